"""Motions between exact poses in space: a translation or a screw, recovered exactly.

Two exact poses ``a`` and ``b`` of a part differ by the rigid motion ``D = b ∘ a⁻¹``
(world frame).  If ``D`` does not rotate it is the translation ``t``.  Otherwise it is,
by Chasles' theorem, one screw: with ``R`` rational, the Cayley vector
``u = vee(R − Rᵀ) / (1 + tr R) = tan(θ/2) n`` is rational (``θ < π``), so
:class:`~apo_sym.solids.Screw` ``(c, u, 1, a)`` has the exact rotation of ``R``
(quaternion ``(1, u)``); its advance is ``a = t·u / |u|²`` and its axis point, the
one on the axis nearest the origin's image, ``c = (t⊥ + u × t⊥ / |u|²) / 2`` with
``t⊥ = t − a u`` — all rational.  :func:`motion_between` checks ``screw.pose() = D``
exactly, so the motion planned is the one observed, never a neighbour of it.

:func:`motion_is_free` sweeps a motion exactly (:mod:`apo_sym.solids.sweep`): a
translation's swept hulls by the separating-axis test, a screw by certified
intervals; touching and sliding are free.

Examples
--------
>>> from apo_sym.solids import SpatialPose
>>> a = SpatialPose(translation=(1, 0, 0))
>>> quarter = SpatialPose.from_quaternion(1, 0, 0, 1, translation=(0, 1, 0))
>>> m = motion_between(a, quarter)
>>> m.kind, m.screw.axis_point, round(m.angle_degrees, 9), m.pitch
('screw', (Fraction(0, 1), Fraction(0, 1), Fraction(0, 1)), 90.0, 0.0)
>>> motion_between(a, SpatialPose(translation=(1, 0, 2))).vector
(Fraction(0, 1), Fraction(0, 1), Fraction(2, 1))
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from fractions import Fraction

from apo_sym.errors import PlanningError
from apo_sym.linalg import cross3, dot
from apo_sym.solids import Screw, Solid, SpatialPose, penetrates, screw_motion_is_free
from apo_sym.solids import swept_by_translation as _swept

__all__ = [
    "SpatialMotion",
    "bodies_within",
    "motion_between",
    "motion_is_free",
    "penetrating_share",
    "screw_reach",
    "screw_sample",
]

Vec = tuple[Fraction, Fraction, Fraction]


@dataclass(frozen=True)
class SpatialMotion:
    """An exact motion of a part from ``start`` to ``end`` (poses in one frame).

    ``kind`` is ``"translation"`` (``vector``), ``"screw"`` (``screw``) or ``"none"``.
    """

    kind: str
    start: SpatialPose
    end: SpatialPose
    vector: Vec = (Fraction(0), Fraction(0), Fraction(0))
    screw: Screw | None = None

    @property
    def letter(self) -> str:
        """The graph's motion letter: ``"R"`` for a screw, else ``"T"``."""
        return "R" if self.kind == "screw" else "T"

    @property
    def distance(self) -> float:
        """Translation length (a screw's advance along its unit axis)."""
        if self.screw is None:
            return math.sqrt(float(dot(self.vector, self.vector)))
        d = self.screw.axis_direction
        return abs(float(self.screw.advance)) * math.sqrt(float(dot(d, d)))

    @property
    def angle_degrees(self) -> float:
        """The screw's turn (degrees, right-handed about its axis direction); 0 otherwise."""
        return 0.0 if self.screw is None else math.degrees(self.screw.angle)

    @property
    def pitch(self) -> float:
        """The screw's advance per radian along its unit axis (0.0 for a pure turn)."""
        return 0.0 if self.screw is None else self.screw.pitch

    def axis_unit(self) -> tuple[float, float, float]:
        """The screw axis as a unit float vector (translation: its direction)."""
        v = self.vector if self.screw is None else self.screw.axis_direction
        n = math.sqrt(float(dot(v, v))) or 1.0
        return tuple(float(c) / n for c in v)  # type: ignore[return-value]


def _sub(a, b) -> Vec:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def motion_between(start: SpatialPose, end: SpatialPose, where: str = "motion") -> SpatialMotion:
    """The exact translation or screw taking a part from *start* to *end* (module text).

    Raises
    ------
    PlanningError
        A half turn (180 degrees): no Cayley vector; an intermediate key frame must show
        which way it turns.
    """
    d = end.compose(start.inverse())
    r, t = d.rotation, d.translation
    if d.rotation == SpatialPose.identity().rotation:
        return SpatialMotion("none" if not any(t) else "translation", start, end, t)
    trace = r[0][0] + r[1][1] + r[2][2]
    if trace == -1:
        raise PlanningError(
            f"{where}: the part turns by 180 degrees between two key frames; observe an "
            "intermediate key frame to show which way it turns"
        )
    u = tuple((r[i][j] - r[j][i]) / (1 + trace) for i, j in ((2, 1), (0, 2), (1, 0)))
    uu = dot(u, u)
    advance = dot(t, u) / uu
    perp = _sub(t, tuple(advance * c for c in u))
    cross = cross3(u, perp)
    c = tuple((perp[i] + cross[i] / uu) / 2 for i in range(3))
    s = Screw(c, u, Fraction(1), advance)
    if s.pose() != d:  # pragma: no cover - the formulas above are exact
        raise PlanningError(f"{where}: the screw recovered from the key frames is not exact")
    return SpatialMotion("screw", start, end, t, s)


def _box(solid: Solid) -> tuple[Vec, Vec]:
    vs = [v for p in solid.pieces for v in p.vertices]
    return (tuple(min(v[k] for v in vs) for k in range(3)),  # type: ignore[return-value]
            tuple(max(v[k] for v in vs) for k in range(3)))  # fmt: skip


def screw_reach(placed: Solid, screw: Screw) -> tuple[Vec, Vec]:
    """An exact box that holds *placed* throughout *screw*: every point stays within its
    distance from the axis point (bounded by the L1 norm) of the axis, plus the advance."""
    c, d = screw.axis_point, screw.axis_direction
    r = max(sum(abs(v[k] - c[k]) for k in range(3)) for p in placed.pieces for v in p.vertices)
    a = abs(screw.advance) * sum(abs(x) for x in d)
    return (tuple(c[k] - r - a for k in range(3)), tuple(c[k] + r + a for k in range(3)))  # type: ignore[return-value]


def bodies_within(box: tuple[Vec, Vec], bodies: Mapping[str, Solid]) -> dict[str, Solid]:
    """The bodies whose bounding box meets *box* (the others cannot be touched)."""
    out = {}
    for name, body in bodies.items():
        lo, hi = _box(body)
        if all(lo[k] <= box[1][k] and box[0][k] <= hi[k] for k in range(3)):
            out[name] = body
    return out


def screw_sample(screw: Screw, share: float) -> SpatialPose:
    """An exact pose close to *screw*'s pose at *share* of its angle (exactly its end pose
    at 1): for samples, not proofs."""
    if share >= 1:
        return screw.pose()
    return Screw.from_angle(screw.axis_point, screw.axis_direction, screw.pitch,
                            screw.angle * share).pose()  # fmt: skip


def penetrating_share(part: Solid, motion: SpatialMotion, body: Solid, samples: int = 16):
    """The first of *samples* evenly spaced shares of a screw at which *part* (body frame)
    penetrates *body* at an exact pose, or None (a translation: its end, 1.0, when its
    exact sweep is blocked)."""
    if motion.screw is None:
        return 1.0 if motion_is_free(part, motion, {"body": body}) else None
    for k in range(1, samples + 1):
        pose = screw_sample(motion.screw, k / samples).compose(motion.start)
        if penetrates(part.transformed(pose), body):
            return k / samples
    return None


def motion_is_free(part: Solid, motion: SpatialMotion, bodies: Mapping[str, Solid]) -> str | None:
    """None when *part* (body frame) moved by *motion* provably penetrates no body;
    else the name of the first body it runs into (or that the sweep cannot clear)."""
    placed = part.transformed(motion.start)
    if motion.screw is not None:  # bodies out of the motion's reach cannot block it
        bodies = bodies_within(screw_reach(placed, motion.screw), bodies)
    for name, body in bodies.items():
        if motion.kind == "screw":
            assert motion.screw is not None
            if not screw_motion_is_free(placed, body, motion.screw):
                return name
        elif any(penetrates(p, body) for p in _swept(placed, motion.vector).pieces):
            return name
    return None
