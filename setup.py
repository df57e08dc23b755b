"""Builds sipdem's Python module with the project's CMake build: the extension target
_sipdem and the program `sipdem` (which sipdem.study runs) go into the package."""
import os
import pathlib
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = pathlib.Path(self.build_temp).resolve() / "cmake"
        target = pathlib.Path(self.get_ext_fullpath(ext.name)).resolve().parent
        cmake = ["cmake", "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release", "-DBUILD_TESTING=OFF",
                 f"-DPython3_EXECUTABLE={sys.executable}", "-DSIPDEM_PYTHON_MODULE=ON"]
        if shutil.which("ninja"):
            cmake += ["-G", "Ninja"]
        if shutil.which("ccache"):
            cmake += ["-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"]
        subprocess.run(cmake, check=True)
        jobs = os.environ.get("SIPDEM_BUILD_JOBS", "2")
        subprocess.run(["cmake", "--build", str(build), "-j", jobs, "--target", "_sipdem", "sipdem"], check=True)
        package = build / "python" / "sipdem"
        target.mkdir(parents=True, exist_ok=True)
        for f in package.glob("_sipdem*.so"):
            shutil.copy2(f, target / f.name)
        shutil.copy2(ROOT / "scripts" / "study_plots.py", target / "study_plots.py")
        (target / "bin").mkdir(exist_ok=True)
        shutil.copy2(build / "sipdem", target / "bin" / "sipdem")


setup(ext_modules=[Extension("sipdem._sipdem", sources=[])], cmdclass={"build_ext": CMakeBuild})
