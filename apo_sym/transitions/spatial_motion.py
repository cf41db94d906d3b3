"""Exact rigid motions of a spatial witness scene and the contacts they keep.

A spatial witness scene (:class:`~apo_sym.spatial.SpatialScene`) has point contacts of
three kinds: ``face-vertex`` (an environment vertex on a face of the object),
``vertex-face`` (an object vertex on an environment face) and ``edge-edge``.  A finite
motion of the object is a translation or a screw displacement
:class:`SpatialMotion`; :func:`moved_contact` gives a kept contact after it (the
point and normal the contact has then, by its kind), :func:`exit_time` how far a
slide can go before a contact runs off its feature, and :func:`second_order` the
sign that decides whether a contact tight to first order under a screw opens or
closes.  Everything is exact (``Fraction``); the rotation of a screw is the rational
matrix of the quaternion ``(1, s ω)`` (Cayley form).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from functools import cached_property

import cdd
import cdd.gmp

from apo_sym.errors import VerificationError
from apo_sym.linalg import cross3, dot
from apo_sym.spatial.witnesses import SpatialScene

__all__ = [
    "SceneContact",
    "SceneGeometry",
    "SpatialMotion",
    "exit_time",
    "moved_contact",
    "second_order",
]

Vec3 = tuple[Fraction, Fraction, Fraction]
Facet = tuple[Fraction, Vec3]  # b + a · x >= 0


def _vec(v: Sequence) -> Vec3:
    return (Fraction(v[0]), Fraction(v[1]), Fraction(v[2]))


def _sub(a: Sequence, b: Sequence) -> Vec3:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _add(a: Sequence, b: Sequence) -> Vec3:
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def _scale(k: Fraction, a: Sequence) -> Vec3:
    return (k * a[0], k * a[1], k * a[2])


def _facets(vertices: Sequence[Sequence[int]]) -> tuple[Facet, ...]:
    mat = cdd.gmp.matrix_from_array([[1, *v] for v in vertices], rep_type=cdd.RepType.GENERATOR)
    rows = cdd.gmp.copy_inequalities(cdd.gmp.polyhedron_from_matrix(mat)).array
    return tuple((Fraction(r[0]), _vec(r[1:])) for r in rows)


def _edge_direction(facets: Sequence[Facet], point: Vec3) -> Vec3:
    tight = [a for b, a in facets if b + dot(a, point) == 0]
    for i in range(len(tight)):
        for j in range(i + 1, len(tight)):
            d = cross3(tight[i], tight[j])
            if any(d):
                return d
    raise VerificationError(f"no edge through the edge-edge contact at {point}")


@dataclass(frozen=True)
class SceneContact:
    """One contact of a witness scene with what its motion needs.

    ``object_edge`` and ``environment_edge`` are the directions of the two edges of an
    ``edge-edge`` contact (``None`` otherwise).
    """

    point: Vec3
    normal: Vec3
    kind: str
    object_edge: Vec3 | None = None
    environment_edge: Vec3 | None = None


@dataclass(frozen=True)
class SceneGeometry:
    """A witness scene with the facets of its bodies (object, and one body per contact)."""

    scene: SpatialScene

    @cached_property
    def object_facets(self) -> tuple[Facet, ...]:
        """Facets ``b + a · x ≥ 0`` of the object in its initial pose."""
        return _facets(self.scene.object_vertices)

    @cached_property
    def environment_facets(self) -> tuple[tuple[Facet, ...], ...]:
        """Facets of each environment body (fixed)."""
        return tuple(_facets(body) for body in self.scene.environment)

    @cached_property
    def contacts(self) -> tuple[SceneContact, ...]:
        """The scene's contacts with their kinds (and edge directions for edge-edge)."""
        out = []
        for i, ((p, n), kind) in enumerate(zip(self.scene.contacts, self.scene.kinds, strict=True)):
            p3, n3 = _vec(p), _vec(n)
            if kind == "edge-edge":
                a = _edge_direction(self.object_facets, p3)
                b = _edge_direction(self.environment_facets[i], p3)
                out.append(SceneContact(p3, n3, kind, a, b))
            else:
                out.append(SceneContact(p3, n3, kind))
        return tuple(out)

    @cached_property
    def scale(self) -> Fraction:
        """The smallest max-norm extent of any body: the unit for motion amounts."""

        def extent(vs: Sequence[Sequence[int]]) -> int:
            return max(max(v[k] for v in vs) - min(v[k] for v in vs) for k in range(3))

        return Fraction(
            min(extent(b) for b in (self.scene.object_vertices, *self.scene.environment))
        )

    @cached_property
    def radius(self) -> Fraction:
        """The largest max-norm coordinate of any vertex of the object."""
        return Fraction(max(abs(x) for v in self.scene.object_vertices for x in v))


@dataclass(frozen=True)
class SpatialMotion:
    """A finite rigid motion of the object: ``x ↦ R (x − c) + c + t``.

    Attributes
    ----------
    kind
        ``"detach"`` (M1), ``"run-off"`` (M2) or ``"screw"`` (M3).
    twist
        The exact twist ``(v, ω)`` the motion follows (``ω = 0`` for translations).
    translation
        ``t``: the displacement of a translation, the advance along the axis of a screw.
    axis_point, cayley
        ``c`` (the point of the screw axis nearest the origin) and ``s``: ``R`` is the
        rotation of the quaternion ``(1, s ω)``, by ``2 atan(s |ω|)`` about ``ω``.
    """

    kind: str
    twist: tuple[Fraction, ...]
    translation: Vec3
    axis_point: Vec3 = (Fraction(0), Fraction(0), Fraction(0))
    cayley: Fraction = Fraction(0)

    @property
    def motion(self) -> str:
        """``"T"`` for a translation, ``"R"`` for a screw (the planar letters)."""
        return "R" if any(self.omega) else "T"

    @property
    def omega(self) -> Vec3:
        """The twist's angular velocity (the axis direction of a screw)."""
        return _vec(self.twist[3:])

    @property
    def pitch(self) -> Fraction:
        """``ω · v / |ω|²`` (0 for a translation)."""
        w = self.omega
        return dot(w, self.twist[:3]) / dot(w, w) if any(w) else Fraction(0)

    @cached_property
    def rotation(self) -> tuple[Vec3, Vec3, Vec3]:
        """The exact rotation matrix (rows)."""
        x, y, z = _scale(self.cayley, self.omega)
        n = 1 + x * x + y * y + z * z
        rows = (
            (1 + x * x - y * y - z * z, 2 * (x * y - z), 2 * (x * z + y)),
            (2 * (x * y + z), 1 - x * x + y * y - z * z, 2 * (y * z - x)),
            (2 * (x * z - y), 2 * (y * z + x), 1 - x * x - y * y + z * z),
        )
        return tuple(_scale(1 / n, r) for r in rows)  # type: ignore[return-value]

    def rotate(self, v: Sequence[Fraction]) -> Vec3:
        """``R v`` (a direction)."""
        return tuple(dot(r, v) for r in self.rotation)  # type: ignore[return-value]

    def apply(self, x: Sequence[Fraction]) -> Vec3:
        """The image of a point of the object."""
        c = self.axis_point
        return _add(_add(self.rotate(_sub(x, c)), c), self.translation)

    def inverse_apply(self, y: Sequence[Fraction]) -> Vec3:
        """The object point that the motion takes to *y* (``Rᵀ`` undoes ``R``)."""
        c = self.axis_point
        u = _sub(_sub(y, self.translation), c)
        rt = tuple(zip(*self.rotation, strict=True))
        return _add(tuple(dot(r, u) for r in rt), c)


def _line_meet(p: Vec3, a: Vec3, q: Vec3, b: Vec3) -> Vec3 | None:
    """The common point of the lines ``p + s a`` and ``q + u b`` (None: they do not meet)."""
    # s a − u b = q − p, solved in the plane of a and b, then checked exactly.
    w = _sub(q, p)
    aa, ab, bb, wa, wb = dot(a, a), dot(a, b), dot(b, b), dot(w, a), dot(w, b)
    det = aa * bb - ab * ab
    if det == 0:
        return None
    s = (wa * bb - wb * ab) / det
    u = (wa * ab - wb * aa) / det
    x, y = _add(p, _scale(s, a)), _add(q, _scale(u, b))
    return x if x == y else None


def moved_contact(c: SceneContact, m: SpatialMotion) -> tuple[Vec3, Vec3]:
    """``(point, normal)`` of a kept contact after the motion, by its kind.

    A face-vertex contact stays at the environment's vertex and turns with the object's
    face; a vertex-face contact moves with the object's vertex on the fixed face; an
    edge-edge contact is where the moved object edge meets the fixed one, with the
    normal ``R a × b`` oriented as before.

    Raises
    ------
    VerificationError
        If the moved edges of an edge-edge contact no longer meet.
    """
    if c.kind == "face-vertex":
        return c.point, m.rotate(c.normal)
    if c.kind == "vertex-face":
        return m.apply(c.point), c.normal
    a, b = m.rotate(c.object_edge), c.environment_edge  # type: ignore[arg-type]
    meet = _line_meet(m.apply(c.point), a, c.point, b)  # type: ignore[arg-type]
    if meet is None:
        raise VerificationError(f"the edges of the contact at {c.point} no longer meet")
    n = cross3(a, b)
    return meet, n if dot(n, c.normal) > 0 else _scale(Fraction(-1), n)


def _leave(facets: Sequence[Facet], x: Vec3, rate: Vec3) -> Fraction | None:
    """First ``t > 0`` at which ``x + t rate`` leaves the body (None: never)."""
    times = []
    for b, a in facets:
        r = dot(a, rate)
        if r < 0:
            times.append((b + dot(a, x)) / -r)
    return min(times) if times else None


def exit_time(geom: SceneGeometry, i: int, d: Sequence[Fraction]) -> Fraction | None:
    """How far the object can slide by ``t d`` before contact *i* runs off (None: never).

    The contact's point moves with the feature it belongs to (fixed for a
    face-vertex contact, with the object for a vertex-face one, along both edges for
    an edge-edge one); it runs off when it leaves the object (in the object's frame)
    or its environment body.

    Raises
    ------
    VerificationError
        If *d* is not a slide of the contact (``n · d ≠ 0``).
    """
    c = geom.contacts[i]
    d3 = _vec(d)
    if dot(c.normal, d3) != 0:
        raise VerificationError(f"direction {d} is not a slide of contact {i}")
    if c.kind == "face-vertex":
        world = (Fraction(0),) * 3
    elif c.kind == "vertex-face":
        world = d3
    else:  # u' b − s' a = d: the meeting point moves along b at u', along a at s'
        a, b = c.object_edge, c.environment_edge
        aa, ab, bb = dot(a, a), dot(a, b), dot(b, b)  # type: ignore[arg-type]
        da, db = dot(d3, a), dot(d3, b)  # type: ignore[arg-type]
        det = ab * ab - aa * bb
        u = (da * ab - db * aa) / det
        world = _scale(u, b)  # type: ignore[arg-type]
    in_object = _sub(world, d3)  # the point's velocity in the object's frame
    times = [
        t
        for t in (
            _leave(geom.object_facets, c.point, in_object),
            _leave(geom.environment_facets[i], c.point, world),
        )
        if t is not None
    ]
    return min(times) if times else None


def second_order(c: SceneContact, m: SpatialMotion) -> int:
    """Sign of the gap's second derivative along the screw, for a first-order-tight contact.

    For the object point ``p`` at the contact, ``v_p = v + ω × p`` and its acceleration
    ``ω × v_p``; the gap of a vertex-face contact (object vertex on a fixed face) has
    second derivative ``n · (ω × v_p)``, that of a face-vertex contact (fixed vertex on
    the turning face, whose normal turns as ``ω × n``) ``−n · (ω × v_p)``.  ``+1``: the
    contact opens, ``−1``: the bodies would interpenetrate, ``0``: undecided at this
    order.  Edge-edge contacts are not decided here (``0``).

    >>> c = SceneContact((0, 0, 0), (0, 0, 1), "vertex-face")
    >>> tw = tuple(Fraction(x) for x in (0, 1, 0, 1, 0, 0))  # about x through (0, 0, 1)
    >>> second_order(c, SpatialMotion("screw", tw, (0, 0, 0)))  # the vertex swings up
    1
    """
    if c.kind == "edge-edge":
        return 0
    w = m.omega
    vp = _add(m.twist[:3], cross3(w, c.point))
    g = dot(c.normal, cross3(w, vp))
    g = g if c.kind == "vertex-face" else -g
    return (g > 0) - (g < 0)
