"""clumpkit.yade.add_clump in the real Yade (Debian's yade, `yade -n -x`): the clump body has
the exact mass, principal moments and centre of the union, and falls under gravity without
spinning."""

import os
import shutil
import subprocess
import sys

import pytest

from conftest import source

SCRIPT = r"""
import math, sys
import clumpkit, clumpkit.yade
from yade import Vector3
clump = clumpkit.Clump.load(sys.argv[1])
O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()]),
             InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()], [Law2_ScGeom_FrictPhys_CundallStrack()]),
             NewtonIntegrator(gravity=(0, 0, -9.81), damping=0)]
O.dt = 1e-6
ids = [clumpkit.yade.add_clump(O, clump, position=(0.01 * k, 0, 0)) for k in range(3)]
for k, cid in enumerate(ids):
    b = O.bodies[cid]
    assert abs(b.state.mass / clump.mass - 1) < 1e-12, (b.state.mass, clump.mass)
    moments = sorted(b.state.inertia)
    for got, want in zip(moments, clump.principal_moments):
        assert abs(got / want - 1) < 1e-9, (moments, clump.principal_moments)
    assert (b.state.pos - Vector3(0.01 * k, 0, 0)).norm() < 1e-12, b.state.pos
steps = 2000
O.run(steps, True)
fall = 9.81 * O.dt**2 * steps * (steps + 1) / 2  # leapfrog from rest: v += g dt, then x += v dt, each step
for k, cid in enumerate(ids):
    b = O.bodies[cid]
    assert b.state.angVel.norm() < 1e-9, b.state.angVel  # no spin: the body sits on the union's centre and axes
    assert abs(b.state.pos[2] + fall) < 1e-9 * fall, (b.state.pos, fall)
    assert abs(b.state.pos[0] - 0.01 * k) < 1e-15 and abs(b.state.pos[1]) < 1e-15
print("YADE OK", len(O.materials))
"""


def test_add_clump_in_the_real_yade(tmp_path):
    yade = shutil.which("yade")
    if not yade:
        pytest.skip("yade is not installed (scripts/install-deps installs it)")
    (tmp_path / "check.py").write_text(SCRIPT)
    env = dict(os.environ)  # PYTHONPATH holds the module
    done = subprocess.run([yade, "-n", "-x", str(tmp_path / "check.py"), source("examples", "sesame9.json")], cwd=tmp_path,
                          capture_output=True, text=True, env=env, timeout=300)
    assert done.returncode == 0 and "YADE OK" in done.stdout, done.stdout + done.stderr
    # The member materials are made once for the three clumps, not once a clump.
    materials = int(done.stdout.split("YADE OK")[1].split()[0])
    assert materials <= 1 + 9
