"""`pip install --no-build-isolation .` puts a working package into a Python environment (here
a scratch --target folder), built in the existing CMake build (CLUMPKIT_BUILD_DIR)."""

import os
import subprocess
import sys

import pytest

from conftest import SOURCE


def test_pip_install_gives_an_importable_package(tmp_path):
    build = os.environ.get("CLUMPKIT_BUILD_DIR")
    if not build:
        pytest.skip("CLUMPKIT_BUILD_DIR is not set (ctest sets it)")
    if subprocess.run([sys.executable, "-m", "pip", "--version"], capture_output=True).returncode != 0:
        pytest.skip("this Python has no pip (scripts/install-deps installs python3-pip)")
    env = dict(os.environ, CLUMPKIT_BUILD_DIR=build, PIP_NO_INDEX="1")
    env.pop("PYTHONPATH", None)  # the installed package, not the build tree's
    done = subprocess.run([sys.executable, "-m", "pip", "install", "--no-build-isolation", "--no-deps", "--target", str(tmp_path / "site"),
                           SOURCE], capture_output=True, text=True, env=env, cwd=tmp_path)
    assert done.returncode == 0, done.stdout + done.stderr
    check = subprocess.run([sys.executable, "-c", "import clumpkit, sys; print(clumpkit.__file__); "
                            "print(clumpkit.union_properties([[0, 0, 0, 1e-3]], 1000)['mass'])"],
                           capture_output=True, text=True, env=dict(env, PYTHONPATH=str(tmp_path / "site")), cwd=tmp_path)
    assert check.returncode == 0, check.stderr
    assert str(tmp_path / "site") in check.stdout
    assert abs(float(check.stdout.split()[-1]) / (1000 * 4 / 3 * 3.141592653589793e-9) - 1) < 1e-6
