"""The freedom of a contact configuration: feasible translations and rotation centres.

For a configuration with feasible-twist cone ``A*`` this module gives

* the feasible **translation directions**: the generators of ``A* ∩ T``
  (:class:`TranslationFreedom`), the "fan on the Gaussian circle" of the paper's
  Figures 4–5;
* the feasible **rotation-centre regions** for CCW and CW rotation
  (:class:`CentreRegion`), the shaded areas of the paper's Figures 9–10, as exact
  intersections of half-planes, as exact vertex/ray descriptions, and as shapely
  geometry clipped to a window;
* each region's **centre**, the default rotation centre of the paper (section 4.3:
  "the center of the feasible rotation area").

Convention (the project's checked one, see :mod:`apo_sym.core.screw`): a CCW unit
rotation about ``r`` is the twist ``(ry, −rx, 1)`` and a CW one ``(−ry, rx, −1)``.
A contact row ``(a, b, c)`` therefore allows a CCW rotation about ``r`` iff
``a·ry − b·rx + c ≥ 0`` and a CW one iff ``−a·ry + b·rx − c ≥ 0``.  Geometrically
``a·ry − b·rx + c = n × (r − p)``: CCW centres lie to the left of the contact's
normal line (looking along ``n``), CW centres to its right, and centres on the
normal line keep the contact (it slides).  This is the opposite of the paper's
eqs. 7–8, which swap CCW and CW.

Exact contacts give exact answers throughout (:func:`freedom_of`).  Float contacts
are accepted only by :func:`rotation_centre_halfplanes` and
:func:`region_polygon`, the drawing path: their half-planes are computed in
floating point and clipped with shapely, and a region of dimension below 2 (a
line or point of centres, which only exact data can certify) is not drawn.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from enum import Enum
from fractions import Fraction
from functools import cmp_to_key
from typing import Any, cast

from apo_sym.core.classification import Classification, classify
from apo_sym.core.cone import Cone, polyhedral_cone
from apo_sym.core.contact import Contact, ContactLike, as_contacts
from apo_sym.errors import InexactInputError, InvalidInputError
from apo_sym.exact import as_rational
from apo_sym.linalg import cross2

__all__ = [
    "DEFAULT_WINDOW_MARGIN",
    "DEFAULT_WINDOW_PAD",
    "CentreRegion",
    "Freedom",
    "HalfPlane",
    "Point",
    "Sense",
    "TranslationFreedom",
    "Window",
    "as_sense",
    "default_window",
    "float_window",
    "freedom_of",
    "rotation_centre_halfplanes",
    "rotation_centre_region",
    "rotation_twist",
    "translation_freedom",
]

Point = tuple[Fraction, Fraction]
#: ``(xmin, ymin, xmax, ymax)``.
Window = tuple[Fraction, Fraction, Fraction, Fraction]

#: The default window is the bounding box of the contact points and the region
#: points, padded on every side by ``max(DEFAULT_WINDOW_MARGIN, DEFAULT_WINDOW_PAD · size)``
#: (``size`` = the box's larger side) and then widened to a square.
DEFAULT_WINDOW_MARGIN = Fraction(1)
DEFAULT_WINDOW_PAD = Fraction(1, 2)


class Sense(Enum):
    """Rotation sense: counter-clockwise (ω > 0) or clockwise (ω < 0)."""

    CCW = "ccw"
    CW = "cw"

    @property
    def sign(self) -> int:
        """``+1`` for CCW, ``−1`` for CW: the sign of ω."""
        return 1 if self is Sense.CCW else -1


def as_sense(sense: Sense | str) -> Sense:
    """Validate a rotation sense: a :class:`Sense` or ``"ccw"``/``"cw"`` (any case).

    >>> as_sense("CW")
    <Sense.CW: 'cw'>
    """
    if isinstance(sense, Sense):
        return sense
    try:
        return Sense(str(sense).lower())
    except ValueError:
        raise InvalidInputError(f"rotation sense must be 'ccw' or 'cw', got {sense!r}") from None


def rotation_twist(centre: Sequence[Any], sense: Sense | str) -> tuple[Fraction, ...]:
    """The unit-rate twist of a rotation about *centre*: ``(ry, −rx, 1)`` or ``(−ry, rx, −1)``.

    >>> rotation_twist((1, 2), "ccw")
    (Fraction(2, 1), Fraction(-1, 1), Fraction(1, 1))
    >>> rotation_twist((1, 2), Sense.CW)
    (Fraction(-2, 1), Fraction(1, 1), Fraction(-1, 1))
    """
    rx, ry = _exact_point(centre, "rotation centre")
    s = as_sense(sense).sign
    return (s * ry, -s * rx, Fraction(s))


@dataclass(frozen=True)
class HalfPlane:
    """The closed half-plane ``a·x + b·y + c ≥ 0`` of centres allowed by one contact.

    Attributes
    ----------
    a, b, c
        Coefficients (exact Fractions for exact contacts, else floats).
    contact
        Index of the contact it comes from.
    """

    a: Any
    b: Any
    c: Any
    contact: int

    def value(self, point: Sequence[Any]) -> Any:
        """``a·x + b·y + c`` at *point* (positive inside, zero on the boundary)."""
        x, y = point
        return self.a * x + self.b * y + self.c

    def contains(self, point: Sequence[Any]) -> bool:
        """True when *point* satisfies the inequality (exactly, for exact data)."""
        return self.value(point) >= 0


def rotation_centre_halfplanes(
    contacts: Iterable[ContactLike], sense: Sense | str
) -> tuple[HalfPlane, ...]:
    """The half-planes whose intersection is the feasible rotation-centre region.

    Accepts exact or float contacts (floats give float coefficients).

    Parameters
    ----------
    contacts
        The configuration.
    sense
        ``"ccw"``/``"cw"`` or a :class:`Sense`.

    Examples
    --------
    A contact at the origin with upward normal: CCW centres have ``x ≤ 0``.

    >>> (h,) = rotation_centre_halfplanes([((0, 0), (0, 1))], "ccw")
    >>> (h.a, h.b, h.c)
    (Fraction(-1, 1), Fraction(0, 1), Fraction(0, 1))
    """
    s = as_sense(sense).sign
    out = []
    for index, contact in enumerate(as_contacts(contacts)):
        a, b, c = contact.row
        # allowed iff s·(a·ry − b·rx + c) ≥ 0
        out.append(HalfPlane(-s * b, s * a, s * c, index))
    return tuple(out)


@dataclass(frozen=True)
class CentreRegion:
    """The exact region of feasible rotation centres for one rotation sense.

    The region is ``conv(points) + cone(rays) + span(lines)`` (exact V-description)
    and equals the intersection of :attr:`halfplanes` (H-description).

    Attributes
    ----------
    sense
        CCW or CW.
    halfplanes
        One closed half-plane per contact.
    points, rays, lines
        The V-description (empty ``points`` for an empty region).  ``points`` are the
        vertices when the region contains no line.
    dim
        −1 (empty), 0 (a point), 1 (a segment, ray or line of centres) or 2 (an area).
    maintained
        Contacts kept closed by every rotation about a centre of the region (those
        whose normal line contains the region); empty for an empty region.
    window
        Window for clipping unbounded regions when none is passed.
    """

    sense: Sense
    halfplanes: tuple[HalfPlane, ...]
    points: tuple[Point, ...]
    rays: tuple[Point, ...]
    lines: tuple[Point, ...]
    dim: int
    maintained: tuple[int, ...]
    window: Window

    @property
    def is_empty(self) -> bool:
        """True when no rotation of this sense is feasible."""
        return self.dim < 0

    @property
    def is_bounded(self) -> bool:
        """True when the region is a bounded polygon, segment or point (or empty)."""
        return not self.rays and not self.lines

    @property
    def kind(self) -> str:
        """``"empty"``, ``"point"``, ``"segment"``, ``"ray"``, ``"line"``, ``"polygon"``
        (bounded area) or ``"unbounded"`` (unbounded area)."""
        if self.dim < 0:
            return "empty"
        if self.dim == 0:
            return "point"
        if self.dim == 1:
            return "line" if self.lines else ("ray" if self.rays else "segment")
        return "polygon" if self.is_bounded else "unbounded"

    def contains(self, point: Sequence[Any]) -> bool:
        """Exact test: is a rotation of this sense about *point* feasible?"""
        p = _exact_point(point, "point")
        return all(h.contains(p) for h in self.halfplanes)

    def clipped_vertices(self, window: Sequence[Any] | None = None) -> tuple[Point, ...]:
        """Exact vertices of the region clipped to *window* (default :attr:`window`),
        in counter-clockwise order; ``()`` if they do not meet."""
        if self.is_empty:
            return ()
        win = self.window if window is None else _window(window)
        return _clipped_vertices(self.halfplanes, win)

    def centre(self, window: Sequence[Any] | None = None) -> Point | None:
        """The centre of the region: the paper's default rotation centre.

        For a bounded region its centroid (area centroid of a polygon, midpoint of a
        segment, the point itself); for an unbounded one the centroid of the region
        clipped to *window* (default :attr:`window`).  The result is exact and lies
        in the region, in its relative interior.  ``None`` for an empty region.

        Raises
        ------
        InvalidInputError
            If an unbounded region does not meet the window.

        Examples
        --------
        >>> r = rotation_centre_region([((0, 0), (0, 1))], "ccw", window=(-4, -1, 0, 1))
        >>> r.kind, r.centre()
        ('unbounded', (Fraction(-2, 1), Fraction(0, 1)))
        """
        if self.is_empty:
            return None
        verts = self.points if self.is_bounded else self.clipped_vertices(window)
        if not verts:
            raise InvalidInputError(
                f"the {self.sense.value.upper()} rotation-centre region does not meet the "
                f"window {window!r}; pass a window that overlaps it"
            )
        return _centroid(_ccw_order(verts))


def rotation_centre_region(
    contacts: Iterable[ContactLike],
    sense: Sense | str,
    *,
    window: Sequence[Any] | None = None,
) -> CentreRegion:
    """The exact region of feasible rotation centres of an exact configuration.

    Parameters
    ----------
    contacts
        Exact contacts.
    sense
        ``"ccw"``/``"cw"`` or a :class:`Sense`.
    window
        ``(xmin, ymin, xmax, ymax)``, exact, for clipping unbounded regions; default
        :func:`default_window` of the configuration.

    Raises
    ------
    InexactInputError
        For float contacts or window.

    Examples
    --------
    Two contacts with opposite normals on parallel lines (the paper's Figure 10):
    rotations of one sense only (CW here; the paper's swapped signs call it CCW),
    about centres in the strip between the two normal lines.

    >>> two = [((0, 0), (0, 1)), ((1, 1), (0, -1))]
    >>> cw = rotation_centre_region(two, "cw")
    >>> cw.kind, cw.lines, cw.contains((Fraction(1, 2), 5))
    ('unbounded', ((Fraction(0, 1), Fraction(1, 1)),), True)
    >>> rotation_centre_region(two, "ccw").kind
    'empty'
    """
    return _regions(_exact_contacts(contacts), window)[as_sense(sense)]


_RegionParts = tuple[
    tuple[HalfPlane, ...],
    tuple[Point, ...],
    tuple[Point, ...],
    tuple[Point, ...],
    int,
    tuple[int, ...],
]


def _region_parts(contacts: tuple[Contact, ...], sense: Sense) -> _RegionParts:
    """H- and V-description, dimension and kept contacts of one region (no window)."""
    halfplanes = rotation_centre_halfplanes(contacts, sense)
    cone = _homogenised(halfplanes)
    points = tuple(sorted((r[0] / r[2], r[1] / r[2]) for r in cone.rays if r[2] > 0))
    if not points:
        return (halfplanes, (), (), (), -1, ())
    rays = tuple((r[0], r[1]) for r in cone.rays if r[2] == 0)
    lines = tuple((v[0], v[1]) for v in cone.lines)
    maintained = tuple(sorted(i for i in cone.implicit_equalities if i < len(halfplanes)))
    return (halfplanes, points, rays, lines, cone.dim - 1, maintained)


def _regions(
    contacts: tuple[Contact, ...], window: Sequence[Any] | None
) -> dict[Sense, CentreRegion]:
    parts = {sense: _region_parts(contacts, sense) for sense in Sense}
    win = _window_around(contacts, parts) if window is None else _window(window)
    return {sense: CentreRegion(sense, *parts[sense], win) for sense in Sense}


def _homogenised(halfplanes: Sequence[HalfPlane], extra: Sequence[Sequence[Fraction]] = ()) -> Cone:
    """The cone ``{(x, y, t): t ≥ 0, a·x + b·y + c·t ≥ 0}`` over the region."""
    rows = [(h.a, h.b, h.c) for h in halfplanes] + [(0, 0, 1), *extra]
    return polyhedral_cone(rows, ambient_dim=3)


def _window_rows(window: Window) -> list[tuple[Fraction, Fraction, Fraction]]:
    xmin, ymin, xmax, ymax = window
    one, zero = Fraction(1), Fraction(0)
    return [(one, zero, -xmin), (-one, zero, xmax), (zero, one, -ymin), (zero, -one, ymax)]


def _clipped_vertices(halfplanes: Sequence[HalfPlane], window: Window) -> tuple[Point, ...]:
    cone = _homogenised(halfplanes, _window_rows(window))
    verts = [(r[0] / r[2], r[1] / r[2]) for r in cone.rays if r[2] > 0]
    return _ccw_order(verts) if verts else ()


def _ccw_order(points: Sequence[Point]) -> tuple[Point, ...]:
    """The vertices of a convex polygon in counter-clockwise order, exactly."""
    pts = sorted(set(points))
    if len(pts) <= 2:
        return tuple(pts)
    n = len(pts)
    mid = (sum((p[0] for p in pts), Fraction(0)) / n, sum((p[1] for p in pts), Fraction(0)) / n)

    def half(p: Point) -> int:  # 0: angle in [0, π), 1: angle in [π, 2π)
        dx, dy = p[0] - mid[0], p[1] - mid[1]
        return 0 if dy > 0 or (dy == 0 and dx > 0) else 1

    def compare(p: Point, q: Point) -> int:
        if half(p) != half(q):
            return half(p) - half(q)
        turn = cross2((p[0] - mid[0], p[1] - mid[1]), (q[0] - mid[0], q[1] - mid[1]))
        return -1 if turn > 0 else (1 if turn < 0 else 0)

    return tuple(sorted(pts, key=cmp_to_key(compare)))


def _centroid(verts: Sequence[Point]) -> Point:
    """Centroid of a convex polygon (CCW vertices), segment or point, exactly."""
    if len(verts) == 1:
        return verts[0]
    area2 = Fraction(0)
    cx = cy = Fraction(0)
    for i, p in enumerate(verts):
        q = verts[(i + 1) % len(verts)]
        cross = cross2(p, q)
        area2 += cross
        cx += (p[0] + q[0]) * cross
        cy += (p[1] + q[1]) * cross
    if area2 == 0:  # collinear: the midpoint of the extreme points
        lo, hi = min(verts), max(verts)
        return ((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2)
    return (cx / (3 * area2), cy / (3 * area2))


@dataclass(frozen=True)
class TranslationFreedom:
    """The feasible translations ``A* ∩ T`` as a cone in the ``(vx, vy)`` plane.

    Attributes
    ----------
    lines, rays
        Exact generators (primitive integer vectors): the translations are
        ``span(lines) + cone(rays)``.
    maintained
        Contacts kept closed by every feasible translation (they can only slide).
    cone
        The cone ``A* ∩ T`` in twist space (``ω = 0``) the generators come from.
    """

    lines: tuple[Point, ...]
    rays: tuple[Point, ...]
    maintained: tuple[int, ...]
    cone: Cone = field(repr=False, compare=False)

    @property
    def dim(self) -> int:
        """Dimension of the cone of translations (0 when none is feasible)."""
        return len(self.lines) + (1 if self.rays else 0) + (1 if len(self.rays) > 1 else 0)

    @property
    def kind(self) -> str:
        """``"plane"``, ``"half-plane"``, ``"wedge"``, ``"line"``, ``"half-line"`` or ``"none"``."""
        kinds = {
            (2, 0): "plane",
            (1, 1): "half-plane",
            (0, 2): "wedge",
            (1, 0): "line",
            (0, 1): "half-line",
            (0, 0): "none",
        }
        return kinds[(len(self.lines), len(self.rays))]

    def contains(self, direction: Sequence[Any]) -> bool:
        """Exact test: is the translation *direction* ``(vx, vy)`` feasible?"""
        d = _exact_point(direction, "translation direction")
        return self.cone.contains((*d, 0))

    def arcs(self) -> tuple[tuple[float, float], ...]:
        """The 2-D part of the fan as angle intervals ``(start, end)`` in radians,
        ``start < end``, counter-clockwise from start to end (for drawing)."""
        if len(self.lines) == 2:
            return ((0.0, 2 * math.pi),)
        if len(self.lines) == 1 and self.rays:
            (line,), (ray,) = self.lines, self.rays
            start = line if cross2(line, ray) > 0 else (-line[0], -line[1])
            a = _angle(start)
            return ((a, a + math.pi),)
        if len(self.rays) == 2:
            r1, r2 = self.rays
            start, end = (r1, r2) if cross2(r1, r2) > 0 else (r2, r1)
            a, b = _angle(start), _angle(end)
            return ((a, b if b > a else b + 2 * math.pi),)
        return ()

    def spokes(self) -> tuple[float, ...]:
        """The isolated feasible directions (1-D fan) as angles in radians."""
        if len(self.lines) == 1 and not self.rays:
            (line,) = self.lines
            return (_angle(line), _angle((-line[0], -line[1])))
        if len(self.rays) == 1 and not self.lines:
            return (_angle(self.rays[0]),)
        return ()


def _angle(v: Sequence[Fraction]) -> float:
    return math.atan2(float(v[1]), float(v[0])) % (2 * math.pi)


def translation_freedom(classification: Classification) -> TranslationFreedom:
    """The feasible translations of a classified configuration.

    >>> t = translation_freedom(classify([((0, 0), (0, 1)), ((1, 0), (1, 0))]))
    >>> t.kind, t.rays
    ('wedge', ((Fraction(0, 1), Fraction(1, 1)), (Fraction(1, 1), Fraction(0, 1))))
    """
    cone = classification.translations
    return TranslationFreedom(
        lines=tuple((v[0], v[1]) for v in cone.lines),
        rays=tuple((v[0], v[1]) for v in cone.rays),
        maintained=classification.maintained_by_translations,
        cone=cone,
    )


@dataclass(frozen=True)
class Freedom:
    """Everything :func:`freedom_of` computes for one exact configuration.

    Attributes
    ----------
    classification
        The exact classification (state, cones).
    translations
        Feasible translation directions.
    ccw, cw
        Feasible rotation-centre regions.
    window
        The window used for clipping (the default one unless given).
    """

    classification: Classification
    translations: TranslationFreedom
    ccw: CentreRegion
    cw: CentreRegion
    window: Window

    @property
    def contacts(self) -> tuple[Contact, ...]:
        """The validated contacts."""
        return self.classification.contacts

    def region(self, sense: Sense | str) -> CentreRegion:
        """The rotation-centre region of *sense*."""
        return self.ccw if as_sense(sense) is Sense.CCW else self.cw


def freedom_of(contacts: Iterable[ContactLike], *, window: Sequence[Any] | None = None) -> Freedom:
    """Feasible translations and CCW/CW rotation-centre regions of an exact configuration.

    Parameters
    ----------
    contacts
        Exact contacts (int, Fraction or sympy rationals).
    window
        ``(xmin, ymin, xmax, ymax)`` for clipping and for the centres of unbounded
        regions; default :func:`default_window`.

    Raises
    ------
    InexactInputError
        For float contacts or window.
    InvalidContactError, InvalidInputError
        For malformed contacts or window.

    Examples
    --------
    A single contact (state A): every translation with a non-negative upward part,
    CCW centres left of the normal line ``x = 0``, CW centres right of it.

    >>> f = freedom_of([((0, 0), (0, 1))])
    >>> f.classification.name, f.translations.kind
    ('A', 'half-plane')
    >>> f.ccw.contains((-1, 3)), f.cw.contains((-1, 3)), f.cw.contains((0, 3))
    (True, False, True)
    >>> f.window
    (Fraction(-1, 1), Fraction(-1, 1), Fraction(1, 1), Fraction(1, 1))
    """
    validated = _exact_contacts(contacts)
    result = classify(validated)
    regions = _regions(validated, window)
    return Freedom(
        classification=result,
        translations=translation_freedom(result),
        ccw=regions[Sense.CCW],
        cw=regions[Sense.CW],
        window=regions[Sense.CCW].window,
    )


def default_window(contacts: Iterable[ContactLike]) -> Window:
    """A square window around the contact points and the rotation-centre regions' points.

    Every non-empty region of the configuration meets it: its vertices lie in it, and a
    region without vertices is bounded by normal lines through contact points.

    >>> default_window([((0, 0), (0, 1)), ((4, 0), (0, 1))])
    (Fraction(-2, 1), Fraction(-4, 1), Fraction(6, 1), Fraction(4, 1))
    """
    validated = _exact_contacts(contacts)
    return _window_around(validated, {s: _region_parts(validated, s) for s in Sense})


def _window_around(contacts: tuple[Contact, ...], parts: dict[Sense, _RegionParts]) -> Window:
    pts = [cast(Point, c.point) for c in contacts]  # exact: checked by _exact_contacts
    pts += [p for part in parts.values() for p in part[1]]
    if not pts:
        pts = [(Fraction(0), Fraction(0))]
    xmin, xmax = min(p[0] for p in pts), max(p[0] for p in pts)
    ymin, ymax = min(p[1] for p in pts), max(p[1] for p in pts)
    size = max(xmax - xmin, ymax - ymin)
    half = size / 2 + max(DEFAULT_WINDOW_MARGIN, DEFAULT_WINDOW_PAD * size)
    cx, cy = (xmin + xmax) / 2, (ymin + ymax) / 2
    return (cx - half, cy - half, cx + half, cy + half)


# --- validation --------------------------------------------------------------------------


def _exact_contacts(contacts: Iterable[ContactLike]) -> tuple[Contact, ...]:
    validated = as_contacts(contacts)
    inexact = [i for i, c in enumerate(validated) if not c.exact]
    if inexact:
        raise InexactInputError(
            f"contact {inexact[0]} has float coordinates; the exact freedom analysis takes "
            "int, Fraction or sympy Rational coordinates (floats: rotation_centre_halfplanes "
            "and region_polygon)"
        )
    return validated


def _exact_point(point: Any, what: str) -> Point:
    if isinstance(point, (str, bytes)) or not isinstance(point, Iterable):
        raise InvalidInputError(f"{what} must be a pair of numbers (x, y), got {point!r}")
    items = tuple(point)
    if len(items) != 2:
        raise InvalidInputError(f"{what} must have 2 coordinates, got {len(items)}")
    return (as_rational(items[0], f"{what} x"), as_rational(items[1], f"{what} y"))


def _window_items(window: Any) -> tuple[Any, ...]:
    if isinstance(window, (str, bytes)) or not isinstance(window, Iterable):
        raise InvalidInputError(f"window must be (xmin, ymin, xmax, ymax), got {window!r}")
    items = tuple(window)
    if len(items) != 4:
        raise InvalidInputError(
            f"window must have 4 numbers (xmin, ymin, xmax, ymax), got {len(items)}"
        )
    return items


def _check_window_order(xmin: Any, ymin: Any, xmax: Any, ymax: Any) -> None:
    if not (xmin < xmax and ymin < ymax):
        raise InvalidInputError(
            f"window needs xmin < xmax and ymin < ymax, got ({xmin}, {ymin}, {xmax}, {ymax})"
        )


def _window(window: Any) -> Window:
    xmin, ymin, xmax, ymax = (as_rational(v, "window bound") for v in _window_items(window))
    _check_window_order(xmin, ymin, xmax, ymax)
    return (xmin, ymin, xmax, ymax)


def float_window(window: Any) -> tuple[float, float, float, float]:
    """Validate *window* ``(xmin, ymin, xmax, ymax)`` as finite floats (the drawing path)."""
    items = _window_items(window)
    try:
        xmin, ymin, xmax, ymax = (float(v) for v in items)
    except (TypeError, ValueError):
        raise InvalidInputError(f"window bounds must be numbers, got {items!r}") from None
    if not all(math.isfinite(v) for v in (xmin, ymin, xmax, ymax)):
        raise InvalidInputError(f"window bounds must be finite, got {items!r}")
    _check_window_order(xmin, ymin, xmax, ymax)
    return (xmin, ymin, xmax, ymax)
