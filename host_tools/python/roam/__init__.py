"""roam: learned, obstacle-avoiding motion by local rotation of dynamical systems.

The same compiled core as the ``roam`` command and the firmware, from numpy:

>>> import numpy as np, roam
>>> scene = roam.Scene([4.0, 1.0], [roam.Ellipse(center=[1.0, 0.5], semi_axes=[1.0, 2.0])])
>>> velocity, status = scene.evaluate(np.array([[-2.0, 0.0], [0.0, 3.0]]))
>>> model = roam.learn([positions_1, positions_2], dt=0.01)       # (T, 2) arrays
>>> velocity, status = model.evaluate(points, scene=scene)          # the model, around the ellipse
>>> model.save("model.json"); header = model.export_header("float", "angle")

Scenes and models are roam's scene and model files (``Scene.from_json``, ``Model.load``);
every evaluation loops over the points in C++ without the GIL (``threads=`` splits it).
Status bits (``STATUS_OK``, ``FAULT_*``, ``INFO_*``) come with every velocity: a fault means a
zero velocity (a NaN position gives ``FAULT_NON_FINITE_INPUT``). Bad input — a wrong shape or
dtype, a NaN in a demonstration, a bad scene or model file — raises ValueError with the
message the ``roam`` command prints (file or argument, JSON path, what is wrong).

Submodules: ``roam.lasa`` (LASA .mat files), ``roam.metrics`` (the LASA benchmark's
RMSE, ė, DTWD), ``roam.plot`` (matplotlib; imported on use).
"""
from __future__ import annotations

import json
import math
import os
import tempfile
from dataclasses import dataclass
from typing import Any, Optional, Sequence, Tuple, Union

import numpy as np

from . import _roam

__version__: str = _roam.__version__

STATUS_OK: int = _roam.STATUS_OK
FAULT_NON_FINITE_INPUT: int = _roam.FAULT_NON_FINITE_INPUT
FAULT_NON_FINITE_RESULT: int = _roam.FAULT_NON_FINITE_RESULT
INFO_INSIDE_OBSTACLE: int = _roam.INFO_INSIDE_OBSTACLE
INFO_CAPACITY_EXCEEDED: int = _roam.INFO_CAPACITY_EXCEEDED
INFO_OUTSIDE_REGIONS: int = _roam.INFO_OUTSIDE_REGIONS
FAULT_MASK: int = _roam.FAULT_MASK

PathLike = Union[str, "os.PathLike[str]"]

__all__ = [
    "__version__", "Scene", "Ellipse", "Box", "Model", "learn", "learn_mat", "learn_csv",
    "STATUS_OK", "FAULT_NON_FINITE_INPUT", "FAULT_NON_FINITE_RESULT", "INFO_INSIDE_OBSTACLE",
    "INFO_CAPACITY_EXCEEDED", "INFO_OUTSIDE_REGIONS", "FAULT_MASK", "lasa", "metrics", "plot",
]


# ---- documents: Python values as scene-file JSON, checked by the scene reader ---------------

def _plain(value: Any, source: str, path: str) -> Any:
    """`value` as JSON-able Python values; non-finite numbers are refused here (JSON has none)."""
    if isinstance(value, np.ndarray):
        value = value.tolist()
    elif isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, dict):
        return {str(k): _plain(v, source, f"{path}.{k}" if path else str(k)) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v, source, f"{path}[{i}]") for i, v in enumerate(value)]
    if isinstance(value, float) and not math.isfinite(value):
        raise ValueError(f"{source}: {path}: must be a finite number (got {value})")
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    if isinstance(value, (Ellipse, Box)):
        return _plain(value.to_dict(), source, path)
    raise ValueError(f"{source}: {path}: expected a number, list, dict or string, got {type(value).__name__}")


def _document_text(document: Any, source: str) -> str:
    return json.dumps(_plain(document, source, ""))


def _integer(value: Any, what: str, minimum: Optional[int] = None) -> int:
    """An int option (numpy integers too; not bool), else ValueError naming it."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{what}: expected an integer, got {type(value).__name__} {value!r}")
    if minimum is not None and value < minimum:
        raise ValueError(f"{what}: must be >= {minimum} (got {value})")
    return int(value)


def _real(value: Any, what: str) -> float:
    """A real-number option, else ValueError naming it (its range is checked by the library)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{what}: expected a number, got {type(value).__name__} {value!r}")
    return float(value)


def _text(value: Any, what: str) -> str:
    if not isinstance(value, str):
        raise ValueError(f"{what}: expected a string, got {type(value).__name__} {value!r}")
    return value


def _fspath(path: PathLike, what: str) -> str:
    try:
        return os.fspath(path)
    except TypeError:
        raise ValueError(f"{what}: expected a file path, got {type(path).__name__}") from None


def _write_text_atomically(path: PathLike, text: str) -> None:
    path = _fspath(path, "out")
    directory = os.path.dirname(os.path.abspath(path))
    fd, temporary = tempfile.mkstemp(dir=directory, prefix=".roam-")
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="") as f:
            f.write(text)
        os.replace(temporary, path)
    except BaseException:
        if os.path.exists(temporary):
            os.unlink(temporary)
        raise


# ---- obstacles ------------------------------------------------------------------------------

@dataclass
class Ellipse:
    """An ellipse (2D) or ellipsoid (3D) obstacle, as a scene file's obstacle entry.

    center, semi_axes (> 0): D numbers. orientation: the rotation obstacle → world, an angle
    in rad (2D) or a unit quaternion (w, x, y, z) (3D); with center it is the obstacle's pose.
    margin (≥ 0) grows the obstacle; boundary=True makes it a hull the motion stays inside;
    reference_point (obstacle frame, default the center); velocity (default at rest).
    """

    center: Sequence[float]
    semi_axes: Sequence[float]
    orientation: Union[float, Sequence[float], None] = None
    margin: float = 0.0
    boundary: bool = False
    reference_point: Optional[Sequence[float]] = None
    velocity: Optional[Sequence[float]] = None

    shape = "ellipse"

    def to_dict(self) -> dict:
        """The scene-file entry of this obstacle."""
        d: dict = {"shape": self.shape, "center": self.center, "semi_axes": self.semi_axes,
                   "margin": self.margin, "boundary": self.boundary}
        if self.orientation is not None:
            o = self.orientation
            if isinstance(o, dict) or np.ndim(o) == 0:
                d["orientation"] = o
            else:
                q = list(np.asarray(o, dtype=object).ravel())
                d["orientation"] = dict(zip("wxyz", q)) if len(q) == 4 else q
        if self.reference_point is not None:
            d["reference_point"] = self.reference_point
        if self.velocity is not None:
            d["velocity"] = self.velocity
        return d

    @staticmethod
    def _from_dict(d: dict) -> "Ellipse | Box":
        cls = Box if d.get("shape") == "box" else Ellipse
        o = d.get("orientation")
        if isinstance(o, dict):
            o = (o["w"], o["x"], o["y"], o["z"])
        return cls(center=d["center"], semi_axes=d["semi_axes"], orientation=o,
                   margin=d.get("margin", 0.0), boundary=d.get("boundary", False),
                   reference_point=d.get("reference_point"), velocity=d.get("velocity"))


@dataclass
class Box(Ellipse):
    """A box (rectangle, cuboid) obstacle; the same fields as Ellipse (semi_axes: half sizes;
    a margin rounds the box)."""

    shape = "box"


# ---- scenes ---------------------------------------------------------------------------------

class Scene:
    """A scene: linear dynamics toward an attractor, obstacles, and the avoidance method.

    Scene(attractor, obstacles, gain=1.0, max_speed=None, method="rotation",
          convergence_radius=π/2, smoothness=0.3, sticky_surface=True)
    builds one in Python (obstacles: Ellipse, Box or scene-file obstacle dicts);
    Scene.from_json(path_or_dict) reads a scene file or document. Both go through the scene
    file's checks: a mistake is a ValueError naming the JSON path, e.g.
    "Scene: obstacles[0].semi_axes[1]: must be > 0 (got -1)".

    With a model (Model.evaluate(points, scene=...)) a scene adds its obstacles and avoidance
    parameters; its dynamics is then ignored.
    """

    def __init__(self, attractor: Sequence[float], obstacles: Sequence[Any] = (), *,
                 gain: float = 1.0, max_speed: Optional[float] = None, method: str = "rotation",
                 convergence_radius: float = math.pi / 2, smoothness: float = 0.3,
                 sticky_surface: bool = True) -> None:
        attractor = _plain(attractor, "Scene", "dynamics.attractor")
        dimension = len(attractor) if isinstance(attractor, list) else 0
        dynamics: dict = {"type": "linear", "attractor": attractor, "gain": gain}
        if max_speed is not None:
            dynamics["max_speed"] = max_speed
        document = {
            "dimension": dimension,
            "dynamics": dynamics,
            "obstacles": list(obstacles),
            "avoidance": {"method": method, "convergence_radius": convergence_radius,
                          "smoothness": smoothness, "sticky_surface": sticky_surface},
        }
        self._data = _roam.SceneData.parse(_document_text(document, "Scene"), "Scene")

    @classmethod
    def _wrap(cls, data: "_roam.SceneData") -> "Scene":
        scene = cls.__new__(cls)
        scene._data = data
        return scene

    @classmethod
    def from_json(cls, source: Union[PathLike, dict]) -> "Scene":
        """A scene file (path) or a scene document (a dict as the file's JSON would hold)."""
        if isinstance(source, dict):
            return cls._wrap(_roam.SceneData.parse(_document_text(source, "scene"), "scene"))
        return cls._wrap(_roam.SceneData.load(_fspath(source, "Scene.from_json")))

    @property
    def dimension(self) -> int:
        """2 or 3."""
        return self._data.dimension

    @property
    def method(self) -> str:
        """"rotation", "modulation" or "none"."""
        return self._data.method

    @property
    def attractor(self) -> np.ndarray:
        return np.array(self._data.attractor)

    @property
    def source(self) -> str:
        """The file or document the scene came from (used in messages and exported headers)."""
        return self._data.source

    @property
    def obstacles(self) -> list:
        """The obstacles as Ellipse and Box objects."""
        return [Ellipse._from_dict(o) for o in self.to_dict().get("obstacles", [])]

    def to_dict(self) -> dict:
        """The scene-file document."""
        return json.loads(self._data.to_json())

    def to_json(self) -> str:
        """The scene-file JSON (what save writes)."""
        return self._data.to_json()

    def save(self, path: PathLike) -> None:
        """Writes the scene file, atomically."""
        self._data.save(_fspath(path, "path"))

    def evaluate(self, points: Any, method: Optional[str] = None,
                 threads: int = 1) -> Tuple[np.ndarray, np.ndarray]:
        """Velocities (N, D) float64 and status bits (N,) uint32 at points (N, D).

        method overrides the scene's ("rotation", "modulation", "none"); threads splits the
        batch (0: one thread per core). A non-finite point gives a zero velocity and
        FAULT_NON_FINITE_INPUT, as the core does; other inputs are checked (ValueError).
        """
        return self._data.evaluate(points, _text(method or "", "method"), _integer(threads, "threads"))

    def rollout(self, start: Sequence[float], dt: float = 0.01, steps: int = 3000,
                method: Optional[str] = None) -> Tuple[np.ndarray, np.ndarray]:
        """Explicit Euler from start: positions and velocities, (steps + 1, D) each, as
        `roam rollout --scene` writes them (every step taken)."""
        return self._data.rollout(start, _real(dt, "dt"), _integer(steps, "steps"),
                                  _text(method or "", "method"))

    def export_header(self, scalar: str = "float", name: str = "scene",
                      out: Optional[PathLike] = None) -> str:
        """The scene as a constexpr table header (`roam export --scene`); written to out if
        given. scalar: "float", "double" or "q16.16"."""
        text = self._data.export_header(_text(scalar, "scalar"), _text(name, "name"))
        if out is not None:
            _write_text_atomically(out, text)
        return text

    def __repr__(self) -> str:
        n = len(self.to_dict().get("obstacles", []))
        return f"roam.Scene({self.dimension}D, {n} obstacles, method={self.method!r})"


# ---- learned models -------------------------------------------------------------------------

def _scene_data(scene: Optional[Scene]) -> Optional["_roam.SceneData"]:
    if scene is None:
        return None
    if not isinstance(scene, Scene):
        raise ValueError(f"scene: expected a roam.Scene or None, got {type(scene).__name__}")
    return scene._data


class Model:
    """A learned model (K-Means regions, a cluster tree and SVR deviations), as model files
    hold it. Made by roam.learn / learn_mat / learn_csv or Model.load(path)."""

    def __init__(self, data: "_roam.ModelData") -> None:
        self._data = data

    @classmethod
    def load(cls, path: PathLike) -> "Model":
        """Reads and checks a model file (ValueError naming the JSON path)."""
        return cls(_roam.ModelData.load(_fspath(path, "Model.load")))

    def save(self, path: PathLike) -> None:
        """Writes the model file (atomically): the bytes `roam learn` writes for the same
        demonstrations and seed."""
        self._data.save(_fspath(path, "path"))

    @property
    def dimension(self) -> int:
        return self._data.dimension

    @property
    def cluster_count(self) -> int:
        return self._data.cluster_count

    @property
    def support_vector_count(self) -> int:
        return self._data.support_vector_count

    @property
    def attractor(self) -> np.ndarray:
        """The attractor, physical coordinates."""
        return np.array(self._data.attractor)

    @property
    def parents(self) -> list:
        """The cluster tree: each cluster's parent (-1: the root)."""
        return list(self._data.parents)

    @property
    def training(self) -> dict:
        """How the model was made: source, data_hash, demos, subsample, clusters, seed, samples."""
        return self._data.training

    @property
    def path(self) -> Optional[str]:
        """The model file it was read from or last saved to."""
        return self._data.path or None

    def evaluate(self, points: Any, scene: Optional[Scene] = None,
                 threads: int = 1) -> Tuple[np.ndarray, np.ndarray]:
        """Velocities (N, D) and status bits (N,) of the learned field at points (N, D),
        avoiding the obstacles of `scene` (by rotation) when given; threads as Scene.evaluate.
        """
        return self._data.evaluate(points, _scene_data(scene), _integer(threads, "threads"))

    def rollout(self, start: Sequence[float], dt: float = 0.01, steps: int = 3000,
                scene: Optional[Scene] = None) -> Tuple[np.ndarray, np.ndarray]:
        """Explicit Euler from start: positions and velocities, (steps + 1, D) each, as
        `roam rollout --model` writes them."""
        return self._data.rollout(start, _real(dt, "dt"), _integer(steps, "steps"), _scene_data(scene))

    def export_header(self, scalar: str = "float", name: str = "model",
                      out: Optional[PathLike] = None) -> str:
        """The model as a constexpr table header (`roam export --model`); written to out if
        given. scalar: "float", "double" or "q16.16"."""
        text = self._data.export_header(_text(scalar, "scalar"), _text(name, "name"))
        if out is not None:
            _write_text_atomically(out, text)
        return text

    def table_bytes(self, scalar: str = "float") -> int:
        """Bytes of the exported tables (the model's cost in flash)."""
        return self._data.table_bytes(_text(scalar, "scalar"))

    def region_outline(self, k: int) -> np.ndarray:
        """Cluster k's region as a closed polygon (M, 2), physical coordinates (2D models)."""
        return self._data.region_outline(_integer(k, "k"))

    def __repr__(self) -> str:
        return (f"roam.Model({self.dimension}D, {self.cluster_count} clusters, "
                f"{self.support_vector_count} support vectors)")


def learn(demos: Sequence[Any], velocities: Optional[Sequence[Any]] = None, *,
          t: Optional[Sequence[Any]] = None, dt: float = 0.01, subsample: int = 1,
          clusters: Union[str, int] = "auto", seed: int = 1, source: str = "python") -> Model:
    """Learns a model from demonstrations: a list of (T, D) position arrays.

    velocities: one (T, D) array per demonstration; without them, forward differences (the
    last sample at rest), with times t (one increasing (T,) array per demonstration) or a
    fixed step dt. subsample keeps every n-th sample. clusters: "auto" (3 to 12) or K.
    seed: the clustering's seed (same input and seed: same model, byte for byte; 1 is
    `roam learn`'s default). source is recorded in the model file as the demonstrations'
    file. The demonstrations go through the reader of `roam learn --csv`, so the model equals
    the one `roam learn --csv` makes from the same numbers.
    """
    return Model(_roam.learn_arrays(demos, velocities, t, _real(dt, "dt"), _integer(subsample, "subsample"),
                                    clusters, _integer(seed, "seed", 0), _text(source, "source")))


def learn_mat(path: PathLike, demos: Optional[Sequence[int]] = None, *, subsample: int = 2,
              clusters: Union[str, int] = "auto", seed: int = 1) -> Model:
    """`roam learn --mat path [--demos ...]`: a model from a .mat file in the LASA layout or in
    ds-opt's (demonstrations ending apart are shifted onto their mean end point, as the command
    does; `training["end_shift"]` says by how much); demos are 1-based (default all). The
    defaults are the command's."""
    indices = [_integer(d, f"demos[{i}]") for i, d in enumerate(demos or [])]
    return Model(_roam.learn_mat(_fspath(path, "path"), indices, _integer(subsample, "subsample"),
                                 clusters, _integer(seed, "seed", 0)))


def learn_csv(path: PathLike, *, subsample: int = 2, clusters: Union[str, int] = "auto",
              seed: int = 1) -> Model:
    """`roam learn --csv path`: a model from CSV demonstrations (demo,t,x,y[,z][,vx,vy[,vz]])."""
    return Model(_roam.learn_csv(_fspath(path, "path"), _integer(subsample, "subsample"), clusters,
                                 _integer(seed, "seed", 0)))


from . import lasa, metrics, plot  # noqa: E402  (they use the names above)
