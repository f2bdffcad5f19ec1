"""Clumps into a running Yade simulation (run inside Yade: ``yade -n -x script.py``).

The clump goes in as clumpkit's Yade export builds it: each sphere with a copy of the material
whose density places Yade's clump body at the union's centre of mass and along its principal
axes, then the exact mass and principal moments set on the body.
"""

__all__ = ["add_clump"]


def add_clump(O, clump, material=-1, position=(0.0, 0.0, 0.0), name="clump"):
    """Adds ``clump`` (a clumpkit.Clump) to Yade's ``O`` with its body frame at ``position`` (m,
    axes along x, y, z) and ``material`` (a material id or object; -1: the last defined). Returns
    the clump body's id."""
    from yade import Vector3  # only inside Yade

    # One script a clump and name, so that its member materials are made once, not once a call.
    scopes = clump.__dict__.setdefault("_yade_scopes", {})
    key = (name, id(O))
    if key not in scopes:
        code = dict(clump._doc.export_files("yade", name))[name + "_yade.py"]
        scopes[key] = {"O": O, "__name__": "clumpkit_yade_" + name}
        exec(compile(code, name + "_yade.py", "exec"), scopes[key])
    return scopes[key]["add_" + name](Vector3(*position), material)
