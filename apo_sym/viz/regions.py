"""Rotation-centre regions as shapely geometry: the drawing path of :mod:`apo_sym.core.freedom`.

The exact regions live in :mod:`apo_sym.core.freedom`; this module turns them (or
float half-planes) into float shapely geometry clipped to a window, for drawing.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from shapely.geometry import MultiPoint, Polygon
from shapely.geometry.base import BaseGeometry

from apo_sym.core.freedom import CentreRegion, HalfPlane, float_window
from apo_sym.errors import InvalidInputError

__all__ = ["region_geometry", "region_polygon"]


def region_geometry(region: CentreRegion, window: Sequence[Any] | None = None) -> BaseGeometry:
    """The exact *region* clipped to *window* as shapely geometry (float coordinates).

    A ``Polygon`` for an area, a ``LineString`` for a line of centres, a ``Point``
    or an empty geometry.

    >>> from apo_sym.core.freedom import freedom_of
    >>> region_geometry(freedom_of([((0, 0), (0, 1))]).ccw).bounds
    (-1.0, -1.0, 0.0, 1.0)
    """
    verts = region.clipped_vertices(window)
    return MultiPoint([(float(x), float(y)) for x, y in verts]).convex_hull


def region_polygon(halfplanes: Sequence[HalfPlane], window: Sequence[Any]) -> BaseGeometry:
    """Clip *window* by float or exact half-planes in floating point (the drawing path).

    Returns the 2-D part of the region inside the window (a ``Polygon``, possibly
    empty).  Regions of lower dimension need exact data: use
    :func:`region_geometry`.

    The clipping is Sutherland-Hodgman on the convex window, one half-plane at a
    time, evaluating each vertex's signed distance to the boundary line.  Each step
    keeps a subset of the previous polygon (up to one rounding of a new vertex), so
    a region squeezed between opposite half-planes collapses to (nearly) zero area.
    Shapely's polygon overlay is not used: with a clipping edge collinear to an
    existing edge, GEOS can return the unclipped polygon.

    >>> from apo_sym.core.freedom import rotation_centre_halfplanes
    >>> hp = rotation_centre_halfplanes([((0.0, 0.0), (0.0, 1.0))], "ccw")
    >>> region_polygon(hp, (-2, -1, 2, 1)).bounds
    (-2.0, -1.0, 0.0, 1.0)
    """
    xmin, ymin, xmax, ymax = float_window(window)
    poly = [(xmin, ymin), (xmax, ymin), (xmax, ymax), (xmin, ymax)]
    for h in halfplanes:
        a, b, c = float(h.a), float(h.b), float(h.c)
        norm = math.hypot(a, b)
        if norm == 0 or not math.isfinite(norm) or not math.isfinite(c):
            raise InvalidInputError(f"half-plane {h!r} has a zero or non-finite normal")
        a, b, c = a / norm, b / norm, c / norm
        poly = _clip(poly, a, b, c)
        if len(poly) < 3:
            return Polygon()
    geom = Polygon(poly)
    return geom if geom.area > 0 else Polygon()


Outline = list[tuple[float, float]]


def _clip(poly: Outline, a: float, b: float, c: float) -> Outline:
    """The part of the convex polygon *poly* where ``a·x + b·y + c >= 0``."""
    out: Outline = []
    values = [a * x + b * y + c for x, y in poly]
    for i, (p, v) in enumerate(zip(poly, values, strict=True)):
        q, w = poly[i - 1], values[i - 1]  # the previous vertex
        if (v >= 0) != (w >= 0):
            t = w / (w - v)
            out.append((q[0] + t * (p[0] - q[0]), q[1] + t * (p[1] - q[1])))
        if v >= 0:
            out.append(p)
    return out
