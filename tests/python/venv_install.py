#!/usr/bin/env python3
"""venv_install.py BUILD_DIR SOURCE_DIR WORK_DIR VERSION — `import roam` in fresh virtual
environments (python3 -m venv --system-site-packages: Debian's numpy stays visible), installed
the two documented ways:
  cmake   cmake --install BUILD_DIR --component python --prefix VENV
  pip     VENV/bin/python -m pip install --no-build-isolation --no-index host_tools/python
          (ROAM_CMAKE_BUILD_DIR=BUILD_DIR: setup.py drives the same, already built, CMake tree)
Each venv's python, run outside both trees with no PYTHONPATH, must import roam from the venv
and print VERSION; the source tree must stay clean of build products."""
import os
import shutil
import subprocess
import sys
from pathlib import Path

build, source, work, version = (Path(sys.argv[1]), Path(sys.argv[2]), Path(sys.argv[3]), sys.argv[4])
env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
shutil.rmtree(work, ignore_errors=True)
work.mkdir(parents=True)


def run(*args, **kwargs):
    r = subprocess.run([str(a) for a in args], cwd=work, env={**env, **kwargs.pop("extra", {})},
                       capture_output=True, text=True, **kwargs)
    if r.returncode != 0:
        sys.exit(f"{' '.join(map(str, args))}: exit {r.returncode}\n{r.stdout}\n{r.stderr}")
    return r.stdout


for how in ("cmake", "pip"):
    venv = work / f"venv-{how}"
    run(sys.executable, "-m", "venv", "--system-site-packages", "--without-pip", venv)
    python = venv / "bin" / "python"
    if how == "cmake":
        run(os.environ.get("CMAKE", "cmake"), "--install", build, "--component", "python", "--prefix", venv)
    else:
        run(python, "-m", "pip", "install", "--no-build-isolation", "--no-index", "--no-deps",
            "--no-cache-dir", "--quiet", source / "host_tools" / "python",
            extra={"ROAM_CMAKE_BUILD_DIR": str(build)})
    out = run(python, "-c", "import roam; print(roam.__version__); print(roam.__file__); "
                            "print(roam.Scene([1.0, 0.0]).evaluate([[0.0, 0.0]])[0].tolist())")
    got_version, location, velocity = out.splitlines()
    if got_version != version:
        sys.exit(f"{how}: roam.__version__ is {got_version!r}, expected {version!r}")
    if not Path(location).resolve().is_relative_to(venv.resolve()):
        sys.exit(f"{how}: roam was imported from {location}, not from {venv}")
    if eval(velocity) != [[1.0, 0.0]]:  # f(x) = -(x - (1, 0)) at the origin
        sys.exit(f"{how}: the installed module evaluates f(0) = {velocity}, expected [[1.0, 0.0]]")
    print(f"{how}: roam {got_version} from {location}")

leftovers = [p for p in ("build", "roam.egg-info") if (source / "host_tools" / "python" / p).exists()]
if leftovers:
    sys.exit(f"pip left {leftovers} in host_tools/python")
