#!/usr/bin/env python3
"""Evaluation throughput of the Python module roam: time per point over a batch of 10^5 points.

    PYTHONPATH=build/python python3 bench/python_bench.py [--points N] [--reference DIR]

Fields: the scene examples/scenes/ellipse_box_2d.json (ROAM, and classic modulation), a
learned model (LASA Angle, demos 1-4, from $ROAM_LASA_DIR or ../shared/datasets/lasa; without
the dataset the arch of examples/learned_model/demos.csv), and that model with the two
obstacles of examples/scenes/angle_obstacle.json; each with 1 thread and with one per core.
The points are uniform in the field's plot range (seeded). Best of --repeats runs.

--reference DIR (or $ROAM_REF_DIR): the author's Python implementation, fetched by you (three
repositories, as tests/reference/README.md describes; never part of roam). The scene is then
also evaluated by it, through tests/reference/generate_reference.py's scene builder (with its
run-time patches), on the first --reference-points points, and the speed-up is printed; with
the LASA dataset (and Debian's python3-sklearn) so is the author's K-Means motion learner,
fitted to the same demonstrations and timed on the model's points.
"""
import argparse
import importlib.util
import os
import time
import warnings
from pathlib import Path

import numpy as np

import roam

ROOT = Path(__file__).resolve().parents[1]


def best_time(call, repeats):
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        call()
        best = min(best, time.perf_counter() - t0)
    return best


def points_in(range_, n, seed=5):
    xmin, xmax, ymin, ymax = range_
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(xmin, xmax, n), rng.uniform(ymin, ymax, n)])


def report(label, seconds, n):
    print(f"{label:48s} {1e9 * seconds / n:9.1f} ns/point  {n / seconds / 1e6:7.2f} M points/s")
    return seconds / n


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--points", type=int, default=100_000)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--reference", default=os.environ.get("ROAM_REF_DIR"),
                        help="the author's implementation (default $ROAM_REF_DIR; none: skipped)")
    parser.add_argument("--reference-points", type=int, default=1000)
    args = parser.parse_args()
    n = args.points
    cores = os.cpu_count() or 1
    print(f"roam {roam.__version__}, {n} points per batch, best of {args.repeats}; {cores} cores")

    scene_file = ROOT / "examples" / "scenes" / "ellipse_box_2d.json"
    scene = roam.Scene.from_json(scene_file)
    x_scene = points_in(scene._data.default_plot_range(), n)
    per_point = {}
    for method in ("rotation", "modulation"):
        for threads in (1, 0):
            t = best_time(lambda: scene.evaluate(x_scene, method=method, threads=threads), args.repeats)
            label = f"scene ellipse_box_2d, {method}, threads={threads or cores}"
            per_point[(method, threads)] = report(label, t, n)

    lasa = Path(os.environ.get("ROAM_LASA_DIR", ROOT.parent / "shared" / "datasets" / "lasa")) / "Angle.mat"
    if lasa.exists():
        model, name = roam.learn_mat(lasa, demos=[1, 2, 3, 4]), "LASA Angle"
    else:
        model, name = roam.learn_csv(ROOT / "examples" / "learned_model" / "demos.csv"), "arch (no LASA)"
    obstacles = roam.Scene.from_json(ROOT / "examples" / "scenes" / "angle_obstacle.json")
    x_model = points_in(model._data.default_plot_range(None), n)
    label = f"model {name} ({model.cluster_count} clusters, {model.support_vector_count} SVs)"
    model_per_point = 0.0
    for threads in (1, 0):
        t = best_time(lambda: model.evaluate(x_model, threads=threads), args.repeats)
        seconds = report(f"{label}, threads={threads or cores}", t, n)
        model_per_point = model_per_point or seconds
    if lasa.exists():
        for threads in (1, 0):
            t = best_time(lambda: model.evaluate(x_model, scene=obstacles, threads=threads), args.repeats)
            report(f"model {name} + 2 obstacles, threads={threads or cores}", t, n)

    if not args.reference:
        print("reference: not measured (give --reference DIR or $ROAM_REF_DIR: the author's implementation)")
        return
    spec = importlib.util.spec_from_file_location(
        "generate_reference", ROOT / "tests" / "reference" / "generate_reference.py")
    gen = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(gen)
    ref = gen.import_reference(args.reference)
    gen.Patches(ref).enable_all()
    ref_scene = gen.Scene(ref, scene_file)
    subset = x_scene[: args.reference_points]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for p in subset[:10]:
            ref_scene.evaluate(p)
        t = best_time(lambda: [ref_scene.evaluate(p) for p in subset], max(1, args.repeats // 2))
    ref_per_point = report(f"reference implementation, scene ellipse_box_2d ({len(subset)} points)",
                           t, len(subset))
    one = per_point[("rotation", 1)]
    print(f"speed-up of roam, rotation: {ref_per_point / one:,.0f}x (1 thread), "
          f"{ref_per_point / per_point[('rotation', 0)]:,.0f}x ({cores} threads)")

    if not lasa.exists():
        print("reference learner: not measured (needs the LASA dataset)")
        return
    # The author's K-Means motion learner, fitted to the same demonstrations (LASA Angle, demos
    # 1-4, subsample 2) handed over in the layout its HandwrittingHandler reads, its attractor
    # set to the origin (where LASA ends; that handler leaves it unset), and its predict()
    # timed on the model's points. Its model is its own, so this compares speed, not answers.
    import vartools.handwritting_handler as handler
    from nonlinear_avoidance.kmeans_learner import KMeansMotionLearner

    demos = roam.lasa.load(lasa, demos=[1, 2, 3, 4], subsample=2)
    cells = np.empty((1, len(demos)), dtype=object)
    for i, d in enumerate(demos):
        cells[0, i] = np.vstack([d.position.T, d.velocity.T])
    handler.scipy.io.loadmat = lambda *_args, **_kwargs: {"data": cells}
    np.random.seed(1)
    data = handler.HandwrittingHandler(file_name=lasa.name, directory_name=str(lasa.parent))
    data.attractor = data.attractor_position = np.zeros(2)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        learner = KMeansMotionLearner(data)
        subset = x_model[: args.reference_points]
        t = best_time(lambda: [learner.predict(p) for p in subset], max(1, args.repeats // 2))
    ref_model = report(f"reference K-Means learner, LASA Angle ({len(subset)} points)", t, len(subset))
    print(f"speed-up of roam's learned model: {ref_model / model_per_point:,.0f}x (1 thread)")


if __name__ == "__main__":
    main()
