"""pip install --no-build-isolation host_tools/python — the package roam, built by roam's own
CMake build: setuptools (Debian's python3-setuptools, no download) runs CMake for the target
roam_python and packs the extension with the Python files of roam/.

ROAM_CMAKE_BUILD_DIR=<build> reuses a configured build tree (the release build: nothing is
rebuilt that is up to date); without it a release build of the module alone is configured in
a scratch directory under the system's temporary directory. ROAM_BUILD_JOBS: parallel jobs
(default 2); CMAKE: the cmake program (default cmake from PATH). Nothing is written into the source tree.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
VERSION = re.search(r"project\(roam VERSION (\S+)", (ROOT / "CMakeLists.txt").read_text()).group(1)
SCRATCH = Path(tempfile.gettempdir()) / f"roam-python-setup-{os.getuid()}"
SCRATCH.mkdir(parents=True, exist_ok=True)
CMAKE = os.environ.get("CMAKE", "cmake")


class CMakeBuild(build_ext):
    """Builds roam._roam with CMake instead of compiling sources itself."""

    def build_extension(self, ext):
        build = Path(os.environ.get("ROAM_CMAKE_BUILD_DIR") or SCRATCH / "cmake")
        if not (build / "CMakeCache.txt").exists():
            subprocess.check_call([
                CMAKE, "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                "-DROAM_PYTHON=ON", "-DROAM_BUILD_TESTS=OFF", "-DROAM_BUILD_BENCHMARKS=OFF",
                "-DROAM_BUILD_PORT=OFF", f"-DPython3_EXECUTABLE={sys.executable}"])
        subprocess.check_call([CMAKE, "--build", str(build), "--target", "roam_python",
                               "-j", os.environ.get("ROAM_BUILD_JOBS", "2")])
        built = sorted((build / "python" / "roam").glob("_roam*.so"))
        if not built:
            raise RuntimeError(f"{build}: the CMake build made no roam/_roam*.so")
        target = Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[0], target)


setup(
    name="roam",
    version=VERSION,
    description="Learned, obstacle-avoiding motion by local rotation of dynamical systems",
    packages=["roam"],
    package_data={"roam": ["*.pyi", "py.typed"]},
    ext_modules=[Extension("roam._roam", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    python_requires=">=3.9",
    install_requires=["numpy"],
    zip_safe=False,
    # Build products go to the scratch directory, not next to the sources.
    options={"build": {"build_base": str(SCRATCH / "build")}, "egg_info": {"egg_base": str(SCRATCH)}},
)
