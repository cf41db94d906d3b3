"""Scene-file shapes: the polygon primitives and the names of a polygon's edges.

A part, a fixture or a table outline is a vertex list (``polygon``) or a
primitive given by its dimensions: ``rectangle``, ``regular_polygon``,
``l_shape``.  Each primitive is one builder in ``_PRIMITIVES`` (its key is
the primitive's key in the file) that returns the polygon and the primitive's
own edge names; to add one, write its builder here and its schema in
:mod:`apo_sym.apo.scene_schema`.

Edge names (:func:`edge_of`) are ``top``, ``bottom``, ``left``, ``right`` (the
edge facing nearest that way in the body's frame, the outermost of parallel ones),
``e0``, ``e1``, ...
(edge ``i`` runs from vertex ``i`` to vertex ``i + 1``, counter-clockwise) and
the extra names of a primitive (``l_shape``: ``foot_top``, ``inner``).

Examples
--------
>>> from apo_sym.apo.scene_reading import _Reader
>>> shape = {"l_shape": {"width": 3, "height": 2, "thickness": 1}}
>>> pts, names = _shape_of(_Reader("s"), shape, "parts[0]")
>>> [(int(x), int(y)) for x, y in pts], names
([(0, 0), (3, 0), (3, 1), (1, 1), (1, 2), (0, 2)], (('foot_top', 2), ('inner', 3)))
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from fractions import Fraction
from typing import Any

from apo_sym.apo.scene_reading import _Reader
from apo_sym.apo.scene_spec import EdgeNames, Number, Point
from apo_sym.errors import InvalidGeometryError, SceneFileError
from apo_sym.geometry.scene import validated_polygon
from apo_sym.linalg import cos_sin_from_half_tan, cross2, dot

__all__ = [
    "EDGE_AXIS_TOLERANCE",
    "EDGE_NAME_ANGLE_TOLERANCE",
    "REGULAR_POLYGON_DENOMINATOR",
    "edge_of",
    "regular_polygon_points",
]

#: The vertices of a ``regular_polygon`` lie exactly on its circle at rational
#: points whose half-angle tangents have at most this denominator: each vertex is
#: within about ``radius / REGULAR_POLYGON_DENOMINATOR`` of the ideal one, and the
#: polygon keeps its mirror symmetry and, for an even number of sides, its
#: parallel opposite sides exactly (unit: dimensionless, a denominator).
REGULAR_POLYGON_DENOMINATOR = 10**9
#: Float (inexactly placed) edges count as equally near a direction, parallel or
#: equally outermost for the names ``top``, ``bottom``, ``left``, ``right`` when they
#: differ by less than this (unit: dimensionless, relative to the larger value or 1);
#: exact bodies are compared exactly.
EDGE_AXIS_TOLERANCE = 1e-9
#: ``top`` (``bottom``, ``left``, ``right``) names the edge whose outward normal is
#: nearest the frame's up (down, left, right) only when it is within this angle: a
#: rectangle turned by an observation error keeps its names, a square near 45 degrees
#: has none rather than an arbitrary one (unit: degrees; 30, so the test is exact,
#: cos² = 3/4).
EDGE_NAME_ANGLE_TOLERANCE = 30
_EDGE_NAME_COS2 = Fraction(3, 4)

Polygon = tuple[Point, ...]
Shape = tuple[Polygon, EdgeNames]


# --- the primitives --------------------------------------------------------------------------


def _simple(reader: _Reader, pts: Polygon, field: str) -> Polygon:
    """The polygon checked by the package's one polygon check
    (:func:`apo_sym.geometry.scene.validated_polygon`), stored counter-clockwise."""
    try:
        ccw = validated_polygon(field, pts)
    except InvalidGeometryError as exc:
        problem = str(exc).removeprefix(f"part {field!r}").lstrip(" :")
        if problem.startswith("repeats vertex"):
            problem = f"repeats a vertex (a polygon lists each vertex once): {problem}"
        elif problem.startswith("is self-intersecting"):
            detail = problem.removeprefix("is self-intersecting").lstrip(" :")
            problem = f"is not a simple polygon (Self-intersection: {detail})"
        raise reader.fail(field, problem) from None
    if ccw == pts:
        return pts
    return pts[::-1]  # stored counter-clockwise, as written reversed


def _polygon(reader: _Reader, value: Sequence[Any], field: str) -> Polygon:
    """A vertex list ``[[x, y], ...]`` (either orientation), checked simple."""
    pts = tuple(reader.point(p, f"{field}[{i}]") for i, p in enumerate(value))
    return _simple(reader, pts, field)


def _rectangle_points(x0: Number, y0: Number, w: Number, h: Number) -> Polygon:
    return ((x0, y0), (x0 + w, y0), (x0 + w, y0 + h), (x0, y0 + h))


def _rectangle(reader: _Reader, r: Mapping[str, Any], f: str) -> Shape:
    w, h = reader.length(r["width"], f"{f}.width"), reader.length(r["height"], f"{f}.height")
    if "corner" in r:
        x0, y0 = reader.point(r["corner"], f"{f}.corner")
    else:
        cx, cy = reader.point(r.get("centre", [0, 0]), f"{f}.centre")
        x0, y0 = cx - w / 2, cy - h / 2
    return _rectangle_points(x0, y0, w, h), ()


def _regular_polygon(reader: _Reader, r: Mapping[str, Any], f: str) -> Shape:
    cx, cy = reader.point(r.get("centre", [0, 0]), f"{f}.centre")
    pts = regular_polygon_points(r["sides"], reader.length(r["radius"], f"{f}.radius"))
    return tuple((x + cx, y + cy) for x, y in pts), ()


def _l_shape(reader: _Reader, r: Mapping[str, Any], f: str) -> Shape:
    w, h = reader.length(r["width"], f"{f}.width"), reader.length(r["height"], f"{f}.height")
    t = reader.length(r["thickness"], f"{f}.thickness")
    tu = reader.length(r.get("upright_thickness", r["thickness"]), f"{f}.upright_thickness")
    if tu >= w or t >= h:
        raise reader.fail(f, "the thicknesses must be less than the width and the height")
    x0, y0 = reader.point(r.get("corner", [0, 0]), f"{f}.corner")
    pts = ((0, 0), (w, 0), (w, t), (tu, t), (tu, h), (0, h))
    names = (("foot_top", 2), ("inner", 3))
    return tuple((x0 + x, y0 + y) for x, y in pts), names


def _vertex_list(reader: _Reader, value: Sequence[Any], field: str) -> Shape:
    return _polygon(reader, value, field), ()


#: The shapes of a scene file: key -> builder ``(reader, the key's value, its field)``
#: giving the polygon (counter-clockwise) and the shape's own edge names.
_PRIMITIVES: dict[str, Callable[[_Reader, Any, str], Shape]] = {
    "polygon": _vertex_list,
    "rectangle": _rectangle,
    "regular_polygon": _regular_polygon,
    "l_shape": _l_shape,
}


def _shape_of(reader: _Reader, value: Mapping[str, Any], field: str) -> Shape:
    """The polygon of an item with one shape key (the schema checked there is one)."""
    key = next(k for k in _PRIMITIVES if k in value)
    return _PRIMITIVES[key](reader, value[key], f"{field}.{key}")


def _unit_circle_point(angle: float) -> tuple[Fraction, Fraction]:
    """A rational point exactly on the unit circle near ``angle`` (half-angle tangent)."""
    half = math.remainder(angle, 2 * math.pi) / 2
    if abs(abs(half) - math.pi / 2) < 1e-15:
        return Fraction(-1), Fraction(0)
    return cos_sin_from_half_tan(
        Fraction(math.tan(half)).limit_denominator(REGULAR_POLYGON_DENOMINATOR)
    )


def regular_polygon_points(sides: int, radius: Fraction) -> tuple[Point, ...]:
    """Rational vertices of a regular polygon, counter-clockwise, bottom edge horizontal.

    Every vertex lies exactly on the circle of ``radius``; the polygon is exactly
    symmetric about the y axis and, for an even number of sides, about the origin.

    Examples
    --------
    >>> square = regular_polygon_points(4, Fraction(1))   # (±1/√2, ±1/√2), nearly
    >>> [(round(float(x), 9), round(float(y), 9)) for x, y in square[:2]]
    [(-0.707106781, -0.707106781), (0.707106781, -0.707106781)]
    >>> all(x * x + y * y == 1 for x, y in square), square[0][1] == square[1][1]
    (True, True)
    >>> hexagon = regular_polygon_points(6, Fraction(2))
    >>> all(x * x + y * y == 4 for x, y in hexagon), round(float(hexagon[1][1]), 9)   # -√3
    (True, -1.732050808)
    """
    pts: dict[int, Point] = {}
    for k in range(sides):
        if k in pts:
            continue
        c, s = _unit_circle_point(-math.pi / 2 - math.pi / sides + 2 * math.pi * k / sides)
        p = (radius * c, radius * s)
        orbit = {k: p, (1 - k) % sides: (-p[0], p[1])}
        if sides % 2 == 0:
            half = sides // 2
            orbit[(k + half) % sides] = (-p[0], -p[1])
            orbit[(1 - k - half) % sides] = (p[0], -p[1])
        for i, q in orbit.items():
            pts.setdefault(i, q)
    return tuple(pts[k] for k in range(sides))


def _centroid(points: Sequence[Point]) -> tuple[Fraction, Fraction]:
    """The exact area centroid of a polygon with rational vertices."""
    a = cx = cy = Fraction(0)
    n = len(points)
    for i in range(n):
        (x0, y0), (x1, y1) = points[i], points[(i + 1) % n]
        cross = Fraction(x0) * Fraction(y1) - Fraction(x1) * Fraction(y0)
        a += cross
        cx += (Fraction(x0) + Fraction(x1)) * cross
        cy += (Fraction(y0) + Fraction(y1)) * cross
    return cx / (3 * a), cy / (3 * a)


# --- edge names ------------------------------------------------------------------------------

#: The directions of the names ``top``, ``bottom``, ``left``, ``right`` in axes turned by
#: ``(cos, sin)``: the frame's up, down, left and right.
_DIRECTIONS: dict[str, Callable[[Number, Number], Point]] = {
    "top": lambda c, s: (-s, c),
    "bottom": lambda c, s: (s, -c),
    "left": lambda c, s: (-c, -s),
    "right": lambda c, s: (c, s),
}


def _exact(v: Number) -> Number:
    """An int as a Fraction, so that integer vertices are compared exactly."""
    return Fraction(v) if isinstance(v, int) else v


def _near(a: Number, b: Number, exact: bool, scale: Number = 1) -> bool:
    """Are ``a`` and ``b`` equal (exactly, or within the tolerance relative to ``scale``)?"""
    return a == b if exact else abs(a - b) <= EDGE_AXIS_TOLERANCE * max(1.0, abs(scale))


def _facing(points: Sequence[Point], d: Point) -> list[tuple[Number, int, Point, bool]]:
    """Edges whose outward normal is within ``EDGE_NAME_ANGLE_TOLERANCE`` of ``d``:
    ``(cos² of the angle, index, normal, exact)``."""
    out = []
    n = len(points)
    dd = dot(d, d)
    for i in range(n):
        (ax, ay), (bx, by) = points[i], points[(i + 1) % n]
        normal = (_exact(by) - _exact(ay), _exact(ax) - _exact(bx))
        exact = all(isinstance(v, Fraction) for v in (*normal, *d))
        nd = dot(normal, d)
        if nd <= 0:
            continue
        cos2 = nd * nd / (dot(normal, normal) * dd)
        if cos2 >= _EDGE_NAME_COS2:
            out.append((cos2, i, normal, exact))
    return out


def _parallel(u: Point, v: Point, exact: bool) -> bool:
    """Are the normals ``u`` and ``v`` parallel (exactly, or within the tolerance)?"""
    c = cross2(u, v)
    return c == 0 if exact else abs(c) <= EDGE_AXIS_TOLERANCE * math.sqrt(dot(u, u) * dot(v, v))


def _height(points: Sequence[Point], i: int, normal: Point, exact: bool) -> Number:
    """How far edge ``i`` lies along ``normal`` (scaled by ``|normal|`` when exact)."""
    h = dot(normal, points[i])
    return h if exact else float(h) / math.sqrt(float(dot(normal, normal)))


def _named_edge(points: Sequence[Point], name: str, axes: tuple[Number, Number]) -> int:
    """The edge ``top``/``bottom``/``left``/``right`` in axes turned by ``axes``: the one whose
    outward normal is nearest that direction (within the angle tolerance); of parallel
    nearest edges, the outermost."""
    n = len(points)
    facing = _facing(points, _DIRECTIONS[name](*(_exact(v) for v in axes)))
    if not facing:
        raise SceneFileError(
            f"the polygon has no {name} edge (none faces within "
            f"{EDGE_NAME_ANGLE_TOLERANCE:g} degrees of {name}); name the edge e0..e{n - 1}"
        )
    best = max(facing, key=lambda f: f[0])
    nearest = [f for f in facing if _near(f[0], best[0], f[3] and best[3])]
    exact = all(f[3] for f in nearest)
    tilted = [f for f in nearest if not _parallel(f[2], best[2], exact)]
    if tilted:
        both = " and ".join(f"e{i}" for i in sorted((best[1], tilted[0][1])))
        raise SceneFileError(
            f"{name} is ambiguous ({both} face equally near {name}); name the edge by index"
        )
    heights = sorted(((_height(points, f[1], best[2], exact), f[1]) for f in nearest), reverse=True)
    if len(heights) > 1 and _near(heights[0][0], heights[1][0], exact, heights[0][0]):
        both = " and ".join(f"e{i}" for i in sorted(h[1] for h in heights[:2]))
        raise SceneFileError(
            f"{name} is ambiguous ({both} are equally outermost); name the edge by index"
        )
    return heights[0][1]


def edge_of(
    points: Sequence[Point],
    name: str,
    edge_names: Sequence[tuple[str, int]] = (),
    axes: tuple[Number, Number] = (1, 0),
) -> int:
    """The index of the edge called ``name`` of a counter-clockwise polygon.

    ``e<i>`` is edge ``i`` (vertex ``i`` to ``i + 1``); ``edge_names`` adds a
    primitive's names.  ``top``/``bottom``/``left``/``right`` are read in the axes
    turned by ``axes = (cos, sin)`` (the table's, or the named frame the body is
    placed in): the edge whose outward normal is nearest that frame's up (down,
    left, right), accepted within
    :data:`~apo_sym.apo.scene_shapes.EDGE_NAME_ANGLE_TOLERANCE`; of parallel nearest
    edges, the outermost.  So an unturned body's outermost level edge facing up is
    its ``top``, and a small observation error does not lose the name.

    Raises
    ------
    SceneFileError
        No edge has that name, two edges face equally near the direction, or two
        parallel ones are equally outermost.

    Examples
    --------
    >>> square = [(0, 0), (2, 0), (2, 2), (0, 2)]
    >>> [edge_of([(Fraction(x), Fraction(y)) for x, y in square], n)
    ...  for n in ("bottom", "right", "top", "left", "e2")]
    [0, 1, 2, 3, 2]
    >>> edge_of(square, "top", axes=(0, 1))  # in a frame turned a quarter turn
    3
    >>> c, s = math.cos(0.001), math.sin(0.001)  # a small observation error
    >>> edge_of([(c * x - s * y, s * x + c * y) for x, y in square], "top")
    2
    """
    named = dict(edge_names)
    if name in named:
        return named[name]
    n = len(points)
    if name.startswith("e") and name[1:].isdigit():
        i = int(name[1:])
        if i < n:
            return i
        raise SceneFileError(f"edge {name!r} does not exist (the polygon has edges e0..e{n - 1})")
    if name not in _DIRECTIONS:
        known = ", ".join([*named, *_DIRECTIONS, f"e0..e{n - 1}"])
        raise SceneFileError(f"unknown edge {name!r} (edges: {known})")
    return _named_edge(points, name, axes)
