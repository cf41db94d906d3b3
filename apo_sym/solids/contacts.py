"""Exact contact detection between touching solids (vertex, edge and face contacts).

Two convex pieces that touch without penetrating meet in a convex set lying in a
plane that separates them, and that plane is parallel to a face of one of them or
to an edge of each (the separating-axis theorem).  :func:`detect_contacts` tries
exactly those planes for every pair of pieces of the moving solid ``a`` and the
fixed solid ``b``: a plane ``m · x = c`` with ``a``'s piece in ``m · x ≥ c`` and
``b``'s in ``m · x ≤ c``, both touching it, gives the features on it (a vertex, an
edge or a face of each) and their intersection, a point, a segment or a polygon.

Contacts follow the spatial conventions of :doc:`/spatial` (and :mod:`apo_sym.spatial`):

* the **normal** points from the fixed body ``b`` into the moving body ``a`` (a
  primitive integer vector), so the contacts classify the motions of ``a`` with
  :func:`apo_sym.spatial.classify` as they are;
* vertex–face, face–vertex and edge–edge contacts are one point contact;
  edge–face, face–edge, edge–edge (parallel, overlapping) and face–face contacts
  are the vertices of their contact segment or polygon;
* the ``kind`` names the touching features, the moving body's first
  (``"face-vertex"``: a face of ``a`` on a vertex of ``b``, as in
  :class:`apo_sym.spatial.SpatialScene`).

Planes from faces are tried first.  An edge–edge plane contributes only points
where no face plane separates the pieces (so a vertex resting on a face gives one
contact, not one per edge pair through it); where several face planes separate
the pieces at one point (a vertex in a corner, vertex against vertex), each gives
a contact — the convex, conservative model of the planar detector.  Equal contacts
(same point, same normal) are merged, the first kept.  Penetration is not checked
here (:mod:`apo_sym.solids.penetration`).

With ``tol > 0`` (an exact distance, scene units) vertices within ``tol`` of a
plane count as on it and pieces whose gap along a candidate normal is at most
``tol`` touch; the contact points are then projected (along the coordinate axis
closest to the normal) onto the plane midway between the two pieces' support planes.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from apo_sym.errors import InvalidInputError
from apo_sym.exact import as_rational
from apo_sym.linalg import cross2, cross3, dot, primitive_int
from apo_sym.solids.polyhedra import (
    ConvexPolyhedron,
    Face,
    Solid,
    as_solid,
    common_integer_vertices,
)
from apo_sym.spatial.contact import SpatialContact

__all__ = ["Feature", "SpatialDetectedContact", "detect_contacts"]

Vec = tuple[Fraction, Fraction, Fraction]
P2 = tuple[Fraction, Fraction]


@dataclass(frozen=True, order=True)
class Feature:
    """A feature of a solid: ``kind`` ``"vertex"``, ``"edge"`` or ``"face"`` and its
    ``index`` in the :class:`~apo_sym.solids.polyhedra.ConvexPolyhedron` ``piece`` of the
    solid named ``solid``."""

    solid: str
    piece: int
    kind: str
    index: int


@dataclass(frozen=True)
class SpatialDetectedContact:
    """A point contact and the features that make it.

    Attributes
    ----------
    contact
        The :class:`~apo_sym.spatial.SpatialContact` (normal from the fixed body into
        the moving one).
    moving, fixed
        The lowest-dimensional feature of each body containing the point (a corner
        of a face–face polygon is, e.g., a vertex of one body on a face of the other,
        or two crossing edges).
    moving_touching, fixed_touching
        The features of each body lying in the contact plane (the contact region is
        their intersection).
    """

    contact: SpatialContact
    moving: Feature
    fixed: Feature
    moving_touching: Feature
    fixed_touching: Feature

    @property
    def kind(self) -> str:
        """The touching features, moving body first: ``"vertex-face"``, ``"face-face"``, ..."""
        return f"{self.moving_touching.kind}-{self.fixed_touching.kind}"

    @property
    def key(self) -> tuple[Feature, Feature, Feature, Feature]:
        """Which features touch: the contact's identity, unchanged while a slide keeps it."""
        return (self.moving_touching, self.fixed_touching, self.moving, self.fixed)


# --- exact planar geometry in a contact plane ---------------------------------------------


def _hull2(points: Sequence[P2]) -> list[P2]:
    """The counter-clockwise convex hull (monotone chain), no repeated or collinear points."""
    pts = sorted(set(points))
    if len(pts) <= 2:
        return pts

    def half(seq: Sequence[P2]) -> list[P2]:
        out: list[P2] = []
        for p in seq:
            while len(out) >= 2 and _turn(out[-2], out[-1], p) <= 0:
                out.pop()
            out.append(p)
        return out

    lower, upper = half(pts), half(pts[::-1])
    hull = lower[:-1] + upper[:-1]
    return hull


def _turn(a: P2, b: P2, c: P2) -> Fraction:
    return cross2((b[0] - a[0], b[1] - a[1]), (c[0] - a[0], c[1] - a[1]))


def _inside(p: P2, g: list[P2]) -> bool:
    if len(g) == 1:
        return p == g[0]
    if len(g) == 2:
        return _on_segment(p, g[0], g[1])
    return all(_turn(g[i - 1], g[i], p) >= 0 for i in range(len(g)))


def _on_segment(p: P2, a: P2, b: P2) -> bool:
    if _turn(a, b, p) != 0:
        return False
    return min(a[0], b[0]) <= p[0] <= max(a[0], b[0]) and min(a[1], b[1]) <= p[1] <= max(a[1], b[1])


def _clip(subject: list[P2], a: P2, b: P2) -> list[P2]:
    """The part of a polygon (or segment) left of the directed line ``a → b`` (closed)."""
    out: list[P2] = []
    n = len(subject)
    closed = n > 2
    for i in range(n):
        p = subject[i]
        sp = _turn(a, b, p)
        if sp >= 0:
            out.append(p)
        if not closed and i == n - 1:
            break
        q = subject[(i + 1) % n]
        sq = _turn(a, b, q)
        if (sp > 0 and sq < 0) or (sp < 0 and sq > 0):
            t = sp / (sp - sq)
            out.append((p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])))
    return out


def _intersect(g: list[P2], h: list[P2]) -> list[P2]:
    """The intersection of two convex hulls (points, segments or polygons), as a hull."""
    if len(g) < len(h):
        g, h = h, g
    if len(h) == 1:
        return h if _inside(h[0], g) else []
    if len(g) == 2:  # two segments
        (a, b), (c, d) = g, h
        if _turn(a, b, c) == 0 and _turn(a, b, d) == 0:
            pts = [p for p in (a, b) if _on_segment(p, c, d)] + [
                p for p in (c, d) if _on_segment(p, a, b)
            ]
            return _hull2(pts)
        d1, d2 = _turn(a, b, c), _turn(a, b, d)
        d3, d4 = _turn(c, d, a), _turn(c, d, b)
        if d1 * d2 > 0 or d3 * d4 > 0:
            return []
        t = d1 / (d1 - d2)
        return [(c[0] + t * (d[0] - c[0]), c[1] + t * (d[1] - c[1]))]
    region = list(h)
    for i in range(len(g)):
        if not region:
            return []
        region = _clip(region, g[i - 1], g[i]) if len(region) > 1 else (
            region if _turn(g[i - 1], g[i], region[0]) >= 0 else [])  # fmt: skip
    return _hull2(region)


# --- one pair of convex pieces -----------------------------------------------------------


@dataclass(frozen=True)
class _Plane:
    normal: tuple[int, int, int]
    on_moving: tuple[int, ...]  # vertex indices of the moving piece on the plane
    on_fixed: tuple[int, ...]
    level: Fraction  # the plane is normal · x = level
    from_edges: bool


def _within(value: int, tol2: Fraction | int, norm2: int) -> bool:
    """``|value| ≤ tol · |m|`` for ``tol2 = tol²``, ``norm2 = |m|²`` (exact, no root)."""
    if not tol2:
        return value == 0
    return value * value <= tol2 * norm2


def _plane(m: tuple[int, int, int], vp: list, vq: list, den: int, tol2: Fraction,
           from_edges: bool) -> _Plane | None:  # fmt: skip
    """The contact plane with normal *m* (from q into p), if the pieces touch along it."""
    sp = [m[0] * v[0] + m[1] * v[1] + m[2] * v[2] for v in vp]
    sq = [m[0] * w[0] + m[1] * w[1] + m[2] * w[2] for w in vq]
    lo, hi = min(sp), max(sq)
    t2 = tol2 * den * den if tol2 else 0  # the tolerance in the scaled coordinates
    n2 = m[0] * m[0] + m[1] * m[1] + m[2] * m[2]
    if not _within(lo - hi, t2, n2):
        return None
    on_p = tuple(i for i, s in enumerate(sp) if _within(s - lo, t2, n2))
    on_q = tuple(i for i, s in enumerate(sq) if _within(hi - s, t2, n2))
    return _Plane(m, on_p, on_q, Fraction(lo + hi, 2 * den), from_edges)


def _candidate_planes(p: ConvexPolyhedron, q: ConvexPolyhedron, tol2: Fraction) -> list[_Plane]:
    (vp, vq), den = common_integer_vertices(p, q)
    out = []
    for f in q.faces:
        out.append(_plane(f.normal, vp, vq, den, tol2, False))
    for g in p.faces:
        out.append(_plane((-g.normal[0], -g.normal[1], -g.normal[2]), vp, vq, den, tol2, False))
    t4 = 4 * tol2 * den * den if tol2 else 0
    for a, b in p.edges:
        e = tuple(vp[b][i] - vp[a][i] for i in range(3))
        for c, d in q.edges:
            e2 = tuple(vq[d][i] - vq[c][i] for i in range(3))
            cr = cross3(e, e2)
            if not any(cr):
                continue
            m = primitive_int(cr)
            # both edges on one plane of normal m (a cheap test before the full one)
            gap = dot(m, vp[a]) - dot(m, vq[c])
            if not _within(gap, t4, dot(m, m)):
                continue
            for s in (1, -1):
                plane = _plane((s * m[0], s * m[1], s * m[2]), vp, vq, den, tol2, True)
                if (plane is not None and {a, b} <= set(plane.on_moving)
                        and {c, d} <= set(plane.on_fixed)):  # fmt: skip
                    out.append(plane)
    return [x for x in out if x is not None]


def _touching(piece: ConvexPolyhedron, on: tuple[int, ...], solid: str, index: int) -> Feature:
    ids = set(on)
    if len(ids) == 1:
        return Feature(solid, index, "vertex", on[0])
    if len(ids) == 2 and (min(ids), max(ids)) in piece.edges:
        return Feature(solid, index, "edge", piece.edges.index((min(ids), max(ids))))
    # exactly a face's vertices; within a tolerance, the face holding most of them
    face = max(range(len(piece.faces)), key=lambda k: (len(ids & set(piece.faces[k].vertices)), -k))
    return Feature(solid, index, "face", face)


def _point_feature(piece: ConvexPolyhedron, touching: Feature, on: tuple[int, ...], x: Vec,
                   solid: str, index: int) -> Feature:  # fmt: skip
    """The lowest-dimensional feature of *piece* in its touching feature that holds *x*."""
    for i in on:
        if piece.vertices[i] == x:
            return Feature(solid, index, "vertex", i)
    if touching.kind == "face":
        for k, (i, j) in enumerate(piece.edges):
            if i in on and j in on and _on_segment3(x, piece.vertices[i], piece.vertices[j]):
                return Feature(solid, index, "edge", k)
    return touching


def _on_segment3(x: Vec, a: Vec, b: Vec) -> bool:
    ab, ax = [b[i] - a[i] for i in range(3)], [x[i] - a[i] for i in range(3)]
    return not any(cross3(ab, ax)) and 0 <= dot(ab, ax) <= dot(ab, ab)


def _region(plane: _Plane, p: ConvexPolyhedron, q: ConvexPolyhedron) -> list[Vec]:
    """The corners of the intersection of the touching features, on the plane."""
    m = plane.normal
    k = max(range(3), key=lambda i: abs(m[i]))
    keep = [i for i in range(3) if i != k]

    def flat(v: Vec) -> P2:
        return (v[keep[0]], v[keep[1]])

    region = _intersect(_hull2([flat(p.vertices[i]) for i in plane.on_moving]),
                        _hull2([flat(q.vertices[i]) for i in plane.on_fixed]))  # fmt: skip
    out = []
    for u in region:
        x: list[Fraction] = [Fraction(0)] * 3
        x[keep[0]], x[keep[1]] = u
        x[k] = (plane.level - m[keep[0]] * u[0] - m[keep[1]] * u[1]) / m[k]
        out.append((x[0], x[1], x[2]))
    return out


def _pair_contacts(
    p: ConvexPolyhedron,
    q: ConvexPolyhedron,
    names: tuple[str, str],
    indices: tuple[int, int],
    tol2: Fraction,
) -> list[SpatialDetectedContact]:
    out: list[SpatialDetectedContact] = []
    by_faces: set[Vec] = set()
    for plane in _candidate_planes(p, q, tol2):
        mt = _touching(p, plane.on_moving, names[0], indices[0])
        ft = _touching(q, plane.on_fixed, names[1], indices[1])
        for x in _region(plane, p, q):
            if plane.from_edges and x in by_faces:
                continue
            if not plane.from_edges:
                by_faces.add(x)
            mf = _point_feature(p, mt, plane.on_moving, x, names[0], indices[0])
            ff = _point_feature(q, ft, plane.on_fixed, x, names[1], indices[1])
            out.append(SpatialDetectedContact(SpatialContact(x, plane.normal), mf, ff, mt, ft))
    return out


def _size(s: Solid) -> Fraction:
    """The largest side of the bounding box of *s* (exact)."""
    points = [v for p in s.pieces for v in p.vertices]
    return max(max(v[i] for v in points) - min(v[i] for v in points) for i in range(3))


def _boxes_meet(p: ConvexPolyhedron, q: ConvexPolyhedron, tol: Fraction) -> bool:
    for i in range(3):
        if min(v[i] for v in p.vertices) > max(w[i] for w in q.vertices) + tol:
            return False
        if min(w[i] for w in q.vertices) > max(v[i] for v in p.vertices) + tol:
            return False
    return True


def _same(c: SpatialContact, d: SpatialContact) -> bool:
    return (
        c.point == d.point and not any(cross3(c.normal, d.normal)) and dot(c.normal, d.normal) > 0
    )


def _glued(region: Sequence[Vec], face: Face, solid: Solid, piece: int) -> bool:
    """True when the contact *region* (the hull of its points) on *face* of one piece
    lies on an opposite face of another piece of the same solid: the face is glued there,
    inside the union, and is no boundary that could constrain a motion."""
    opposite = (-face.normal[0], -face.normal[1], -face.normal[2])
    for k, other in enumerate(solid.pieces):
        if k != piece and all(other.contains(x) for x in region):
            if any(g.normal == opposite and dot(g.normal, region[0]) == g.offset
                   for g in other.faces):  # fmt: skip
                return True
    return False


def _without_seams(
    found: list[tuple[int, SpatialDetectedContact]], moving: Solid, fixed: Sequence[Solid]
) -> list[SpatialDetectedContact]:
    """The contacts less those made on a face where two pieces of a union are glued.

    A union's pieces share faces inside it (a slab cut in two, a mesh's cells); a body
    resting across such a seam touches the inner face along a segment, which is no
    constraint of the union (it is covered by the other piece's opposite face).  Each
    group of contacts on one pair of touching features is one convex region: dropped
    when the whole region is covered.  *found* pairs each contact with its fixed solid.
    """
    groups: dict[tuple[int, Feature, Feature], list[Vec]] = {}
    for b, d in found:
        groups.setdefault((b, d.moving_touching, d.fixed_touching), []).append(d.contact.point)
    seams = set()
    for (b, mt, ft), region in groups.items():
        for feature, solid in ((mt, moving), (ft, fixed[b])):
            if feature.kind == "face" and len(solid.pieces) > 1:
                face = solid.pieces[feature.piece].faces[feature.index]
                if _glued(region, face, solid, feature.piece):
                    seams.add((b, mt, ft))
    return [d for b, d in found if (b, d.moving_touching, d.fixed_touching) not in seams]


def detect_contacts(a: Any, b: Any, tol: Any = 0) -> tuple[SpatialDetectedContact, ...]:
    """The contacts of the moving solid *a* with the fixed solid *b* (exact).

    Parameters
    ----------
    a
        The moving body: a :class:`~apo_sym.solids.polyhedra.Solid` or a
        :class:`~apo_sym.solids.polyhedra.ConvexPolyhedron` (named ``"moving"`` then).
    b
        The fixed bodies: a solid, a convex polyhedron (named ``"fixed"``) or a
        sequence of them (``"fixed 0"``, ... for bare polyhedra); each contact's
        :class:`Feature` names its solid.
    tol
        An exact non-negative distance (scene units); 0 (the default) decides exactly.
        A float is taken at its exact binary value.  A *tol* larger than the moving
        solid itself (its bounding box's largest side) is refused: every feature
        would be in contact.

    Returns
    -------
    tuple of SpatialDetectedContact
        In piece-pair order (pieces of *a*, then the fixed solids and their pieces),
        then plane order (faces of the fixed piece, faces of the moving one, edge
        pairs), equal contacts merged.

    Examples
    --------
    A unit cube resting on a table face to face: the four corners of the square.

    >>> from apo_sym.solids.polyhedra import box
    >>> from apo_sym.spatial import classify
    >>> cs = detect_contacts(box((0, 0, 0), (1, 1, 1)), box((-5, -5, -1), (5, 5, 0)))
    >>> len(cs), cs[0].kind, cs[0].contact.normal == (0, 0, 1)
    (4, 'face-face', True)
    >>> classify([c.contact for c in cs]).name   # the cone of three corners on a plane
    'A2'
    """
    sa = as_solid(a, "moving")
    fixed = [as_solid(b, "fixed")] if isinstance(b, (Solid, ConvexPolyhedron)) else None
    if fixed is None:
        try:
            fixed = [as_solid(x, f"fixed {k}") for k, x in enumerate(b)]
        except TypeError:
            raise InvalidInputError(
                "b must be a Solid, a ConvexPolyhedron or a sequence of them"
            ) from None
    if isinstance(tol, bool):
        raise InvalidInputError("tol must be a number")
    if isinstance(tol, numbers.Real) and not isinstance(tol, numbers.Rational):
        if not math.isfinite(tol):  # a float (NumPy's too)
            raise InvalidInputError(f"tol must be a finite number, got {tol!r}")
        t = Fraction(float(tol))  # its exact binary value
    else:  # exact numbers (a Decimal's exponent bounded: 1e-99999998 would never finish)
        t = as_rational(tol, "tol")
    if t < 0:
        raise InvalidInputError(f"tol must be non-negative, got {tol!r}")
    size = _size(sa)
    if t > size:  # every feature pair would touch: no contact information, quadratic work
        raise InvalidInputError(
            f"tol {float(t):.6g} is larger than the moving solid itself ({float(size):.6g} "
            "across): every feature would be in contact; is the unit right?"
        )
    found: list[tuple[int, SpatialDetectedContact]] = []
    for i, p in enumerate(sa.pieces):
        for b, sb in enumerate(fixed):
            for j, q in enumerate(sb.pieces):
                if _boxes_meet(p, q, t):
                    pair = _pair_contacts(p, q, (sa.name, sb.name), (i, j), t * t)
                    found += [(b, d) for d in pair]
    kept = _without_seams(found, sa, fixed)
    unique: list[SpatialDetectedContact] = []
    for d in kept:
        if not any(_same(d.contact, u.contact) for u in unique):
            unique.append(d)
    return tuple(unique)
