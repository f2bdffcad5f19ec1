"""Shared pieces of the Python tests: the shipped meshes, the clumpkit program beside the module
(the same numbers must come out of both), and scratch directories."""

import json
import os
import subprocess

import pytest

SOURCE = os.environ.get("CLUMPKIT_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BIN = os.environ.get("CLUMPKIT_BIN", "clumpkit")


def source(*parts):
    return os.path.join(SOURCE, *parts)


def run_cli(*args, cwd=None):
    """Runs the clumpkit program; returns its stdout (fails the test on a non-zero exit)."""
    done = subprocess.run([BIN, *map(str, args)], cwd=cwd, capture_output=True, text=True)
    assert done.returncode == 0, f"clumpkit {' '.join(map(str, args))}\n{done.stdout}\n{done.stderr}"
    return done.stdout


def read_json(path):
    with open(path) as f:
        return json.load(f)


@pytest.fixture
def sesame():
    return source("meshes", "sesame.stl")
