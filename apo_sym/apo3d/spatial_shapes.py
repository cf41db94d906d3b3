"""The shapes of a spatial scene file: primitives, unions and meshes to exact solids.

Each shape becomes a tuple of exact :class:`~apo_sym.solids.ConvexPolyhedron`
pieces in the body's frame (lengths already in inches):

* ``box`` — one piece; ``hull`` — the exact convex hull of the points;
* ``prism`` — a polygon extruded along z (:func:`apo_sym.solids.prism`: a convex
  polygon is one piece, a non-convex simple one a piece per ear-clipping triangle);
* ``regular_prism`` — the planar file's regular polygon
  (:func:`~apo_sym.apo.scene_shapes.regular_polygon_points`, exact rational vertices on
  the circle) extruded;
* ``wedge`` — a right triangular prism, one piece;
* ``union`` — the pieces of each listed shape, together (pieces may touch or overlap);
* ``mesh`` — a convex STL or OBJ file, one piece (:mod:`apo_sym.apo3d.meshes`).

Examples
--------
>>> from apo_sym.apo.scene_reading import _Reader
>>> pieces = shape_pieces(_Reader("s"), {"wedge": {"length": 2, "width": 1, "height": 1}},
...                       "parts[0]")
>>> len(pieces), len(pieces[0].vertices), len(pieces[0].faces)
(1, 6, 5)
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping
from fractions import Fraction
from pathlib import Path
from typing import Any

from apo_sym.apo.scene_reading import _Problem, _Reader
from apo_sym.apo.scene_shapes import regular_polygon_points
from apo_sym.errors import ApoSymError, SceneFileError
from apo_sym.solids import ConvexPolyhedron, prism

__all__ = ["SHAPE_KEYS"]  # shape_pieces is the builder's step (it takes its reader)

#: The keys of a spatial shape in a scene file.
SHAPE_KEYS = ("box", "prism", "regular_prism", "wedge", "hull", "mesh", "union")

Pieces = tuple[ConvexPolyhedron, ...]


def _p3(reader: _Reader, value: Any, field: str) -> tuple[Fraction, Fraction, Fraction]:
    return (
        reader.length(value[0], f"{field}[0]"),
        reader.length(value[1], f"{field}[1]"),
        reader.length(value[2], f"{field}[2]"),
    )


def _box(reader: _Reader, r: Mapping[str, Any], f: str, base: Path) -> Pieces:
    size = _p3(reader, r["size"], f"{f}.size")
    if any(s <= 0 for s in size):
        raise reader.fail(f"{f}.size", "every edge length must be positive")
    if "corner" in r:
        lo = _p3(reader, r["corner"], f"{f}.corner")
    else:
        c = _p3(reader, r.get("centre", [0, 0, 0]), f"{f}.centre")
        lo = (c[0] - size[0] / 2, c[1] - size[1] / 2, c[2] - size[2] / 2)
    hi = tuple(a + s for a, s in zip(lo, size, strict=True))
    return (ConvexPolyhedron(itertools.product(*zip(lo, hi, strict=True))),)


def _shifted(pieces: Pieces, dz: Fraction) -> Pieces:
    if not dz:
        return pieces
    return tuple(ConvexPolyhedron([(x, y, z + dz) for x, y, z in p.vertices]) for p in pieces)


def _prism(reader: _Reader, r: Mapping[str, Any], f: str, base: Path) -> Pieces:
    poly = [
        (reader.length(p[0], f"{f}.polygon[{i}][0]"), reader.length(p[1], f"{f}.polygon[{i}][1]"))
        for i, p in enumerate(r["polygon"])
    ]
    height = reader.length(r["height"], f"{f}.height")
    solid = prism(poly, height)
    return _shifted(solid.pieces, reader.length(r.get("base", 0), f"{f}.base"))


def _regular_prism(reader: _Reader, r: Mapping[str, Any], f: str, base: Path) -> Pieces:
    pts = regular_polygon_points(r["sides"], reader.length(r["radius"], f"{f}.radius"))
    height = reader.length(r["height"], f"{f}.height")
    z0 = reader.length(r.get("base", 0), f"{f}.base")
    return (ConvexPolyhedron([(x, y, z) for x, y in pts for z in (z0, z0 + height)]),)


def _wedge(reader: _Reader, r: Mapping[str, Any], f: str, base: Path) -> Pieces:
    a, w, h = (reader.length(r[k], f"{f}.{k}") for k in ("length", "width", "height"))
    cx, cy, cz = _p3(reader, r.get("corner", [0, 0, 0]), f"{f}.corner")
    tri = [(Fraction(0), Fraction(0)), (a, Fraction(0)), (Fraction(0), h)]  # the x–z plane
    return (ConvexPolyhedron([(cx + x, cy + y, cz + z) for x, z in tri for y in (Fraction(0), w)]),)


def _hull(reader: _Reader, r: Any, f: str, base: Path) -> Pieces:
    return (ConvexPolyhedron([_p3(reader, p, f"{f}[{i}]") for i, p in enumerate(r)]),)


def _mesh(reader: _Reader, r: Mapping[str, Any], f: str, base: Path) -> Pieces:
    from apo_sym.apo3d.meshes import mesh_pieces

    scale = reader.number(r.get("scale", 1), f"{f}.scale") * reader.scale
    try:
        return mesh_pieces(base / r["file"], scale, f)
    except SceneFileError as exc:
        raise reader.fail(f, str(exc).removeprefix(f + ": ")) from None


def _union(reader: _Reader, r: Any, f: str, base: Path) -> Pieces:
    out: list[ConvexPolyhedron] = []
    for i, item in enumerate(r):
        out += shape_pieces(reader, item, f"{f}[{i}]", base)
    return tuple(out)


_BUILDERS = {
    "box": _box,
    "prism": _prism,
    "regular_prism": _regular_prism,
    "wedge": _wedge,
    "hull": _hull,
    "mesh": _mesh,
    "union": _union,
}


def shape_pieces(
    reader: _Reader, value: Mapping[str, Any], field: str, base: Path | None = None
) -> Pieces:
    """The convex pieces of the one shape in *value* (schema-valid), body frame, inches.

    *base* is the folder mesh paths are relative to (default the working directory).
    A problem is recorded on *reader* and raised as its ``_Problem``.
    """
    key = next(k for k in SHAPE_KEYS if k in value)
    try:
        return _BUILDERS[key](reader, value[key], f"{field}.{key}", base or Path())
    except _Problem:
        raise
    except ApoSymError as exc:  # a degenerate hull, a non-simple prism outline, ...
        raise reader.fail(f"{field}.{key}", str(exc)) from None
