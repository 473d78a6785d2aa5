"""The LASA benchmark's metrics, as `roam lasa-bench` computes them (ds-opt's definitions):

- rmse(field, positions, velocities): mean over points of the per-point RMS velocity error
- edot(field, positions, velocities): mean |1 − cos| between field and demonstrated velocity
- dtwd(field, demo): DTW cost of a rollout from sample start_index (dt 0.01 s, ≤ 3000 steps,
  ds-opt's stop rule) against the whole demonstration; a list of demos: lock step, one each
- dtw(a, b): the plain DTW cost of two trajectories
- direction_bound(train_positions, train_velocities, test_positions, test_velocities): how well
  the test directions can be predicted from the position at all (the benchmarks' ė bound)

field is a roam.Model (with an optional scene= for extra obstacles) or a roam.Scene.
positions and velocities are (N, D) arrays, or lists of them (one per demonstration; stacked,
as lasa-bench stacks a split).
"""
from __future__ import annotations

from typing import Any, List, Optional, Sequence, Union

import numpy as np

from . import _roam

__all__ = ["rmse", "edot", "dtwd", "dtw", "direction_bound"]


def _field(field: Any) -> Any:
    data = getattr(field, "_data", None)
    if data is None:
        raise ValueError(f"field: expected a roam.Model or a roam.Scene, got {type(field).__name__}")
    return data


def _scene(scene: Any) -> Any:
    return None if scene is None else _field(scene)


def _stacked(value: Any) -> Any:
    if isinstance(value, (list, tuple)) and value and all(isinstance(v, np.ndarray) for v in value):
        return np.concatenate([np.asarray(v, dtype=float) for v in value])
    return value


def rmse(field: Any, positions: Union[np.ndarray, Sequence[np.ndarray]],
         velocities: Union[np.ndarray, Sequence[np.ndarray]], scene: Any = None) -> float:
    """ds-opt velocity RMSE: mean over points of sqrt(mean over dimensions of the squared error)."""
    return _roam.metric_rmse(_field(field), _scene(scene), _stacked(positions), _stacked(velocities))


def edot(field: Any, positions: Union[np.ndarray, Sequence[np.ndarray]],
         velocities: Union[np.ndarray, Sequence[np.ndarray]], scene: Any = None) -> float:
    """ds-opt ė: mean |1 − f(x)·ẋ / (‖f(x)‖ ‖ẋ‖)| (a 0/0 term counts 0)."""
    return _roam.metric_edot(_field(field), _scene(scene), _stacked(positions), _stacked(velocities))


def dtwd(field: Any, demo: Union[np.ndarray, Sequence[np.ndarray]], start_index: int = 19,
         dt: float = 0.01, steps: int = 3000, scene: Any = None) -> Union[float, List[float]]:
    """DTW cost of the rollout from demo[start_index] against the whole demo (positions (T, D));
    NaN when the rollout turned non-finite. Given a list of demos, one value per demo, their
    rollouts run in lock step as ds-opt's evaluation (and `roam lasa-bench`) runs a split."""
    from . import _integer, _real

    start_index, dt, steps = _integer(start_index, "start_index"), _real(dt, "dt"), _integer(steps, "steps")
    if isinstance(demo, (list, tuple)):
        return _roam.metric_dtwd_split(_field(field), _scene(scene), list(demo), start_index, dt, steps)
    return _roam.metric_dtwd(_field(field), _scene(scene), demo, start_index, dt, steps)


def dtw(a: np.ndarray, b: np.ndarray) -> float:
    """Classic DTW accumulated cost of two (N, D) and (M, D) trajectories (Euclidean)."""
    return _roam.metric_dtw(a, b)


def direction_bound(train_positions: Union[np.ndarray, Sequence[np.ndarray]],
                    train_velocities: Union[np.ndarray, Sequence[np.ndarray]],
                    test_positions: Union[np.ndarray, Sequence[np.ndarray]],
                    test_velocities: Union[np.ndarray, Sequence[np.ndarray]],
                    neighbours: Sequence[int] = (1, 2, 3, 5, 10, 20, 50, 100, 200, 400)) -> "tuple[float, int]":
    """The least ė at the test states of "the mean unit direction of the k nearest training
    states", over k in `neighbours` (chosen on the test states: an optimistic estimate of what a
    field of the position reaches; docs/algorithm.md §9.1), and that k. Training states at rest
    are left out; a test state at rest counts 0, neighbours that cancel exactly count 1."""
    edot_value, k = _roam.metric_direction_bound(_stacked(train_positions), _stacked(train_velocities),
                                                 _stacked(test_positions), _stacked(test_velocities),
                                                 [int(n) for n in neighbours])
    return float(edot_value), int(k)
