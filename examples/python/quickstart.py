#!/usr/bin/env python3
"""The roam pipeline from Python: learn a LASA shape, add an obstacle, plot, export.

    python3 examples/python/quickstart.py [--out DIR]     (default out/)

The LASA Angle shape is read from $ROAM_LASA_DIR, else ../shared/datasets/lasa next to the
checkout; without the dataset it learns four synthetic arches instead.
"""
import argparse, os, pathlib
import matplotlib; matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import roam

root = pathlib.Path(__file__).resolve().parents[2]
parser = argparse.ArgumentParser(); parser.add_argument("--out", default="out")
out = pathlib.Path(parser.parse_args().out); out.mkdir(parents=True, exist_ok=True)
angle = pathlib.Path(os.environ.get("ROAM_LASA_DIR", root.parent / "shared/datasets/lasa")) / "Angle.mat"
if angle.exists():
    demos = [d.position for d in roam.lasa.load(angle, demos=[1, 2, 3, 4], subsample=2)]
    model = roam.learn_mat(angle, demos=[1, 2, 3, 4])              # = roam learn --lasa Angle.mat
else:                                                               # arches from (-40, 0) to (0, 0)
    s = np.linspace(0.0, 1.0, 120)[:, None]
    demos = [np.hstack([-40 + 40 * s, (10 + 2 * k) * np.sin(np.pi * s)]) for k in range(4)]
    model = roam.learn(demos, dt=0.05)
middle = demos[0][len(demos[0]) // 2]                               # an obstacle on the first path
scene = roam.Scene(model.attractor, [roam.Ellipse(center=middle, semi_axes=[3.0, 2.0], orientation=0.4)])
fig, ax = plt.subplots(figsize=(7, 5))
roam.plot.field(ax, model, scene=scene, demos=demos, rollouts=[d[0] for d in demos])
fig.savefig(out / "quickstart.png", dpi=100)
model.save(out / "quickstart_model.json")
model.export_header("float", "quickstart", out=out / "quickstart.hpp")
x, v = model.rollout(demos[0][0], dt=0.01, steps=3000, scene=scene)
print(f"{model}; rollout ends {np.linalg.norm(x[-1] - model.attractor):.3f} from the attractor; "
      f"wrote {out}/quickstart.png, quickstart_model.json, quickstart.hpp ({model.table_bytes()} B of tables)")
