"""Contacts from mesh files: the exact point contacts of a moving mesh on fixed ones.

:func:`mesh_contacts` reads each mesh with :func:`~apo_sym.apo3d.mesh_pieces`, the
loader of the spatial scene files (so the same meshes are accepted and the same ones
refused: open, misoriented, inside-out, self-intersecting or degenerate meshes get one
clear error; a non-convex mesh is split exactly into convex pieces,
:func:`~apo_sym.apo3d.convex_decomposition`), in the file's own units, and detects the contacts with
:func:`~apo_sym.solids.detect_contacts` (normals from the fixed bodies into the
moving one, the convention of :func:`~apo_sym.modes.contact_modes`).  That detector,
not :func:`~apo_sym.modes.polyhedron_contacts`, is used because it takes what the
loader returns (convex pieces, several fixed bodies) and names the touching
features; where several face planes separate the bodies at a point (a vertex in a
corner) it gives one contact per plane, where ``polyhedron_contacts`` refuses.

Bodies whose interiors intersect are refused (:func:`~apo_sym.solids.penetrates`,
exact), and so are bodies that touch nowhere: their contact set is empty, and a
request for its modes is almost always a mistake in the files (a gap, a wrong
frame), so it is an error rather than the one free mode of no contacts.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from pathlib import Path

from apo_sym.apo3d.meshes import mesh_pieces
from apo_sym.errors import InputFileError
from apo_sym.solids import Solid, SpatialDetectedContact, detect_contacts, penetrates

__all__ = ["mesh_contacts"]


def mesh_contacts(moving: Path, fixed: Path | Sequence[Path]) -> tuple[SpatialDetectedContact, ...]:
    """The contacts of the mesh *moving* with the fixed mesh (or meshes) *fixed*.

    Parameters
    ----------
    moving
        A closed, outward STL or OBJ mesh (convex or not): the body whose modes are
        wanted.  Contacts are found piece by piece, so a face split between pieces
        gives a contact at each piece's corners.
    fixed
        One such mesh, or several (the environment).  Each solid is named by its
        file's name (the contacts' :class:`~apo_sym.solids.Feature` says which).

    Raises
    ------
    SceneFileError
        A mesh the loader refuses (:func:`~apo_sym.apo3d.mesh_pieces`).
    InputFileError
        The moving body penetrates a fixed one, or touches none of them.

    Examples
    --------
    A unit cube resting on a slab: the four corners of the square, normal up.

    >>> import tempfile, pathlib
    >>> from apo_sym.apo3d import CUBE_OBJ
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (d / "cube.obj").write_text(CUBE_OBJ)
    >>> faces = [line for line in CUBE_OBJ.splitlines() if line.startswith("f")]
    >>> slab = [f"v {x} {y} {z}" for x in (-2, 3) for y in (-2, 3) for z in (-1, 0)]
    >>> _ = (d / "slab.obj").write_text("\\n".join(slab + faces))
    >>> cs = mesh_contacts(d / "cube.obj", d / "slab.obj")
    >>> sorted(tuple(map(int, c.contact.point)) for c in cs)
    [(0, 0, 0), (0, 1, 0), (1, 0, 0), (1, 1, 0)]
    >>> {c.contact.normal == (0, 0, 1) for c in cs}, {c.kind for c in cs}
    ({True}, {'face-face'})
    """
    paths = [Path(fixed)] if isinstance(fixed, (str, Path)) else [Path(p) for p in fixed]
    if not paths:
        raise InputFileError("name at least one fixed mesh")
    body = _solid(Path(moving), "moving")
    env = [_solid(p, f"fixed {k}" if len(paths) > 1 else "fixed") for k, p in enumerate(paths)]
    for p, s in zip(paths, env, strict=True):
        if penetrates(body, s):
            raise InputFileError(
                f"{Path(moving).name} and {p.name} overlap (their interiors meet): "
                "contact modes need bodies that touch without penetrating"
            )
    found = detect_contacts(body, env)
    if not found:
        names = ", ".join(p.name for p in paths)
        raise InputFileError(
            f"{Path(moving).name} does not touch {names}: no contacts, so no contact modes"
        )
    return found


def _solid(path: Path, field: str) -> Solid:
    return Solid(path.name, mesh_pieces(path, Fraction(1), field))
