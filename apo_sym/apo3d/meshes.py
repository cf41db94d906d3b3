"""Mesh files (STL, OBJ) as exact solids: convex pieces whose union is the mesh.

:func:`mesh_pieces` reads a triangle mesh with trimesh
(an optional dependency: ``pip install apo-sym[mesh]``) and refuses, with one
clear :class:`~apo_sym.errors.SceneFileError`, anything it cannot take exactly:

* a damaged file, named by the line, vertex or face at fault
  (:func:`~apo_sym.apo3d.check_obj`, :func:`~apo_sym.apo3d.check_stl`), a path that is
  no regular file, a file trimesh cannot read, one with no triangles, or one too
  large (:data:`MESH_FILE_LIMIT`, :data:`MESH_FACE_LIMIT`);
* a **degenerate** triangle (a repeated vertex, or zero exact area);
* a mesh that is **not closed** (some edge is not shared by exactly two triangles) or
  **not consistently oriented** (two neighbouring triangles run their shared edge the
  same way) — trimesh's ``is_watertight`` and ``is_winding_consistent``;
* a mesh that **intersects itself**: two triangles meeting anywhere but in the
  vertices and edge they share (exact separating-axis tests; the candidate pairs
  found by a float broad phase with a sound margin — boxes, then planes — for
  triangles sharing no vertex, and by a sweep of the corners' directions at each
  vertex for those sharing one, so a fan is not tried pair by pair);
* a mesh whose triangles face **inwards** (negative exact volume) or enclose nothing.

A convex mesh is one piece, its exact hull.  A non-convex one is split exactly into
convex pieces by :func:`~apo_sym.apo3d.convex_decomposition` (a binary space
partition by its face planes, then merging; refused beyond
:data:`~apo_sym.apo3d.MESH_PIECE_LIMIT` cells), so contact detection on the pieces is
as exact as on a primitive.

Vertices are merged only when exactly equal (trimesh's merging within a tolerance
would collapse a small mesh). Exactness starts here: each float coordinate becomes
the shortest decimal that reads back as the stored number (as a float32 for a binary
STL, whose coordinates are float32), an exact rational, times the scene's length
scale. Convexity is then decided exactly: a closed, consistently oriented, outward
mesh is convex exactly when its exact volume equals the exact volume of the convex
hull of its vertices (the mesh's region lies in that hull, so equal volumes mean the
same solid). The pieces' exact volumes are checked to sum to the mesh's (divergence
theorem).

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

import itertools
import math
from collections.abc import Iterator
from fractions import Fraction
from pathlib import Path
from typing import Any

from apo_sym.apo3d.mesh_decomposition import convex_decomposition, volume6
from apo_sym.apo3d.mesh_files import check_obj, check_stl, stl_is_binary
from apo_sym.errors import ApoSymError, SceneFileError, VerificationError
from apo_sym.linalg import cross3, dot
from apo_sym.solids import ConvexPolyhedron

__all__ = ["CUBE_OBJ", "MESH_FACE_LIMIT", "MESH_FILE_LIMIT", "mesh_pieces", "mesh_text_obj"]

#: Most triangles of a mesh file: more is refused, since exact contact detection pairs
#: every edge of a piece with every edge of another (a convex CAD part has far fewer).
MESH_FACE_LIMIT = 1_000
#: Largest mesh file read (bytes); checked before the file is parsed.
MESH_FILE_LIMIT = 16 * 2**20

Vec = tuple[Any, Any, Any]  # exact: ints or Fractions

#: Below this lower bound on the ∞-norm of a corner's unit directions (a corner of a
#: triangle near a half-plane) the self-intersection check's broad phase takes every
#: direction (unit: none, a ratio of at most 1).
_CORNER_FLOOR = 1e-3
#: Margin of the self-intersection check's float broad phase for triangles sharing no
#: vertex, on coordinates scaled into [-1, 1] (unit: none): their float error is below
#: 1e-13, so no pair that may meet is dropped.
_APART_EPS = 1e-12
#: Margin added to the float boxes of corner directions (unit: none, directions have
#: ∞-norm 1): float error is below 1e-12 here, so no overlapping pair is missed.
_CORNER_EPS = 1e-6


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


def _load(path: Path, field: str) -> tuple[Any, bool]:
    """The mesh in *path*, its vertices merged exactly, and whether it stores float32."""
    try:
        import trimesh
    except ImportError:
        raise SceneFileError(
            f"{field}: reading mesh files needs trimesh (pip install 'apo-sym[mesh]')"
        ) from None
    if not path.exists():
        raise SceneFileError(f"{field}: no mesh file {str(path)!r}")
    if not path.is_file():  # a directory, /dev/zero, a pipe: nothing to read a size from
        raise SceneFileError(f"{field}: {str(path)!r} is not a regular file")
    if path.stat().st_size > MESH_FILE_LIMIT:
        raise SceneFileError(
            f"{field}: {path.name}: larger than MESH_FILE_LIMIT = {MESH_FILE_LIMIT} bytes"
        )
    kind = path.suffix.lower().lstrip(".")
    if kind not in ("stl", "obj"):
        raise SceneFileError(f"{field}: {path.name}: a mesh file must be .stl or .obj")
    data = path.read_bytes()
    problem = check_obj(data) if kind == "obj" else check_stl(data)
    if problem is not None:
        raise SceneFileError(f"{field}: {path.name}: {problem}")
    try:  # unprocessed: trimesh's merging within a tolerance would move vertices
        mesh = trimesh.load(str(path), file_type=kind, force="mesh", process=False)
    except Exception as exc:  # trimesh raises many kinds on a malformed file
        raise SceneFileError(
            f"{field}: {path.name}: not a readable {kind.upper()} mesh ({type(exc).__name__})"
        ) from None
    if not hasattr(mesh, "faces") or len(mesh.faces) == 0:
        raise SceneFileError(f"{field}: {path.name}: the file has no triangles")
    return _merged(mesh, f"{field}: {path.name}"), kind == "stl" and stl_is_binary(data)


def _merged(mesh: Any, where: str) -> Any:
    """*mesh* with its exactly equal vertices merged (an STL repeats them per triangle)."""
    import numpy as np
    import trimesh

    verts, faces = np.asarray(mesh.vertices, dtype=float), np.asarray(mesh.faces)
    finite = np.isfinite(verts).all(axis=1)
    bad = np.flatnonzero(~finite[faces].all(axis=1))
    if bad.size:
        raise SceneFileError(f"{where}: triangle {bad[0]} has a coordinate that is not finite")
    # + 0.0 makes -0.0 equal to 0.0 (np.unique compares rows bytewise)
    uniq, inverse = np.unique(verts + 0.0, axis=0, return_inverse=True)
    faces = inverse.reshape(-1)[faces]
    return trimesh.Trimesh(vertices=uniq, faces=faces, process=False)


def _volume6(vertices: list[Vec], triangles: list[tuple[int, ...]]) -> Fraction:
    """Six times the exact signed volume enclosed by oriented triangles."""
    return sum(
        (dot(vertices[a], cross3(vertices[b], vertices[c])) for a, b, c in triangles), Fraction(0)
    )


def _cone_has(e1: Vec, e2: Vec, w: Vec) -> bool:
    """Whether *w* (in the plane of *e1*, *e2*) lies in the closed cone they span."""
    n = cross3(e1, e2)
    return dot(cross3(w, e2), n) >= 0 and dot(cross3(e1, w), n) >= 0


def _sub(a: Vec, b: Vec) -> Vec:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _dot3(a: Vec, b: Vec) -> Any:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]  # inline: the sweep's inner loop


def _triangles_meet(p: list[Vec], q: list[Vec]) -> bool:
    """Whether two closed triangles meet (exact separating-axis test).

    Disjoint convex sets have a separating plane normal to a facet of their Minkowski
    difference: a triangle's normal, an edge-by-edge cross product, or (coplanar
    triangles) an edge's normal within the plane."""
    e = [_sub(p[k - 1], p[k]) for k in range(3)]
    f = [_sub(q[k - 1], q[k]) for k in range(3)]
    n, m = cross3(e[0], e[1]), cross3(f[0], f[1])
    axes = itertools.chain(
        (n, m),
        (cross3(a, b) for a in e for b in f),
        (cross3(n, a) for a in e),
        (cross3(m, b) for b in f),
    )
    for ax in axes:  # lazily: most pairs are separated by the first axes
        sp, sq = [_dot3(ax, v) for v in p], [_dot3(ax, v) for v in q]
        if max(sp) < min(sq) or max(sq) < min(sp):
            return False
    return True


def _one_side(normal: Vec, vectors: list[Vec]) -> bool:
    """Whether the *vectors* all point strictly to one side of the plane of *normal*."""
    sides = [_dot3(normal, w) for w in vectors]
    return all(x > 0 for x in sides) or all(x < 0 for x in sides)


def _improper(verts: list[Vec], t: tuple[int, ...], u: tuple[int, ...]) -> bool:
    """Whether triangles *t* and *u* meet beyond the vertices and edge they share."""
    shared = set(t) & set(u)
    if not shared:
        return _triangles_meet([verts[i] for i in t], [verts[i] for i in u])
    if len(shared) == 3:
        return True
    if len(shared) == 2:  # meet beyond the edge only if coplanar and folded onto each other
        a, b = sorted(shared)
        c, d = (next(i for i in x if i not in shared) for x in (t, u))
        n = cross3(_sub(verts[b], verts[a]), _sub(verts[c], verts[a]))
        m = cross3(_sub(verts[b], verts[a]), _sub(verts[d], verts[a]))
        return cross3(n, m) == (0, 0, 0) and dot(n, m) > 0
    (v,) = shared
    e = [_sub(verts[i], verts[v]) for i in t if i != v]
    f = [_sub(verts[i], verts[v]) for i in u if i != v]
    n, m = cross3(*e), cross3(*f)
    if _one_side(n, f) or _one_side(m, e):
        return False  # one triangle meets the other's plane only at v
    line = cross3(n, m)
    if line == (0, 0, 0):  # one plane: do the two corners at v overlap?
        return any(_cone_has(e[0], e[1], w) for w in f) or any(_cone_has(f[0], f[1], w) for w in e)
    # else both meet the planes' common line in segments from v: do they run the same way?
    back = (-line[0], -line[1], -line[2])
    return any(_cone_has(e[0], e[1], w) and _cone_has(f[0], f[1], w) for w in (line, back))


def _overlapping(boxes: list[tuple[list[Any], list[Any]]]) -> Iterator[tuple[int, int]]:
    """The pairs of boxes that overlap (closed): a sweep along x."""
    active: list[int] = []
    for t in sorted(range(len(boxes)), key=lambda i: boxes[i][0][0]):
        lo, hi = boxes[t]
        active = [u for u in active if boxes[u][1][0] >= lo[0]]
        for u in active:
            ulo, uhi = boxes[u]
            if ulo[1] <= hi[1] and lo[1] <= uhi[1] and ulo[2] <= hi[2] and lo[2] <= uhi[2]:
                yield u, t
        active.append(t)


def _direction_box(e1: Vec, e2: Vec) -> tuple[list[float], list[float]]:
    """A box holding ``w / ‖w‖∞`` for every *w* in the corner spanned by *e1*, *e2*.

    A broad phase only, so floats with a wide margin will do: each *w* is a positive
    multiple of a point *p* of the segment from ``e1 / ‖e1‖∞`` to ``e2 / ‖e2‖∞`` (an
    int quotient rounds correctly, however large), and ``‖p‖∞ ≥ c · p / ‖c‖₁`` for
    ``c`` their sum, so dividing the segment's box by that bound covers the corner."""
    a = [x / max(map(abs, e1)) for x in e1]
    b = [x / max(map(abs, e2)) for x in e2]
    c = [x + y for x, y in zip(a, b, strict=True)]
    low = min(
        sum(x * y for x, y in zip(c, a, strict=True)), sum(x * y for x, y in zip(c, b, strict=True))
    )
    m = low / (sum(map(abs, c)) or 1)
    if m < _CORNER_FLOOR:  # a corner near a half-plane: any direction
        return [-2.0] * 3, [2.0] * 3
    lo = [min(x, y, x / m, y / m) - _CORNER_EPS for x, y in zip(a, b, strict=True)]
    hi = [max(x, y, x / m, y / m) + _CORNER_EPS for x, y in zip(a, b, strict=True)]
    return lo, hi


def _apart_candidates(verts: list[Vec], tris: list[tuple[int, ...]]) -> set[tuple[int, int]]:
    """The pairs of triangles sharing no vertex that may meet: boxes overlap and neither
    has the other strictly to one side of its plane.

    A broad phase in floats on all pairs at once (at most :data:`MESH_FACE_LIMIT`
    squared), sound by a margin: coordinates are divided by the largest magnitude (an
    exact positive scaling, each quotient correctly rounded, so within 2⁻⁵³ of the
    true one in [-1, 1]), where the plane values' float error is below 1e-13."""
    import numpy as np

    top = max(abs(c) for v in verts for c in v) or 1
    pts = np.array([[float(c / top) for c in v] for v in verts])[np.array(tris)]  # (n, 3, 3)
    lo, hi = pts.min(axis=1) - _APART_EPS, pts.max(axis=1) + _APART_EPS
    overlap = (lo[:, None] <= hi[None]).all(-1) & (lo[None] <= hi[:, None]).all(-1)
    t, u = np.nonzero(np.triu(overlap, 1))
    faces = np.array(tris)
    apart = ~(faces[t][:, :, None] == faces[u][:, None, :]).any(axis=(1, 2))
    t, u = t[apart], u[apart]
    normal = np.cross(pts[:, 1] - pts[:, 0], pts[:, 2] - pts[:, 0])
    offset = np.einsum("ij,ij->i", normal, pts[:, 0])
    for first in (True, False):  # u's vertices against t's plane, then t's against u's
        a, b = (t, u) if first else (u, t)
        side = np.einsum("pkj,pj->pk", pts[b], normal[a]) - offset[a][:, None]
        keep = ~((side > _APART_EPS).all(axis=1) | (side < -_APART_EPS).all(axis=1))
        t, u = t[keep], u[keep]
    return {(int(x), int(y)) for x, y in zip(t, u, strict=True)}


def _self_intersection(verts: list[Vec], tris: list[tuple[int, ...]]) -> tuple[int, int] | None:
    """Two triangles meeting beyond their shared features (exact tests, pairs found by
    sweeps: of triangles' boxes for pairs sharing no vertex, of the directions of the
    corners at each vertex for pairs sharing one — a fan's triangles all share its
    centre, so their boxes all overlap, but their corners' directions do not)."""
    sets = [frozenset(t) for t in tris]
    candidates = _apart_candidates(verts, tris)
    stars: dict[int, list[int]] = {}
    edges: dict[frozenset[int], list[int]] = {}
    for t, tri in enumerate(tris):
        for k in range(3):
            stars.setdefault(tri[k], []).append(t)
            edges.setdefault(frozenset((tri[k], tri[k - 1])), []).append(t)
    for ts in edges.values():
        candidates.update((a, b) for a, b in itertools.combinations(sorted(ts), 2))
    for v, ts in stars.items():
        corners = [[_sub(verts[i], verts[v]) for i in tris[t] if i != v] for t in ts]
        boxes = [_direction_box(*c) for c in corners]
        for a, b in _overlapping(boxes):
            t, u = sorted((ts[a], ts[b]))
            if len(sets[t] & sets[u]) != 2:  # pairs on an edge are taken above
                candidates.add((t, u))
    for t, u in sorted(candidates):
        if _improper(verts, tris[t], tris[u]):
            return t, u
    return None


def _check_surface(verts: list[Vec], tris: list[tuple[int, ...]]) -> str | None:
    """What is wrong with the exact surface (degenerate or crossing triangles), if anything."""
    for k, (a, b, c) in enumerate(tris):
        if cross3(_sub(verts[b], verts[a]), _sub(verts[c], verts[a])) == (0, 0, 0):
            return f"triangle {k} is degenerate (zero area): remove it"
    crossing = _self_intersection(verts, tris)
    if crossing is not None:
        return "the mesh intersects itself (triangles {} and {} meet): repair it".format(*crossing)
    return None


def mesh_pieces(path: Path, scale: Fraction, field: str) -> tuple[ConvexPolyhedron, ...]:
    """The convex pieces of the mesh file *path*, coordinates times *scale* (exact).

    One piece, the exact hull, for a convex mesh; else the pieces of
    :func:`~apo_sym.apo3d.convex_decomposition`, whose union is exactly the mesh's
    solid (their volumes are checked to sum to its exact volume).

    Raises
    ------
    SceneFileError
        The file is unreadable, not closed, not consistently oriented, inside out,
        empty, too large, self-intersecting or has a degenerate triangle, or needs
        more than :data:`~apo_sym.apo3d.MESH_PIECE_LIMIT` cells (module text); the
        message names *field*.
    """
    mesh, single = _load(path, field)
    name = path.name
    if len(mesh.faces) > MESH_FACE_LIMIT:
        raise SceneFileError(
            f"{field}: {name}: more than MESH_FACE_LIMIT = {MESH_FACE_LIMIT} triangles"
        )
    tris = [tuple(int(i) for i in f) for f in mesh.faces.tolist()]
    bad = next((k for k, t in enumerate(tris) if len(set(t)) < 3), None)
    if bad is not None:
        raise SceneFileError(
            f"{field}: {name}: triangle {bad} is degenerate (a repeated vertex): remove it"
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
    verts = _exact_vertices(mesh, single, scale)
    # the work is done on integers over one common denominator (far faster than
    # Fractions; a uniform scaling changes no sign), the pieces scaled back at the end
    den = math.lcm(*(c.denominator for v in verts for c in v))
    ints = [(int(x * den), int(y * den), int(z * den)) for x, y, z in verts]
    problem = _check_surface(ints, tris)
    if problem is not None:
        raise SceneFileError(f"{field}: {name}: {problem}")
    volume = _volume6(ints, tris)
    if volume <= 0:
        raise SceneFileError(
            f"{field}: {name}: the triangles face inwards or enclose "
            "nothing (exact volume ≤ 0): flip the mesh's normals"
        )
    exact = _volume6(verts, tris)
    try:
        hull = ConvexPolyhedron(verts)
        if volume6(hull) == exact:
            return (hull,)
        pieces = convex_decomposition(ints, tris)
    except ApoSymError as exc:
        raise SceneFileError(f"{field}: {name}: {exc}") from None
    pieces = tuple(
        ConvexPolyhedron([tuple(Fraction(c) / den for c in v) for v in p.vertices]) for p in pieces
    )
    if sum((volume6(p) for p in pieces), Fraction(0)) != exact:
        raise VerificationError(f"{name}: the convex pieces' volumes do not sum to the mesh's")
    return pieces


def _exact_vertices(mesh: Any, single: bool, scale: Fraction) -> list[Vec]:
    """The mesh's (finite) vertices as exact rationals (module text), times *scale*."""
    out: list[Vec] = []
    for x, y, z in mesh.vertices.tolist():
        out.append(
            (
                _shortest(x, single) * scale,
                _shortest(y, single) * scale,
                _shortest(z, single) * scale,
            )
        )
    return out
