# Learned models from Python: learning (arrays, CSV, LASA), model files, evaluation with and
# without obstacles, rollouts, export — compared byte for byte and bit for bit with the roam
# command run on the same input (at test time, so a change to the learner changes both).
import json
import numpy as np
import pytest

import roam
from conftest import DEMOS_CSV, SCENES, bits, dsopt_file, lasa_file, read_csv, run_cli


def csv_demos(path=DEMOS_CSV):
    """examples/learned_model/demos.csv as lists of positions and times, one per demo."""
    header, rows = read_csv(path)
    assert header[:4] == ["demo", "t", "x", "y"]
    ids = rows[:, 0]
    order = [i for k, i in enumerate(ids) if k == 0 or ids[k - 1] != i]
    return ([rows[ids == i, 2:4] for i in order], [rows[ids == i, 1] for i in order])


def write_demo_csv(path, positions, times, velocities=None):
    with open(path, "w") as f:
        f.write("demo,t,x,y" + (",vx,vy" if velocities is not None else "") + "\n")
        for i, (x, t) in enumerate(zip(positions, times)):
            for k in range(len(t)):
                row = [i + 1, t[k], *x[k]] + ([*velocities[i][k]] if velocities is not None else [])
                f.write(",".join(repr(float(v)) if j else str(int(v)) for j, v in enumerate(row)) + "\n")


@pytest.fixture(scope="module")
def arch(tmp_path_factory):
    """The arch demonstrations' model, learned by the roam command, and its file."""
    out = tmp_path_factory.mktemp("arch") / "arch.json"
    run_cli("learn", "--csv", DEMOS_CSV, "--subsample", "2", "--seed", "1", "--out", out)
    return roam.Model.load(out), out


@pytest.mark.parametrize("subsample,clusters,seed", [(1, "auto", 7), (2, 4, 1), (3, "auto", 0)])
def test_learn_from_arrays_is_roam_learn_byte_for_byte(subsample, clusters, seed, tmp_path):
    positions, times = csv_demos()
    cli_model = tmp_path / "cli.json"
    run_cli("learn", "--csv", DEMOS_CSV, "--subsample", subsample, "--clusters", clusters,
            "--seed", seed, "--out", cli_model)
    model = roam.learn(positions, t=times, subsample=subsample, clusters=clusters, seed=seed,
                       source=str(DEMOS_CSV))
    model.save(tmp_path / "python.json")
    assert (tmp_path / "python.json").read_bytes() == cli_model.read_bytes()
    assert model.training["seed"] == seed and model.training["subsample"] == subsample
    assert model.path == str(tmp_path / "python.json")


def test_learn_with_velocities_and_a_fixed_step_is_roam_learn(tmp_path):
    positions, _ = csv_demos()
    times = [np.arange(len(x)) * 0.05 for x in positions]
    velocities = [np.gradient(x, axis=0) * 20.0 for x in positions]
    write_demo_csv(tmp_path / "v.csv", positions, times, velocities)
    run_cli("learn", "--csv", tmp_path / "v.csv", "--subsample", "1", "--seed", "3", "--out", tmp_path / "cli.json")
    m = roam.learn(positions, velocities, t=times, subsample=1, seed=3, source=str(tmp_path / "v.csv"))
    m.save(tmp_path / "py.json")
    assert (tmp_path / "py.json").read_bytes() == (tmp_path / "cli.json").read_bytes()
    # Without velocities, dt gives the times: forward differences over k·dt.
    write_demo_csv(tmp_path / "p.csv", positions, times)
    run_cli("learn", "--csv", tmp_path / "p.csv", "--subsample", "1", "--out", tmp_path / "cli_p.json")
    roam.learn(positions, dt=0.05, source=str(tmp_path / "p.csv")).save(tmp_path / "py_p.json")
    assert (tmp_path / "py_p.json").read_bytes() == (tmp_path / "cli_p.json").read_bytes()


def test_learn_csv_is_roam_learn(arch, tmp_path):
    _, cli_file = arch
    roam.learn_csv(DEMOS_CSV, subsample=2, seed=1).save(tmp_path / "m.json")
    assert (tmp_path / "m.json").read_bytes() == cli_file.read_bytes()


def test_learn_mat_is_roam_learn(tmp_path):
    angle = lasa_file("Angle")
    run_cli("learn", "--lasa", angle, "--demos", "1,2,3,4", "--subsample", "2", "--seed", "1",
            "--out", tmp_path / "cli.json")
    model = roam.learn_mat(angle, demos=[1, 2, 3, 4])
    model.save(tmp_path / "py.json")
    assert (tmp_path / "py.json").read_bytes() == (tmp_path / "cli.json").read_bytes()
    assert model.training["demos"] == [1, 2, 3, 4] and model.cluster_count >= 3


def test_learn_mat_ds_opt_is_roam_learn_and_reports_the_shifts(tmp_path):
    cshape = dsopt_file("3D_Cshape_top")
    run_cli("learn", "--mat", cshape, "--demos", "1,3,5", "--subsample", "2", "--seed", "1",
            "--out", tmp_path / "cli.json")
    model = roam.learn_mat(cshape, demos=[1, 3, 5])
    model.save(tmp_path / "py.json")
    assert (tmp_path / "py.json").read_bytes() == (tmp_path / "cli.json").read_bytes()
    assert model.dimension == 3
    shifts = model.training["end_shift"]
    assert shifts == json.loads((tmp_path / "cli.json").read_text())["training"]["end_shift"]
    assert len(shifts) == 3 and all(len(s) == 3 for s in shifts)
    assert np.allclose(np.sum(shifts, axis=0), 0.0, atol=1e-12)  # onto the mean of the ends


def test_load_save_round_trip_and_properties(arch, tmp_path):
    model, path = arch
    model.save(tmp_path / "again.json")
    assert (tmp_path / "again.json").read_bytes() == path.read_bytes()
    # The expected figures come from the model file itself: the counts and the table layout
    # the exporter writes (codegen/src/export.cpp): a scalar per value, int32 parents, uint32 offsets.
    doc = json.loads(path.read_text())
    clusters = doc["clusters"]
    regressors = [r for c in clusters for r in c["regressors"]]
    svs = sum(len(r["coefficients"]) for r in regressors)
    k, d = len(clusters), doc["dimension"]
    scalars = 3 * d + 2 * k * d + svs * (d + 1) + 2 * len(regressors)
    assert model.dimension == 2 and model.cluster_count == k == 3 and model.support_vector_count == svs
    assert model.parents.count(-1) == 1 and len(model.parents) == 3
    assert model.training["source"] == str(DEMOS_CSV) and model.training["clusters"] == "auto"
    assert model.training["end_shift"] == []  # the demonstrations end at one point
    assert model.table_bytes("float") == 4 * scalars + 4 * k + 4 * (len(regressors) + 1)
    assert model.table_bytes("double") == 8 * scalars + 4 * k + 4 * (len(regressors) + 1)
    assert repr(model) == f"roam.Model(2D, 3 clusters, {svs} support vectors)"


def test_evaluate_matches_roam_field(arch, tmp_path):
    model, path = arch
    run_cli("field", "--model", path, "--grid", "-2,12,-3,6,40,30", "--out", tmp_path / "f.csv")
    _, cli = read_csv(tmp_path / "f.csv")
    v, status = model.evaluate(cli[:, :2])
    assert np.array_equal(bits(v), bits(cli[:, 2:]))
    assert np.any(status & roam.INFO_OUTSIDE_REGIONS) and not np.all(status & roam.INFO_OUTSIDE_REGIONS)
    v2, s2 = model.evaluate(cli[:, :2], threads=2)
    assert np.array_equal(bits(v2), bits(v)) and np.array_equal(s2, status)


def obstacle_scene(tmp_path, model):
    scene = roam.Scene(model.attractor, [roam.Box(center=[5.0, 3.0], semi_axes=[0.6, 0.4], orientation=0.3)])
    scene.save(tmp_path / "box.json")
    return scene


def test_evaluate_and_rollout_with_obstacles_match_the_cli(arch, tmp_path):
    model, path = arch
    scene = obstacle_scene(tmp_path, model)
    run_cli("field", "--model", path, "--scene", tmp_path / "box.json", "--grid", "0,10,0,6,30,20",
            "--out", tmp_path / "f.csv")
    _, cli = read_csv(tmp_path / "f.csv")
    v, _ = model.evaluate(cli[:, :2], scene=scene)
    assert np.array_equal(bits(v), bits(cli[:, 2:]))
    assert not np.array_equal(v, model.evaluate(cli[:, :2])[0])  # the box changes the field

    run_cli("rollout", "--model", path, "--scene", tmp_path / "box.json", "--from", "0.5,0.5",
            "--steps", "800", "--out", tmp_path / "r.csv")
    _, r = read_csv(tmp_path / "r.csv")
    x, xv = model.rollout([0.5, 0.5], steps=800, scene=scene)
    assert np.array_equal(bits(x), bits(r[:, 1:3])) and np.array_equal(bits(xv), bits(r[:, 3:5]))


def test_export_matches_roam_export(arch, tmp_path):
    _, path = arch
    model = roam.Model.load(path)  # the header names the model file it came from
    for scalar in ("float", "double", "q16.16"):
        out = tmp_path / f"arch_{scalar}.hpp"
        run_cli("export", "--model", path, "--scalar", scalar, "--name", "arch", "--out", out)
        assert model.export_header(scalar, "arch") == out.read_text()
    model.export_header("float", "arch", out=tmp_path / "mine.hpp")
    assert (tmp_path / "mine.hpp").read_text() == (tmp_path / "arch_float.hpp").read_text()
    assert "namespace arch" in roam.learn_csv(DEMOS_CSV).export_header("double", "arch")


def test_region_outlines_hold_their_centers(arch):
    model, _ = arch
    for k in range(model.cluster_count):
        outline = model.region_outline(k)
        assert outline.ndim == 2 and outline.shape[1] == 2 and len(outline) >= 3
        _, status = model.evaluate(outline.mean(axis=0)[None, :])
        assert not status[0] & roam.INFO_OUTSIDE_REGIONS
