"""ndbg: assembly planning with non-directional blocking graphs over real 3D meshes.

Load an assembly, then ask it::

    import ndbg
    a = ndbg.load("urdf/flashlight.urdf")
    plan = a.plan()                      # the same dict as `ndbg plan --json`
    assert a.validate(plan)["failures"] == []

or build one from meshes held in Python (trimesh meshes or numpy arrays)::

    a = ndbg.Assembly.from_meshes({"peg": peg_mesh, "block": (vertices, faces)})

Every answer is a plain dict or list with the fields of the command line's JSON.
Errors are raised as :class:`ndbg.Error` with the command line's message; its
``kind`` attribute names the kind of error.
"""

from ._ndbg import DEFAULT_TOLERANCE, Assembly, Error, from_meshes, load

__all__ = ["Assembly", "Error", "DEFAULT_TOLERANCE", "load", "from_meshes"]
