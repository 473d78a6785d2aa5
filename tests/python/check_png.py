#!/usr/bin/env python3
"""check_png.py FILE [MIN_COLOURS] [MIN_INK]: fails (exit 1, saying why) unless FILE is a PNG
picture with at least MIN_COLOURS distinct colours (default 16) and a fraction MIN_INK of
pixels that are not the background (the most common colour; default 0.02): not blank."""
import sys

import numpy as np
from matplotlib import image


def check(path, min_colours=16, min_ink=0.02):
    with open(path, "rb") as f:
        if f.read(8) != b"\x89PNG\r\n\x1a\n":
            return f"{path}: not a PNG file"
    pixels = (image.imread(path)[..., :3] * 255).round().astype(np.uint32)
    flat = (pixels[..., 0] << 16) | (pixels[..., 1] << 8) | pixels[..., 2]
    colours, counts = np.unique(flat, return_counts=True)
    ink = 1.0 - counts.max() / flat.size
    if len(colours) < min_colours:
        return f"{path}: {len(colours)} distinct colours, expected at least {min_colours}"
    if ink < min_ink:
        return f"{path}: {ink:.3%} of the pixels differ from the background, expected {min_ink:.1%}"
    print(f"{path}: {pixels.shape[1]}x{pixels.shape[0]}, {len(colours)} colours, {ink:.1%} not background")
    return None


if __name__ == "__main__":
    problem = check(sys.argv[1], *(float(a) for a in sys.argv[2:]))
    if problem:
        sys.exit(problem)
