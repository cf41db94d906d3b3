"""The controllers that execute a robot command in the simulation, each written once.

A command moves the tool along a :class:`Path` -- a straight :func:`line` or a
:func:`turn` about a fixed centre -- parameterised by its length (inch) or angle
(radians).  Four controllers follow paths:

:func:`position_move`
   Position control: the tool follows the path exactly, with a smooth speed
   profile, whatever it meets.  Approach, transfer, lifts, descents, detaching
   moves, free moves; and every command of the open-loop program.
:func:`guarded_move`
   Move until contact: the tool follows the path at ``move_speed``, then the last
   ``slow_distance`` before the planned contact at ``contact_speed``, and stops
   when the reaction against the motion (the force opposing a translation, the
   torque about a rotation's centre per unit lever arm) exceeds ``guard_force``;
   it may run ``overshoot`` past the planned end to find the contact.  The wrist
   is compliant in the directions the motion does not command (across a
   translation and in rotation, in both directions of the plane during a turn;
   zero force is the target): a snug part that meets an edge yields to it instead
   of being driven into it.  An insertion (a guarded move that expects no contact
   against it, only walls it slides between) that lands on the edge of its opening
   holds, and slides across, away from the side the contact is on (found from the
   wrist's torque and the part's leading face), until the reaction drops, then goes
   on.
:func:`compliant_slide`
   Slide along a contact: a translation that keeps the maintained contacts closed
   with ``contact_force`` along their normals (impedance control of the tool
   across the motion), ending like a guarded move when it also establishes a
   contact that resists it (the friction of the kept contacts, their Coulomb
   coefficient -- :meth:`~apo_sym.physics.world.World.contact_friction` -- times
   their force, is not taken for that reaction).
:func:`compliant_rotation`
   Rotate about a contact: a turn about the kept contact whose position across
   the motion is controlled to keep ``contact_force`` on that contact, ending on
   the torque of the established contact.

The compliance is an admittance: each control period the tool is moved by
``admittance · (F − F*) · period`` in the compliant directions, ``F`` the contact
force on the held part as the wrist's sensor reads it (low-pass filtered with the
time constant ``sensor_timeconst``), ``F*`` the target, up to the wrist's travel
(``wrist_travel``, ``wrist_turn``).  Every controller
stops early on a jam (a contact force above ``force_limit``) or a penetration
beyond :data:`~apo_sym.physics.parameters.PENETRATION_TOLERANCE`, and reports how
and where it ended (:class:`ControlOutcome`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from apo_sym.physics.parameters import PENETRATION_TOLERANCE, PhysicsParameters
from apo_sym.physics.world import World

__all__ = [
    "CONTROLLERS",
    "ControlOutcome",
    "Path",
    "compliant_rotation",
    "compliant_slide",
    "guarded_move",
    "line",
    "position_move",
    "turn",
]

_BAND_SETTLE = 0.1  # s a compliant move may take to bring the force into its band


@dataclass(frozen=True)
class Path:
    """A tool path: from ``start`` (``x, y, z, theta``; inch, radians) along a line to
    ``end``, or about ``centre`` by the signed ``angle``."""

    start: np.ndarray
    end: np.ndarray
    centre: tuple[float, float] | None = None
    angle: float = 0.0

    @property
    def length(self) -> float:
        """The path's length: inches (line) or radians (turn)."""
        if self.centre is not None:
            return abs(self.angle)
        return float(np.linalg.norm(self.end[:3] - self.start[:3]))

    def at(self, s: float) -> np.ndarray:
        """The tool pose a parameter ``s`` along the path (``s`` may exceed the length)."""
        if self.centre is None:
            length = self.length
            if length == 0:
                return self.end.copy()
            return self.start + (self.end - self.start) * (s / length)
        a = math.copysign(s, self.angle)
        (cx, cy), co, si = self.centre, math.cos(a), math.sin(a)
        x, y = self.start[0] - cx, self.start[1] - cy
        return np.array(
            [cx + co * x - si * y, cy + si * x + co * y, self.start[2], self.start[3] + a]
        )

    def twist(self, point: np.ndarray) -> np.ndarray:
        """The unit motion at a tool ``point``: ``(vx, vy, omega)`` per unit of ``s``."""
        if self.centre is None:
            d = (self.end - self.start)[:2]
            norm = float(np.linalg.norm(d))
            return np.array([*(d / norm), 0.0]) if norm else np.zeros(3)
        w = math.copysign(1.0, self.angle)
        rx, ry = point[:2] - np.asarray(self.centre)
        return np.array([-w * ry, w * rx, w])


def line(start: np.ndarray, end: np.ndarray) -> Path:
    """The straight path from ``start`` to ``end`` (angle and all)."""
    return Path(np.asarray(start, float).copy(), np.asarray(end, float).copy())


def turn(start: np.ndarray, centre: tuple[float, float], angle: float) -> Path:
    """The turn of the tool about ``centre`` by ``angle`` (radians, CCW positive)."""
    start = np.asarray(start, float).copy()
    path = Path(start, start, (float(centre[0]), float(centre[1])), float(angle))
    return Path(start, path.at(abs(angle)), path.centre, path.angle)


@dataclass(frozen=True)
class ControlOutcome:
    """How a controller ended.

    Attributes
    ----------
    controller
        Its name (a key of :data:`CONTROLLERS`).
    stop
        ``"end"`` (the planned end reached), ``"contact"`` (a guarded stop),
        ``"no contact"`` (the expected contact not found by the end of the
        overshoot), ``"jam"`` (force limit), ``"penetration"``, ``"unstable"`` (the
        simulation diverged) or ``"stuck"`` (an
        insertion that slid the wrist's whole travel without getting off the edge it
        rests on, or any move still running after twice the time its path takes at
        ``contact_speed``).
    travelled
        How far along the path it went (inch or radians).
    band
        For a compliant move, the smallest and largest maintained contact force (N)
        while it ran (after the first ``0.1`` s); else None.
    """

    controller: str
    stop: str
    travelled: float
    band: tuple[float, float] | None = None


@dataclass(frozen=True)
class _Mode:
    """What a controller does besides following the path."""

    name: str
    speed: float  # inch/s (a turn: of its farthest point)
    guard: float | None = None  # stop threshold of the reaction along the motion
    contact_at: float | None = None  # fraction of the path where the contact is met
    search: bool = False  # an insertion: slide off an edge it lands on
    comply: np.ndarray | None = None  # compliant translation directions (rows, world)
    comply_turn: bool = False  # compliant in rotation about the tool
    target: np.ndarray | None = None  # target contact force on the part (N, world)
    band_axis: np.ndarray | None = None  # the direction whose force is kept in the band


def _profile(
    s: float, fast: float, slow: float, zone: tuple[float, float], a: float, end: float, dt: float
) -> float:
    """The rate at ``s``: up a ramp of acceleration ``a`` to ``fast``, ``slow`` inside
    ``zone`` (ramping down before it, up after it), and down a ramp to stop at ``end``
    (infinite: no braking)."""
    up = math.sqrt(2 * a * max(s, 0.0)) + a * dt
    before, after = zone
    if s < before:
        cap = slow + math.sqrt(2 * a * (before - s))
    elif s > after:
        cap = slow + math.sqrt(2 * a * (s - after))
    else:
        cap = slow
    down = math.sqrt(2 * a * max(end - s, 0.0)) if math.isfinite(end) else math.inf
    return min(fast, cap, up, down)


def _radius(world: World, path: Path) -> float:
    """The largest distance (inch) from a turn's centre to the held part or the tool."""
    points = [world.tool[:2]]
    if world.held is not None:
        points += list(np.asarray(world.footprint(world.held).exterior.coords))
    return max(1e-3, max(math.dist(p, path.centre) for p in points))  # type: ignore[arg-type]


def _apply(pose: np.ndarray, offset: np.ndarray) -> np.ndarray:
    """``pose`` moved by the compliance ``offset`` (dx, dy, dtheta about the tool point)."""
    return pose + np.array([offset[0], offset[1], 0.0, offset[2]])


def _follow(world: World, path: Path, mode: _Mode) -> ControlOutcome:
    """Follow ``path`` under ``mode`` until it ends, stops on contact, or fails.

    Lengths along a turn are the arc of its farthest point (``scale`` inches per
    radian).  A guarded path slows to ``contact_speed`` over its last
    ``slow_distance``, where its guard is armed (before, friction along kept
    contacts is no contact to stop on; a real obstruction there is a jam), runs up
    to ``overshoot`` past its end and stops on the guard; any other path brakes to
    stop at its end.
    """
    params = world.params
    dt = params.control_period
    scale = 1.0 if path.centre is None else _radius(world, path)
    end = path.length * scale
    meet = end * (1.0 if mode.contact_at is None else mode.contact_at)
    slow_from = max(0.0, meet - params.slow_distance)
    if mode.guard is not None:  # slow from before the contact on; armed there
        limit, brake, zone = end + params.overshoot, math.inf, (slow_from, math.inf)
    elif mode.contact_at is not None:  # slow through the contact, then on to the end
        limit, brake = end, end
        zone = (slow_from, meet + params.slow_distance)
    else:
        limit, brake, zone, slow_from = end, end, (math.inf, math.inf), math.inf
    s, offset, sensed = 0.0, np.zeros(3), world.wrench()
    smoothing = dt / (dt + params.sensor_timeconst)
    band = [math.inf, -math.inf] if mode.band_axis is not None else None
    elapsed = 0.0
    held = 0.0  # an insertion resting on an edge: the way (±1) it slides off, else 0
    # a watchdog: twice the time the whole path takes at contact speed, and a second
    deadline = 2 * limit / min(mode.speed, params.contact_speed) + 1.0
    while True:
        rate = _profile(s, mode.speed, params.contact_speed, zone, params.acceleration, brake, dt)
        s = min(s + rate * dt, limit) if not held else s
        world.command(_apply(path.at(s / scale), offset))
        world.advance()
        elapsed += dt
        w = world.watch
        if w.unstable:
            return ControlOutcome(mode.name, "unstable", s / scale, _band(band))
        if w.force > params.force_limit:
            return ControlOutcome(mode.name, "jam", s / scale, _band(band))
        if w.penetration > PENETRATION_TOLERANCE:
            return ControlOutcome(mode.name, "penetration", s / scale, _band(band))
        wrench = world.wrench()
        sensed += (wrench - sensed) * smoothing  # the force sensor's low-pass filter
        armed = mode.guard is not None and s >= slow_from
        if armed and _reaction(wrench, path, world, mode) >= mode.guard:
            return ControlOutcome(mode.name, "contact", s / scale, _band(band))
        if mode.search:
            held, offset = _search(world, path, wrench, offset, held)
            if held and np.linalg.norm(offset[:2]) >= params.wrist_travel * (1 - 1e-9):
                return ControlOutcome(mode.name, "stuck", s / scale, _band(band))
        if elapsed > deadline:
            return ControlOutcome(mode.name, "stuck", s / scale, _band(band))
        if band is not None and elapsed > _BAND_SETTLE:
            f = float(sensed[:2] @ mode.band_axis)
            band[0], band[1] = min(band[0], f), max(band[1], f)
        if s >= limit:
            stop = "end" if mode.guard is None else "no contact"
            return ControlOutcome(mode.name, stop, s / scale, _band(band))
        offset = _bounded(offset + _admittance(sensed, mode, params) * dt, params)


def _search(
    world: World, path: Path, wrench: np.ndarray, offset: np.ndarray, held: float
) -> tuple[float, np.ndarray]:
    """An insertion that meets a reaction against it rests on the edge of the opening:
    it holds while the reaction exceeds ``guard_force`` and slides across, away from
    the side the contact is on, at ``contact_speed``; it goes on once the reaction has
    dropped to half of that.  Returns the way it slides (``held``: ±1 along the
    direction across the motion, decided when the hold begins; 0 when not holding)
    and the new compliance offset.

    The side is where the contact point is across the motion: on the part's leading
    face, a distance ``lead`` ahead of the tool, the torque ``τ`` about the tool of
    the force ``F`` puts it at ``u = (τ − lead (d × F)) / (a × F)`` along the
    direction ``a`` across the motion ``d``.
    """
    p = world.params
    reaction = _reaction(wrench, path, world, None)
    if reaction < (p.guard_force / 2 if held else p.guard_force):
        return 0.0, offset
    a = _across(world, path)[0]
    if not held:
        d = path.twist(world.tool[:2])[:2]
        force = wrench[:2]
        corners = np.asarray(world.footprint(world.held).exterior.coords) - world.tool[:2]
        lead = float(np.max(corners @ d))
        a_x_f = a[0] * force[1] - a[1] * force[0]
        d_x_f = d[0] * force[1] - d[1] * force[0]
        side = (wrench[2] - lead * d_x_f) / a_x_f if abs(a_x_f) > 1e-9 else 0.0
        held = -1.0 if side > 0 else 1.0  # away from the contact (a flat landing: +a)
    step = held * p.contact_speed * p.control_period * a
    return held, _bounded(offset + np.array([step[0], step[1], 0.0]), p)


def _reaction(wrench: np.ndarray, path: Path, world: World, mode: _Mode | None) -> float:
    """The reaction against the motion (N, or N·inch about a turn's centre), less the
    friction a slide's maintained contacts make (their Coulomb coefficient times their
    force)."""
    reaction = -float(wrench @ path.twist(world.tool[:2]))
    if mode is not None and mode.band_axis is not None and path.centre is None:
        reaction -= world.contact_friction() * max(0.0, float(wrench[:2] @ mode.band_axis))
    return reaction


def _bounded(offset: np.ndarray, params: PhysicsParameters) -> np.ndarray:
    """The compliance offset within the wrist's travel and turn."""
    travel = float(np.linalg.norm(offset[:2]))
    if travel > params.wrist_travel:
        offset[:2] *= params.wrist_travel / travel
    turn = math.radians(params.wrist_turn)
    offset[2] = min(max(offset[2], -turn), turn)
    return offset


def _band(band: list[float] | None) -> tuple[float, float] | None:
    if band is None or band[0] > band[1]:
        return None
    return (band[0], band[1])


def _admittance(wrench: np.ndarray, mode: _Mode, params: PhysicsParameters) -> np.ndarray:
    """The compliance's rate of change: tool speed per unit of force error."""
    rate = np.zeros(3)
    if mode.comply is not None and len(mode.comply):
        error = wrench[:2] - (mode.target if mode.target is not None else 0.0)
        basis = np.atleast_2d(mode.comply)
        rate[:2] = params.admittance * (basis.T @ (basis @ error))
    if mode.comply_turn:
        rate[2] = math.radians(params.rotational_admittance) * wrench[2]
    return rate


def position_move(world: World, path: Path, speed: float) -> ControlOutcome:
    """Follow ``path`` exactly at up to ``speed`` (inch/s; a turn: its farthest point)."""
    return _follow(world, path, _Mode("position move", speed))


def _guard(world: World, path: Path, lever: float, guard: bool) -> float | None:
    """The stop threshold: ``guard_force``, times ``lever`` (inch) for a turn."""
    if not guard:
        return None
    return world.params.guard_force * (1.0 if path.centre is None else max(lever, 1e-3))


def _across(world: World, path: Path) -> np.ndarray:
    """The direction across a line path, as one row."""
    d = path.twist(world.tool[:2])[:2]
    return np.array([[-d[1], d[0]]])


def guarded_move(
    world: World, path: Path, *, lever: float = 1.0, guard: bool = True, contact_at: float = 1.0
) -> ControlOutcome:
    """Move until contact along ``path``, with a wrist compliant where it does not move.

    The move runs at ``move_speed`` and its last ``slow_distance`` at
    ``contact_speed``.  ``lever`` (inch) is, for a turn, the distance from its
    centre to the contact it expects, so that the stop torque is ``guard_force ·
    lever``.  With ``guard`` false the move expects no contact against the motion,
    only contacts it slides into (a snug insertion): it runs at ``slide_speed``
    (``contact_speed`` from ``slow_distance`` before ``contact_at`` to as far after
    it), slides off an edge of the opening it lands on (see the module docstring), and ends
    at its planned end.
    """
    p = world.params
    line_path = path.centre is None
    mode = _Mode(
        "guarded move",
        p.move_speed if guard else p.slide_speed,
        guard=_guard(world, path, lever, guard),
        contact_at=contact_at,
        search=line_path and not guard,
        comply=_across(world, path) if line_path else np.eye(2),
        comply_turn=line_path,
    )
    return _follow(world, path, mode)


def _kept_force(normals: np.ndarray, across: np.ndarray, force: float) -> np.ndarray | None:
    """The target force of the maintained contacts (unit ``normals``, from the
    environment into the part), in the compliant directions ``across``: ``force``
    along their mean normal; None when they oppose each other (a part between two
    walls is only centred)."""
    total = np.sum(normals, axis=0)
    if np.linalg.norm(total) < 0.5:
        return None
    n = total / np.linalg.norm(total)
    n = across.T @ (across @ n)
    norm = float(np.linalg.norm(n))
    return None if norm < 0.5 else force * n / norm


def compliant_slide(
    world: World,
    path: Path,
    normals: np.ndarray,
    *,
    guard: bool = False,
    contact_at: float = 1.0,
) -> ControlOutcome:
    """Slide along ``path`` at ``slide_speed`` keeping ``contact_force`` on the maintained
    contacts.

    ``normals`` are their unit normals (from the environment into the part).  Kept
    contacts on opposite sides (a part sliding between two walls) are only
    centred: zero force across, and the wrist compliant in rotation too, so that
    the walls align the part.  With ``guard`` the slide ends on the reaction of a
    contact it establishes, as a guarded move (slowing to ``contact_speed`` for its
    last ``slow_distance``); otherwise at its planned end.
    """
    p = world.params
    across = _across(world, path)
    target = _kept_force(np.atleast_2d(normals), across, p.contact_force)
    mode = _Mode(
        "compliant slide",
        p.slide_speed,
        guard=_guard(world, path, 1.0, guard),
        contact_at=contact_at,
        comply=across,
        comply_turn=target is None,
        target=target,
        band_axis=None if target is None else target / np.linalg.norm(target),
    )
    return _follow(world, path, mode)


def compliant_rotation(
    world: World,
    path: Path,
    normals: np.ndarray,
    *,
    lever: float = 1.0,
    guard: bool = False,
    contact_at: float = 1.0,
) -> ControlOutcome:
    """Turn along ``path`` about a kept contact, keeping ``contact_force`` on it.

    ``normals`` are the unit normals of the contacts kept at the centre; the tool's
    position is compliant in both directions of the plane, with ``contact_force``
    along their mean normal as the target.  The farthest point moves at
    ``slide_speed``.  With ``guard`` the turn ends on the torque of the contact it
    establishes (``lever`` as in :func:`guarded_move`).
    """
    p = world.params
    plane = np.eye(2)
    target = _kept_force(np.atleast_2d(normals), plane, p.contact_force)
    mode = _Mode(
        "compliant rotation",
        p.slide_speed,
        guard=_guard(world, path, lever, guard),
        contact_at=contact_at,
        comply=plane,
        target=target,
        band_axis=None if target is None else target / np.linalg.norm(target),
    )
    return _follow(world, path, mode)


#: The controllers by name, as the reports name them.
CONTROLLERS = {
    "position move": position_move,
    "guarded move": guarded_move,
    "compliant slide": compliant_slide,
    "compliant rotation": compliant_rotation,
}
