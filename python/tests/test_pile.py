"""Piles from Python are the command line's piles: the same angles for the same seed; the
read-out of a state in arrays (read by clumpkit or by VTK) equals `clumpkit repose` of its
file; Ctrl-C stops a pile and leaves no result behind; two samples compared."""

import _thread
import os
import subprocess
import threading

import numpy as np
import pytest

import clumpkit
from conftest import read_json, run_cli, source

# The quick box, one thread: the path from clump to both angles in about a minute a pile.
SMALL = ["--preset", "quick", "--seed", "2", "--threads", "1"]


@pytest.fixture(scope="module")
def piles(tmp_path_factory):
    """The same pile run by the command line and by the module, with their files."""
    root = tmp_path_factory.mktemp("piles")
    clump_file = source("examples", "paper9.json")
    run_cli("pile", clump_file, *SMALL, "--no-frames", "-o", root / "cli")
    result = clumpkit.pile(clumpkit.Clump.load(clump_file), "quick", seed=2, threads=1, directory=root / "py",
                           frames=False)
    return root, result


def test_a_pile_equals_the_command_lines_for_the_same_seed(piles):
    root, result = piles
    cli = read_json(root / "cli" / "result.json")
    for key in ("internal_angle_deg", "internal_angle_se_deg", "external_angle_deg", "external_angle_se_deg", "particles",
                "bulk_density", "simulated_seconds"):
        assert result.data[key] == cli[key], key
    assert result.internal_angle == cli["internal_angle_deg"] and result.external_angle == cli["external_angle_deg"]
    assert os.path.exists(root / "py" / "result.json") and os.path.exists(root / "py" / "final.vtp")
    assert result.upper_profile.shape[1] == 2 and len(result.upper_profile) > 3
    assert np.all(np.diff(result.lower_profile[:, 0]) > 0)  # bins in order along the box


def test_repose_of_a_state_in_arrays_equals_repose_of_its_file(piles):
    root, _ = piles
    cli = run_cli("repose", root / "py", "--json")
    expect = __import__("json").loads(cli)
    state = clumpkit.read_state(root / "py" / "final.vtp")
    d_eq = clumpkit.PileResult(read_json(root / "py" / "result.json")).equivalent_diameter
    got = clumpkit.repose(state["positions"], state["radii"], state["body_ids"], state["speeds"], preset="quick",
                          d_eq=d_eq)
    for key in ("internal_angle_deg", "external_angle_deg", "internal_angle_se_deg", "external_angle_se_deg"):
        assert got.data[key] == pytest.approx(expect[key], rel=1e-12, abs=1e-12), key
    with pytest.raises(ValueError, match="radii must be a 1-d array"):
        clumpkit.repose(state["positions"], state["radii"][:-1], state["body_ids"], preset="quick")
    # The study box is larger than this pile: refused with the reason.
    assert not np.isnan(got.internal_angle) and not np.isnan(got.external_angle)
    with pytest.raises(ValueError, match="fill only"):
        clumpkit.repose(state["positions"], state["radii"], state["body_ids"], preset="study")


def test_repose_of_arrays_read_by_vtk_equals_clumpkits(piles):
    if subprocess.run(["/usr/bin/python3", "-c", "import vtk"], capture_output=True).returncode != 0:
        pytest.skip("python3-vtk9 is not installed")
    try:
        import vtk
        from vtk.util.numpy_support import vtk_to_numpy
    except ImportError:
        pytest.skip("this Python has no vtk (Debian's /usr/bin/python3 has python3-vtk9)")
    root, result = piles
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(str(root / "py" / "final.vtp"))
    reader.Update()
    data = reader.GetOutput()
    points = vtk_to_numpy(data.GetPoints().GetData())
    arrays = data.GetPointData()
    got = clumpkit.repose(points, vtk_to_numpy(arrays.GetArray("radius")), vtk_to_numpy(arrays.GetArray("body_id")),
                          vtk_to_numpy(arrays.GetArray("velocity")), preset="quick",
                          d_eq=result.equivalent_diameter)
    # The same numbers as clumpkit's own reading of the file (which holds 9 digits: the pile's own
    # read-out of its doubles differs in the 7th digit of an angle).
    state = clumpkit.read_state(root / "py" / "final.vtp")
    ours = clumpkit.repose(state["positions"], state["radii"], state["body_ids"], state["speeds"], preset="quick",
                           d_eq=result.equivalent_diameter)
    assert got.internal_angle == ours.internal_angle and got.external_angle == ours.external_angle
    assert got.internal_angle == pytest.approx(result.internal_angle, abs=1e-5)


def test_ctrl_c_stops_a_pile_and_leaves_no_result(tmp_path):
    clump = clumpkit.Clump.load(source("examples", "paper9.json"))
    timer = threading.Timer(2.0, _thread.interrupt_main)
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        clumpkit.pile(clump, "quick", threads=1, directory=tmp_path / "stopped")
    timer.cancel()
    assert not os.path.exists(tmp_path / "stopped" / "result.json")
    assert not [f for f in os.listdir(tmp_path / "stopped") if ".tmp" in f]  # nothing half-written


def test_bad_pile_input_names_the_problem():
    clump = clumpkit.Clump.load(source("examples", "paper9.json"))
    with pytest.raises(ValueError, match="preset"):
        clumpkit.pile(clump, "huge")
    with pytest.raises(ValueError, match="scale"):
        clumpkit.pile(clump, "quick", scale=-1)
    with pytest.raises(ValueError, match="no_such_key"):
        clumpkit.pile(clump, "quick", config={"no_such_key": 1.0})


def test_compare_gives_the_f_statistic_of_the_closed_form():
    rng = np.random.default_rng(7)
    a, b = rng.normal(10, 1, 30), rng.normal(10.5, 2, 25)
    c = clumpkit.compare(a, b)
    va, vb = np.var(a, ddof=1), np.var(b, ddof=1)
    assert c["F"] == pytest.approx(max(va, vb) / min(va, vb), rel=1e-12)
    assert 0 <= c["p_F"] <= 1 and "verdict" in c and c["text"]
