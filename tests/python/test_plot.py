# roam.plot: matplotlib drawings of scenes and models, and the `roam plot` picture itself.
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import roam  # noqa: E402
from check_png import check  # noqa: E402
from conftest import DEMOS_CSV, SCENES  # noqa: E402
from test_model import csv_demos  # noqa: E402


def test_field_of_a_scene(tmp_path):
    scene = roam.Scene.from_json(SCENES / "boundary_2d.json")
    fig, ax = plt.subplots(figsize=(5, 4))
    assert roam.plot.field(ax, scene, rollouts=[[-1.0, 1.0]], resolution=60) is ax
    from matplotlib.patches import Ellipse, Polygon

    shapes = [p for p in ax.patches if isinstance(p, (Ellipse, Polygon))]
    assert len(shapes) >= len(scene.obstacles) and ax.get_aspect() == 1.0
    fig.savefig(tmp_path / "scene.png", dpi=80)
    plt.close(fig)
    assert check(tmp_path / "scene.png") is None


def test_field_of_a_model_with_an_obstacle(tmp_path):
    model = roam.learn_csv(DEMOS_CSV)
    scene = roam.Scene(model.attractor, [roam.Ellipse(center=[5.0, 3.0], semi_axes=[0.8, 0.5], margin=0.2)])
    fig, ax = plt.subplots(figsize=(5, 4))
    positions, _ = csv_demos()
    roam.plot.field(ax, model, scene=scene, demos=positions, rollouts=[p[0] for p in positions], resolution=50)
    # regions + the obstacle and its margin; demos and rollouts are lines
    from matplotlib.patches import Ellipse, Polygon  # streamplot's arrows are patches too

    assert sum(isinstance(p, Polygon) for p in ax.patches) == model.cluster_count
    assert sum(isinstance(p, Ellipse) for p in ax.patches) == 2
    assert len(ax.lines) >= 2 * len(positions) + 1
    fig.savefig(tmp_path / "model.png", dpi=80)
    plt.close(fig)
    assert check(tmp_path / "model.png") is None
    with pytest.raises(ValueError, match="only with a model"):
        roam.plot.field(ax, scene, scene=scene)
    with pytest.raises(ValueError, match="3D; plots are 2D only"):
        roam.plot.field(ax, roam.Scene.from_json(SCENES / "mixed_3d.json"))
    with pytest.raises(ValueError, match=r"^range: needs xmin < xmax"):
        roam.plot.field(ax, model, range=(1, 0, 0, 1))


def test_png_is_roam_plot(tmp_path):
    model = roam.learn_csv(DEMOS_CSV)
    positions, _ = csv_demos()
    roam.plot.png(model, tmp_path / "m.png", demos=positions, width=400, height=300)
    roam.plot.png(roam.Scene.from_json(SCENES / "ellipse_box_2d.json"), tmp_path / "s.png", width=400, height=300)
    for name in ("m.png", "s.png"):
        assert check(tmp_path / name) is None
    with pytest.raises(ValueError, match="is a 3D scene"):
        roam.plot.png(roam.Scene.from_json(SCENES / "mixed_3d.json"), tmp_path / "never.png")
    assert not (tmp_path / "never.png").exists()
    blank = tmp_path / "blank.png"
    plt.imsave(blank, np.ones((20, 20, 3)))
    assert "distinct colours" in check(blank)
