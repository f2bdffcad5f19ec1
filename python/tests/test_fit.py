"""Fits from Python are the command line's fits: the same spheres and mass properties bit for
bit, the same export files; the exact union against a closed form; Ctrl-C and a raising
progress callable stop a fit."""

import _thread
import os
import threading
import time

import numpy as np
import pytest

import clumpkit
from conftest import read_json, run_cli

QUICK = dict(volume_samples=8000, surface_samples=1000)


def test_a_fit_equals_the_command_lines_bit_for_bit(sesame, tmp_path):
    run_cli("fit", sesame, "-n", 6, "--mass", "2.7mg", "--volume-samples", 8000, "--surface-samples", 1000, "--seed", 3,
            "--no-preview", "-q", "-o", tmp_path / "cli.json")
    ours = clumpkit.fit(clumpkit.Mesh.load(sesame), n=6, mass=2.7e-6, seed=3, **QUICK)
    theirs = read_json(tmp_path / "cli.json")
    assert np.array_equal(ours.spheres, np.array(theirs["spheres"]))
    props = theirs["mass_properties"]
    assert ours.mass == props["mass"] and ours.volume == props["volume"]
    assert np.array_equal(ours.inertia, np.array(props["inertia"]))
    assert np.array_equal(ours.principal_moments, np.array(props["principal_moments"]))
    assert ours.effective_density == theirs["effective_density"]
    assert ours.metrics["precision"] == theirs["metrics"]["precision"]
    # The mass asked for is the clump's mass, on the union (not the sum) of its spheres.
    assert ours.mass == pytest.approx(2.7e-6, rel=1e-12, abs=0)
    # The file the module writes reads back as the same clump.
    ours.save(tmp_path / "py.json")
    back = clumpkit.Clump.load(tmp_path / "py.json")
    assert np.array_equal(back.spheres, ours.spheres) and back.mass == pytest.approx(ours.mass, rel=back.relative_error, abs=0)
    # (a file keeps the spheres and the density; the union is integrated again on reading, within its bound)


def test_a_breakable_clump_equals_the_command_lines_and_its_spheres_never_overlap(sesame, tmp_path):
    run_cli("fit", sesame, "-n", 5, "--no-overlap", "--radius", 0.2, "--volume-samples", 8000, "--surface-samples", 1000,
            "--no-preview", "-q", "-o", tmp_path / "cli.json")
    ours = clumpkit.fit(clumpkit.Mesh.load(sesame), n=5, no_overlap=True, radius=0.2, **QUICK)
    assert np.array_equal(ours.spheres, np.array(read_json(tmp_path / "cli.json")["spheres"]))
    s = ours.spheres
    assert np.allclose(s[:, 3], 0.2e-3, rtol=1e-12, atol=0)
    gaps = [np.linalg.norm(s[i, :3] - s[j, :3]) - s[i, 3] - s[j, 3] for i in range(len(s)) for j in range(i + 1, len(s))]
    assert min(gaps) >= 0
    # No overlap: the union's volume is the sum of the spheres'.
    assert ours.volume == pytest.approx(5 * 4 / 3 * np.pi * 0.2e-3 ** 3, rel=1e-6)


def test_export_files_equal_the_command_lines(tmp_path):
    clump_file = os.path.join(os.environ.get("CLUMPKIT_SOURCE_DIR", "."), "examples", "sesame9.json")
    run_cli("export", clump_file, "--to", "all", "-o", tmp_path / "cli")
    clump = clumpkit.Clump.load(clump_file)
    paths = clump.export("all", tmp_path / "py", name="sesame9")
    assert len(paths) >= 12
    for path in paths:
        with open(path, "rb") as mine, open(tmp_path / "cli" / os.path.relpath(path, tmp_path / "py"), "rb") as cli:
            assert mine.read() == cli.read(), path


def test_a_list_of_counts_gives_one_clump_each_and_auto_reaches_its_target(sesame):
    mesh = clumpkit.Mesh.load(sesame)
    clumps = clumpkit.fit(mesh, n=[2, 4], **QUICK)
    assert [len(c.spheres) for c in clumps] == [2, 4]
    auto = clumpkit.fit(mesh, n="auto", target=0.6, **QUICK)
    assert auto.metrics["precision"] >= 0.6
    with pytest.raises(ValueError, match="names a count twice"):
        clumpkit.fit(mesh, n=[3, 3])
    with pytest.raises(ValueError, match="belong to n='auto'"):
        clumpkit.fit(mesh, n=3, target=0.9)


def test_the_union_of_two_overlapping_spheres_has_the_closed_form_volume_and_inertia():
    r, d = 1e-3, 1.2e-3  # two equal spheres, centres d apart
    u = clumpkit.union_properties([[0, 0, 0, r], [d, 0, 0, r]], density=1000)
    lens = np.pi * (4 * r + d) * (2 * r - d) ** 2 / 12  # the lens both spheres hold
    volume = 2 * 4 / 3 * np.pi * r**3 - lens
    # Within the error bound the union reports (Gauss-Legendre slices), and the bound is tight.
    assert abs(u["volume"] / volume - 1) <= u["relative_error"] and u["relative_error"] < 1e-6
    assert u["mass"] == 1000 * u["volume"]
    assert np.allclose(u["centre_of_mass"], [d / 2, 0, 0], rtol=0, atol=1e-15)
    one = clumpkit.union_properties([[0, 0, 0, r]], density=1000)
    sphere_moment = 2 / 5 * 1000 * 4 / 3 * np.pi * r**5  # I = 2/5 m r^2
    assert np.allclose(one["inertia"], np.eye(3) * sphere_moment, rtol=1e-9, atol=1e-12 * sphere_moment)
    with pytest.raises(ValueError, match="radii must be positive"):
        clumpkit.union_properties([[0, 0, 0, -1]])


def test_ctrl_c_stops_a_fit_with_keyboard_interrupt(sesame):
    mesh = clumpkit.Mesh.load(sesame)
    timer = threading.Timer(1.0, _thread.interrupt_main)
    started = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        clumpkit.fit(mesh, n=40, volume_samples=200000)  # a minute or more unless stopped
    timer.cancel()
    assert time.monotonic() - started < 30


def test_a_progress_callable_that_raises_stops_the_fit_with_its_exception(sesame):
    calls = []

    def progress(*values):
        calls.append(values)
        if len(calls) == 3:
            raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        clumpkit.fit(clumpkit.Mesh.load(sesame), n=9, progress=progress, **QUICK)
    assert len(calls) == 3 and calls[0][0] == 9


def test_one_process_reads_and_writes_the_same_paths_again_with_the_files_made_anew(tmp_path):
    """A long-lived process (a notebook) loads a clump, saves another, deletes both and makes
    them anew, over and over: the filesystem hands the freed inodes out again, so a new output
    may get an old input's; nothing a finished call read may refuse a later call's output, not
    even the very file it read (saving a clump over the file it was loaded from: the call that
    read it has ended)."""
    spheres = np.array([[0, 0, 0, 1e-3], [1.2e-3, 0, 0, 1e-3]])
    source, copy = tmp_path / "in.json", tmp_path / "out.json"
    for k in range(24):
        clumpkit.Clump.from_spheres(spheres, density=1000.0 + k).save(source)
        clump = clumpkit.Clump.load(source)
        clump.save(copy)
        assert clumpkit.Clump.load(copy).effective_density == pytest.approx(1000.0 + k)
        os.remove(source)
        os.remove(copy)
    clumpkit.Clump.from_spheres(spheres).save(source)
    clumpkit.Clump.load(source).save(source)  # its reader's call is over: not an input any more
    assert clumpkit.Clump.load(source).effective_density == pytest.approx(1000.0)
