"""Pictures of 2D fields with matplotlib (imported on first use; roam works without it).

field(ax, scene_or_model, ...) draws what `roam plot` draws — obstacles (light grey, dark
outline, the margin dashed; a hull grey outside, white inside), the attractor (a black star),
dark-blue streamlines and, for a model, its regions, the demonstrations and rollouts — into a
matplotlib Axes, so that it can sit in a figure with others. png(...) writes the `roam plot`
picture itself (drawn by roam's own cairo renderer, no matplotlib).
"""
from __future__ import annotations

import math
import os
from typing import Any, Optional, Sequence, Tuple

import numpy as np

__all__ = ["field", "png"]

_OBSTACLE_FILL = "#d9d9d9"
_OUTLINE = "#333333"
_STREAM = "#1f3b73"
_REGION_COLOURS = ["#e8f0fb", "#fbeee6", "#e9f7ea", "#f7e9f5", "#fdf8e1", "#e6f6f7"]


def _split(scene_or_model: Any, scene: Any) -> Tuple[Any, Any]:
    from . import Model, Scene

    if isinstance(scene_or_model, Model):
        if scene is not None and not isinstance(scene, Scene):
            raise ValueError(f"scene: expected a roam.Scene or None, got {type(scene).__name__}")
        return scene_or_model, scene
    if isinstance(scene_or_model, Scene):
        if scene is not None:
            raise ValueError("scene: only with a model (a scene has its own obstacles)")
        return None, scene_or_model
    raise ValueError(f"expected a roam.Scene or a roam.Model, got {type(scene_or_model).__name__}")


def _rotation(orientation: Any) -> float:
    return 0.0 if orientation is None else float(orientation)


def _box_corners(center: np.ndarray, half: np.ndarray, angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    local = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], dtype=float) * half
    return center + local @ np.array([[c, s], [-s, c]])


def _draw_obstacle(ax: Any, obstacle: Any) -> None:
    from matplotlib import patches

    center = np.asarray(obstacle.center, dtype=float)
    half = np.asarray(obstacle.semi_axes, dtype=float)
    angle = _rotation(obstacle.orientation)
    fill = "white" if obstacle.boundary else _OBSTACLE_FILL

    def shape(grow: float, **style: Any) -> Any:
        if obstacle.shape == "box":
            return patches.Polygon(_box_corners(center, half + grow, angle), closed=True, **style)
        return patches.Ellipse(tuple(center), 2 * (half[0] + grow), 2 * (half[1] + grow),
                               angle=math.degrees(angle), **style)

    ax.add_patch(shape(0.0, facecolor=fill, edgecolor=_OUTLINE, linewidth=1.2, zorder=2))
    if obstacle.margin > 0:
        # A hull's margin shrinks it; an obstacle's grows it (a box's rounded corners are drawn square).
        grow = -obstacle.margin if obstacle.boundary else obstacle.margin
        ax.add_patch(shape(grow, fill=False, edgecolor=_OUTLINE, linestyle="--", linewidth=0.8, zorder=2))


def field(ax: Any, scene_or_model: Any, *, scene: Any = None,
          range: Optional[Sequence[float]] = None, resolution: int = 120, density: float = 1.2,
          method: Optional[str] = None, regions: bool = True,
          demos: Optional[Sequence[np.ndarray]] = None,
          rollouts: Optional[Sequence[Sequence[float]]] = None, dt: float = 0.01,
          steps: int = 3000) -> Any:
    """Draws a 2D scene's or model's field into the matplotlib Axes `ax` and returns it.

    scene: a model's extra obstacles. range: (xmin, xmax, ymin, ymax), default `roam plot`'s
    (the obstacles and attractor, or the model's demonstrations and regions, padded).
    resolution: grid points per axis of the evaluation under the streamlines; density:
    matplotlib's streamplot density. method: a scene's method override. regions: draw a
    model's regions. demos: (T, 2) arrays drawn in orange; rollouts: start points, each
    rolled out (dt, steps) and drawn in red.
    """
    model, obstacles_scene = _split(scene_or_model, scene)
    target = model if model is not None else obstacles_scene
    if target.dimension != 2:
        raise ValueError(f"plot.field: the {type(target).__name__.lower()} is {target.dimension}D; plots are 2D only")
    if range is None:
        range = (model._data.default_plot_range(None if scene is None else scene._data)
                 if model is not None else obstacles_scene._data.default_plot_range())
    xmin, xmax, ymin, ymax = (float(v) for v in range)
    if not (xmin < xmax and ymin < ymax):
        raise ValueError(f"range: needs xmin < xmax and ymin < ymax (got {tuple(range)})")

    if model is not None and regions:
        from matplotlib import patches

        for k in np.arange(model.cluster_count):
            ax.add_patch(patches.Polygon(model.region_outline(int(k)), closed=True, zorder=0,
                                         facecolor=_REGION_COLOURS[k % len(_REGION_COLOURS)],
                                         edgecolor="#9aa7b8", linewidth=0.6))
    if obstacles_scene is not None:
        if any(o.boundary for o in obstacles_scene.obstacles):
            ax.set_facecolor(_OBSTACLE_FILL)
        for obstacle in obstacles_scene.obstacles:
            _draw_obstacle(ax, obstacle)

    xs = np.linspace(xmin, xmax, resolution)
    ys = np.linspace(ymin, ymax, resolution)
    gx, gy = np.meshgrid(xs, ys)
    points = np.column_stack([gx.ravel(), gy.ravel()])
    if model is not None:
        v, status = model.evaluate(points, scene=scene, threads=0)
    else:
        v, status = obstacles_scene.evaluate(points, method=method, threads=0)
    from . import FAULT_MASK, INFO_INSIDE_OBSTACLE

    hidden = (status & (FAULT_MASK | INFO_INSIDE_OBSTACLE)) != 0
    u = np.ma.masked_array(v[:, 0], hidden).reshape(gx.shape)
    w = np.ma.masked_array(v[:, 1], hidden).reshape(gx.shape)
    ax.streamplot(xs, ys, u, w, density=density, color=_STREAM, linewidth=0.8, arrowsize=0.8, zorder=1)

    for demo in demos or []:
        d = np.asarray(demo, dtype=float)
        ax.plot(d[:, 0], d[:, 1], color="#f28e2b", linewidth=1.5, zorder=3)
    for start in rollouts or []:
        x, _ = (model.rollout(start, dt, steps, scene=scene) if model is not None
                else obstacles_scene.rollout(start, dt, steps, method=method))
        ax.plot(x[:, 0], x[:, 1], color="#d62728", linewidth=1.5, zorder=4)

    attractor = target.attractor
    ax.plot([attractor[0]], [attractor[1]], marker="*", color="black", markersize=14, zorder=5)
    ax.set_xlim(xmin, xmax)
    ax.set_ylim(ymin, ymax)
    ax.set_aspect("equal")
    return ax


def png(scene_or_model: Any, path: "str | os.PathLike[str]", *, scene: Any = None,
        demos: Optional[Sequence[np.ndarray]] = None, rollouts: bool = True, width: int = 900,
        height: int = 700) -> None:
    """Writes the picture `roam plot` draws (roam's cairo renderer) as a PNG file: a scene's
    field, or a model's with its regions, cluster tree, demos (drawn as trained) and their
    rollouts, and the obstacles of `scene`."""
    model, obstacles_scene = _split(scene_or_model, scene)
    path = os.fspath(path)
    if model is not None:
        model._data.plot_png(path, None if scene is None else scene._data, demos, rollouts, width, height)
    else:
        obstacles_scene._data.plot_png(path, width, height)
