# Bad input is a ValueError with a message that names the argument (or file and JSON path) and
# what is wrong — the roam command's messages where the same check applies — never a crash.
import re

import numpy as np
import pytest

import roam
from conftest import DEMOS_CSV, SCENES, run_cli


@pytest.fixture(scope="module")
def scene():
    return roam.Scene.from_json(SCENES / "ellipse_box_2d.json")


@pytest.fixture(scope="module")
def model():
    return roam.learn_csv(DEMOS_CSV)


def raises(message, call, *args, **kwargs):
    with pytest.raises(ValueError, match=message) as info:
        call(*args, **kwargs)
    return str(info.value)


@pytest.mark.parametrize("points,message", [
    (np.zeros((4, 3)), r"^points: expected an \(N, 2\) array, got shape \(4, 3\)$"),
    (np.zeros(2), r"^points: expected an \(N, 2\) array, got shape \(2,\)$"),
    (np.zeros((2, 2, 2)), r"^points: expected an \(N, 2\) array, got shape \(2, 2, 2\)$"),
    (np.array([["a", "b"]]), r"^points: expected an \(N, 2\) array of numbers \(float64\), got dtype <U1$"),
    (np.zeros((3, 2), dtype=complex), r"got dtype complex128$"),
    (np.array([[1, None]], dtype=object), r"got dtype object$"),
    ("1,2", r"got dtype <U3$"),
])
def test_points_of_the_wrong_shape_or_dtype(scene, model, points, message):
    raises(message, scene.evaluate, points)
    raises(message, model.evaluate, points)


def test_other_numbers_are_converted(scene):
    ref, _ = scene.evaluate(np.array([[1.0, -3.0], [0.0, 0.0]]))
    for points in ([[1, -3], [0, 0]], np.array([[1, -3], [0, 0]], dtype=np.int32),
                   np.array([[1.0, -3.0], [0.0, 0.0]], dtype=np.float32),
                   np.asfortranarray([[1.0, -3.0], [0.0, 0.0]])):
        assert np.array_equal(scene.evaluate(points)[0], ref)
    v, s = scene.evaluate(np.zeros((0, 2)))
    assert v.shape == (0, 2) and s.shape == (0,)


def test_bad_arguments_of_evaluate_and_rollout(scene, model):
    raises(r'^method: expected "rotation", "modulation" or "none" \(got "rotate"\)$', scene.evaluate, [[0, 0]], method="rotate")
    raises(r"^threads: must be >= 0", scene.evaluate, [[0, 0]], threads=-1)
    raises(r"^dt: must be a finite number > 0 \(got -0\.1", scene.rollout, [0, 0], dt=-0.1)
    raises(r"^dt: must be a finite number > 0 \(got nan", model.rollout, [0, 0], dt=float("nan"))
    raises(r"^steps: must be 1 to 10000000 \(got 0\)$", model.rollout, [0, 0], steps=0)
    raises(r"^start: expected a \(2,\) array, got shape \(3,\)$", model.rollout, [0, 0, 0])
    raises(r"^start\[1\]: must be a finite number \(got nan\)$", scene.rollout, [0, np.nan])


def test_bad_scene_documents_name_the_json_path(tmp_path):
    raises(r"^Scene: obstacles\[1\]\.semi_axes\[0\]: must be > 0 \(got -1\)$", roam.Scene,
           [4.0, 1.0], [roam.Ellipse(center=[1, 0], semi_axes=[1, 1]), roam.Box(center=[0, 0], semi_axes=[-1, 1])])
    raises(r"^Scene: obstacles\[0\]\.center\[0\]: must be a finite number \(got nan\)$", roam.Scene,
           [0.0, 0.0], [roam.Ellipse(center=[np.nan, 0], semi_axes=[1, 1])])
    raises(r"^Scene: dynamics\.attractor\[1\]: must be a finite number \(got inf\)$", roam.Scene, [0.0, np.inf])
    raises(r"^Scene: avoidance\.method: ", roam.Scene, [0.0, 0.0], method="rotate")
    raises(r"^Scene: obstacles\[0\]\.center: ", roam.Scene, [0.0, 0.0], [roam.Ellipse(center=[0, 0, 0], semi_axes=[1, 1])])
    raises(r"^scene: dimension: ", roam.Scene.from_json, {"dimension": 4})
    raises(r"^scene: ", roam.Scene.from_json, {"dimension": 2, "dynamics": {"type": "linear", "attractor": [0, 0]}, "extra": 1})
    raises(r"^Scene: obstacles\[0\]: expected a number, list, dict or string, got object$",
           roam.Scene, [0.0, 0.0], [object()])
    # A scene file: the same message as `roam field` prints.
    bad = SCENES.parent.parent / "tests" / "host_tools" / "data" / "bad_semi_axes_2d.json"
    message = raises(r"bad_semi_axes_2d\.json: obstacles\[1\]\.semi_axes\[0\]: must be > 0 \(got -1\)$",
                     roam.Scene.from_json, bad)
    cli = run_cli("field", "--scene", bad, "--grid", "0,1,0,1,2,2", "--out", tmp_path / "x.csv", expect=2)
    assert cli.strip() == f"roam: error: {message}"
    (tmp_path / "broken.json").write_text('{"dimension": 2,\n "dynamics": {')
    raises(r"broken\.json: .*parse error at line 2", roam.Scene.from_json, tmp_path / "broken.json")
    raises(r"missing\.json", roam.Scene.from_json, tmp_path / "missing.json")
    raises(r"^Scene\.from_json: expected a file path, got int$", roam.Scene.from_json, 3)


def test_bad_model_files(tmp_path):
    (tmp_path / "m.json").write_text('{"format": "roam-model", "schema_version": 1, "dimension": 2}')
    message = raises(r"m\.json: ", roam.Model.load, tmp_path / "m.json")
    cli = run_cli("field", "--model", tmp_path / "m.json", "--grid", "0,1,0,1,2,2", "--out", tmp_path / "x.csv", expect=2)
    assert cli.strip() == f"roam: error: {message}"
    (tmp_path / "t.json").write_text("[1, 2")
    raises(r"t\.json: .*parse error", roam.Model.load, tmp_path / "t.json")


def test_bad_demonstrations():
    x = np.column_stack([np.linspace(-1, 0, 20), np.linspace(1, 0, 20)])
    raises(r"^demos: expected a list of \(T, D\) position arrays \(one per demonstration\), got ndarray$", roam.learn, x)
    raises(r"^demos: expected at least one demonstration", roam.learn, [])
    raises(r"^demos\[1\]: expected an \(N, 2\) array, got shape \(20, 3\)$", roam.learn, [x, np.zeros((20, 3))])
    raises(r"^demos\[0\]: expected 2 or 3 columns \(x, y\[, z\]\), got 4$", roam.learn, [np.zeros((5, 4))])
    y = x.copy()
    y[7, 1] = np.nan
    raises(r"^demos\[1\]\[7, 1\]: must be a finite number \(got nan\)$", roam.learn, [x, y])
    raises(r"^demos\[0\]: has 1 sample\(s\), needs at least 2$", roam.learn, [x[:1]])
    raises(r"^demos\[0\]: expected .* of numbers \(float64\), got dtype <U", roam.learn, [np.array([["a", "b"]])])
    raises(r"^velocities: expected one array per demonstration \(2\), got 1$", roam.learn, [x, x], [x])
    raises(r"^velocities\[0\]: expected 20 rows \(as demos\[0\]\), got 19$", roam.learn, [x], [x[1:]])
    t = np.linspace(0, 1, 20)
    t[5] = t[4]
    raises(r"^t\[0\]\[5\]: times must increase", roam.learn, [x], t=[t])
    raises(r"^t\[0\]: expected a \(20,\) array of times, got shape \(19,\)$", roam.learn, [x], t=[t[1:]])
    raises(r"^dt: must be a finite number > 0", roam.learn, [x], dt=0.0)
    raises(r'^clusters: expected "auto" or a number of clusters 1\.\.64 \(got 0\)$', roam.learn, [x], clusters=0)
    raises(r"^clusters: .*\(got 'many'\)$", roam.learn_csv, DEMOS_CSV, clusters="many")
    raises(r"^subsample: must be >= 1 \(got 0\)$", roam.learn, [x], subsample=0)
    raises(r"demos\.csv:2: demo 1: 120 samples, subsampled by 1000, leave 1 \(need at least 2\)$", roam.learn_csv, DEMOS_CSV, subsample=1000)
    at_rest = [np.zeros((10, 2)), np.zeros((10, 2))]
    raises(r"^python: the demonstrations do not move$", roam.learn, at_rest)  # the learner's refusal


def test_bad_lasa_files_and_exports(tmp_path, model):
    (tmp_path / "Angle.mat").write_bytes(b"MATLAB 5.0 MAT-file, truncated")
    raises(r"Angle\.mat", roam.lasa.load, tmp_path / "Angle.mat")
    raises(r"Angle\.mat", roam.learn_mat, tmp_path / "Angle.mat")
    raises(r"--scalar", model.export_header, "half")
    raises(r'^--name: "not an identifier" is not a C\+\+ identifier$', model.export_header, "float", "not an identifier")
    raises(r"no such file", roam.lasa.load, tmp_path / "None.mat")


def test_scenes_that_cannot_go_with_a_model(model):
    raises(r"^Scene: is a 3D scene but the model is 2D$", model.evaluate, [[0, 0]],
           scene=roam.Scene([0.0, 0.0, 0.0]))
    raises(r'^Scene: avoidance\.method "modulation" cannot be used with a learned model',
           model.evaluate, [[0, 0]], scene=roam.Scene([0.0, 0.0], method="modulation"))
    raises(r"^scene: expected a roam\.Scene or None, got str$", model.evaluate, [[0, 0]], scene="box.json")
    raises(r"^field: expected a roam\.Model or a roam\.Scene, got list$", roam.metrics.rmse, [1], [[0, 0]], [[0, 0]])
    raises(r"^velocities: expected as many rows as positions \(2\), got 1$", roam.metrics.rmse,
           model, [[0, 0], [1, 1]], [[0, 0]])
    raises(r"^positions\[0, 0\]: must be a finite number \(got nan\)$", roam.metrics.edot, model, [[np.nan, 0]], [[0, 0]])
    raises(r"^k: must be 0 to 2 \(got 9\)$", model.region_outline, 9)  # the arch model: 3 clusters


def test_options_of_the_wrong_type(model, scene):
    # Not pybind11's "incompatible function arguments": a ValueError naming the option.
    raises(r"^dt: expected a number, got str 'x'$", model.rollout, [0, 0], dt="x")
    raises(r"^steps: expected an integer, got float 1\.5$", scene.rollout, [0, 0], steps=1.5)
    raises(r"^threads: expected an integer, got float 1\.5$", model.evaluate, [[0, 0]], threads=1.5)
    raises(r"^threads: expected an integer, got bool True$", scene.evaluate, [[0, 0]], threads=True)
    raises(r"^seed: must be >= 0 \(got -1\)$", roam.learn_csv, DEMOS_CSV, seed=-1)
    raises(r"^subsample: expected an integer, got str '2'$", roam.learn_csv, DEMOS_CSV, subsample="2")
    raises(r"^scalar: expected a string, got int 3$", model.export_header, 3, "a")
    raises(r"^method: expected a string, got int 1$", scene.evaluate, [[0, 0]], method=1)
    raises(r"^demos\[1\]: expected an integer, got str '2'$", roam.learn_mat, "Angle.mat", demos=[1, "2"])
    raises(r"^subsample: must be >= 1 \(got 0\)$", roam.lasa.load, "Angle.mat", subsample=0)
    raises(r"^start_index: expected an integer", roam.metrics.dtwd, model, np.zeros((30, 2)), start_index=None)
    assert model.rollout([0, 0], dt=np.float32(0.01), steps=np.int64(3))[0].shape == (4, 2)
