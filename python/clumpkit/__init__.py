"""clumpkit: multi-sphere clumps of real particles for DEM, from Python.

Load or build a mesh, fit an N-sphere clump with its exact union mass and inertia, export it to
a DEM code, run the piling test, and read the angle of repose of any engine's pile::

    import clumpkit
    mesh = clumpkit.Mesh.load("meshes/sesame.stl", units="mm")
    clump = clumpkit.fit(mesh, n=9, mass=2.7e-6)
    clump.export("liggghts", "out")

Lengths are SI (metres) everywhere except where a function takes ``units``; masses are kg,
densities kg/m^3, inertia kg m^2, angles degrees. Errors are ``ValueError`` (bad values, with
the message the command line prints) or ``OSError`` (files); Ctrl-C stops a long call with
``KeyboardInterrupt`` and leaves no half-written file.
"""

import errno as _errno
import os as _os

import numpy as _np

from . import _clumpkit

__all__ = ["Mesh", "Clump", "PileResult", "fit", "union_properties", "pile", "repose", "read_state", "compare",
           "export_targets", "Error"]

Error = _clumpkit.Error  # a ValueError: what is wrong and what to do

_METRES = {"mm": 1e-3, "cm": 1e-2, "m": 1.0, "in": 0.0254}


def _metres_per(units):
    if units not in _METRES:
        raise ValueError(f"unknown length unit '{units}'; use mm, cm, m or in")
    return _METRES[units]


def _existing(path):
    path = _os.fspath(path)
    if not _os.path.exists(path):
        raise FileNotFoundError(_errno.ENOENT, "no such file", path)
    return path


class Mesh:
    """A closed triangle mesh of one particle.

    ``Mesh(vertices, faces, units="mm")`` takes an (n, 3) array of vertex coordinates in ``units``
    and an (m, 3) array of vertex indices, counter-clockwise seen from outside (a trimesh or
    PyVista mesh passes in as its arrays); ``Mesh.load(path, units="mm")`` reads any format
    assimp reads.
    """

    def __init__(self, vertices, faces, units="mm"):
        self.units = units
        self._mesh = _clumpkit._Mesh(_np.asarray(vertices, dtype=float), _np.asarray(faces), _metres_per(units))
        self.warnings = []
        warning = _clumpkit._implausible_size_warning(self._mesh, units)
        if warning:
            self.warnings.append(warning)

    @classmethod
    def load(cls, path, units="mm"):
        """Reads the mesh at ``path`` (STL, OBJ, PLY, OFF, ... as assimp reads them) in ``units``."""
        mesh = cls.__new__(cls)
        mesh.units = units
        _metres_per(units)
        mesh._mesh, mesh.warnings = _clumpkit._Mesh.load(_existing(path), units)
        return mesh

    @classmethod
    def _wrap(cls, native, units):
        mesh = cls.__new__(cls)
        mesh.units, mesh._mesh, mesh.warnings = units, native, []
        return mesh

    @property
    def vertices(self):
        """(n, 3) float array of the vertices, in the mesh's units."""
        return self._mesh.vertices(_metres_per(self.units))

    @property
    def faces(self):
        """(m, 3) int array of vertex indices."""
        return self._mesh.faces()

    def info(self):
        """Volume (m^3), area (m^2), centroid (m), inertia at unit density about the centroid
        (kg m^2 per kg/m^3), principal moments and axes, dimensions L, W, T (m), equivalent
        diameter (m), sphericity, and the mesh's health (``check()``)."""
        d = self._mesh.properties()
        d["health"] = self.check()
        return d

    def check(self):
        """The mesh's health: counts of degenerate faces, border, non-manifold and misoriented
        edges, components, self-intersections; ``closed_solid`` and the ``problems`` in words."""
        return self._mesh.health()

    def repair(self, weld_tolerance=0.0, alpha=0.0, offset=0.0, allow_wrap=True, force=False):
        """A repaired copy and what was done: welds, hole fills, re-orientation and, when
        exact fixes are not enough, an alpha wrap. Lengths in the mesh's units (0: the defaults
        of ``clumpkit mesh repair``)."""
        k = _metres_per(self.units)
        native, report = self._mesh.repair(weld_tolerance * k, alpha * k, offset * k, allow_wrap, force)
        return Mesh._wrap(native, self.units), report

    def split(self):
        """The separate solids of the mesh, each a Mesh."""
        return [Mesh._wrap(m, self.units) for m in self._mesh.split()]

    def save(self, path, units=None):
        """Writes the mesh (.stl, .obj, .ply, .off) in ``units`` (default the mesh's)."""
        self._mesh.save(_os.fspath(path), units or self.units)

    def __repr__(self):
        return f"Mesh({len(self.faces)} faces, units={self.units!r})"


class Clump:
    """An N-sphere clump in its body frame (origin at the union's centre of mass, axes along
    its principal axes) with the exact mass properties of the union of its spheres."""

    def __init__(self, native):
        self._doc = native

    @property
    def spheres(self):
        """(k, 4) float array x, y, z, r in the body frame, metres."""
        return self._doc.spheres()

    @property
    def mass(self):
        """kg: the effective density times the union's volume."""
        return self._doc.mass()

    @property
    def volume(self):
        """m^3 of the union of the spheres (overlaps counted once)."""
        return self._doc.volume()

    @property
    def centre_of_mass(self):
        """The union's centre of mass in the mesh's frame, metres (the body frame's origin)."""
        rotation, translation = self._doc.rotation(), self._doc.translation()
        return -rotation.T @ translation

    @property
    def rotation(self):
        """3x3 rotation taking mesh coordinates to the body frame: x_body = R x_mesh + t."""
        return self._doc.rotation()

    @property
    def translation(self):
        """t of x_body = R x_mesh + t, metres."""
        return self._doc.translation()

    @property
    def inertia(self):
        """3x3 inertia tensor of the union about its centre of mass, body frame, kg m^2."""
        return self._doc.inertia()

    @property
    def principal_moments(self):
        """The three principal moments, ascending, kg m^2."""
        return self._doc.principal_moments()

    @property
    def effective_density(self):
        """kg/m^3 on the union's volume (the real particle's mass over the clump's volume when a
        mass or density was given)."""
        return self._doc.effective_density()

    @property
    def relative_error(self):
        """Bound on the relative error of the union's volume and inertia."""
        return self._doc.relative_error()

    @property
    def metrics(self):
        """Against the mesh it was fitted to (None for a clump made from spheres): precision
        1 - |C xor T| / |T|, dice, iou, volume ratio, inside fraction, coverage, inertia ratios
        (same density and mass-matched), centre-of-mass offset, surface deviation, protrusion."""
        return self._doc.metrics()

    @property
    def time_step(self):
        """The Rayleigh time step of the smallest sphere, s, for the material the clump records."""
        return self._doc.time_step()

    @property
    def notes(self):
        """What the fit or the mass data leave to say (inconsistencies, a lowered radius)."""
        return self._doc.notes()

    @classmethod
    def from_spheres(cls, spheres, density=1000.0):
        """A clump of the given (k, 4) spheres x, y, z, r (metres) at ``density``, in its body frame."""
        return cls(_clumpkit._clump_from_spheres(_np.asarray(spheres, dtype=float), float(density)))

    @classmethod
    def load(cls, path):
        """Reads a clump file written by ``save`` or ``clumpkit fit``."""
        return cls(_clumpkit._Clump.load(_existing(path)))

    def save(self, path):
        """Writes the clump file (JSON, SI units), whole or not at all."""
        self._doc.save(_os.fspath(path))

    def export(self, target, directory, scale=1.0, density=None, name="clump"):
        """Writes the clump for a DEM code (``export_targets()``: liggghts, lammps, yade, edem, pfc,
        mercurydpm, chrono, demengine, kratos, csv, vtp, stl, or all) into ``directory``; returns
        the paths written. Warnings (what a code cannot take) are in ``self.export_warnings``."""
        paths, self.export_warnings = self._doc.export(target, _os.fspath(directory), float(scale), density, name)
        return paths

    def preview(self, path, mesh=None, title="clump"):
        """Writes an SVG of the spheres (three views), over ``mesh`` if given."""
        self._doc.preview(None if mesh is None else mesh._mesh, _os.fspath(path), title)

    def __repr__(self):
        return f"Clump({len(self.spheres)} spheres, mass {self.mass:.4g} kg)"


def export_targets():
    """The DEM codes ``Clump.export`` writes for."""
    return _clumpkit._export_targets()


def fit(mesh, n=20, *, containment="inside", mass=None, density=None, min_radius=None, tolerance=None, target=None,
        max_spheres=None, seed=1, threads=0, waviness_weight=0.2, inertia_weight=0.5, volume_samples=40000,
        surface_samples=3000, shear_modulus=1e7, poisson=0.3, allow_components=False, radius=None, no_overlap=False,
        progress=None):
    """Fits an N-sphere clump to a closed mesh, as ``clumpkit fit`` does (same options, same clump).

    ``n``: a count; a list of counts (a list of clumps is returned); or ``"auto"``, the smallest
    count whose precision reaches ``target`` (default 0.85, at most ``max_spheres``, default 100).
    ``mass`` (kg) or ``density`` (kg/m^3) of the real particle set the effective density.
    ``min_radius`` and ``tolerance`` are in the mesh's units (None: T/4 lowered for N, and 1 % of
    r_eq). ``radius`` (mesh units) gives every sphere one radius; ``no_overlap`` makes a breakable
    clump, spheres that touch but do not overlap. ``progress(spheres, start, stage, stages, evaluations, objective, precision)`` is called
    as the fit goes; raising in it, or Ctrl-C, stops the fit.
    """
    if not isinstance(mesh, Mesh):
        raise TypeError("fit needs a clumpkit.Mesh (Mesh.load(path) or Mesh(vertices, faces))")
    k = _metres_per(mesh.units)
    if isinstance(n, str):
        if n != "auto":
            raise ValueError(f"n '{n}' is not a count; give a whole number, a list of them, or 'auto'")
        counts = []
    else:
        counts = [int(c) for c in n] if hasattr(n, "__iter__") else [int(n)]
        if not counts:
            raise ValueError("n is an empty list; give at least one count")
        if len(set(counts)) != len(counts):
            raise ValueError(f"n names a count twice ({counts}); give each count once")
    if (target is not None or max_spheres is not None) and counts:
        raise ValueError("target and max_spheres belong to n='auto'; give n='auto', or leave them out")
    target = 0.85 if target is None else float(target)
    if not 0 < target < 1:
        raise ValueError(f"target {target} is out of range; give 0 < target < 1 (the default is 0.85)")
    docs = _clumpkit._fit(mesh._mesh, counts, target, 100 if max_spheres is None else int(max_spheres),
                          None if mass is None else float(mass), None if density is None else float(density), mesh.units,
                          0.0 if min_radius is None else float(min_radius) * k, 0.0 if tolerance is None else float(tolerance) * k,
                          containment, float(waviness_weight), float(inertia_weight), int(seed), int(volume_samples),
                          int(surface_samples), int(threads), bool(allow_components), float(shear_modulus), float(poisson),
                          0.0 if radius is None else float(radius) * k, bool(no_overlap), progress)
    clumps = [Clump(d) for d in docs]
    return clumps if len(counts) > 1 else clumps[0]


def union_properties(spheres, density=1000.0):
    """The exact mass properties of the union of spheres (k, 4) x, y, z, r (overlaps counted
    once): volume, mass, area, centre_of_mass, inertia (about the centre of mass) and the
    relative_error bound."""
    return _clumpkit._union_properties(_np.asarray(spheres, dtype=float), float(density))


class PileResult:
    """A piling test's read-out: both angles with their standard errors and sides, the surface
    profiles, the charge and its bulk density, the notes. ``data`` holds result.json's keys."""

    def __init__(self, data):
        self.data = data

    def _angle(self, key):
        value = self.data.get(key)
        return float("nan") if value is None else value

    @property
    def internal_angle(self):
        """The drained (internal) angle, degrees (nan: no side gave one)."""
        return self._angle("internal_angle_deg")

    @property
    def internal_angle_se(self):
        return self._angle("internal_angle_se_deg")

    @property
    def external_angle(self):
        """The poured (external) angle, degrees."""
        return self._angle("external_angle_deg")

    @property
    def external_angle_se(self):
        return self._angle("external_angle_se_deg")

    @property
    def upper_profile(self):
        """(k, 2) array x, z (m) of the surface over the plates."""
        return self.data["upper_profile"]

    @property
    def lower_profile(self):
        """(k, 2) array x, z (m) of the surface of the pile below."""
        return self.data["lower_profile"]

    @property
    def equivalent_diameter(self):
        """m: the seed's equivalent-volume diameter, which set the bins."""
        return self.data["readout"]["equivalent_diameter_mm"] * 1e-3

    @property
    def notes(self):
        return self.data.get("notes", [])

    def __repr__(self):
        return (f"PileResult(internal {self.internal_angle:.1f} ± {self.internal_angle_se:.1f}°, "
                f"external {self.external_angle:.1f} ± {self.external_angle_se:.1f}°)")


def _config_toml(config):
    """A piling config given as a dict of its keys ({"seed.shear_modulus": 2.5e6}) as TOML."""
    if not config:
        return ""
    lines = []
    for key, value in config.items():
        if isinstance(value, bool):
            text = "true" if value else "false"
        elif isinstance(value, (int, float)):
            text = repr(float(value)) if isinstance(value, float) else str(value)
        elif isinstance(value, str):
            text = '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
        else:
            raise ValueError(f"config key '{key}': {value!r} is not a number, a string or a boolean")
        lines.append(f"{key} = {text}")
    return "\n".join(lines) + "\n"


def pile(clump, preset="quick", *, scale=None, seed=None, config=None, threads=0, directory=None, frames=True, resume=False,
         progress=None):
    """Runs the piling test of ``clump`` on the native engine, as ``clumpkit pile`` does.

    ``preset``: quick (a fifth of the laboratory's box), study or paper; ``config``: a dict of
    piling config keys that override it; ``scale``: the box's scale. With ``directory`` the
    pile's files are written there as the command writes them (result.json, profile.svg,
    final.vtp, frames, checkpoint; ``resume`` continues from its checkpoint). ``progress(phase,
    time, expected, rms_speed, wall_seconds)`` is called as it runs; raising in it, or Ctrl-C,
    stops the pile. Returns a PileResult.
    """
    if not isinstance(clump, Clump):
        raise TypeError("pile needs a clumpkit.Clump (fit(...), Clump.load(path) or Clump.from_spheres(...))")
    directory = "" if directory is None else _os.fspath(directory)
    return PileResult(_clumpkit._pile(clump._doc, preset, _config_toml(config), scale, seed, int(threads), directory, bool(frames),
                                      bool(resume), progress))


def repose(positions, radii, body_ids, velocities=None, *, preset="study", scale=None, config=None, d_eq=None, check=True):
    """The piling test's read-out of a final state held in arrays (a running Yade's bodies, a
    LIGGGHTS dump read in Python): sphere centres (n, 3) and radii (n,) in metres, the seed each
    sphere belongs to (n,), and optionally velocities (n, 3) or speeds (n,) in m/s (moving seeds
    are left out). The box is the preset's (with ``config`` and ``scale``) that the pile ran in;
    ``check`` refuses a state that is not a pile of that box. ``d_eq`` (m) sets the bins (default:
    from the seeds' union volumes). Returns a PileResult."""
    return PileResult(_clumpkit._repose(_np.asarray(positions, dtype=float), _np.asarray(radii, dtype=float),
                                        _np.asarray(body_ids), None if velocities is None else _np.asarray(velocities, dtype=float),
                                        preset, _config_toml(config), scale, d_eq, bool(check)))


def read_state(path):
    """The spheres of a final state file (a VTK .vtp/.vtu in any data mode, or a LIGGGHTS/LAMMPS
    text dump): a dict of positions (n, 3), radii, body_ids and speeds."""
    positions, radii, bodies, speeds = _clumpkit._read_state(_existing(path))
    return {"positions": positions, "radii": radii, "body_ids": bodies, "speeds": speeds}


def compare(a, b, alpha=0.05, bins=6, names=("a", "b")):
    """Two samples compared as the paper compares its seed meter with the laboratory: Fisher's F
    test of equal variances, Pearson's chi-squared test of normality of each, and Student's (or
    Welch's) t test of equal means. Returns a dict (F, F_crit, p_F, chi2, p_chi2, t, t_crit, p_t,
    verdict, notes, ...) with the table in words under "text"."""
    data, text = _clumpkit._compare([float(x) for x in a], [float(x) for x in b], float(alpha), int(bins), names[0], names[1])
    data["text"] = text
    return data
