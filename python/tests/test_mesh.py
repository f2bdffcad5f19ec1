"""Meshes from files and from arrays: the same numbers either way; bad input raises the right
exception with the command line's message; check, repair and split."""

import numpy as np
import pytest

import clumpkit


def test_mesh_from_file_and_from_its_arrays_give_the_same_numbers(sesame):
    loaded = clumpkit.Mesh.load(sesame, units="mm")
    rebuilt = clumpkit.Mesh(loaded.vertices, loaded.faces, units="mm")
    a, b = loaded.info(), rebuilt.info()
    assert a["volume"] == b["volume"] and a["area"] == b["area"]
    assert np.array_equal(a["centroid"], b["centroid"]) and np.array_equal(a["inertia"], b["inertia"])
    # The sesame seed of the paper: L 3.254, W 1.867, T 0.925 mm; the mesh is within 5 % of each.
    length, width, thickness = a["dimensions"]
    for got, paper in ((length, 3.254e-3), (width, 1.867e-3), (thickness, 0.925e-3)):
        assert abs(got / paper - 1) < 0.05
    assert a["health"]["closed_solid"] and a["health"]["problems"] == []
    # The same mesh given in metres is the same solid.
    metres = clumpkit.Mesh(loaded.vertices * 1e-3, loaded.faces, units="m")
    assert metres.info()["volume"] == pytest.approx(a["volume"], rel=1e-12, abs=0)


def test_a_cube_from_arrays_has_the_closed_form_volume_centroid_and_inertia():
    v = np.array([[x, y, z] for x in (0, 2) for y in (0, 2) for z in (0, 2)], dtype=float)  # mm
    f = [[0, 3, 2], [0, 1, 3], [4, 7, 5], [4, 6, 7], [0, 5, 1], [0, 4, 5],
         [2, 7, 6], [2, 3, 7], [0, 6, 4], [0, 2, 6], [1, 7, 3], [1, 5, 7]]  # counter-clockwise seen from outside
    info = clumpkit.Mesh(v, f, units="mm").info()
    a = 2e-3
    assert info["volume"] == pytest.approx(a**3, rel=1e-12, abs=0)
    assert np.allclose(info["centroid"], [a / 2] * 3, rtol=1e-12)
    assert np.allclose(np.diag(info["inertia"]), [a**5 / 6] * 3, rtol=1e-12)  # I = m a^2 / 6, m = a^3 at unit density
    assert info["health"]["closed_solid"]


def test_bad_input_raises_value_error_or_os_error_with_the_reason(tmp_path):
    with pytest.raises(FileNotFoundError):
        clumpkit.Mesh.load(tmp_path / "none.stl")
    with pytest.raises(ValueError, match=r"face 0 names vertex 7, and the mesh has vertices 0 to 2"):
        clumpkit.Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 7]])
    with pytest.raises(ValueError, match=r"vertices must be an \(n, 3\) array"):
        clumpkit.Mesh([[0, 0], [1, 0]], [[0, 1, 1]])
    with pytest.raises(ValueError, match="non-finite"):
        clumpkit.Mesh([[0, 0, np.nan], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    with pytest.raises(ValueError, match="unknown length unit"):
        clumpkit.Mesh.load(tmp_path / "none.stl", units="furlong")
    (tmp_path / "junk.stl").write_text("this is not a mesh")
    with pytest.raises(ValueError) as error:
        clumpkit.Mesh.load(tmp_path / "junk.stl")
    assert "junk.stl" in str(error.value)
    assert isinstance(error.value, clumpkit.Error)


def test_an_open_mesh_is_said_to_be_open_and_repair_closes_it(sesame):
    mesh = clumpkit.Mesh.load(sesame)
    holed = clumpkit.Mesh(mesh.vertices, mesh.faces[1:], units="mm")
    health = holed.check()
    assert not health["closed_solid"] and health["border_edges"] == 3
    assert any("hole" in p or "border" in p for p in health["problems"])
    repaired, report = holed.repair()
    assert repaired.check()["closed_solid"] and report["actions"]
    # The report's volumes are the meshes': the wrap (an offset shell) stays within 2 % of the seed.
    assert report["volume_after"] == pytest.approx(repaired.info()["volume"], rel=1e-12, abs=0)
    assert repaired.info()["volume"] == pytest.approx(mesh.info()["volume"], rel=0.02, abs=0)


def test_split_gives_each_solid(sesame):
    mesh = clumpkit.Mesh.load(sesame)
    v, f = mesh.vertices, mesh.faces
    two = clumpkit.Mesh(np.vstack([v, v + [10.0, 0, 0]]), np.vstack([f, f + len(v)]), units="mm")
    parts = two.split()
    assert len(parts) == 2
    assert sum(p.info()["volume"] for p in parts) == pytest.approx(2 * mesh.info()["volume"], rel=1e-12, abs=0)


def test_a_mesh_in_metres_read_as_millimetres_is_warned_about(sesame):
    mesh = clumpkit.Mesh.load(sesame)
    tiny = clumpkit.Mesh(mesh.vertices * 1e-3, mesh.faces, units="mm")
    assert tiny.warnings and "units" in tiny.warnings[0]
