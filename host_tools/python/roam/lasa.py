"""LASA handwriting .mat files (MATLAB v5), read by roam's loader (the one `roam learn --lasa`
uses, with its integrity checks): demonstrations as numpy arrays.

>>> demos = roam.lasa.load("Angle.mat")           # all 7, every sample
>>> demos[0].position.shape, demos[0].velocity.shape, demos[0].t.shape
((1000, 2), (1000, 2), (1000,))

The dataset is not part of roam (its terms forbid redistribution); see the README for where
to get it.
"""
from __future__ import annotations

import os
from typing import List, NamedTuple, Optional, Sequence, Union

import numpy as np

from . import _roam

__all__ = ["Demonstration", "load"]


class Demonstration(NamedTuple):
    """One demonstration: times (T,), positions (T, 2) and the dataset's own velocities (T, 2)."""

    t: np.ndarray
    position: np.ndarray
    velocity: np.ndarray


def load(path: Union[str, "os.PathLike[str]"], demos: Optional[Sequence[int]] = None,
         subsample: int = 1) -> List[Demonstration]:
    """The demonstrations of a LASA .mat file. demos: 1-based indices (default all, in order);
    subsample keeps every n-th sample, starting at the first. A damaged file or a bad index is
    a ValueError naming the file and the MATLAB element, e.g.
    "Angle.mat: demos{3}.pos: expected a 2×N double matrix, got 3×1000"."""
    from . import _fspath, _integer

    indices = [_integer(d, f"demos[{i}]") for i, d in enumerate(demos or [])]
    subsample = _integer(subsample, "subsample", 1)
    return [Demonstration(*d) for d in _roam.load_lasa(_fspath(path, "path"), indices, subsample)]
