"""Convex pieces of a part: what a physics engine can collide.

MuJoCo collides convex shapes only (a mesh is replaced by its convex hull), so a
non-convex part is given to it as a union of convex pieces.  A planar polygon is
cut into the triangles of its constrained Delaunay triangulation (shapely), and
neighbouring pieces are merged while their union stays convex (Hertel and
Mehlhorn's greedy rule, which keeps at most four times the fewest pieces); a
convex polygon is one piece.  Each piece becomes a prism, the planar polygon
extruded along Z (:func:`prism_vertices`).  A 3-D part is a union of convex
pieces too, given directly as vertex sets, so the model builder takes pieces and
does not care where they came from.

Examples
--------
An L-shaped part is two convex pieces that cover it exactly:

>>> from shapely.geometry import Polygon
>>> L = [(0, 0), (3, 0), (3, 1), (1, 1), (1, 2), (0, 2)]
>>> pieces = convex_pieces(L)
>>> len(pieces), round(sum(Polygon(p).area for p in pieces), 9) == Polygon(L).area
(2, True)
>>> convex_pieces([(0, 0), (2, 0), (2, 1), (0, 1)])
[((0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (0.0, 1.0))]
"""

from __future__ import annotations

from collections.abc import Sequence

import shapely
from shapely.geometry import Polygon

from apo_sym.errors import InvalidGeometryError

__all__ = ["CONVEXITY_TOLERANCE", "convex_pieces", "prism_vertices"]

#: A union of pieces counts as convex when its convex hull is larger by at most this
#: fraction of its area (unit: fraction of the area; float triangulation noise only).
CONVEXITY_TOLERANCE = 1e-9

Point = tuple[float, float]


def _ccw(points: Sequence[Sequence[float]]) -> tuple[Point, ...]:
    """The vertices as floats, counter-clockwise, without the closing repeat."""
    ring = Polygon([(float(x), float(y)) for x, y in points])
    if not ring.exterior.is_ccw:
        ring = Polygon(list(ring.exterior.coords)[::-1])
    return tuple((float(x), float(y)) for x, y in ring.exterior.coords[:-1])


def _is_convex(polygon: Polygon) -> bool:
    return polygon.convex_hull.area - polygon.area <= CONVEXITY_TOLERANCE * polygon.area


def _merged(a: Polygon, b: Polygon) -> Polygon | None:
    """The union of two pieces sharing an edge, if it is one convex polygon."""
    if a.intersection(b).length <= 0:  # meeting in a point only, or not at all
        return None
    union = shapely.union(a, b).simplify(0)
    if union.geom_type != "Polygon" or not _is_convex(union):
        return None
    return union


def convex_pieces(polygon: Sequence[Sequence[float]]) -> list[tuple[Point, ...]]:
    """Convex polygons (floats, counter-clockwise) whose union is the simple ``polygon``.

    Raises
    ------
    InvalidGeometryError
        The polygon is not simple or has no area.
    """
    shape = Polygon([(float(x), float(y)) for x, y in polygon])
    if not shape.is_valid or shape.area <= 0:
        raise InvalidGeometryError(f"cannot cut {list(polygon)!r} into convex pieces: not simple")
    if _is_convex(shape):
        return [_ccw(polygon)]
    pieces = list(shapely.constrained_delaunay_triangles(shape).geoms)
    merged = True
    while merged:
        merged = False
        for i in range(len(pieces)):
            for j in range(i + 1, len(pieces)):
                union = _merged(pieces[i], pieces[j])
                if union is not None:
                    pieces[i] = union
                    del pieces[j]
                    merged = True
                    break
            if merged:
                break
    return [_ccw(p.exterior.coords[:-1]) for p in pieces]


def prism_vertices(piece: Sequence[Point], bottom: float, top: float) -> list[float]:
    """The vertices of ``piece`` extruded from ``bottom`` to ``top`` (flat x, y, z list).

    >>> prism_vertices([(0, 0), (1, 0), (0, 1)], 0, 2)[:6]
    [0.0, 0.0, 0.0, 1.0, 0.0, 0.0]
    """
    return [float(c) for z in (bottom, top) for x, y in piece for c in (x, y, z)]
