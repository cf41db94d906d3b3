"""Scene-file shapes: the polygon primitives and the names of a polygon's edges.

A part, a fixture or a table outline is a vertex list (``polygon``) or a
primitive given by its dimensions: ``rectangle``, ``regular_polygon``,
``l_shape``.  Each primitive is one builder in ``_PRIMITIVES`` (its key is
the primitive's key in the file) that returns the polygon and the primitive's
own edge names; to add one, write its builder here and its schema in
:mod:`apo_sym.apo.scene_schema`.

Edge names (:func:`edge_of`) are ``top``, ``bottom``, ``left``, ``right`` (the
outermost horizontal or vertical edge facing that way), ``e0``, ``e1``, ...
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
from apo_sym.linalg import cos_sin_from_half_tan

__all__ = [
    "EDGE_AXIS_TOLERANCE",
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
#: An edge of a body placed at an inexact (float) rotation counts as horizontal or
#: vertical for the names ``top``, ``bottom``, ``left``, ``right`` when its slope is
#: below this (unit: dimensionless, a slope); exact bodies are compared exactly.
EDGE_AXIS_TOLERANCE = 1e-9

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


def _level(u: Number, w: Number, exact: bool) -> bool:
    """Is the component ``u`` zero (exactly, or relative to ``w`` within the tolerance)?"""
    return u == 0 if exact else abs(u) <= EDGE_AXIS_TOLERANCE * abs(w)


def _axis_edges(points: Sequence[Point]) -> dict[str, list[tuple[Number, int]]]:
    """Candidate edges for top/bottom/left/right: ``(height along the normal, index)``."""
    out: dict[str, list[tuple[Number, int]]] = {"top": [], "bottom": [], "left": [], "right": []}
    n = len(points)
    for i in range(n):
        (ax, ay), (bx, by) = points[i], points[(i + 1) % n]
        dx, dy = bx - ax, by - ay
        exact = all(isinstance(v, Fraction) for v in (dx, dy))

        if _level(dy, dx, exact):
            out["bottom" if dx > 0 else "top"].append((-ay if dx > 0 else ay, i))
        elif _level(dx, dy, exact):
            out["right" if dy > 0 else "left"].append((ax if dy > 0 else -ax, i))
    return out


def edge_of(points: Sequence[Point], name: str, edge_names: Sequence[tuple[str, int]] = ()) -> int:
    """The index of the edge called ``name`` of a counter-clockwise polygon.

    ``e<i>`` is edge ``i`` (vertex ``i`` to ``i + 1``); ``top``/``bottom`` are the
    highest/lowest horizontal edge facing up/down, ``left``/``right`` the outermost
    vertical edge facing that way; ``edge_names`` adds a primitive's names.

    Raises
    ------
    SceneFileError
        No edge has that name, or two edges are equally outermost.

    Examples
    --------
    >>> square = [(0, 0), (2, 0), (2, 2), (0, 2)]
    >>> [edge_of([(Fraction(x), Fraction(y)) for x, y in square], n)
    ...  for n in ("bottom", "right", "top", "left", "e2")]
    [0, 1, 2, 3, 2]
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
    if name not in ("top", "bottom", "left", "right"):
        known = ", ".join([*named, "top", "bottom", "left", "right", f"e0..e{n - 1}"])
        raise SceneFileError(f"unknown edge {name!r} (edges: {known})")
    candidates = sorted(_axis_edges(points)[name], key=lambda c: c[0], reverse=True)
    if not candidates:
        raise SceneFileError(f"the polygon has no {name} edge; name the edge e0..e{n - 1}")
    if len(candidates) > 1 and candidates[0][0] == candidates[1][0]:
        both = " and ".join(f"e{c[1]}" for c in candidates[:2])
        raise SceneFileError(f"{name} is ambiguous ({both} are level); name the edge by index")
    return candidates[0][1]
