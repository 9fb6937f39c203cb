"""Builds roughride._core with CMake for `pip install .` (pyproject.toml).

The extension is the CMake target roughride_python (CMakeLists.txt); this
only configures a build folder for the running interpreter, builds that
target and copies the module where setuptools packs it.
Environment: ROUGHRIDE_BUILD_JOBS (default 2), CMAKE_ARGS (extra arguments).
"""

import os
import pathlib
import shlex
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        target = pathlib.Path(self.get_ext_fullpath(ext.name)).resolve()
        build = pathlib.Path(self.build_temp).resolve() / "cmake"
        args = ["-DCMAKE_BUILD_TYPE=Release", f"-DPython3_EXECUTABLE={sys.executable}", "-DROUGHRIDE_PYTHON=ON",
                *shlex.split(os.environ.get("CMAKE_ARGS", ""))]
        subprocess.check_call(["cmake", "-S", str(ROOT), "-B", str(build), *args])
        jobs = os.environ.get("ROUGHRIDE_BUILD_JOBS", "2")
        subprocess.check_call(["cmake", "--build", str(build), "--target", "roughride_python", "-j", jobs])
        built = sorted((build / "python" / "roughride").glob("_core*" + (".pyd" if os.name == "nt" else ".so")))
        if not built:
            raise RuntimeError(f"CMake built no roughride._core in {build}/python/roughride")
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[0], target)


setup(ext_modules=[Extension("roughride._core", sources=[])], cmdclass={"build_ext": CMakeBuild},
      # setuptools' own folders inside the CMake build folder (ignored by git), not beside it.
      options={"build": {"build_base": "build/setuptools"}, "egg_info": {"egg_base": "build"}})
