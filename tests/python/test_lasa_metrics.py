# roam.lasa and roam.metrics: the LASA loader's arrays and the benchmark's numbers, against
# `roam lasa-bench` on the same shape (its report prints 10 significant digits).
import csv

import numpy as np
import pytest

import roam
from conftest import DEMOS_CSV, lasa_file, run_cli


def test_lasa_load_gives_the_files_demonstrations():
    angle = lasa_file("Angle")
    demos = roam.lasa.load(angle)
    assert len(demos) == 7
    d = demos[0]
    assert d.position.shape == (1000, 2) and d.velocity.shape == (1000, 2) and d.t.shape == (1000,)
    assert np.all(np.diff(d.t) > 0)
    assert np.allclose(d.position[-1], 0.0)  # LASA demonstrations end at the origin
    half = roam.lasa.load(angle, demos=[3, 1], subsample=2)
    assert np.array_equal(half[0].position, demos[2].position[::2])
    assert np.array_equal(half[1].velocity, demos[0].velocity[::2])


def test_metrics_are_lasa_bench(tmp_path):
    angle = lasa_file("Angle")
    run_cli("lasa-bench", "--data", angle.parent, "--shapes", "Angle", "--out", tmp_path / "r.csv")
    with open(tmp_path / "r.csv") as f:
        row = next(csv.DictReader(f))
    model = roam.learn_mat(angle, demos=[1, 2, 3, 4], subsample=2, seed=1)
    demos = roam.lasa.load(angle, subsample=2)
    train, test = demos[:4], demos[4:]
    for split, name in ((train, "train"), (test, "test")):
        x = [d.position for d in split]
        v = [d.velocity for d in split]
        assert roam.metrics.rmse(model, x, v) == pytest.approx(float(row[f"rmse_{name}"]), rel=1e-9)
        assert roam.metrics.edot(model, x, v) == pytest.approx(float(row[f"edot_{name}"]), rel=1e-8)
        dtwd = roam.metrics.dtwd(model, x)
        assert len(dtwd) == len(split)
        assert np.mean(dtwd) == pytest.approx(float(row[f"dtwd_{name}"]), rel=1e-9)
    bound, k = roam.metrics.direction_bound([d.position for d in train], [d.velocity for d in train],
                                            [d.position for d in test], [d.velocity for d in test])
    assert bound == pytest.approx(float(row["edot_test_bound"]), rel=1e-9)
    assert k == int(float(row["bound_neighbours"]))
    one = roam.metrics.dtwd(model, train[0].position)
    assert np.isfinite(one) and one > 0


def test_metrics_by_hand():
    # A scene whose field is exactly f(x) = -x (method none): the demonstrated velocity -x
    # gives zero error, 2x (opposite) gives ė = 2, and the RMSE is the per-point RMS.
    scene = roam.Scene([0.0, 0.0], method="none")
    x = np.array([[1.0, 0.0], [0.0, 2.0], [3.0, 4.0]])
    assert roam.metrics.rmse(scene, x, -x) == 0.0
    assert roam.metrics.edot(scene, x, -x) == pytest.approx(0.0, abs=1e-15)
    assert roam.metrics.edot(scene, x, x) == pytest.approx(2.0)
    expected = np.mean(np.sqrt(np.mean((-x - 0.0) ** 2, axis=1)))
    assert roam.metrics.rmse(scene, x, np.zeros_like(x)) == pytest.approx(expected)
    a = np.array([[0.0, 0.0], [1.0, 0.0]])
    b = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]])
    assert roam.metrics.dtw(a, b) == pytest.approx(1.0)  # 0 + 0 + |(1,0) - (2,0)|
    assert roam.metrics.dtw(a, a) == 0.0
    # The bound: agreeing neighbours predict exactly; two demonstrations moving opposite ways
    # along one line leave about 1 whatever k.
    line = np.column_stack([np.arange(50.0), np.zeros(50)])
    right = np.tile([2.0, 0.0], (50, 1))
    test = np.column_stack([np.arange(40) * 1.1 + 0.3, np.zeros(40)])
    assert roam.metrics.direction_bound(line, right, test, np.tile([1.0, 0.0], (40, 1)))[0] == pytest.approx(0.0, abs=1e-12)
    both_x, both_v = [line, line + [0.5, 0.0]], [right, -right]
    contra, _ = roam.metrics.direction_bound(both_x, both_v, test, np.tile([1.0, 0.0], (40, 1)))
    assert 0.7 < contra < 1.3
    with pytest.raises(ValueError, match="neighbour"):
        roam.metrics.direction_bound(line, right, test, np.tile([1.0, 0.0], (40, 1)), neighbours=[0])
    model = roam.learn_csv(DEMOS_CSV)
    positions = [np.asarray(p) for p in (model.rollout([-40.0, 0.0], steps=100)[0],)]
    assert roam.metrics.dtwd(model, positions[0], start_index=0, steps=100) >= 0.0
