"""Finite motions of the object in a :class:`~apo_sym.Scene` and penetration checks.

A :class:`Translation` moves the object by a vector; a :class:`Rotation` turns it
about a centre.  A rotation is exact when it is given by the tangent of its half
angle ``t = tan(θ/2)`` as a rational (then ``cos θ = (1 − t²)/(1 + t²)`` and
``sin θ = 2t/(1 + t²)`` are rational, so exact scenes stay exact and the contacts
after the motion can be classified exactly); :meth:`Rotation.by_angle` gives a
float one.

Penetration is measured with shapely as the interior overlap area of the object
with each environment part; more than :data:`PENETRATION_AREA_TOLERANCE` is
penetration.  :func:`execute` checks the whole **sweep**, not only the end pose:

* a translation is checked exactly in shapely's float geometry: the region swept
  by each object edge is the convex hull of its start and end positions;
* a rotation by θ is sampled at ``N`` equal angle steps, with ``N`` the smallest
  count whose chord error ``r (1 − cos(θ / 2N))`` (``r`` the largest distance of an
  object vertex from the centre) is at most :data:`SWEEP_CHORD_TOLERANCE`; the region
  swept by an edge between consecutive samples is the hull of its two positions,
  after splitting the edge at its point nearest the centre (so each piece moves
  away from the centre monotonically; an edge turning about a point of its own
  would otherwise sweep a filled bow-tie).  The hull lies inside the true swept
  region except for a sliver no deeper than ``SWEEP_CHORD_TOLERANCE`` at the split
  point.  So a penetration is found unless it is shallower than
  ``SWEEP_CHORD_TOLERANCE`` everywhere, and a touching contact is mistaken for one only
  if the environment reaches within ``SWEEP_CHORD_TOLERANCE`` of a split point.  At most
  :data:`MAX_SWEEP_SAMPLES` samples are taken (more raises).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np
import shapely
from shapely.geometry import Polygon

from apo_sym.core.contact import Contact
from apo_sym.core.freedom import Sense
from apo_sym.errors import InvalidGeometryError, InvalidInputError
from apo_sym.exact import as_rational, is_exact_number
from apo_sym.geometry.poses import Pose
from apo_sym.geometry.scene import Part, Scene
from apo_sym.linalg import cos_sin_from_half_tan

__all__ = [
    "DEPTH_SAMPLE_SPACING",
    "MAX_SWEEP_SAMPLES",
    "PENETRATION_AREA_TOLERANCE",
    "SWEEP_CHORD_TOLERANCE",
    "Motion",
    "MotionResult",
    "Rotation",
    "Translation",
    "execute",
    "move",
    "penetration_area",
    "penetration_depth",
    "sweep_penetration_area",
    "sweep_penetration_depth",
]

#: Interior overlap area (scene units²) above which two parts penetrate.
PENETRATION_AREA_TOLERANCE = 1e-9
#: :func:`penetration_depth` samples boundaries inside the other body at this spacing
#: (scene units); the depth it reports is low by at most half of it.
DEPTH_SAMPLE_SPACING = 1e-3
#: Largest chord error (scene units) allowed when sampling a rotation's sweep.
SWEEP_CHORD_TOLERANCE = 1e-5
#: Upper bound on rotation sweep samples; a motion needing more is refused.
MAX_SWEEP_SAMPLES = 20000

Number = Fraction | float


def _coord(value: Any, what: str) -> Number:
    if is_exact_number(value):
        exact = as_rational(value, what)
        try:
            float(exact)  # the sweep is sampled in floats
        except OverflowError:
            raise InvalidInputError(
                f"{what} is too large for the float sweep ({len(str(abs(int(exact))))} digits)"
            ) from None
        return exact
    try:
        out = float(value)
    except OverflowError:
        out = math.inf
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"{what} must be a number, got {value!r}"[:200]) from exc
    if isinstance(value, bool) or not math.isfinite(out):
        raise InvalidInputError(f"{what} must be a finite number, got {value!r}")
    return out


def _vector(value: Any, what: str) -> tuple[Number, Number]:
    try:
        x, y = value
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"{what} must be a pair (x, y), got {value!r}") from exc
    return (_coord(x, f"{what} x"), _coord(y, f"{what} y"))


@dataclass(frozen=True)
class Translation:
    """Translate the object by ``vector``.

    >>> Translation((1, 0)).exact, Translation((0.5, 0)).exact
    (True, False)
    """

    vector: tuple[Number, Number]

    def __post_init__(self) -> None:
        object.__setattr__(self, "vector", _vector(self.vector, "translation vector"))

    @property
    def exact(self) -> bool:
        """True when the vector is exact."""
        return all(isinstance(v, Fraction) for v in self.vector)

    @property
    def distance(self) -> float:
        """The Euclidean length of the vector."""
        return math.hypot(float(self.vector[0]), float(self.vector[1]))

    @property
    def direction(self) -> tuple[float, float]:
        """The unit direction (floats); ``(0.0, 0.0)`` for a zero vector."""
        d = self.distance
        if d == 0:
            return (0.0, 0.0)
        return (float(self.vector[0]) / d, float(self.vector[1]) / d)

    def pose_after(self, pose: Pose, s: float | int = 1) -> Pose:
        """The object's pose after the fraction *s* of the motion."""
        return pose.shifted(self.vector[0] * s, self.vector[1] * s)


@dataclass(frozen=True)
class Rotation:
    """Rotate the object about ``centre`` by the angle ``2 atan(half_tan)`` (CCW positive).

    >>> r = Rotation((0, 0), Fraction(1, 2))
    >>> r.exact, r.cos_sin(), round(r.angle, 4)
    (True, (Fraction(3, 5), Fraction(4, 5)), 0.9273)
    >>> Rotation.by_angle((0, 0), -0.1).sense
    <Sense.CW: 'cw'>
    """

    centre: tuple[Number, Number]
    half_tan: Number

    def __post_init__(self) -> None:
        object.__setattr__(self, "centre", _vector(self.centre, "rotation centre"))
        object.__setattr__(self, "half_tan", _coord(self.half_tan, "rotation half-angle tangent"))

    @classmethod
    def by_angle(cls, centre: Sequence[Any], angle: float) -> Rotation:
        """A float rotation by *angle* radians, ``|angle| < π``."""
        a = float(_coord(angle, "rotation angle"))
        if not abs(a) < math.pi:
            raise InvalidInputError(f"rotation angle must lie in (-π, π), got {a!r}")
        return cls(centre, math.tan(a / 2))

    @property
    def exact(self) -> bool:
        """True when centre and angle are exact."""
        return isinstance(self.half_tan, Fraction) and all(
            isinstance(v, Fraction) for v in self.centre
        )

    @property
    def angle(self) -> float:
        """The rotation angle in radians (CCW positive)."""
        return 2 * math.atan(float(self.half_tan))

    @property
    def sense(self) -> Sense | None:
        """:class:`~apo_sym.core.freedom.Sense` ``CCW`` or ``CW``; None for a zero angle."""
        return Sense.CCW if self.half_tan > 0 else Sense.CW if self.half_tan < 0 else None

    def cos_sin(self) -> tuple[Number, Number]:
        """``(cos θ, sin θ)``: exact rationals for an exact rotation."""
        return cos_sin_from_half_tan(self.half_tan)

    def pose_after(self, pose: Pose, s: float | int = 1) -> Pose:
        """The object's pose after the fraction *s* of the motion (exact at ``s = 1``)."""
        if s == 1:
            c, si = self.cos_sin()
        else:
            a = self.angle * s
            c, si = math.cos(a), math.sin(a)
        return pose.then(c, si, self.centre)


#: A finite motion of a body: the one family of motion types (witnesses, macros,
#: task models and the execution check all use these two).
Motion = Translation | Rotation


def move(scene: Scene, motion: Motion) -> Scene:
    """The scene after *motion* of its object (no penetration check).

    >>> table = Part("table", [(-5, -1), (5, -1), (5, 0), (-5, 0)])
    >>> s = Scene(Part("block", [(0, 0), (1, 0), (1, 1), (0, 1)]), (table,))
    >>> move(s, Translation((0, 1))).obj.world[0]
    (Fraction(0, 1), Fraction(1, 1))
    """
    if not isinstance(motion, (Translation, Rotation)):
        raise InvalidInputError(f"motion must be a Translation or Rotation, got {motion!r}")
    return scene.with_object_pose(motion.pose_after(scene.obj.pose))


def _float_pts(part: Part) -> list[tuple[float, float]]:
    return [(float(x), float(y)) for x, y in part.world]


def _overlap(region: Any, environment: Sequence[Part]) -> float:
    return max((region.intersection(e.shape).area for e in environment), default=0.0)


def penetration_area(scene: Scene) -> float:
    """Largest interior overlap area of the object with an environment part.

    >>> table = Part("table", [(-5, -1), (5, -1), (5, 0), (-5, 0)])
    >>> sunk = Part("block", [(0, -1), (1, -1), (1, 1), (0, 1)], Pose(0, Fraction(1, 2)))
    >>> penetration_area(Scene(sunk, (table,)))
    0.5
    """
    return _overlap(scene.obj.shape, scene.environment)


def _areal(g: Any) -> Any:
    """The polygonal part of ``g``: a union that meets a piece only along a line or at a
    point (a vertex in a corner) is a GeometryCollection, which has no boundary."""
    if g.geom_type != "GeometryCollection":
        return g
    return shapely.union_all([p for p in shapely.get_parts(g) if p.area > 0])


def _deepest_inside(outer: Any, body: Any) -> float:
    """Largest distance from ``body``'s boundary of a point of ``outer``'s boundary in ``body``."""
    inner = outer.boundary.intersection(body)
    if inner.is_empty:
        return 0.0
    pts = shapely.get_coordinates(shapely.segmentize(inner, DEPTH_SAMPLE_SPACING))
    if len(pts) == 0:
        return 0.0
    return float(np.max(shapely.distance(shapely.points(pts), body.boundary)))


def penetration_depth(a: Any, b: Any) -> float:
    """How deep two bodies (shapely polygons) penetrate: the deepest point of either
    boundary inside the other body, as its distance to that body's boundary.

    A corner driven into a wall gives the corner's distance behind the wall -- the
    translation that would pull it out -- however small the overlap area; touching
    bodies give 0.  Boundaries are sampled at :data:`DEPTH_SAMPLE_SPACING` (vertices
    and edge crossings always included), so the result is low by at most half that
    spacing, and only where the deepest point lies inside an edge.

    Examples
    --------
    >>> from shapely.geometry import Polygon
    >>> wall = Polygon([(0, 0), (4, 0), (4, 1), (0, 1)])
    >>> corner = Polygon([(2, 0.9), (3, 1.9), (2, 2.9), (1, 1.9)])  # tip 0.1 below y = 1
    >>> round(penetration_depth(corner, wall), 9), corner.intersection(wall).area < 0.011
    (0.1, True)
    >>> penetration_depth(Polygon([(0, 1), (1, 1), (1, 2)]), wall)  # touching
    0.0
    """
    a, b = _areal(a), _areal(b)
    if a.is_empty or b.is_empty or not a.intersects(b):
        return 0.0
    return max(_deepest_inside(a, b), _deepest_inside(b, a))


def _rotation_samples(scene: Scene, motion: Rotation) -> int:
    cx, cy = (float(v) for v in motion.centre)
    r = max(math.hypot(x - cx, y - cy) for x, y in _float_pts(scene.obj))
    angle = abs(motion.angle)
    if angle == 0 or r <= SWEEP_CHORD_TOLERANCE:
        return 1
    # the angle whose chord sagitta at radius r is the tolerance: 2 acos(1 - h/r),
    # written 4 asin(sqrt(h / 2r)) so that it stays positive for radii far above 1/h
    step = 4 * math.asin(math.sqrt(SWEEP_CHORD_TOLERANCE / (2 * r)))
    if not (step > 0 and math.isfinite(r)):
        raise InvalidGeometryError(f"rotation at radius {r:.3g}: too far from its centre to sample")
    n = max(1, math.ceil(angle / step))
    if n > MAX_SWEEP_SAMPLES:
        raise InvalidGeometryError(
            f"rotation by {motion.angle:.3g} rad at radius {r:.3g} needs {n} sweep samples "
            f"(limit MAX_SWEEP_SAMPLES = {MAX_SWEEP_SAMPLES}); split the motion"
        )
    return n


def _split_at_feet(outline: list[tuple[float, float]], centre) -> list[float]:
    """Edge parameters of the feet of the perpendiculars from *centre* (or -1: none)."""
    cx, cy = centre
    feet = []
    for (ax, ay), (bx, by) in zip(outline, outline[1:] + outline[:1], strict=True):
        ux, uy = bx - ax, by - ay
        length2 = ux * ux + uy * uy
        if not (length2 > 0 and math.isfinite(length2)):
            feet.append(-1.0)  # an edge rounded to a point: nothing to split
            continue
        t = ((cx - ax) * ux + (cy - ay) * uy) / length2
        feet.append(t if 0 < t < 1 else -1.0)
    return feet


def _refined(outline: list[tuple[float, float]], feet: list[float]) -> list[tuple[float, float]]:
    out = []
    for (ax, ay), (bx, by), t in zip(outline, outline[1:] + outline[:1], feet, strict=True):
        out.append((ax, ay))
        if t > 0:
            out.append((ax + t * (bx - ax), ay + t * (by - ay)))
    return out


def _sample_outlines(scene: Scene, motion: Motion) -> list[list[tuple[float, float]]]:
    """Float outlines of the object at the sweep samples (start and end included)."""
    start = _float_pts(scene.obj)
    end = _float_pts(move(scene, motion).obj)
    if isinstance(motion, Translation):
        return [start, end]
    n = _rotation_samples(scene, motion)
    cx, cy = (float(v) for v in motion.centre)
    outlines = [start]
    for k in range(1, n):
        a = motion.angle * k / n
        c, s = math.cos(a), math.sin(a)
        outlines.append([(cx + c * (x - cx) - s * (y - cy), cy + s * (x - cx) + c * (y - cy))
                         for x, y in start])  # fmt: skip
    outlines.append(end)
    return outlines


def _swept_pieces(scene: Scene, motion: Motion) -> list[Any]:
    """Polygons whose union is the swept region: the sampled outlines and the hulls between."""
    outlines = _sample_outlines(scene, motion)
    pieces = [Polygon(o) for o in outlines]
    if isinstance(motion, Rotation):
        # split edges where they pass closest to the centre: each piece then moves
        # monotonically away from it and the hull of its two positions stays inside
        # the true sweep (up to the chord error)
        feet = _split_at_feet(outlines[0], tuple(float(v) for v in motion.centre))
        outlines = [_refined(o, feet) for o in outlines]
    quads = []
    for before, after in itertools.pairwise(outlines):
        m = len(before)
        quads += [(before[i], before[(i + 1) % m], after[i], after[(i + 1) % m]) for i in range(m)]
    hulls = shapely.convex_hull(shapely.multipoints(np.asarray(quads, dtype=float)))
    return [*pieces, *hulls]


def _swept_region(scene: Scene, motion: Motion) -> Any:
    """The region swept by the object (the union of :func:`_swept_pieces`)."""
    return shapely.union_all(_swept_pieces(scene, motion))


def sweep_penetration_area(scene: Scene, motion: Motion) -> float:
    """Largest overlap area of the region swept by the object with an environment part.

    Per environment part only the pieces of the sweep that meet it are united (an
    STR-tree query), so a long sampled rotation far from most of the environment
    stays cheap; the area is that of the whole sweep's overlap.
    """
    if not scene.environment:
        return 0.0
    pieces = _swept_pieces(scene, motion)
    tree = shapely.STRtree(pieces)
    worst = 0.0
    for part in scene.environment:
        near = tree.query(part.shape, predicate="intersects")
        if len(near):
            region = shapely.union_all([pieces[i] for i in near])
            worst = max(worst, region.intersection(part.shape).area)
    return worst


def sweep_penetration_depth(scene: Scene, motion: Motion) -> tuple[float, str | None]:
    """The deepest :func:`penetration_depth` of the region swept by the object into an
    environment part, and that part's name (None when the sweep touches nothing).

    >>> table = Part("table", [(-5, -1), (5, -1), (5, 0), (-5, 0)])
    >>> s = Scene(Part("block", [(0, 0), (1, 0), (1, 1), (0, 1)]), (table,))
    >>> sweep_penetration_depth(s, Rotation((1, 0), Fraction(1, 10)))[1]  # tips into the table
    'table'
    >>> sweep_penetration_depth(s, Translation((2, 0)))
    (0.0, None)
    """
    region = _swept_region(scene, motion)
    worst, name = 0.0, None
    for e in scene.environment:
        d = penetration_depth(region, e.shape)
        if d > worst:
            worst, name = d, e.name
    return worst, name


@dataclass(frozen=True)
class MotionResult:
    """Outcome of :func:`execute`.

    Attributes
    ----------
    scene
        The scene after the motion.
    sweep_penetration
        Largest overlap area of the swept region with an environment part.
    contacts
        The contacts detected after the motion.
    """

    scene: Scene
    sweep_penetration: float
    contacts: tuple[Contact, ...]

    @property
    def penetrates(self) -> bool:
        """True when the sweep overlaps the environment by more than the tolerance."""
        return self.sweep_penetration > PENETRATION_AREA_TOLERANCE


def execute(scene: Scene, motion: Motion) -> MotionResult:
    """Execute *motion*: check its sweep for penetration and detect the new contacts.

    Examples
    --------
    >>> table = Part("table", [(-5, -1), (5, -1), (5, 0), (-5, 0)])
    >>> s = Scene(Part("block", [(0, 0), (1, 0), (1, 1), (0, 1)]), (table,))
    >>> execute(s, Translation((1, 0))).penetrates  # sliding
    False
    >>> execute(s, Translation((0, -1))).penetrates
    True
    >>> r = execute(s, Rotation((1, 0), Fraction(-1, 10)))  # tip CW over the right corner
    >>> r.penetrates, len(r.contacts)
    (False, 1)
    """
    after = move(scene, motion)
    return MotionResult(after, sweep_penetration_area(scene, motion), after.contacts())
