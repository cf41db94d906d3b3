"""Mesh files (STL, OBJ) as exact convex solids, read with trimesh.

:func:`mesh_pieces` reads a triangle mesh with trimesh
(an optional dependency: ``pip install apo-sym[mesh]``) and refuses, with one
clear :class:`~apo_sym.errors.SceneFileError`, anything it cannot take exactly:

* a file trimesh cannot read, one with no triangles, or one too large
  (:data:`MESH_FILE_LIMIT`, :data:`MESH_FACE_LIMIT`);
* a mesh that is **not closed** (some edge is not shared by exactly two triangles) or
  **not consistently oriented** (two neighbouring triangles run their shared edge the
  same way) — trimesh's ``is_watertight`` and ``is_winding_consistent``;
* a mesh whose triangles face **inwards** (negative exact volume) or enclose nothing;
* a **non-convex** mesh.  Exact convex decomposition of an arbitrary mesh is not
  offered: the decompositions of maintained libraries (V-HACD, CoACD) are
  approximate, so their pieces' union is not the mesh.  Split such a part into
  convex pieces in a CAD tool (or with one of those libraries, accepting their
  approximation) and list one mesh file per piece under ``union``.

Exactness starts here: each float coordinate becomes the shortest decimal that
reads back as the stored number (as a float32 for a binary STL, whose coordinates
are float32), an exact rational, times the scene's length scale.  Convexity is then
decided exactly: a closed, consistently oriented, outward mesh is convex exactly
when its exact volume equals the exact volume of the convex hull of its vertices
(the mesh's region lies in that hull, so equal volumes mean the same solid).

Examples
--------
>>> import tempfile, pathlib
>>> cube = pathlib.Path(tempfile.mkdtemp()) / "cube.obj"
>>> _ = cube.write_text(CUBE_OBJ)
>>> piece = mesh_pieces(cube, Fraction(1), "parts[0].mesh")[0]
>>> len(piece.vertices), len(piece.faces)
(8, 6)
"""

from __future__ import annotations

import math
from fractions import Fraction
from pathlib import Path
from typing import Any

from apo_sym.errors import ApoSymError, SceneFileError
from apo_sym.linalg import cross3, dot
from apo_sym.solids import ConvexPolyhedron

__all__ = ["CUBE_OBJ", "MESH_FACE_LIMIT", "MESH_FILE_LIMIT", "mesh_pieces", "mesh_text_obj"]

#: Most triangles of a mesh file: more is refused, since exact contact detection pairs
#: every edge of a piece with every edge of another (a convex CAD part has far fewer).
MESH_FACE_LIMIT = 1_000
#: Largest mesh file read (bytes); checked before the file is parsed.
MESH_FILE_LIMIT = 16 * 2**20

Vec = tuple[Fraction, Fraction, Fraction]


def mesh_text_obj(
    vertices: list[tuple[object, object, object]], faces: list[tuple[int, ...]]
) -> str:
    """The text of a Wavefront OBJ file with these vertices and (0-based) faces."""
    lines = [f"v {x} {y} {z}" for x, y, z in vertices]
    lines += ["f " + " ".join(str(i + 1) for i in f) for f in faces]
    return "\n".join(lines) + "\n"


#: A unit cube ``[0, 1]³`` as OBJ text, outward-facing triangles (for examples and tests).
CUBE_OBJ = mesh_text_obj(
    [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)],
    [
        (0, 1, 3),
        (0, 3, 2),
        (4, 6, 7),
        (4, 7, 5),
        (0, 4, 5),
        (0, 5, 1),
        (2, 3, 7),
        (2, 7, 6),
        (0, 2, 6),
        (0, 6, 4),
        (1, 5, 7),
        (1, 7, 3),
    ],
)


def _shortest(value: float, single: bool) -> Fraction:
    """The shortest decimal reading back as *value* (as a float32 where *single*)."""
    if single:
        import numpy as np

        f32 = np.float32(value)
        if float(f32) == value:
            return Fraction(np.format_float_positional(f32, unique=True, trim="0"))
    return Fraction(repr(float(value)))


def _load(path: Path, field: str) -> Any:
    try:
        import trimesh
    except ImportError:
        raise SceneFileError(
            f"{field}: reading mesh files needs trimesh (pip install 'apo-sym[mesh]')"
        ) from None
    if not path.is_file():
        raise SceneFileError(f"{field}: no mesh file {str(path)!r}")
    if path.stat().st_size > MESH_FILE_LIMIT:
        raise SceneFileError(
            f"{field}: {path.name}: larger than MESH_FILE_LIMIT = {MESH_FILE_LIMIT} bytes"
        )
    kind = path.suffix.lower().lstrip(".")
    if kind not in ("stl", "obj"):
        raise SceneFileError(f"{field}: {path.name}: a mesh file must be .stl or .obj")
    try:
        mesh = trimesh.load(str(path), file_type=kind, force="mesh", process=True)
    except Exception as exc:  # trimesh raises many kinds on a malformed file
        raise SceneFileError(
            f"{field}: {path.name}: not a readable {kind.upper()} mesh ({type(exc).__name__})"
        ) from None
    if not hasattr(mesh, "faces") or len(mesh.faces) == 0:
        raise SceneFileError(f"{field}: {path.name}: the file has no triangles")
    return mesh


def _volume6(vertices: list[Vec], triangles: list[tuple[int, ...]]) -> Fraction:
    """Six times the exact signed volume enclosed by oriented triangles."""
    return sum(
        (dot(vertices[a], cross3(vertices[b], vertices[c])) for a, b, c in triangles), Fraction(0)
    )


def _hull_volume6(hull: ConvexPolyhedron) -> Fraction:
    total = Fraction(0)
    for f in hull.faces:
        ids = f.vertices
        for k in range(1, len(ids) - 1):
            a, b, c = (hull.vertices[i] for i in (ids[0], ids[k], ids[k + 1]))
            total += dot(a, cross3(b, c))
    return total


def mesh_pieces(path: Path, scale: Fraction, field: str) -> tuple[ConvexPolyhedron, ...]:
    """The convex piece of the mesh file *path*, coordinates times *scale* (exact).

    Raises
    ------
    SceneFileError
        The file is unreadable, not closed, not consistently oriented, inside out,
        empty, too large or not convex (module text); the message names *field*.
    """
    mesh = _load(path, field)
    name = path.name
    if len(mesh.faces) > MESH_FACE_LIMIT:
        raise SceneFileError(
            f"{field}: {name}: more than MESH_FACE_LIMIT = {MESH_FACE_LIMIT} triangles"
        )
    if not mesh.is_watertight:
        raise SceneFileError(
            f"{field}: {name}: the mesh is not closed (an edge is not shared "
            "by exactly two triangles): repair it (e.g. fill its holes)"
        )
    if not mesh.is_winding_consistent:
        raise SceneFileError(
            f"{field}: {name}: the mesh is not consistently oriented "
            "(neighbouring triangles disagree): fix its normals"
        )
    with path.open("rb") as fh:  # an ASCII STL starts "solid"; a binary one stores float32
        single = path.suffix.lower() == ".stl" and fh.read(5).lower() != b"solid"
    verts: list[Vec] = []
    for row in mesh.vertices.tolist():
        if not all(math.isfinite(v) for v in row):
            raise SceneFileError(f"{field}: {name}: a vertex coordinate is not finite")
        x, y, z = (_shortest(v, single) * scale for v in row)
        verts.append((x, y, z))
    tris = [tuple(int(i) for i in f) for f in mesh.faces.tolist()]
    volume = _volume6(verts, tris)
    if volume <= 0:
        raise SceneFileError(
            f"{field}: {name}: the triangles face inwards or enclose "
            "nothing (exact volume ≤ 0): flip the mesh's normals"
        )
    try:
        hull = ConvexPolyhedron(verts)
    except ApoSymError as exc:
        raise SceneFileError(f"{field}: {name}: {exc}") from None
    if _hull_volume6(hull) != volume:
        raise SceneFileError(
            f"{field}: {name}: the mesh is not convex; give it as a union of convex pieces "
            "(one mesh file per piece under `union`, e.g. split in a CAD tool or by V-HACD or "
            "CoACD)"
        )
    return (hull,)
