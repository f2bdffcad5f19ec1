"""Builds the extension module clumpkit._clumpkit with the project's CMake build (the same
libraries as the command line), for `pip install .` (see pyproject.toml)."""

import os
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = os.path.dirname(os.path.abspath(__file__))
os.makedirs(os.path.join(HERE, "build-python"), exist_ok=True)


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        out = os.path.dirname(os.path.abspath(self.get_ext_fullpath(ext.name)))
        # CLUMPKIT_BUILD_DIR: an existing CMake build of this tree to build the module in (no
        # second build of the libraries); else a build of its own under build-python/.
        build = os.path.abspath(os.environ.get("CLUMPKIT_BUILD_DIR") or os.path.join(self.build_temp, "cmake"))
        os.makedirs(build, exist_ok=True)
        configure = ["cmake", "-S", HERE, "-B", build, "-DCMAKE_BUILD_TYPE=Release", "-DCLUMPKIT_BUILD_TESTS=OFF",
                     "-DCLUMPKIT_BUILD_BENCH=OFF", "-DCLUMPKIT_PYTHON=ON", f"-DPYTHON_EXECUTABLE={sys.executable}"]
        if not os.path.exists(os.path.join(build, "CMakeCache.txt")):
            if subprocess.run(["ninja", "--version"], capture_output=True).returncode == 0:
                configure += ["-G", "Ninja"]
            subprocess.check_call(configure)

        subprocess.check_call(["cmake", "--build", build, "--target", "_clumpkit", "-j", str(os.cpu_count() or 2)])
        built = os.path.join(build, "python", "clumpkit")
        module = next(f for f in os.listdir(built) if f.startswith("_clumpkit") and f.endswith(".so"))
        os.makedirs(out, exist_ok=True)
        self.copy_file(os.path.join(built, module), os.path.join(out, module))


# build-python/: setuptools' own build folder, apart from the CMake build/ of the Makefile.
setup(ext_modules=[CMakeExtension("clumpkit._clumpkit")], cmdclass={"build_ext": CMakeBuild},
      options={"build": {"build_base": "build-python"}, "egg_info": {"egg_base": "build-python"}})
