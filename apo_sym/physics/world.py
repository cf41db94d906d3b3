"""The running simulation: the gripper's command, its sensors, and what is watched.

:class:`World` holds a compiled model (:func:`~apo_sym.physics.model.build_model`)
and its state.  The controllers command the tool pose (:meth:`World.command`) and
advance one control period at a time (:meth:`World.advance`); they read the
contact wrench on the held part (:meth:`World.wrench`, the wrist's force sensor).
Every period the world also records what the verdicts need: the deepest
penetration and where, the largest contact force on the held part, the largest
load on the grasp (:meth:`World.grip_load`) and how far any other part was
pushed.  Poses are ``(x, y, theta)`` in the robot frame (inch, radians), heights in
inches, forces in newtons, torques in newton-inches.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import mujoco
import numpy as np
from shapely.geometry import Point, Polygon

from apo_sym.apo.motions import _HALF_STEP
from apo_sym.physics.model import BuiltModel, initial_data
from apo_sym.physics.parameters import INCH, PhysicsParameters

__all__ = ["BodyContact", "Trajectory", "Watch", "World"]

_RECORD_EVERY = 10  # control periods between two samples of the trajectory
#: MuJoCo's warnings of a diverging state, and the word its messages use for each.
_BAD_STATE = {"mjWARN_BADQPOS": "QPOS", "mjWARN_BADQVEL": "QVEL", "mjWARN_BADQACC": "QACC"}


def _quiet(message: str) -> None:
    """MuJoCo's warning handler: drop the message.  Every warning is also counted in
    ``MjData.warning``, which :meth:`World.stable` reads; MuJoCo's own handler would
    append it to ``MUJOCO_LOG.TXT`` in the working directory (a file nobody asked for)."""


mujoco.set_mju_user_warning(_quiet)


@dataclass(frozen=True)
class BodyContact:
    """One body pair in MuJoCo's contact list, its points merged.

    Attributes
    ----------
    bodies
        The two names (part, fixture or obstacle), sorted.
    distance
        The smallest signed distance (inch; negative is penetration).
    force
        The summed normal force (N).
    """

    bodies: tuple[str, str]
    distance: float
    force: float


@dataclass
class Watch:
    """What happened since the watch was started (one program command)."""

    penetration: float = 0.0
    penetrated: tuple[str, str] | None = None
    force: float = 0.0
    pushed_by: str | None = None
    grip: float = 0.0
    knocked: float = 0.0
    knocked_part: str | None = None
    duration: float = 0.0
    unstable: bool = False


@dataclass
class Trajectory:
    """Samples of a run, every few control periods.

    Attributes
    ----------
    time
        Simulated time (s), shape ``(n,)``.
    command
        The number of the program command running, ``(n,)``.
    tool
        The commanded tool pose ``x, y, z, theta`` (inch, radians), ``(n, 4)``.
    parts
        Per part, its pose ``x, y, z, theta``, ``(n, 4)``.
    force
        The largest contact force on the held part (N), ``(n,)``.
    """

    time: list = field(default_factory=list)
    command: list = field(default_factory=list)
    tool: list = field(default_factory=list)
    parts: dict = field(default_factory=dict)
    force: list = field(default_factory=list)

    def arrays(self) -> dict[str, np.ndarray]:
        """The samples as arrays (``parts`` entries named ``part:<name>``)."""
        out = {k: np.asarray(getattr(self, k), dtype=float) for k in ("time", "tool", "force")}
        out["command"] = np.asarray(self.command, dtype=int)
        out |= {f"part:{k}": np.asarray(v, dtype=float) for k, v in self.parts.items()}
        return out


class World:
    """A compiled model in motion (see the module docstring)."""

    def __init__(self, built: BuiltModel, params: PhysicsParameters, safe_height: float) -> None:
        self.built, self.params = built, params
        self.model, self.data = initial_data(built)
        self.tool = np.array([0.0, 0.0, safe_height, 0.0])  # the commanded tool pose
        self.held: str | None = None
        self.command_number = 0
        self.watch = Watch()
        self.trajectory = Trajectory(parts={p: [] for p in built.parts})
        self._vertices = {p: np.asarray(v, dtype=float) for p, v in built.polygons.items()}
        self._owner_names = sorted(set(built.geom_owner))
        self._owner_index = np.array([self._owner_names.index(o) for o in built.geom_owner])
        self._rest = {p: self.pose(p) for p in built.parts}
        self._periods = 0
        self.diverged = ""  # why the simulation is taken as diverged (see stable)
        self._force = 0.0
        self._held_index = -1
        self._sense()
        self._record()

    # --- state ---------------------------------------------------------------------------

    def pose(self, part: str) -> np.ndarray:
        """The part's pose ``(x, y, theta)``."""
        q = self.data.qpos[self.built.qpos(part)]
        return np.array([q[0] / INCH, q[1] / INCH, q[3]])

    def height(self, part: str) -> float:
        """How high the part's underside is above its table (inch)."""
        return float(self.data.qpos[self.built.qpos(part)][2] / INCH)

    def footprint(self, part: str) -> Polygon:
        """The part's outline at its pose (shapely, inch)."""
        return Polygon(_placed(self._vertices[part], self.pose(part)))

    def displacement(self, part: str, pose: np.ndarray) -> float:
        """The largest vertex distance (inch) between the part now and at ``pose``."""
        v = self._vertices[part]
        return float(np.max(np.linalg.norm(_placed(v, self.pose(part)) - _placed(v, pose), axis=1)))

    def table_under(self, part: str) -> str | None:
        """The table whose outline holds the part's centroid, or None."""
        c = self.footprint(part).centroid
        for name, outline in self.built.tables:
            if Polygon(outline).covers(Point(c.x, c.y)):
                return name
        return None

    # --- gripper -------------------------------------------------------------------------

    def command(self, tool: np.ndarray) -> None:
        """Command the tool pose ``(x, y, z, theta)`` (the mocap body follows at once)."""
        self.tool = np.asarray(tool, dtype=float).copy()
        x, y, z, theta = self.tool
        self.data.mocap_pos[0] = [x * INCH, y * INCH, z * INCH]
        self.data.mocap_quat[0] = [math.cos(theta / 2), 0.0, 0.0, math.sin(theta / 2)]

    def part_under_tool(self, grasp_height: float) -> str | None:
        """The resting part whose footprint covers the tool point, if the tool is low."""
        if abs(self.tool[2] - grasp_height) > _HALF_STEP:
            return None
        here = Point(*self.tool[:2])
        for part in self.built.parts:
            if self.footprint(part).covers(here):
                return part
        return None

    def close(self, part: str) -> None:
        """Weld ``part`` to the tool where it is now, and lift its table friction."""
        x, y, _, theta = self.tool
        px, py, pt = self.pose(part)
        c, s = math.cos(pt), math.sin(pt)
        dx, dy = x - px, y - py
        # the grip site: the tool pose in the part frame (so the weld holds it as it is)
        local = (c * dx + s * dy, -s * dx + c * dy, theta - pt)
        site = self.built.site(part)
        self.model.site_pos[site] = [
            local[0] * INCH,
            local[1] * INCH,
            (self.tool[2] - self.height(part)) * INCH,
        ]
        self.model.site_quat[site] = [math.cos(local[2] / 2), 0, 0, math.sin(local[2] / 2)]
        self.data.eq_active[self.built.weld(part)] = 1
        self._friction(part, on=False)
        self.held = part
        self._held_index = self._owner_names.index(part)

    def open(self) -> None:
        """Release the held part (its table friction acts again)."""
        if self.held is not None:
            self.data.eq_active[self.built.weld(self.held)] = 0
            self._friction(self.held, on=True)
            self._rest[self.held] = self.pose(self.held)
            self.held = None

    def _friction(self, part: str, *, on: bool) -> None:
        i = self.built.parts.index(part)
        values = self.built.table_friction[part] if on else (0.0, 0.0, 0.0)
        self.model.dof_frictionloss[[4 * i, 4 * i + 1, 4 * i + 3]] = values

    def grip_load(self) -> float:
        """The force (N) the grasp's weld carries now: what the fingers must hold (the
        held part's inertia, its weight and the contact forces pushing it)."""
        d = self.data
        if self.held is None or d.ne < 3:
            return 0.0
        # equality rows come first, and only the held part's weld is active
        return math.sqrt(float(d.efc_force[0] ** 2 + d.efc_force[1] ** 2 + d.efc_force[2] ** 2))

    # --- sensing -------------------------------------------------------------------------

    def _sense(self) -> None:
        """Read MuJoCo's contact list once per period into arrays: each contact's owners
        (indices into ``_owner_names``), distance (inch) and force (N, world frame, on
        its second geom's body) and point (inch)."""
        n = self.data.ncon
        c = self.data.contact
        self._a = self._owner_index[c.geom1[:n]]
        self._b = self._owner_index[c.geom2[:n]]
        self._dist = c.dist[:n] / INCH
        address = c.efc_address[:n]
        local = np.zeros((n, 3))
        active = address >= 0
        if active.any():
            local[active] = self.data.efc_force[address[active][:, None] + np.arange(3)]
        self._normal = np.maximum(local[:, 0], 0.0)
        self._forces = np.einsum("nji,nj->ni", c.frame[:n].reshape(n, 3, 3), local)
        self._points = c.pos[:n, :2] / INCH
        self._mu = c.friction[:n, 0].copy()

    def contacts(self) -> list[BodyContact]:
        """MuJoCo's contact list, merged per body pair and mapped to names."""
        a, b, names = self._a, self._b, self._owner_names
        lo, hi = np.minimum(a, b), np.maximum(a, b)
        key = lo * len(names) + hi
        out = []
        for k in np.unique(key).tolist():
            mask = key == k
            pair = tuple(sorted((names[k // len(names)], names[k % len(names)])))
            out.append(
                BodyContact(
                    pair,
                    float(self._dist[mask].min()),  # type: ignore[arg-type]
                    float(self._normal[mask].sum()),
                )
            )
        return sorted(out, key=lambda c: c.bodies)

    def contact_friction(self) -> float:
        """The Coulomb coefficient of the held part's contacts now: the largest of MuJoCo's
        (the pair rule applied), or the part's own when it touches nothing."""
        if self.held is None:
            return 0.0
        mine = (self._a == self._held_index) | (self._b == self._held_index)
        if mine.any():
            return float(self._mu[mine].max())
        return float(self.built.friction[self.held])

    def wrench(self, about: np.ndarray | None = None) -> np.ndarray:
        """The contact wrench on the held part: ``(fx, fy, torque)`` (N, N·inch), the torque
        about ``about`` (default the tool point); zero when nothing is held."""
        if self.held is None:
            return np.zeros(3)
        about = self.tool[:2] if about is None else about
        me = self._held_index
        sign = (self._b == me).astype(float) - (self._a == me)  # the force acts on geom2
        if not sign.any():
            return np.zeros(3)
        forces = self._forces[:, :2] * sign[:, None]
        arms = self._points - about
        torque = arms[:, 0] * forces[:, 1] - arms[:, 1] * forces[:, 0]
        return np.array([forces[:, 0].sum(), forces[:, 1].sum(), torque.sum()])

    # --- stepping ------------------------------------------------------------------------

    def start_watch(self, number: int) -> Watch:
        """A fresh watch for program command ``number``; parts not held are watched from
        where they are now."""
        self.command_number = number
        self.watch = Watch()
        return self.watch

    def advance(self, periods: int = 1) -> None:
        """Run ``periods`` control periods, watching and recording."""
        for _ in range(periods):
            mujoco.mj_step(self.model, self.data, nstep=self.params.control_steps)
            self._periods += 1
            self._observe()
            if self._periods % _RECORD_EVERY == 0:
                self._record()

    def settle(self, seconds: float) -> None:
        """Run for ``seconds`` with the tool where it is."""
        self.advance(max(1, round(seconds / self.params.control_period)))

    def _observe(self) -> None:
        w = self.watch
        w.duration += self.params.control_period
        if not self.stable():
            w.unstable = True
            return
        self._sense()
        if len(self._dist) and -self._dist.min() > w.penetration:
            i = int(np.argmin(self._dist))
            w.penetration = -float(self._dist[i])
            w.penetrated = tuple(sorted(self._owner_names[k] for k in (self._a[i], self._b[i])))
        self._force = 0.0
        if self.held is not None:
            me = self._held_index
            other = np.where(self._a == me, self._b, np.where(self._b == me, self._a, -1))
            touching = other >= 0
            if touching.any():
                per_body = np.bincount(
                    other[touching], self._normal[touching], minlength=len(self._owner_names)
                )
                k = int(np.argmax(per_body))
                self._force = float(per_body[k])
                if self._force > w.force:
                    w.force, w.pushed_by = self._force, self._owner_names[k]
            w.grip = max(w.grip, self.grip_load())
        if self._periods % _RECORD_EVERY == 0:
            self.check_places()

    def stable(self) -> bool:
        """False once the simulation has diverged (MuJoCo warned of a bad state, or a
        coordinate is not finite); it is then not reset, and its verdict fails."""
        for name, word in _BAD_STATE.items():
            warning = self.data.warning[int(getattr(mujoco.mjtWarning, name))]
            if warning.number:
                self.diverged = (
                    f"MuJoCo: NaN, Inf or huge value in {word} at DOF {warning.lastinfo}, "
                    f"t = {self.data.time:.4f} s"
                )
                return False
        if not (np.isfinite(self.data.qpos).all() and np.isfinite(self.data.qvel).all()):
            self.diverged = "a coordinate is not finite"
            return False
        return True

    def check_places(self) -> None:
        """Update the watch's displacement of the parts not held (every few periods: the
        vertex distances cost more than the step)."""
        w = self.watch
        for part in self.built.parts:
            if part != self.held:
                d = self.displacement(part, self._rest[part])
                if d > w.knocked:
                    w.knocked, w.knocked_part = d, part

    def record(self) -> None:
        """Add a sample to the trajectory now (it samples itself every few periods)."""
        self._record()

    def _record(self) -> None:
        t = self.trajectory
        t.time.append(float(self.data.time))
        t.command.append(self.command_number)
        t.tool.append(tuple(float(v) for v in self.tool))  # type: ignore[arg-type]
        for part in self.built.parts:
            x, y, theta = self.pose(part)
            t.parts[part].append((float(x), float(y), self.height(part), float(theta)))
        t.force.append(self._force)

    def rested(self, part: str) -> None:
        """Take the part's pose now as where it was left (after it was released)."""
        self._rest[part] = self.pose(part)


def _placed(vertices: np.ndarray, pose: np.ndarray) -> np.ndarray:
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return vertices @ np.array([[c, s], [-s, c]]) + pose[:2]
