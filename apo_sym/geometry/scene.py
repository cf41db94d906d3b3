"""Polygonal parts with poses, and vertex-on-edge contact detection.

A :class:`Part` is a simple polygon given in its own frame plus a :class:`Pose`
``(x, y, θ)``; a :class:`Scene` is one manipulated object among fixed
environment parts.  Geometry that shapely needs (areas, overlaps) goes through
shapely; incidence, which decides contacts, is done here.

Two paths, never mixed silently:

* **Exact.**  Vertices, pose and rotation given as int/Fraction/sympy rationals
  (a rotation by its exact ``cos, sin`` pair, see
  :meth:`~apo_sym.geometry.poses.Pose.from_cos_sin`).  World
  coordinates are Fractions, incidence tests are exact, and
  :func:`detect_contacts` returns exact :class:`~apo_sym.Contact` objects that
  :func:`apo_sym.classify` accepts.
* **Float.**  Any float anywhere makes the part inexact; incidence is decided with
  the named tolerances :data:`CONTACT_DISTANCE_TOLERANCE` and :data:`NORMAL_ANGLE_TOLERANCE`
  and the contacts are float (unit normals).

Contact rules (normals point from the environment into the object):

* an object vertex on an environment edge gives the edge's outward normal;
* an environment vertex on an object edge gives the object edge's inward normal;
* edge-on-edge (collinear overlapping edges) needs no special case: the ends of
  the shared segment are vertices lying on the other body's edge, so it becomes
  two vertex-on-line contacts there;
* a vertex on an edge counts only if the vertex's two adjacent edges lie in the
  closed half-plane on its own side of the edge's line (the line locally
  separates the bodies).  This decides **vertex-on-vertex** touching: each edge
  at the common point whose line separates the bodies there contributes one
  contact, and equal contacts (same point, same normal direction) are merged.  A
  corner resting flush at the end of a table gives one contact (the table's top
  edge), a vertex in a concave corner two, corner against corner one per
  separating edge line — a convex (conservative) model of a contact whose true
  free set is not convex.
"""

from __future__ import annotations

import functools
import itertools
import math
from collections.abc import Iterable, Mapping, Sequence, Set
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import shapely
from shapely.geometry import Polygon

from apo_sym.core.contact import Contact
from apo_sym.errors import InvalidGeometryError
from apo_sym.geometry.poses import Pose, _number, _uniform
from apo_sym.linalg import cross2, dot, primitive

__all__ = [
    "AREA_TOLERANCE",
    "CONTACT_DISTANCE_TOLERANCE",
    "NORMAL_ANGLE_TOLERANCE",
    "VERTEX_LIMIT",
    "DetectedContact",
    "Part",
    "Pose",
    "Scene",
    "detect_contacts",
    "validated_polygon",
]

Number = Fraction | float
Point = tuple[Number, Number]

#: Float path: a vertex within this distance of an edge touches it (scene units).
CONTACT_DISTANCE_TOLERANCE = 1e-9
#: Float path: normals whose directions differ by less than this (radians) are equal,
#: and a neighbour this far (as a sine) behind a contact line still counts as "on its side".
NORMAL_ANGLE_TOLERANCE = 1e-9
#: Float path: a polygon whose ``|area|`` is at most this is degenerate (scene units²).
AREA_TOLERANCE = 1e-12
#: Most vertices of one part (an endless iterable of vertices stops here).
VERTEX_LIMIT = 100_000


def _pair(value: Any, what: str) -> tuple[Any, Any]:
    if isinstance(value, (str, bytes, Set, Mapping)) or not isinstance(value, Iterable):
        raise InvalidGeometryError(f"{what} must be an ordered pair (x, y), got {value!r}"[:200])
    items = tuple(itertools.islice(value, 3))
    if len(items) != 2:
        got = "more than 2" if len(items) == 3 else len(items)
        raise InvalidGeometryError(f"{what} must have 2 coordinates, got {got}")
    return items


def _sub(a: Sequence, b: Sequence) -> Point:
    return (a[0] - b[0], a[1] - b[1])


@dataclass(frozen=True)
class Part:
    """A simple polygon (vertices in its own frame) placed by a :class:`Pose`.

    Vertices are stored counter-clockwise (clockwise input is reversed, keeping the
    first vertex first).  Rejected with
    :class:`~apo_sym.InvalidGeometryError`: fewer than 3 vertices, repeated
    vertices, zero area, three consecutive collinear vertices, self-intersection.

    Examples
    --------
    >>> p = Part("block", [(0, 0), (0, 1), (2, 1), (2, 0)])  # clockwise input
    >>> p.vertices[1], p.exact, p.shape.area
    ((Fraction(2, 1), Fraction(0, 1)), True, 2.0)
    >>> Part("bad", [(0, 0), (1, 1), (2, 2)])
    Traceback (most recent call last):
    ...
    apo_sym.errors.InvalidGeometryError: part 'bad' has zero area: its vertices are collinear
    """

    name: str
    vertices: tuple[Point, ...]
    pose: Pose = field(default_factory=Pose)

    def __post_init__(self) -> None:
        if not isinstance(self.pose, Pose):
            raise InvalidGeometryError(f"part {self.name!r}: pose must be a Pose")
        object.__setattr__(self, "vertices", validated_polygon(self.name, self.vertices))

    @property
    def exact(self) -> bool:
        """True when the world coordinates are exact."""
        return self.pose.is_exact and isinstance(self.vertices[0][0], Fraction)

    @functools.cached_property
    def world(self) -> tuple[Point, ...]:
        """Vertices in world coordinates, counter-clockwise."""
        pts = [self.pose.apply(v) for v in self.vertices]
        if self.exact:
            return tuple(pts)
        return tuple((float(x), float(y)) for x, y in pts)

    @property
    def shape(self) -> Polygon:
        """The shapely polygon of the world vertices (floats)."""
        return Polygon([(float(x), float(y)) for x, y in self.world])

    def placed(self, pose: Pose) -> Part:
        """The same polygon at another pose (the vertices are not validated again)."""
        if not isinstance(pose, Pose):
            raise InvalidGeometryError(f"part {self.name!r}: pose must be a Pose")
        part = object.__new__(Part)
        for name, value in (("name", self.name), ("vertices", self.vertices), ("pose", pose)):
            object.__setattr__(part, name, value)
        return part


def validated_polygon(name: str, vertices: Any) -> tuple[Point, ...]:
    """The vertices of a simple polygon, counter-clockwise, first vertex kept first.

    The one polygon check of the package (parts, fixtures and scene files use it).
    Exact input stays exact (Fractions) and is checked exactly; any float makes
    every coordinate float, checked with :data:`CONTACT_DISTANCE_TOLERANCE` and
    :data:`AREA_TOLERANCE`.

    Raises
    ------
    InvalidGeometryError
        Fewer than 3 vertices, a non-number, repeated vertices, zero area, three
        consecutive collinear vertices, or a self-intersection; the message starts
        with ``part '<name>'``.

    Examples
    --------
    >>> validated_polygon("tile", [(0, 0), (0, 1), (1, 0)])[1]
    (Fraction(1, 1), Fraction(0, 1))
    """
    if isinstance(vertices, (str, bytes, Set, Mapping)) or not isinstance(vertices, Iterable):
        raise InvalidGeometryError(f"part {name!r}: vertices must be a sequence of (x, y)")
    vertices = list(itertools.islice(vertices, VERTEX_LIMIT + 1))
    if len(vertices) > VERTEX_LIMIT:
        raise InvalidGeometryError(
            f"part {name!r}: more than VERTEX_LIMIT = {VERTEX_LIMIT} vertices"
        )
    raw = [_pair(v, f"part {name!r} vertex {i}") for i, v in enumerate(vertices)]
    if len(raw) < 3:
        raise InvalidGeometryError(f"part {name!r} needs at least 3 vertices, got {len(raw)}")
    flat = _uniform([_number(c, f"part {name!r} coordinate") for v in raw for c in v])
    pts = [(flat[2 * i], flat[2 * i + 1]) for i in range(len(raw))]
    exact = isinstance(flat[0], Fraction)
    _check_distinct(name, pts, exact)
    area2 = sum(cross2(pts[i], pts[(i + 1) % len(pts)]) for i in range(len(pts)))
    if (area2 == 0) if exact else (abs(area2) <= 2 * AREA_TOLERANCE):
        if len(pts) > 3:
            _check_crossings(name, pts, exact)  # a bow-tie: say so, not "zero area"
        raise InvalidGeometryError(f"part {name!r} has zero area: its vertices are collinear")
    if area2 < 0:  # keep the first vertex, reverse the order
        pts = [pts[0], *pts[:0:-1]]
    _check_simple(name, pts, exact)
    return tuple(pts)


def _check_distinct(name: str, pts: list[Point], exact: bool) -> None:
    for i, a in enumerate(pts):
        for j in range(i + 1, len(pts)):
            b = pts[j]
            same = a == b if exact else math.dist(a, b) <= CONTACT_DISTANCE_TOLERANCE
            if same:
                raise InvalidGeometryError(
                    f"part {name!r} repeats vertex {i} at vertex {j} ({a}); "
                    "vertices must be distinct"
                )


def _check_simple(name: str, pts: list[Point], exact: bool) -> None:
    n = len(pts)
    for i in range(n):
        a, b, c = pts[i - 1], pts[i], pts[(i + 1) % n]
        turn = cross2(_sub(b, a), _sub(c, b))
        if (turn == 0) if exact else abs(turn) <= AREA_TOLERANCE:
            raise InvalidGeometryError(
                f"part {name!r}: vertices {(i - 1) % n}, {i}, {(i + 1) % n} are collinear; "
                "drop the middle one"
            )
    _check_crossings(name, pts, exact)


def _check_crossings(name: str, pts: list[Point], exact: bool) -> None:
    n = len(pts)
    if exact:
        for i in range(n):
            for j in range(i + 1, n):
                if j == i + 1 or (i == 0 and j == n - 1):
                    continue
                if _segments_meet(pts[i], pts[(i + 1) % n], pts[j], pts[(j + 1) % n]):
                    raise InvalidGeometryError(
                        f"part {name!r} is self-intersecting: edges {i} and {j} meet"
                    )
    elif not shapely.is_valid(Polygon(pts)):
        reason = shapely.is_valid_reason(Polygon(pts))
        raise InvalidGeometryError(f"part {name!r} is self-intersecting ({reason})")


def _sign(v: Number) -> int:
    return (v > 0) - (v < 0)


def _on_segment(p: Point, a: Point, b: Point) -> bool:
    ab, ap = _sub(b, a), _sub(p, a)
    return cross2(ab, ap) == 0 and 0 <= dot(ap, ab) <= dot(ab, ab)


def _segments_meet(a: Point, b: Point, c: Point, d: Point) -> bool:
    """Exact test: do closed segments ab and cd share a point?"""
    d1, d2 = _sign(cross2(_sub(b, a), _sub(c, a))), _sign(cross2(_sub(b, a), _sub(d, a)))
    d3, d4 = _sign(cross2(_sub(d, c), _sub(a, c))), _sign(cross2(_sub(d, c), _sub(b, c)))
    if d1 * d2 < 0 and d3 * d4 < 0:
        return True
    return (
        _on_segment(c, a, b) or _on_segment(d, a, b) or _on_segment(a, c, d) or _on_segment(b, c, d)
    )


# --- contacts ----------------------------------------------------------------------------


@dataclass(frozen=True)
class DetectedContact:
    """A contact and the features that make it.

    Attributes
    ----------
    contact
        The :class:`~apo_sym.Contact` (normal from the environment into the object).
    vertex_owner
        ``"object"`` (an object vertex on an environment edge) or ``"environment"``.
    vertex_part, vertex_index
        The part and index of the touching vertex.
    edge_part, edge_index
        The part and index of the touched edge (from vertex ``edge_index`` to the next).
    """

    contact: Contact
    vertex_owner: str
    vertex_part: str
    vertex_index: int
    edge_part: str
    edge_index: int

    @property
    def key(self) -> tuple[str, str, int, str, int]:
        """Which features touch (owner, vertex part and index, edge part and index):
        the contact's identity, unchanged while a slide keeps it."""
        return (self.vertex_owner, self.vertex_part, self.vertex_index, self.edge_part,
                self.edge_index)  # fmt: skip


def _touches(v: Point, a: Point, b: Point, exact: bool, tol: float) -> bool:
    if exact:
        return _on_segment(v, a, b)
    ab, av = _sub(b, a), _sub(v, a)
    length = math.hypot(*ab)
    along = dot(av, ab) / length
    return abs(cross2(ab, av)) / length <= tol and -tol <= along <= length + tol


def _on_side(
    v: Point, neighbours: Sequence[Point], n: Point, sign: int, exact: bool, behind: float
) -> bool:
    """Do the edges from *v* to its neighbours lie in ``sign · n · (u − v) ≥ 0``?

    Float path: a neighbour may lie ``behind`` (a distance) or, as a sine, up to
    :data:`NORMAL_ANGLE_TOLERANCE` behind the line."""
    for u in neighbours:
        d = _sub(u, v)
        s = sign * dot(n, d)
        if exact:
            if s < 0:
                return False
        elif s < -max(NORMAL_ANGLE_TOLERANCE * math.hypot(*d), behind) * math.hypot(*n):
            return False
    return True


def _same_contact(c: Contact, d: Contact, exact: bool) -> bool:
    if exact:
        return (
            c.point == d.point and cross2(c.normal, d.normal) == 0 and dot(c.normal, d.normal) > 0
        )
    return (
        math.dist(c.point, d.point) <= CONTACT_DISTANCE_TOLERANCE
        and abs(cross2(c.normal, d.normal)) <= NORMAL_ANGLE_TOLERANCE
        and dot(c.normal, d.normal) > 0
    )


def _vertex_edge_contacts(
    vertex_body: Part, edge_body: Part, owner: str, exact: bool, tol: float, behind: float
) -> list[DetectedContact]:
    vs, es = vertex_body.world, edge_body.world
    out = []
    for j, (a, b) in enumerate(zip(es, es[1:] + es[:1], strict=True)):
        outward = (b[1] - a[1], a[0] - b[0])  # right-hand normal of a CCW edge
        # normal from environment into object; the vertex body lies on sign·normal side
        normal, sign = (outward, 1) if owner == "object" else ((-outward[0], -outward[1]), -1)
        lo_x, hi_x = min(a[0], b[0]), max(a[0], b[0])
        lo_y, hi_y = min(a[1], b[1]), max(a[1], b[1])
        slack = 0 if exact else tol
        for i, v in enumerate(vs):
            if not (lo_x - slack <= v[0] <= hi_x + slack and lo_y - slack <= v[1] <= hi_y + slack):
                continue  # outside the edge's bounding box: cannot touch it
            if not _touches(v, a, b, exact, tol):
                continue
            if not _on_side(v, (vs[i - 1], vs[(i + 1) % len(vs)]), normal, sign, exact, behind):
                continue
            if exact:
                n = primitive(normal)
            else:
                length = math.hypot(*normal)
                n = (normal[0] / length, normal[1] / length)
            contact = Contact(v, n)
            out.append(DetectedContact(contact, owner, vertex_body.name, i, edge_body.name, j))
    return out


def detect_contacts(
    obj: Part, environment: Sequence[Part], *, tolerance: float | None = None
) -> tuple[DetectedContact, ...]:
    """All vertex-on-edge contacts between *obj* and the *environment* parts.

    Exact when every part is exact and no ``tolerance`` is given (then
    ``classify`` takes the contacts), otherwise float with the module tolerances.
    ``tolerance`` (scene units) replaces :data:`CONTACT_DISTANCE_TOLERANCE` for a
    rough pose (an observation): a vertex that close to an edge touches it, and
    its neighbours may lie that far behind the edge's line.  Object vertices come first, then
    environment vertices, each in part, edge and vertex order; equal contacts are
    merged (the first is kept).  Penetration is not checked here (see
    :mod:`apo_sym.geometry.simulate`).

    Examples
    --------
    A unit square resting on a table edge-on-edge gives two contacts:

    >>> table = Part("table", [(-5, -1), (5, -1), (5, 0), (-5, 0)])
    >>> block = Part("block", [(0, 0), (1, 0), (1, 1), (0, 1)])
    >>> [list(map(str, d.contact.as_list())) for d in detect_contacts(block, [table])]
    [['0', '0', '0', '1'], ['1', '0', '0', '1']]
    """
    parts = [obj, *environment]
    if not all(isinstance(p, Part) for p in parts):
        raise InvalidGeometryError("detect_contacts takes Part objects")
    exact = tolerance is None and all(p.exact for p in parts)
    tol = CONTACT_DISTANCE_TOLERANCE if tolerance is None else float(tolerance)
    if not tol >= 0:
        raise InvalidGeometryError(f"contact tolerance must be non-negative, got {tolerance!r}")
    behind = 0.0 if tolerance is None else tol
    found: list[DetectedContact] = []
    for env in environment:
        found += _vertex_edge_contacts(obj, env, "object", exact, tol, behind)
    for env in environment:
        found += _vertex_edge_contacts(env, obj, "environment", exact, tol, behind)
    unique: list[DetectedContact] = []
    for d in found:
        if not any(_same_contact(d.contact, u.contact, exact) for u in unique):
            unique.append(d)
    return tuple(unique)


@dataclass(frozen=True)
class Scene:
    """One manipulated ``obj`` among fixed ``environment`` parts.

    Examples
    --------
    >>> from apo_sym import classify
    >>> table = Part("table", [(-5, -1), (5, -1), (5, 0), (-5, 0)])
    >>> s = Scene(Part("block", [(0, 0), (1, 0), (1, 1), (0, 1)]), (table,))
    >>> classify(s.contacts()).name
    'A1'
    """

    obj: Part
    environment: tuple[Part, ...]

    def __post_init__(self) -> None:
        env = tuple(self.environment)
        if not isinstance(self.obj, Part) or not all(isinstance(p, Part) for p in env):
            raise InvalidGeometryError("a Scene holds Part objects")
        object.__setattr__(self, "environment", env)

    @property
    def exact(self) -> bool:
        """True when every part is exact."""
        return self.obj.exact and all(p.exact for p in self.environment)

    def detected(self) -> tuple[DetectedContact, ...]:
        """The contacts with the features that make them (see :func:`detect_contacts`)."""
        return detect_contacts(self.obj, self.environment)

    def contacts(self) -> tuple[Contact, ...]:
        """The contacts alone."""
        return tuple(d.contact for d in self.detected())

    def with_object_pose(self, pose: Pose) -> Scene:
        """The scene with the object moved to *pose*."""
        return Scene(self.obj.placed(pose), self.environment)
