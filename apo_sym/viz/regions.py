"""Rotation-centre regions as shapely geometry: the drawing path of :mod:`apo_sym.core.freedom`.

The exact regions live in :mod:`apo_sym.core.freedom`; this module turns them (or
float half-planes) into float shapely geometry clipped to a window, for drawing.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import shapely
from shapely.geometry import MultiPoint, Polygon, box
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
    """Clip *window* by float or exact half-planes with shapely (the drawing path).

    Returns the 2-D part of the region inside the window (a ``Polygon``, possibly
    empty).  Regions of lower dimension need exact data: use
    :func:`region_geometry`.

    >>> from apo_sym.core.freedom import rotation_centre_halfplanes
    >>> hp = rotation_centre_halfplanes([((0.0, 0.0), (0.0, 1.0))], "ccw")
    >>> region_polygon(hp, (-2, -1, 2, 1)).bounds
    (-2.0, -1.0, 0.0, 1.0)
    """
    xmin, ymin, xmax, ymax = float_window(window)
    geom: BaseGeometry = box(xmin, ymin, xmax, ymax)
    mx, my = (xmin + xmax) / 2, (ymin + ymax) / 2
    radius = math.hypot(xmax - xmin, ymax - ymin) / 2
    for h in halfplanes:
        a, b, c = float(h.a), float(h.b), float(h.c)
        norm = math.hypot(a, b)
        if norm == 0:
            raise InvalidInputError(f"half-plane {h!r} has a zero normal")
        nx, ny = a / norm, b / norm
        s = (a * mx + b * my + c) / norm  # signed distance of the window centre
        if s >= radius:
            continue
        if s <= -radius:
            return Polygon()
        qx, qy = mx - s * nx, my - s * ny  # foot of the centre on the boundary line
        tx, ty = -ny * 2 * radius, nx * 2 * radius
        ux, uy = nx * 3 * radius, ny * 3 * radius
        quad = Polygon(
            [
                (qx - tx, qy - ty),
                (qx + tx, qy + ty),
                (qx + tx + ux, qy + ty + uy),
                (qx - tx + ux, qy - ty + uy),
            ]
        )
        geom = shapely.intersection(geom, quad)
    return geom if isinstance(geom, Polygon) and geom.area > 0 else Polygon()
