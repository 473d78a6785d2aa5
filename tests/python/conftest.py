# Shared by the Python tests (run by ctest: tests/python/CMakeLists.txt sets the environment).
#   ROAM_CLI         the roam command of the same build: the tests compare against what it does
#   ROAM_SOURCE_DIR  the checkout (example scenes, reference vectors, demonstrations)
#   ROAM_LASA_DIR    the LASA dataset (the tests that need it fail, saying so, when it is missing)
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

SOURCE_DIR = Path(os.environ.get("ROAM_SOURCE_DIR", Path(__file__).resolve().parents[2]))
SCENES = SOURCE_DIR / "examples" / "scenes"
REFERENCE = SOURCE_DIR / "tests" / "reference"
DEMOS_CSV = SOURCE_DIR / "examples" / "learned_model" / "demos.csv"


def cli():
    path = os.environ.get("ROAM_CLI")
    if not path:
        pytest.fail("ROAM_CLI is not set: run the Python tests through ctest (label python)")
    return path


def run_cli(*args, expect=0):
    """Runs `roam ARGS`; fails the test unless it exits with `expect`. Returns stderr."""
    r = subprocess.run([cli(), *map(str, args)], capture_output=True, text=True)
    assert r.returncode == expect, f"roam {' '.join(map(str, args))}: exit {r.returncode}\n{r.stderr}"
    return r.stderr


def read_csv(path):
    """A CSV file roam wrote (%.17g): header, then rows as float64 (exactly the printed doubles)."""
    lines = Path(path).read_text().splitlines()
    return lines[0].split(","), np.array([[float(c) for c in l.split(",")] for l in lines[1:] if l])


def write_points(path, points):
    dim = points.shape[1]
    with open(path, "w") as f:
        f.write("x,y\n" if dim == 2 else "x,y,z\n")
        for p in points:
            f.write(",".join(repr(float(v)) for v in p) + "\n")


def _dataset_file(variable, folder, name, what):
    """A file of a dataset read from a path (never part of the repository): $variable, else
    ../shared/datasets/<folder> beside the checkout. A test that needs it fails when it is
    missing, saying where it looked."""
    directory = Path(os.environ.get(variable, SOURCE_DIR.parent / "shared" / "datasets" / folder))
    path = directory / f"{name}.mat"
    if not path.exists():
        pytest.fail(f"{path} missing: this test needs {what} (set {variable}, then reconfigure)")
    return path


def lasa_file(shape):
    return _dataset_file("ROAM_LASA_DIR", "lasa", shape,
                         "the LASA dataset (or scripts/fetch-lasa.sh DIR)")


def dsopt_file(name):
    return _dataset_file("ROAM_DSOPT_DIR", "ds-opt", name, "the ds-opt robot demonstrations")


def bits(a):
    """The IEEE-754 bit patterns, for bit-for-bit comparisons (NaN == NaN, -0 != +0)."""
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)
