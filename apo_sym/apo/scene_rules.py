"""Scene-file placement rules: a pose snapped against edges instead of solved by hand.

A pose gives ``x``, ``y`` and ``theta`` (in a named table ``frame`` if it says
so), then the rules of ``_RULES`` apply in that order, each when its key is
present:

``rest_on: shelf.top``
    move the part along that edge's outward normal until it rests on the edge;
    with ``side: bottom`` first turn it so that its own bottom edge lies flat on
    it (no angle to solve);
``touch: post.left``
    then slide it along the resting edge until it touches a second edge;
``offset: [dx, dy]``
    then move it by that much (e.g. lift a key frame off its contact);
``turn: {until: catch.bottom, sense: ccw, about: v0}``
    last, swing it about a point until it first touches an edge (or turn it
    by ``angle``).

A rule is a function ``(reader, value, field, ctx, at)`` that moves the
``_Placement`` ``at``; to add one, write it here, add it to ``_RULES`` in
its place in the order, and add its key to the pose in
:mod:`apo_sym.apo.scene_schema`.  Every rotation a rule computes is exact when
its cosine and sine are rational (``side`` where the two edges' lengths multiply to a
rational, and quarter turns); otherwise the pose is a float one.

Examples
--------
>>> from apo_sym.apo.scene_reading import _Reader
>>> square = ((Fraction(-1), Fraction(-1)), (Fraction(1), Fraction(-1)),
...           (Fraction(1), Fraction(1)), (Fraction(-1), Fraction(1)))
>>> floor = ((Fraction(0), Fraction(0)), (Fraction(9), Fraction(0)),
...          (Fraction(9), Fraction(2)), (Fraction(0), Fraction(2)))
>>> ctx = _Context("work table", {}, {"floor": (floor, (), (1, 0))}, square)
>>> _place(_Reader("s"), {"x": 4, "rest_on": "floor", "turn": {"angle": 90}}, "f", ctx)
ObservedPose(x=Fraction(4, 1), y=Fraction(3, 1), theta=Fraction(90, 1))
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

from apo_sym.apo.scene_reading import _num, _Reader
from apo_sym.apo.scene_shapes import EDGE_AXIS_TOLERANCE, edge_of
from apo_sym.apo.scene_spec import EdgeNames, Number, ObservedPose, Point, _exact_turn
from apo_sym.apo.units import point_text
from apo_sym.errors import SceneFileError
from apo_sym.linalg import cross2, dot

__all__ = ["SNAP_SLAB_TOLERANCE", "TURN_START_TOLERANCE"]

#: A rotation ``turn: {until: ...}`` must turn by more than this (radians) before the
#: first touch: a vertex already on the edge's line does not stop it.
TURN_START_TOLERANCE = 1e-9

#: A float-placed part's vertex this far beyond an end of the edge it snaps to still
#: counts as over it: float rounding (unit: dimensionless, a fraction of the edge's extent).
SNAP_SLAB_TOLERANCE = 1e-9

Edge = tuple[Point, Point]
#: A body a pose may snap to: its polygon (table frame), a primitive's edge names and the
#: ``(cos, sin)`` of the axes its ``top``/``bottom``/``left``/``right`` are read in.
Body = tuple[tuple[Point, ...], EdgeNames, tuple[Number, Number]]


@dataclass
class _Context:
    """What a pose may refer to: the table's frames, bodies by name, the part's own shape."""

    where: str  # "parts table" or "work table"
    frames: dict[str, ObservedPose]
    bodies: dict[str, Body]
    polygon: tuple[Point, ...] = ()
    edge_names: EdgeNames = ()
    hint: str = ""
    localised: frozenset[str] = frozenset()  # parts whose bodies are as localised

    def as_localised(self, ref: str) -> str:
        """`` (as localised)`` when the edge ``ref`` is on a part taken as localised."""
        body = ref if ref in self.bodies else ref.rpartition(".")[0] or ref
        return " (as localised)" if body in self.localised else ""


@dataclass
class _Placement:
    """A pose being placed: position, angle as written, ``(cos, sin)`` (exact or float),
    the exact rotation when known, the rules applied so far and the edge rested on."""

    x: Number
    y: Number
    theta: Number
    unit: str
    rotation: tuple[Fraction, Fraction] | None
    cs: tuple[Number, Number]
    rules: list[str] = field(default_factory=list)
    resting: Edge | None = None

    def apply(self, p: Sequence[Number]) -> Point:
        """A part-frame point in the table frame."""
        c, s = self.cs
        return (c * p[0] - s * p[1] + self.x, s * p[0] + c * p[1] + self.y)

    def world(self, polygon: Sequence[Point]) -> list[Point]:
        return [self.apply(p) for p in polygon]

    def pose(self) -> ObservedPose:
        """The placed pose: float coordinates where the rotation is inexact."""
        x, y = self.x, self.y
        if self.rotation is None and not isinstance(self.theta, Fraction):
            x, y = float(x), float(y)
        return ObservedPose(x, y, self.theta, self.unit, self.rotation, "; ".join(self.rules))


def _rotation(
    angle: Number, unit: str
) -> tuple[tuple[Fraction, Fraction] | None, tuple[Number, Number]]:
    """The exact rotation by ``angle`` if it is a quarter turn, and its ``(cos, sin)``."""
    exact = _exact_turn(angle, unit)
    return exact, exact or ObservedPose(0, 0, angle, unit).cos_sin()


# --- what a pose refers to ---------------------------------------------------------------------


def _named_frame(
    reader: _Reader, frames: Mapping[str, ObservedPose], name: str, field: str
) -> ObservedPose:
    """The table frame called ``name``."""
    if name not in frames:
        known = ", ".join(frames) or "none"
        raise reader.fail(f"{field}.frame", f"unknown frame {name!r} (frames here: {known})")
    return frames[name]


def _edge(reader: _Reader, ref: str, ctx: _Context, field: str) -> Edge:
    """The endpoints of a referenced edge ``body`` or ``body.edge`` (table frame); ``top``
    and the like are read in the axes of the frame the body is placed in."""
    body, _, name = ref.rpartition(".") if ref not in ctx.bodies else (ref, "", "top")
    if not body:
        body, name = name, "top"
    if body not in ctx.bodies:
        known = ", ".join(ctx.bodies) or "none"
        hint = f"; {ctx.hint}" if ctx.hint else ""
        raise reader.fail(
            field, f"unknown body {body!r} at the {ctx.where} (bodies: {known}{hint})"
        )
    pts, names, axes = ctx.bodies[body]
    try:
        i = edge_of(pts, name, names, axes)
    except SceneFileError as exc:
        raise reader.fail(field, f"{body}: {exc}") from None
    return pts[i], pts[(i + 1) % len(pts)]


def _written(reader: _Reader, value: Mapping[str, Any], field: str, ctx: _Context) -> _Placement:
    """The pose as written: ``x, y, theta``, in the named ``frame`` if there is one."""
    unit = reader.angle_unit
    x: Number = reader.length(value.get("x", 0), f"{field}.x")
    y: Number = reader.length(value.get("y", 0), f"{field}.y")
    theta: Number = reader.number(value.get("theta", 0), f"{field}.theta")
    rules = []
    if value.get("frame") is not None:
        frame = _named_frame(reader, ctx.frames, value["frame"], field)
        x, y = frame.apply((x, y))
        theta = frame.theta + theta
        rules.append(f"in frame {value['frame']}")
    return _Placement(x, y, theta, unit, *_rotation(theta, unit), rules)


# --- the rules ---------------------------------------------------------------------------------


def _rest_on(
    reader: _Reader, value: Mapping[str, Any], field: str, ctx: _Context, at: _Placement
) -> None:
    """``rest_on`` (and ``side``): along the edge's outward normal until resting on it."""
    a, b = at.resting = _edge(reader, value["rest_on"], ctx, f"{field}.rest_on")
    v = (b[0] - a[0], b[1] - a[1])
    normal = (v[1], -v[0])
    if "side" in value:
        _lay_on_side(reader, value, field, ctx, at, v)
    lowest = _lowest_over(at.world(ctx.polygon), (a, b), normal, normal)
    if lowest is None:
        raise reader.fail(
            f"{field}.rest_on",
            f"the part is not over the edge {value['rest_on']} (from {_pt(a)} to {_pt(b)}): "
            "resting on it, it would touch nothing (move x or y over it)",
        )
    lam = (dot(normal, a) - lowest) / dot(normal, normal)
    at.x, at.y = at.x + lam * normal[0], at.y + lam * normal[1]
    side = f" side {value['side']}" if "side" in value else ""
    at.rules.append(f"rest_on {value['rest_on']}{side}{ctx.as_localised(value['rest_on'])}")


def _lay_on_side(
    reader: _Reader,
    value: Mapping[str, Any],
    field: str,
    ctx: _Context,
    at: _Placement,
    v: Point,
) -> None:
    """``side``: the rotation that lays the part's own edge flat on an edge along ``v``."""
    if "theta" in value:
        raise reader.fail(f"{field}.theta", "give either theta or side (side sets it)")
    try:
        i = edge_of(ctx.polygon, value["side"], ctx.edge_names)
    except SceneFileError as exc:
        raise reader.fail(f"{field}.side", str(exc)) from None
    p, q = ctx.polygon[i], ctx.polygon[(i + 1) % len(ctx.polygon)]
    u = (q[0] - p[0], q[1] - p[1])
    k2 = dot(u, u) * dot(v, v)
    k = _exact_sqrt(k2)
    if k is not None:
        at.rotation = (-dot(u, v) / k, -cross2(u, v) / k)
        at.cs = at.rotation
    else:
        kf = math.sqrt(float(k2))
        at.rotation, at.cs = None, (-float(dot(u, v)) / kf, -float(cross2(u, v)) / kf)
    at.theta = _angle_of(at.cs, at.unit)


def _touch(
    reader: _Reader, value: Mapping[str, Any], field: str, ctx: _Context, at: _Placement
) -> None:
    """``touch``: slide along the resting edge until touching a second edge."""
    a, b = _edge(reader, value["touch"], ctx, f"{field}.touch")
    assert at.resting is not None  # the schema makes touch need rest_on, which comes first
    (ra, rb) = at.resting
    v = (rb[0] - ra[0], rb[1] - ra[1])
    n2 = (b[1] - a[1], a[0] - b[0])
    along = dot(n2, v)
    if along == 0 or (not isinstance(along, Fraction) and abs(along) < 1e-12):
        raise reader.fail(
            f"{field}.touch",
            f"{value['touch']} is parallel to {value['rest_on']}: sliding along "
            "the resting edge never reaches it",
        )
    lowest = _lowest_over(at.world(ctx.polygon), (a, b), n2, v)
    if lowest is None:
        raise reader.fail(
            f"{field}.touch",
            f"sliding along {value['rest_on']}, the part passes the edge {value['touch']} "
            f"(from {_pt(a)} to {_pt(b)}) without touching it",
        )
    mu = (dot(n2, a) - lowest) / along
    at.x, at.y = at.x + mu * v[0], at.y + mu * v[1]
    at.rules.append(f"touch {value['touch']}{ctx.as_localised(value['touch'])}")


def _offset(
    reader: _Reader, value: Mapping[str, Any], field: str, ctx: _Context, at: _Placement
) -> None:
    """``offset``: move by ``[dx, dy]``."""
    dx, dy = reader.point(value["offset"], f"{field}.offset")
    at.x, at.y = at.x + dx, at.y + dy
    at.rules.append(f"offset ({_num(dx / reader.scale)}, {_num(dy / reader.scale)})")  # as written


def _turn(
    reader: _Reader, value: Mapping[str, Any], field: str, ctx: _Context, at: _Placement
) -> None:
    """``turn``: rotate about a point by an angle, or until the part first touches an edge."""
    t = value["turn"]
    about = t.get("about", "origin")
    cx, cy = _turn_centre(reader, about, field, ctx, at)
    angle = _turn_angle(reader, t, (cx, cy), field, ctx, at)
    turn, (tc, ts) = _rotation(angle, at.unit)
    (c, s), x, y = at.cs, at.x, at.y
    at.x, at.y = cx + tc * (x - cx) - ts * (y - cy), cy + ts * (x - cx) + tc * (y - cy)
    at.cs = (tc * c - ts * s, ts * c + tc * s)
    at.rotation = at.cs if (turn is not None and at.rotation is not None) else None  # type: ignore[assignment]
    at.theta = at.theta + angle
    how = f"{t['sense']} until {t['until']}" if "until" in t else f"{_num(angle)} {at.unit}"
    at.rules.append(f"turn {how} about {about}")


def _turn_centre(reader: _Reader, about: Any, field: str, ctx: _Context, at: _Placement) -> Point:
    """The point a ``turn`` is about: ``[x, y]``, ``origin`` or vertex ``v<i>``."""
    if isinstance(about, list):
        return reader.point(about, f"{field}.turn.about")
    if about == "origin":
        return at.x, at.y
    i = int(about[1:])
    if i >= len(ctx.polygon):
        raise reader.fail(
            f"{field}.turn.about", f"vertex {about} does not exist (v0..v{len(ctx.polygon) - 1})"
        )
    return at.apply(ctx.polygon[i])


def _turn_angle(
    reader: _Reader, t: Mapping[str, Any], centre: Point, field: str, ctx: _Context, at: _Placement
) -> Number:
    """The angle of a ``turn``: as given, or until the first touch (angle unit)."""
    if "until" not in t:
        return reader.number(t["angle"], f"{field}.turn.angle")
    edge = _edge(reader, t["until"], ctx, f"{field}.turn.until")
    rad = _first_touch(at.world(ctx.polygon), centre, edge, t["sense"] == "ccw")
    if rad is None:
        about = t.get("about", "origin")
        raise reader.fail(
            f"{field}.turn.until", f"turning {t['sense']} about {about} never touches {t['until']}"
        )
    return math.degrees(rad) if at.unit == "deg" else rad


#: The placement rules, in the order they apply: pose key -> rule.
_RULES: dict[str, Callable[[_Reader, Mapping[str, Any], str, _Context, _Placement], None]] = {
    "rest_on": _rest_on,
    "touch": _touch,
    "offset": _offset,
    "turn": _turn,
}


def _place(reader: _Reader, value: Mapping[str, Any], field: str, ctx: _Context) -> ObservedPose:
    """The pose ``value`` (a storage pose or a key frame) placed by its rules; a
    ``rest_on`` that no ``touch`` places along its edge needs ``x`` or ``y`` (where along
    the edge), which would otherwise silently be 0."""
    at = _written(reader, value, field, ctx)
    for key, rule in _RULES.items():
        if key in value:
            rule(reader, value, field, ctx, at)
    if "rest_on" in value and "touch" not in value and "x" not in value and "y" not in value:
        raise reader.fail(
            field,
            f"rest_on {value['rest_on']} needs x (or y): where along the edge the part "
            "rests (or touch: a second edge to slide to)",
        )
    return at.pose()


# --- exact and float geometry of the rules -----------------------------------------------------


def _pt(p: Point) -> str:
    """A point (inch) as a message shows it, in the scene's unit."""
    return point_text(p, "g")


def _lowest_over(world: Sequence[Point], edge: Edge, n: Point, v: Point) -> Number | None:
    """The least ``n · p`` over the points ``p`` of the polygon ``world`` whose line along
    ``v`` crosses the segment ``edge``: the first points to meet the edge when the
    polygon moves along ``v`` (None if the polygon passes the segment by).  Those points
    lie in the slab across ``v`` that the segment spans; the least is at a vertex inside
    it or where an edge crosses the slab's sides."""
    across = (-v[1], v[0])
    lo, hi = sorted((dot(across, edge[0]), dot(across, edge[1])))
    if not all(isinstance(c, Fraction) for p in (*world, *edge, v) for c in p):
        slack = SNAP_SLAB_TOLERANCE * max(1.0, abs(float(hi - lo)))  # float rounding
        lo, hi = lo - slack, hi + slack
    heights = [dot(n, p) for p in world if lo <= dot(across, p) <= hi]
    for p, q in zip(world, [*world[1:], world[0]], strict=True):
        tp, tq = dot(across, p), dot(across, q)
        for side in (lo, hi):
            if (tp - side) * (tq - side) < 0:
                f = (side - tp) / (tq - tp)
                heights.append(dot(n, (p[0] + f * (q[0] - p[0]), p[1] + f * (q[1] - p[1]))))
    return min(heights, default=None)


def _exact_sqrt(q: Number) -> Fraction | None:
    if not isinstance(q, Fraction) or q < 0:
        return None
    n, d = math.isqrt(q.numerator), math.isqrt(q.denominator)
    return Fraction(n, d) if n * n == q.numerator and d * d == q.denominator else None


def _angle_of(cs: tuple[Number, Number], unit: str) -> Number:
    """The angle of an exact or float rotation: an exact Fraction for a quarter turn."""
    for q, turn in enumerate([(1, 0), (0, 1), (-1, 0), (0, -1)]):
        if cs[0] == turn[0] and cs[1] == turn[1]:
            return (
                Fraction(90 * (q if q < 3 else -1))
                if unit == "deg"
                else (Fraction(0) if q == 0 else math.pi / 2 * (q if q < 3 else -1))
            )
    rad = math.atan2(float(cs[1]), float(cs[0]))
    return math.degrees(rad) if unit == "deg" else rad


def _solve_turn(r: Point, n: Point, offset: float, ccw: bool) -> list[float]:
    """Angles φ (in the sense, in (0, 2π)) with ``n · R(φ) r + offset = 0``."""
    a = float(n[0] * r[0] + n[1] * r[1])
    b = float(n[1] * r[0] - n[0] * r[1])
    size = math.hypot(a, b)
    if size == 0 or abs(offset) > size:
        return []
    base, spread = math.atan2(b, a), math.acos(max(-1.0, min(1.0, -offset / size)))
    out = []
    for phi in (base + spread, base - spread):
        phi = phi % (2 * math.pi) if ccw else -((-phi) % (2 * math.pi))
        if abs(phi) > TURN_START_TOLERANCE:
            out.append(phi)
    return out


def _on_segment(p: Sequence[float], a: Point, b: Point) -> bool:
    d = (float(b[0] - a[0]), float(b[1] - a[1]))
    t = ((p[0] - float(a[0])) * d[0] + (p[1] - float(a[1])) * d[1]) / (d[0] ** 2 + d[1] ** 2)
    return -EDGE_AXIS_TOLERANCE <= t <= 1 + EDGE_AXIS_TOLERANCE


def _rotated(
    centre: tuple[float, float], r: tuple[float, float], phi: float
) -> tuple[float, float]:
    """``centre + R(φ) r`` in floats."""
    return (
        centre[0] + math.cos(phi) * r[0] - math.sin(phi) * r[1],
        centre[1] + math.sin(phi) * r[0] + math.cos(phi) * r[1],
    )


def _first_touch(world: Sequence[Point], centre: Point, edge: Edge, ccw: bool) -> float | None:
    """The smallest turn (radians, signed by the sense) of the polygon ``world`` about
    ``centre`` at which a vertex of it meets the edge, or an end of the edge meets one
    of its sides; None if it never does."""
    (ax, ay), (bx, by) = edge
    c = (float(centre[0]), float(centre[1]))
    n = (float(by - ay), float(ax - bx))
    found: list[float] = []
    for px, py in world:  # a vertex of the turning polygon meets the edge
        r = (float(px) - c[0], float(py) - c[1])
        for phi in _solve_turn(r, n, n[0] * (c[0] - float(ax)) + n[1] * (c[1] - float(ay)), ccw):
            if _on_segment(_rotated(c, r, phi), (ax, ay), (bx, by)):
                found.append(phi)
    m = len(world)
    for q in edge:  # an end of the edge meets a side of the turning polygon
        r = (float(q[0]) - c[0], float(q[1]) - c[1])
        for i in range(m):
            p0, p1 = world[i], world[(i + 1) % m]
            side = (float(p1[1] - p0[1]), float(p0[0] - p1[0]))
            offset = side[0] * (c[0] - float(p0[0])) + side[1] * (c[1] - float(p0[1]))
            for psi in _solve_turn(r, side, offset, not ccw):
                if _on_segment(_rotated(c, r, psi), p0, p1):
                    found.append(-psi)
    return min(found, key=abs, default=None)
