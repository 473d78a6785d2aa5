#!/usr/bin/env python3
"""Generate reference velocities for roam's scene files with the author's
Python implementation of rotational obstacle avoidance.

The reference packages (nonlinear_obstacle_avoidance, dynamic_obstacle_avoidance
and various_tools) are *imported* from --ref-root; none of their code is copied
here.  A few known defects of the reference are corrected at run time by small
wrappers defined below (see README.md for the reasons):

  1. argument order of the positional call to
     RotationalAvoider.get_smooth_continuation_weight,
  2. the 'cos_margin' that snaps directions close to the null direction,
  3. (not patched) points whose reference result is non-finite or raises are
     dropped and counted,
  4. (extra) the near-parallel shortcut of VectorRotationXd.from_directions,
     which rotates by up to ~1e-5 rad in an arbitrary plane.

Usage (Debian's python, which has numpy/scipy/shapely/networkx):

    /usr/bin/python3 tests/reference/generate_reference.py \
        --ref-root /work/ref --scenes examples/scenes --out tests/reference
"""

import argparse
import json
import math
import os
import sys
import time
import warnings
import zlib
from pathlib import Path

import numpy as np

# The reference contains debugging `breakpoint()` calls on some error paths.
# They must never stop a batch run; we count them instead.
os.environ["PYTHONBREAKPOINT"] = "0"
BREAKPOINT_HITS = [0]


def _count_breakpoint(*_args, **_kwargs):
    BREAKPOINT_HITS[0] += 1


sys.breakpointhook = _count_breakpoint

# Number of random free-space samples wanted per scene.
N_RANDOM = 250
# Free-space threshold on Gamma (both for obstacles and for boundary hulls).
GAMMA_MIN = 1.02
# Points this close to the attractor are not used.
ATTRACTOR_EXCLUSION = 1e-3
# Padding (in world units) around obstacles + attractor for the sampling box.
SAMPLING_PAD = 3.0
# Replacement for the reference's cos_margin (negligible, see README).
TINY_COS_MARGIN = 1e-15


# ---------------------------------------------------------------------------
# Importing the reference
# ---------------------------------------------------------------------------
def import_reference(ref_root):
    """Put the three reference repositories on sys.path and import what we use.

    Returns a simple namespace-like dict of the classes/modules needed."""
    ref_root = Path(ref_root)
    for sub in ("nonlinear_obstacle_avoidance", "dynamic_obstacle_avoidance",
                "various_tools"):
        path = ref_root / sub
        if not path.is_dir():
            sys.exit(f"reference repository not found: {path}")
        sys.path.insert(0, str(path))

    from scipy.spatial.transform import Rotation
    import vartools.directional_space.unit_direction as unit_direction_mod
    import vartools.directional_space.directional_space as directional_space_mod
    from vartools.dynamical_systems import LinearSystem
    from dynamic_obstacle_avoidance.obstacles import EllipseWithAxes, CuboidXd
    from dynamic_obstacle_avoidance.containers import ObstacleContainer
    import nonlinear_avoidance.avoidance.rotational_avoider as avoider_mod
    import nonlinear_avoidance.vector_rotation as vector_rotation_mod

    return dict(
        Rotation=Rotation,
        unit_direction_mod=unit_direction_mod,
        directional_space_mod=directional_space_mod,
        LinearSystem=LinearSystem,
        EllipseWithAxes=EllipseWithAxes,
        CuboidXd=CuboidXd,
        ObstacleContainer=ObstacleContainer,
        avoider_mod=avoider_mod,
        vector_rotation_mod=vector_rotation_mod,
        RotationalAvoider=avoider_mod.RotationalAvoider,
    )


# ---------------------------------------------------------------------------
# Run-time corrections of the reference
# ---------------------------------------------------------------------------
class Patches:
    """Installs / removes the run-time corrections; can toggle each one so the
    effect of every patch can be measured (--compare-patches)."""

    def __init__(self, ref):
        self.ref = ref
        avoider_cls = ref["RotationalAvoider"]
        ud = ref["unit_direction_mod"]
        self._orig_weight = avoider_cls.get_smooth_continuation_weight
        self._orig_angle_defaults = ud.get_angle_from_vector.__defaults__
        self._orig_as_angle_defaults = ud.UnitDirection.as_angle.__defaults__
        rotation_cls = ref["vector_rotation_mod"].VectorRotationXd
        self._orig_from_directions = rotation_cls.__dict__["from_directions"]
        self.near_parallel_calls = 0    # from_directions calls we re-computed
        self.swapped_calls = 0          # positional calls that got reordered
        self.angle_space_calls = 0      # calls of get_angle_space (should be 0)
        self._wrap_angle_space_counter()

    # -- patch 1 ------------------------------------------------------------
    def set_argument_order_fix(self, enabled):
        avoider_cls = self.ref["RotationalAvoider"]
        original = self._orig_weight
        patches = self

        def smooth_continuation_weight(avoider, *args, **kwargs):
            # directional_convergence_summing() calls this method with four
            # positional arguments in the order (gamma, convergence, reference,
            # base), while the method expects (gamma, reference, convergence,
            # base).  The other call site (avoid_sequence) uses keywords and is
            # passed through unchanged.
            if len(args) == 4 and not kwargs:
                gamma, conv_vec, ref_vec, base = args
                patches.swapped_calls += 1
                return original(avoider, gamma, vector_reference=ref_vec,
                                vector_convergence=conv_vec, base=base)
            return original(avoider, *args, **kwargs)

        if enabled:
            avoider_cls.get_smooth_continuation_weight = smooth_continuation_weight
        else:
            avoider_cls.get_smooth_continuation_weight = original

    # -- patch 2 ------------------------------------------------------------
    def set_margin_fix(self, enabled):
        # The avoider reaches the direction-space conversion through two
        # names: the module function get_angle_from_vector (imported by name
        # into rotational_avoider, same function object) and the method
        # UnitDirection.as_angle, which forwards its own cos_margin default.
        # Replacing the defaults of these two function objects affects every
        # module that imported them.
        ud = self.ref["unit_direction_mod"]
        if enabled:
            ud.get_angle_from_vector.__defaults__ = (TINY_COS_MARGIN,)
            ud.UnitDirection.as_angle.__defaults__ = (TINY_COS_MARGIN,)
        else:
            ud.get_angle_from_vector.__defaults__ = self._orig_angle_defaults
            ud.UnitDirection.as_angle.__defaults__ = self._orig_as_angle_defaults

    # -- extra patch: near-parallel rotations ------------------------------------
    def set_near_parallel_fix(self, enabled):
        # VectorRotationXd.from_directions treats two unit vectors as parallel
        # as soon as np.allclose() holds (component differences up to ~1e-5),
        # then picks an arbitrary perpendicular axis but still rotates by
        # arccos(dot) -- up to ~1e-5 rad in the wrong plane; for identical
        # vectors arccos(1 - 1ulp) even gives 1.5e-8 rad.  For that branch only
        # we build the rotation from the true perpendicular component with an
        # atan2 angle (zero angle for identical vectors).  All other inputs,
        # including (anti-)parallel ones, go to the original unchanged.
        rotation_cls = self.ref["vector_rotation_mod"].VectorRotationXd
        original = self._orig_from_directions.__func__
        patches = self

        def from_directions(cls, vec_init, vec_rot):
            a = vec_init / np.linalg.norm(vec_init)
            b = vec_rot / np.linalg.norm(vec_rot)
            if not np.allclose(a, b):
                return original(cls, vec_init, vec_rot)
            patches.near_parallel_calls += 1
            dot = float(np.dot(a, b))
            perp = b - a * dot
            perp_norm = np.linalg.norm(perp)
            if np.array_equal(a, b) or not perp_norm:
                result = original(cls, a, a)  # arbitrary axis, then zero angle
                result.rotation_angle = 0.0
                return result
            return cls(base=np.array([a, perp / perp_norm]).T,
                       rotation_angle=math.atan2(perp_norm, dot))

        if enabled:
            rotation_cls.from_directions = classmethod(from_directions)
        else:
            rotation_cls.from_directions = self._orig_from_directions

    def _wrap_angle_space_counter(self):
        # get_angle_space has its margin hard-coded (1e-5) and cannot be
        # re-parametrised; it is not on the avoider's code path.  Count calls
        # to prove that (the count is reported by --compare-patches).
        patches = self
        for mod in (self.ref["directional_space_mod"],
                    sys.modules["vartools.directional_space"]):
            original = mod.get_angle_space

            def counting(*args, _original=original, **kwargs):
                patches.angle_space_calls += 1
                return _original(*args, **kwargs)

            mod.get_angle_space = counting

    def enable_all(self):
        self.set_argument_order_fix(True)
        self.set_margin_fix(True)
        self.set_near_parallel_fix(True)


# ---------------------------------------------------------------------------
# Scene construction
# ---------------------------------------------------------------------------
def make_dynamics(ref, dyn, dimension):
    """f(x) = -gain (x - attractor), speed clipped to max_speed if given.

    vartools' LinearSystem(maximum_velocity=...) does not clip: it rescales
    every velocity to maximum_velocity (times distance within 1 of the
    attractor).  We therefore build the LinearSystem without it and clip with
    the base class' own limit_velocity()."""
    LinearSystem = ref["LinearSystem"]
    if dyn.get("type", "linear") != "linear":
        raise ValueError(f"unsupported dynamics type {dyn.get('type')}")
    gain = float(dyn.get("gain", 1.0))
    max_speed = dyn.get("max_speed")

    class ClippedLinearSystem(LinearSystem):
        def evaluate(self, position, max_vel=None):
            velocity = super().evaluate(position)
            if max_speed is not None:
                velocity = self.limit_velocity(velocity, float(max_speed))
            return velocity

    return ClippedLinearSystem(
        attractor_position=np.array(dyn["attractor"], dtype=float),
        A_matrix=-gain * np.eye(dimension),
    )


def make_obstacle(ref, spec, dimension):
    if dimension == 2:
        orientation = float(spec.get("orientation", 0.0))
    else:
        q = spec.get("orientation", {"w": 1.0, "x": 0.0, "y": 0.0, "z": 0.0})
        # scipy uses scalar-last quaternions; rotation obstacle -> world.
        orientation = ref["Rotation"].from_quat([q["x"], q["y"], q["z"], q["w"]])

    shape = spec["shape"]
    cls = {"ellipse": ref["EllipseWithAxes"], "box": ref["CuboidXd"]}[shape]
    velocity = np.array(spec.get("velocity", [0.0] * dimension), dtype=float)
    obstacle = cls(
        center_position=np.array(spec["center"], dtype=float),
        orientation=orientation,
        axes_length=2.0 * np.array(spec["semi_axes"], dtype=float),
        margin_absolut=float(spec.get("margin", 0.0)),
        is_boundary=bool(spec.get("boundary", False)),
        linear_velocity=velocity,
    )
    if "reference_point" in spec:
        obstacle.set_reference_point(
            np.array(spec["reference_point"], dtype=float), in_global_frame=False)
    return obstacle


class Scene:
    def __init__(self, ref, path):
        self.path = Path(path)
        with open(path) as fh:
            self.data = json.load(fh)
        self.ref = ref
        self.dimension = int(self.data["dimension"])
        self.specs = self.data["obstacles"]
        avo = self.data.get("avoidance", {})
        if avo.get("method", "rotation") != "rotation":
            raise ValueError("only method 'rotation' is supported")
        self.convergence_radius = float(avo.get("convergence_radius", math.pi / 2))
        self.smoothness = float(avo.get("smoothness", 0.3))
        self.sticky_surface = bool(avo.get("sticky_surface", True))
        self.attractor = np.array(self.data["dynamics"]["attractor"], dtype=float)

        self.dynamics = make_dynamics(ref, self.data["dynamics"], self.dimension)
        self.obstacles = [make_obstacle(ref, s, self.dimension) for s in self.specs]
        self.container = ref["ObstacleContainer"]()
        for obs in self.obstacles:
            self.container.append(obs)
        self.avoider = ref["RotationalAvoider"](
            initial_dynamics=self.dynamics,
            obstacle_environment=self.container,
            convergence_radius=self.convergence_radius,
        )
        self.avoider.smooth_continuation_power = self.smoothness

    @property
    def stem(self):
        return self.path.stem

    @property
    def seed(self):
        # Fixed, reproducible seed per scene, derived from the file stem.
        return zlib.crc32(self.stem.encode()) % 100000

    def evaluate(self, position):
        return self.avoider.avoid(np.asarray(position, dtype=float),
                                  sticky_surface=self.sticky_surface)

    # -- free space -----------------------------------------------------------
    def gammas(self, position):
        return [obs.get_gamma(np.asarray(position, dtype=float), in_global_frame=True)
                for obs in self.obstacles]

    def is_free(self, position):
        if np.linalg.norm(np.asarray(position) - self.attractor) < ATTRACTOR_EXCLUSION:
            return False
        # The reference's boundary get_gamma is already inverted (> 1 inside),
        # so one threshold serves both kinds.
        return all(g > GAMMA_MIN for g in self.gammas(position))

    # -- sampling box ---------------------------------------------------------
    def _half_extent(self, spec):
        """Half extent of the axis-aligned box around an obstacle (with margin)."""
        semi = np.array(spec["semi_axes"], dtype=float) + float(spec.get("margin", 0.0))
        if self.dimension == 2:
            a = float(spec.get("orientation", 0.0))
            rot = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
        else:
            q = spec.get("orientation", {"w": 1.0, "x": 0.0, "y": 0.0, "z": 0.0})
            rot = self.ref["Rotation"].from_quat([q["x"], q["y"], q["z"], q["w"]]).as_matrix()
        if spec["shape"] == "ellipse":
            return np.sqrt((rot ** 2) @ (semi ** 2))
        return np.abs(rot) @ semi

    def sampling_box(self):
        hulls = [s for s in self.specs if s.get("boundary", False)]
        if hulls:
            # Inside the (first) hull's bounding box; the free-space test
            # removes everything outside the hull.
            spec = hulls[0]
            c = np.array(spec["center"], dtype=float)
            h = self._half_extent(spec)
            return c - h, c + h
        lo = self.attractor.copy()
        hi = self.attractor.copy()
        for spec in self.specs:
            c = np.array(spec["center"], dtype=float)
            h = self._half_extent(spec)
            lo = np.minimum(lo, c - h)
            hi = np.maximum(hi, c + h)
        return lo - SAMPLING_PAD, hi + SAMPLING_PAD

    def random_points(self):
        rng = np.random.default_rng(self.seed)
        lo, hi = self.sampling_box()
        points = []
        while len(points) < N_RANDOM:
            candidate = rng.uniform(lo, hi)
            if self.is_free(candidate):
                points.append(candidate)
        return points

    # -- hand-picked points (2D) ---------------------------------------------
    def _point_at_gamma(self, index, direction, gamma_target):
        """Point on the ray centre + t * direction (t > 0) of obstacle `index`
        where that obstacle's Gamma equals gamma_target (bisection)."""
        obs = self.obstacles[index]
        c = np.array(self.specs[index]["center"], dtype=float)
        direction = direction / np.linalg.norm(direction)
        g = lambda t: obs.get_gamma(c + t * direction, in_global_frame=True)
        lo, hi = 1e-6, 1.0
        while g(hi) < gamma_target:
            hi *= 2.0
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            if g(mid) < gamma_target:
                lo = mid
            else:
                hi = mid
        return c + hi * direction

    def _point_at_hull_gamma(self, index, direction, gamma_target):
        """Point inside boundary hull `index` at (inverted) Gamma gamma_target."""
        obs = self.obstacles[index]
        c = np.array(self.specs[index]["center"], dtype=float)
        direction = direction / np.linalg.norm(direction)
        g = lambda t: obs.get_gamma(c + t * direction, in_global_frame=True)
        lo, hi = 1e-6, 1.0
        while g(hi) > 1.0:  # walk out until outside the hull
            hi *= 2.0
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            if g(mid) > gamma_target:
                lo = mid
            else:
                hi = mid
        return c + lo * direction

    def handpicked_points(self):
        """~20 deterministic points: close to obstacle surfaces
        (Gamma in 1.02..1.3) and in the shadow behind obstacles (the side
        away from the attractor).  Filtered like the random points."""
        if self.dimension != 2:
            return []
        solid = [i for i, s in enumerate(self.specs) if not s.get("boundary", False)]
        hulls = [i for i, s in enumerate(self.specs) if s.get("boundary", False)]
        near_gammas = [1.03, 1.1, 1.2, 1.28]
        # (angular offset from the shadow axis, Gamma) of the shadow points
        shadow = [(0.0, 1.05), (0.05, 1.1), (-0.05, 1.1), (0.0, 1.5),
                  (0.2, 1.25), (-0.2, 1.25), (0.0, 2.5), (0.4, 1.04)]
        n_ring = 12 // len(solid)
        n_shadow = len(shadow) // len(solid)
        points = []
        for i in solid:
            c = np.array(self.specs[i]["center"], dtype=float)
            to_attr = self.attractor - c
            base_angle = math.atan2(to_attr[1], to_attr[0])
            # ring of points around the obstacle, close to its surface
            for k in range(n_ring):
                ang = base_angle + 2 * math.pi * (k + 0.5) / n_ring
                d = np.array([math.cos(ang), math.sin(ang)])
                points.append(self._point_at_gamma(i, d, near_gammas[k % 4]))
            # shadow: the side away from the attractor, on and near the axis
            back = base_angle + math.pi
            for off, gam in shadow[:n_shadow]:
                d = np.array([math.cos(back + off), math.sin(back + off)])
                points.append(self._point_at_gamma(i, d, gam))
        # close to the wall of a boundary hull
        for i in hulls:
            for k, gam in enumerate([1.03, 1.1, 1.2, 1.28]):
                ang = 2 * math.pi * k / 4 + 0.3
                d = np.array([math.cos(ang), math.sin(ang)])
                points.append(self._point_at_hull_gamma(i, d, gam))
        return [p for p in points if self.is_free(p)]


# ---------------------------------------------------------------------------
# Evaluation and output
# ---------------------------------------------------------------------------
def safe_evaluate(scene, position):
    """Reference velocity or None if it raises or is not finite."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            v = np.asarray(scene.evaluate(position), dtype=float)
    except Exception:  # noqa: BLE001 - any failure of the reference drops the point
        return None
    if v.shape != (scene.dimension,) or not np.all(np.isfinite(v)):
        return None
    return v


def write_csv(scene, points, out_dir):
    rows = []
    dropped = 0
    for p in points:
        v = safe_evaluate(scene, p)
        if v is None:
            dropped += 1
            continue
        rows.append((p, v))
    compare = "velocity" if scene.sticky_surface else "direction"
    axes = ["x", "y", "z"][: scene.dimension]
    header = ",".join(axes + ["v" + a for a in axes])
    path = Path(out_dir) / f"{scene.stem}.csv"
    with open(path, "w") as fh:
        fh.write(f"# scene={scene.path.name} seed={scene.seed} compare={compare} "
                 f"dropped_nonfinite={dropped}\n")
        fh.write(header + "\n")
        for p, v in rows:
            fh.write(",".join(repr(float(x)) for x in list(p) + list(v)) + "\n")
    return path, len(rows), dropped


def direction_angle(a, b):
    """Angle between two vectors (robust near 0)."""
    na, nb = np.linalg.norm(a), np.linalg.norm(b)
    if not na or not nb:
        return 0.0 if na == nb else math.pi
    a, b = a / na, b / nb
    return 2.0 * math.atan2(np.linalg.norm(a - b), np.linalg.norm(a + b))


def compare_patches(scenes, patches, threshold=1e-9):
    """Print how many points change direction by > threshold when one patch
    is switched off (all others on)."""
    print(f"patch effect (points whose direction changes by > {threshold:g} rad):")
    for scene in scenes:
        points = scene.random_points() + scene.handpicked_points()
        patches.enable_all()
        patches.swapped_calls = 0
        base = [safe_evaluate(scene, p) for p in points]
        swapped = patches.swapped_calls
        counts = {}
        for name, toggle in (("argument_order", patches.set_argument_order_fix),
                             ("cos_margin", patches.set_margin_fix),
                             ("near_parallel", patches.set_near_parallel_fix)):
            toggle(False)
            other = [safe_evaluate(scene, p) for p in points]
            toggle(True)
            counts[name] = sum(
                1 for a, b in zip(base, other)
                if a is not None and b is not None and direction_angle(a, b) > threshold)
        print(f"  {scene.stem:16s} points={len(points):4d} "
              f"swapped_calls={swapped:5d} "
              f"diff_without_argument_order_fix={counts['argument_order']:4d} "
              f"diff_without_cos_margin_fix={counts['cos_margin']:4d} "
              f"diff_without_near_parallel_fix={counts['near_parallel']:4d}")
    print(f"  get_angle_space calls during all evaluations: {patches.angle_space_calls}")


def measure_timing(scenes, names, patches, n_calls=200, repeats=5):
    """Mean wall time of one avoid() call (time.perf_counter), over n_calls
    free-space points; the best of `repeats` runs is reported, with all
    patches on and, for comparison, with all patches off."""
    print(f"timing: mean microseconds per avoid() call ({n_calls} calls, "
          f"best of {repeats} runs):")
    for scene in scenes:
        if scene.stem not in names:
            continue
        points = scene.random_points()
        points = (points * (n_calls // len(points) + 1))[:n_calls]
        result = {}
        for label, enabled in (("patched", True), ("unpatched", False)):
            patches.set_argument_order_fix(enabled)
            patches.set_margin_fix(enabled)
            patches.set_near_parallel_fix(enabled)
            runs = []
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                for p in points[:10]:  # warm-up
                    scene.evaluate(p)
                for _ in range(repeats):
                    t0 = time.perf_counter()
                    for p in points:
                        scene.evaluate(p)
                    runs.append((time.perf_counter() - t0) / n_calls)
            result[label] = 1e6 * min(runs)
        patches.enable_all()
        print(f"  {scene.stem:16s} patched {result['patched']:8.1f} us   "
              f"unpatched {result['unpatched']:8.1f} us")


def main():
    here = Path(__file__).resolve().parent
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--ref-root", default=os.environ.get("ROAM_REF_DIR", "/work/ref"),
                        help="directory holding the three reference repositories "
                             "(default: $ROAM_REF_DIR or /work/ref)")
    parser.add_argument("--scenes", default=str(here.parent.parent / "examples" / "scenes"),
                        help="directory of scene *.json files")
    parser.add_argument("--out", default=str(here), help="output directory for the CSVs")
    parser.add_argument("--compare-patches", action="store_true",
                        help="also report how many points each patch changes")
    parser.add_argument("--no-near-parallel-fix", action="store_true",
                        help="keep the reference's near-parallel shortcut in "
                             "VectorRotationXd.from_directions (extra patch off)")
    parser.add_argument("--timing", action="store_true",
                        help="also time avoid() on ellipse_2d, ellipse_box_2d, ellipsoid_3d")
    args = parser.parse_args()

    ref = import_reference(args.ref_root)
    patches = Patches(ref)
    patches.enable_all()
    if args.no_near_parallel_fix:
        patches.set_near_parallel_fix(False)

    scene_files = sorted(Path(args.scenes).glob("*.json"))
    if not scene_files:
        sys.exit(f"no scenes in {args.scenes}")
    scenes = [Scene(ref, f) for f in scene_files]

    Path(args.out).mkdir(parents=True, exist_ok=True)
    for scene in scenes:
        random_pts = scene.random_points()
        hand_pts = scene.handpicked_points()
        hits_before = BREAKPOINT_HITS[0]
        path, n, dropped = write_csv(scene, random_pts + hand_pts, args.out)
        print(f"{path.name:22s} seed={scene.seed:5d} random={len(random_pts)} "
              f"handpicked={len(hand_pts)} written={n} dropped_nonfinite={dropped} "
              f"debug_breakpoints={BREAKPOINT_HITS[0] - hits_before}")

    if args.compare_patches:
        compare_patches(scenes, patches)
    if args.timing:
        measure_timing(scenes, {"ellipse_2d", "ellipse_box_2d", "ellipsoid_3d"}, patches)


if __name__ == "__main__":
    main()
