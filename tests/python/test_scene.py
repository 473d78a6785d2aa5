# Scenes from Python: the scene files' reader, the core's evaluation, rollouts and export, each
# compared bit for bit with what the roam command computes from the same file.
import math

import numpy as np
import pytest

import roam
from conftest import REFERENCE, SCENES, bits, read_csv, run_cli, write_points

REFERENCE_STEMS = ["ellipse_2d", "ellipse_box_2d", "boundary_2d", "wide_radius_2d",
                   "ellipsoid_3d", "mixed_3d", "hull_3d"]


def reference(stem):
    lines = (REFERENCE / f"{stem}.csv").read_text().splitlines()
    assert lines[0].startswith("# scene=")
    rows = np.array([[float(c) for c in l.split(",")] for l in lines[2:] if l])
    dim = rows.shape[1] // 2
    return "compare=velocity" in lines[0], rows[:, :dim], rows[:, dim:]


@pytest.mark.parametrize("stem", REFERENCE_STEMS)
def test_reference_vectors_bit_for_bit_with_the_cli(stem, tmp_path):
    # The points of the C++ reference test (the author's implementation's velocities):
    # Python gives exactly the doubles `roam field` gives, and both agree with the reference
    # as closely as the C++ test requires.
    compare_speed, x, v_ref = reference(stem)
    assert len(x) >= 200
    scene = roam.Scene.from_json(SCENES / f"{stem}.json")
    v, status = scene.evaluate(x)
    assert v.shape == x.shape and v.dtype == np.float64
    assert status.shape == (len(x),) and status.dtype == np.uint32
    assert not np.any(status & roam.FAULT_MASK)

    write_points(tmp_path / "points.csv", x)
    run_cli("field", "--scene", SCENES / f"{stem}.json", "--points", tmp_path / "points.csv",
            "--out", tmp_path / "out.csv")
    _, cli = read_csv(tmp_path / "out.csv")
    assert np.array_equal(bits(cli[:, :x.shape[1]]), bits(x))
    assert np.array_equal(bits(v), bits(cli[:, x.shape[1]:]))

    cos = np.sum(v * v_ref, axis=1) / (np.linalg.norm(v, axis=1) * np.linalg.norm(v_ref, axis=1))
    angle = np.arccos(np.clip(cos, -1.0, 1.0))
    assert angle.max() < 1e-7
    if compare_speed:
        speed = np.abs(np.linalg.norm(v, axis=1) - np.linalg.norm(v_ref, axis=1)) / np.linalg.norm(v_ref, axis=1)
        assert speed.max() < 1e-9


@pytest.mark.parametrize("method", ["rotation", "modulation", "none"])
def test_methods_and_grid_match_the_cli(method, tmp_path):
    run_cli("field", "--scene", SCENES / "ellipse_box_2d.json", "--grid", "-4,6,-5,4,41,37",
            "--method", method, "--out", tmp_path / "grid.csv")
    _, cli = read_csv(tmp_path / "grid.csv")
    scene = roam.Scene.from_json(str(SCENES / "ellipse_box_2d.json"))
    v, status = scene.evaluate(cli[:, :2], method=method)
    assert np.array_equal(bits(v), bits(cli[:, 2:]))
    if method == "none":
        assert np.array_equal(v, -(cli[:, :2] - scene.attractor))  # f(x) = -(x - x_a), gain 1


def test_threads_change_nothing():
    rng = np.random.default_rng(3)
    x = rng.uniform(-5, 6, size=(5000, 2))
    scene = roam.Scene.from_json(SCENES / "ellipse_box_2d.json")
    v1, s1 = scene.evaluate(x)
    for threads in (2, 3, 0):
        v, s = scene.evaluate(x, threads=threads)
        assert np.array_equal(bits(v), bits(v1)) and np.array_equal(s, s1)


def test_non_finite_points_get_the_cores_answer():
    scene = roam.Scene.from_json(SCENES / "ellipse_2d.json")
    x = np.array([[np.nan, 0.0], [0.0, np.inf], [-np.inf, 1.0], [-3.0, 0.0]])
    v, status = scene.evaluate(x)
    assert np.all(v[:3] == 0.0)
    assert np.all(status[:3] == roam.FAULT_NON_FINITE_INPUT)
    assert status[3] == roam.STATUS_OK and np.linalg.norm(v[3]) > 0


def test_inside_an_obstacle_is_flagged():
    scene = roam.Scene([4.0, 1.0], [roam.Ellipse(center=[1.0, 0.5], semi_axes=[1.0, 2.0])])
    _, status = scene.evaluate([[1.0, 0.5], [-3.0, -3.0]])
    assert status[0] & roam.INFO_INSIDE_OBSTACLE and not status[1] & roam.INFO_INSIDE_OBSTACLE


def test_a_scene_built_in_python_is_the_scene_file():
    # examples/scenes/ellipse_box_2d.json, written out with Ellipse and Box.
    built = roam.Scene(
        [4.0, 1.0],
        [roam.Ellipse(center=[1.0, 0.5], semi_axes=np.array([1.0, 2.0]), orientation=0.5235987755982988),
         roam.Box(center=(2.6, -2.4), semi_axes=[0.8, 0.5], orientation=-0.349)],
        gain=1.0)
    loaded = roam.Scene.from_json(SCENES / "ellipse_box_2d.json")
    assert built.to_json() == loaded.to_json()
    assert roam.Scene.from_json(loaded.to_dict()).to_json() == loaded.to_json()
    x = np.random.default_rng(1).uniform(-4, 6, size=(500, 2))
    assert np.array_equal(bits(built.evaluate(x)[0]), bits(loaded.evaluate(x)[0]))
    obstacles = loaded.obstacles
    assert [type(o) for o in obstacles] == [roam.Ellipse, roam.Box]
    assert obstacles[1].center == [2.6, -2.4] and obstacles[1].orientation == -0.349


def test_every_obstacle_option_reaches_the_scene():
    scene = roam.Scene(
        [0.0, 0.0, 0.0],
        [roam.Ellipse(center=[2, 0, 0], semi_axes=[1, 0.5, 0.5], orientation=(1.0, 0.0, 0.0, 0.0),
                      margin=0.1, reference_point=[0.2, 0, 0], velocity=[0, 0.1, 0]),
         roam.Box(center=[0, 0, 0], semi_axes=[8, 8, 8], boundary=True, margin=0.5)],
        max_speed=2.0, method="modulation", convergence_radius=2.0, smoothness=0.5,
        sticky_surface=False)
    d = scene.to_dict()
    assert scene.dimension == 3 and scene.method == "modulation"
    assert d["dynamics"]["max_speed"] == 2.0
    assert d["obstacles"][0]["reference_point"] == [0.2, 0, 0]
    assert d["obstacles"][0]["velocity"] == [0, 0.1, 0]
    assert d["obstacles"][0]["orientation"] == {"w": 1.0, "x": 0.0, "y": 0.0, "z": 0.0}
    assert d["obstacles"][1]["boundary"] is True
    assert d["avoidance"] == {"method": "modulation", "convergence_radius": 2.0,
                              "smoothness": 0.5, "sticky_surface": False}
    v, _ = scene.evaluate([[6.0, 0.0, 0.0]])
    assert np.linalg.norm(v) <= 2.0 + 1e-12


def test_save_load_and_export_match_the_cli(tmp_path):
    scene = roam.Scene.from_json(SCENES / "mixed_3d.json")
    scene.save(tmp_path / "copy.json")
    assert roam.Scene.from_json(tmp_path / "copy.json").to_json() == scene.to_json()
    for scalar in ("float", "double", "q16.16"):
        out = tmp_path / f"cell_{scalar}.hpp"
        run_cli("export", "--scene", SCENES / "mixed_3d.json", "--scalar", scalar, "--name", "cell",
                "--out", out)
        assert scene.export_header(scalar, "cell") == out.read_text()
    scene.export_header("float", "cell", out=tmp_path / "mine.hpp")
    assert (tmp_path / "mine.hpp").read_text() == (tmp_path / "cell_float.hpp").read_text()


def test_rollout_matches_the_cli(tmp_path):
    run_cli("rollout", "--scene", SCENES / "ellipse_box_2d.json", "--from", "-2,0.3", "--dt", "0.01",
            "--steps", "500", "--out", tmp_path / "r.csv")
    header, cli = read_csv(tmp_path / "r.csv")
    assert header == ["t", "x", "y", "vx", "vy"]
    x, v = roam.Scene.from_json(SCENES / "ellipse_box_2d.json").rollout([-2.0, 0.3], dt=0.01, steps=500)
    assert x.shape == (501, 2) and v.shape == (501, 2)
    assert np.array_equal(bits(x), bits(cli[:, 1:3])) and np.array_equal(bits(v), bits(cli[:, 3:5]))


def test_help_and_repr_say_what_things_are():
    assert "scene file" in roam.Scene.__doc__ and "JSON path" in roam.Scene.__doc__
    assert "FAULT_NON_FINITE_INPUT" in roam.Scene.evaluate.__doc__
    assert repr(roam.Scene.from_json(SCENES / "ellipse_box_2d.json")) == \
        "roam.Scene(2D, 2 obstacles, method='rotation')"
    assert roam.__version__.count(".") == 2
    assert math.isclose(roam.Scene([1.0, 2.0]).attractor[1], 2.0)


def test_the_type_stubs_cover_the_api():
    # Every public name and method of the package has its stub (roam/*.pyi), and no stub
    # names something the package lacks.
    import ast
    import inspect
    from pathlib import Path

    def declared(tree):
        names, members = set(), {}
        for node in tree.body:
            if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
                names.add(node.name)
            if isinstance(node, ast.ClassDef):
                members[node.name] = {n.name for n in node.body if isinstance(n, ast.FunctionDef)}
            if isinstance(node, (ast.AnnAssign, ast.Assign)):
                targets = [node.target] if isinstance(node, ast.AnnAssign) else node.targets
                names.update(t.id for t in targets if isinstance(t, ast.Name))
            if isinstance(node, ast.ImportFrom):
                names.update(a.asname or a.name for a in node.names)
        return names, members

    package = Path(roam.__file__).parent
    for module in (roam, roam.lasa, roam.metrics, roam.plot):
        stub = package / (Path(module.__file__).stem + ".pyi")
        names, members = declared(ast.parse(stub.read_text()))
        public = set(getattr(module, "__all__"))
        assert public <= names, f"{stub.name} lacks {public - names}"
        for cls in members:
            runtime = {n for n, _ in inspect.getmembers(getattr(module, cls)) if not n.startswith("_")}
            runtime = {n for n in runtime if not isinstance(getattr(getattr(module, cls), n), (str, int, float))}
            stubbed = {n for n in members[cls] if not n.startswith("_")}
            assert stubbed <= runtime | set(getattr(getattr(module, cls), "_fields", ())), (cls, stubbed - runtime)
            if cls in ("Scene", "Model"):
                assert runtime <= stubbed, f"{stub.name}: {cls} lacks {runtime - stubbed}"
