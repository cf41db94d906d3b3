"""The spatial motion model (M1–M4) applied exactly to the 95 spatial witness scenes.

:data:`SPATIAL_MOTION_MODEL` states the model; :func:`spatial_outcomes` applies rules
M1–M3 to one witness scene and returns every :class:`SpatialOutcome` (the finite
motion, the contacts it keeps, detaches or runs off, and the exact state before and
after, both by :func:`apo_sym.spatial.classify`).  Rule M4 (gradual decrease) and
M5 (blocking by execution) are applied when the graph is built
(:mod:`apo_sym.transitions.spatial_graph`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

from apo_sym.errors import VerificationError
from apo_sym.linalg import cross3, dot
from apo_sym.spatial import SpatialState, classify
from apo_sym.spatial.witnesses import SpatialScene
from apo_sym.transitions.spatial_cones import cone_faces, cone_generators
from apo_sym.transitions.spatial_motion import (
    SceneGeometry,
    SpatialMotion,
    exit_time,
    moved_contact,
    second_order,
)

__all__ = [
    "SPATIAL_AMOUNT",
    "SPATIAL_MOTION_MODEL",
    "SpatialOutcome",
    "screw_verdict",
    "spatial_outcomes",
]

#: The spatial motion model (disassembly direction: the object moves, the environment
#: is fixed).  proofs/spatial/TRANSITIONS.md explains each choice.
SPATIAL_MOTION_MODEL = """\
M1  *Translations.*  A translation ``d`` in ``A* ∩ T ⊂ R³`` keeps the contacts it
    slides along (``n · d = 0``) and detaches the rest.  One direction is taken
    from every face of ``A* ∩ T`` other than its lineality space (the sum of the
    face's extreme rays, a point of its relative interior, by cddlib's exact
    double description); its kept contacts are the face's equality set.
M2  *Run-off.*  If ``A* ∩ T`` is a linear subspace (every feasible translation is a
    slide), the object slides along each of ``± g`` for the subspace's basis
    vectors ``g`` (and ``±g1 ± g2`` in a plane) until the first contact runs off its
    feature (a vertex off a face, a meeting point off an edge), and a little past.
M3  *Screws.*  A twist ``x = (v, ω) ∈ A*`` with ``ω ≠ 0`` is the screw about the
    axis through ``c = ω × v / |ω|²`` along ``ω`` with pitch ``h = ω · v / |ω|²``.
    Twists are taken from the relative interior of every face of ``A*`` (plus a
    lineality direction where that point has ``ω = 0``), from every face of the cone
    of axes through each contact point (pure rotations about the point), and along
    the line through every pair of contact points (rotations keeping both).  A
    contact is *kept* by the finite screw when it is on the axis (``h = 0``, or
    ``n · ω = 0`` and not edge-edge: it slides along the axis), or when ``h = 0`` and
    its normal is parallel to ``ω`` (it turns in its own plane).  A first-order-tight
    contact that is not kept is decided at second order: it opens (the sign of the
    gap's second derivative is positive) or the twist is discarded (it would
    penetrate, or the sign is zero, or it is an edge-edge contact, which is not
    decided at second order).
M4  *Gradual decrease.*  Of the executed outcomes of one state by one kind of motion
    (T or R), the edges keep those whose target has the largest minimum number of
    contacts (Theorem M's bound, the spatial Figure 21); the others are recorded as
    ``skipped``.  States without motion (``A* = {0}``) are left out.
M5  *Blocking.*  Every outcome is executed on its polyhedral scene before M4: a
    motion whose sweep runs into the environment is no transition (``blocked``),
    nor one whose sweep is not proved free (``unproved``: a sampled sweep does not
    count as executed), nor one whose contacts, re-detected after it, are not the
    predicted ones.
"""

#: Largest displacement (max-norm) of any object point in one motion, as a fraction of
#: the scene's smallest body extent (:attr:`SceneGeometry.scale`).
SPATIAL_AMOUNT = Fraction(1, 16)

Vector = tuple[Fraction, ...]


@dataclass(frozen=True)
class SpatialOutcome:
    """One motion of the model applied to one witness scene (disassembly direction).

    ``before`` are the scene's contacts, ``after`` the kept ones after the motion
    (moved by their kinds), ``kept`` their indices.  ``source`` and ``target`` are
    the exact states of ``before`` and ``after``.
    """

    witness: str
    scene: SpatialScene
    source: SpatialState
    target: SpatialState
    motion: SpatialMotion
    kept: tuple[int, ...]
    before: tuple[tuple[Vector, Vector], ...]
    after: tuple[tuple[Vector, Vector], ...]

    @property
    def kind(self) -> str:
        """``"detach"``, ``"run-off"`` or ``"screw"``."""
        return self.motion.kind


def _ray_key(x: Sequence[Fraction]) -> Vector:
    m = max(abs(v) for v in x)
    return tuple(v / m for v in x)


def _max_norm(v: Sequence[Fraction]) -> Fraction:
    return max(abs(x) for x in v)


# --- M1, M2: translations --------------------------------------------------------------


def _translation(
    geom: SceneGeometry, d: Vector, kept: Sequence[int], kind: str, past: Fraction | None
) -> SpatialMotion:
    """A translation along *d*: a fixed fraction of the scene, or *past* (a run-off)."""
    if past is None:
        amount = SPATIAL_AMOUNT * geom.scale / _max_norm(d)
        exits = [t for i in kept if (t := exit_time(geom, i, d)) is not None]
        if exits:
            amount = min(amount, min(exits) / 2)
    else:
        amount = past
    return SpatialMotion(kind, (*d, Fraction(0), Fraction(0), Fraction(0)), _scaled(amount, d))


def _scaled(k: Fraction, v: Sequence[Fraction]) -> tuple[Fraction, Fraction, Fraction]:
    return (k * v[0], k * v[1], k * v[2])


def _slide_directions(lines: Sequence[Vector]) -> list[Vector]:
    out = [tuple(s * x for x in g) for g in lines for s in (1, -1)]
    if len(lines) == 2:
        g1, g2 = lines
        for a in (1, -1):
            for b in (1, -1):
                out.append(tuple(a * x + b * y for x, y in zip(g1, g2, strict=True)))
    return out


def _run_off(geom: SceneGeometry, d: Vector) -> tuple[Fraction, tuple[int, ...]] | None:
    """The slide amount just past the first run-off along *d*, and the contacts still on."""
    times = {i: exit_time(geom, i, d) for i in range(len(geom.contacts))}
    finite = sorted({t for t in times.values() if t is not None})
    if not finite:
        return None
    first = finite[0]
    gap = (finite[1] - first) / 2 if len(finite) > 1 else first
    amount = first + min(first / 8, gap)
    return amount, tuple(i for i, t in times.items() if t is None or t > amount)


def _translation_motions(geom: SceneGeometry) -> list[tuple[SpatialMotion, tuple[int, ...]]]:
    normals = [c.normal for c in geom.contacts]
    everything = frozenset(range(len(normals)))
    out = []
    faces = cone_faces(normals, 3)
    for f in faces:
        if f.tight != everything and any(f.point):
            kept = tuple(sorted(f.tight))
            out.append((_translation(geom, f.point, kept, "detach", None), kept))
    rays, lines = cone_generators(normals, 3)
    if not rays and lines and normals:  # every translation is a slide: M2
        for d in _slide_directions(lines):
            run = _run_off(geom, d)
            if run is not None:
                out.append((_translation(geom, d, run[1], "run-off", run[0]), run[1]))
    return out


# --- M3: screws ------------------------------------------------------------------------


def _screw_twists(geom: SceneGeometry, rows: Sequence[Vector]) -> list[Vector]:
    twists: list[Vector] = []

    def add(x: Sequence[Fraction]) -> None:
        if any(x[3:]) and all(dot(r, x) >= 0 for r in rows):
            key = _ray_key(x)
            if key not in twists:
                twists.append(key)

    _, lines = cone_generators(rows, 6)
    for f in cone_faces(rows, 6):
        if any(f.point[3:]):
            add(f.point)
        for g in lines:
            for s in (1, -1):
                add(tuple(a + s * b for a, b in zip(f.point, g, strict=True)))
    points = [c.point for c in geom.contacts]
    for p in points:  # x = (p × ω, ω): rotations about an axis through p
        moments = [tuple(r[3 + k] + cross3(r[:3], p)[k] for k in range(3)) for r in rows]
        _, axis_lines = cone_generators(moments, 3)
        for f in cone_faces(moments, 3):
            for w in [f.point] if any(f.point) else _slide_directions(axis_lines):
                add((*cross3(p, w), *w))
    for i, p in enumerate(points):
        for q in points[i + 1 :]:
            w = tuple(b - a for a, b in zip(p, q, strict=True))
            if any(w):
                for s in (1, -1):
                    ws = tuple(s * x for x in w)
                    add((*cross3(p, ws), *ws))
    return twists


def _on_axis(p: Vector, c: Vector, w: Vector) -> bool:
    return not any(cross3(tuple(a - b for a, b in zip(p, c, strict=True)), w))


def screw_verdict(
    geom: SceneGeometry, x: Sequence[Fraction], rows: Sequence[Vector]
) -> tuple[tuple[int, ...] | None, str]:
    """Rule M3 on twist *x*: the contacts the finite screw keeps, or ``None`` and why it
    is discarded (a tight contact penetrating or undecided at second order, or an
    edge-edge contact off the axis)."""
    v, w = x[:3], x[3:]
    ww = dot(w, w)
    c = tuple(k / ww for k in cross3(w, v))
    h = dot(w, v) / ww
    probe = SpatialMotion("screw", tuple(x), (Fraction(0),) * 3, c)
    kept = []
    for i, (sc, r) in enumerate(zip(geom.contacts, rows, strict=True)):
        if dot(r, x) > 0:
            continue  # opens at first order
        if _on_axis(sc.point, c, w) and (h == 0 or sc.kind != "edge-edge"):
            kept.append(i)  # tight: on the axis, v_p = h ω ⊥ n
        elif h == 0 and not any(cross3(sc.normal, w)):
            kept.append(i)
        elif sc.kind == "edge-edge":
            return None, "a tight edge-edge contact off the axis"
        elif (sign := second_order(sc, probe)) <= 0:
            return None, "a tight contact penetrating at second order" if sign else (
                "a tight contact undecided at second order")  # fmt: skip
    return tuple(kept), ""


def _screw(
    geom: SceneGeometry, x: Vector, rows: Sequence[Vector]
) -> tuple[SpatialMotion, tuple[int, ...]] | None:
    """The finite screw along twist *x* and the contacts it keeps (None: discarded by M3)."""
    kept, _ = screw_verdict(geom, x, rows)
    if kept is None:
        return None
    v, w = x[:3], x[3:]
    ww = dot(w, w)
    c = tuple(k / ww for k in cross3(w, v))
    h = dot(w, v) / ww
    reach = geom.radius + _max_norm(c)
    s = SPATIAL_AMOUNT * geom.scale / (4 * _max_norm(w) * (3 * reach + abs(h) * _max_norm(w) + 1))
    motion = SpatialMotion("screw", tuple(x), _scaled(2 * h * s, w), c, s)
    return motion, tuple(kept)


def _screw_motions(geom: SceneGeometry) -> list[tuple[SpatialMotion, tuple[int, ...]]]:
    rows = [(*c.normal, *cross3(c.point, c.normal)) for c in geom.contacts]
    out = []
    for x in _screw_twists(geom, rows):
        found = _screw(geom, x, rows)
        if found is not None:
            out.append(found)
    return out


# --- outcomes --------------------------------------------------------------------------


def _touching(geom: SceneGeometry, i: int, m: SpatialMotion, point: Vector) -> bool:
    """The moved contact point lies on the moved object and on its environment body."""
    local = m.inverse_apply(point)
    return all(b + dot(a, local) >= 0 for b, a in geom.object_facets) and all(
        b + dot(a, point) >= 0 for b, a in geom.environment_facets[i]
    )


def spatial_outcomes(
    name: str, scene: SpatialScene, *, screws: bool = True
) -> list[SpatialOutcome]:
    """Every outcome of rules M1–M3 on one witness scene (those that change the state);
    only M1–M2's translations with ``screws=False``.

    Raises
    ------
    VerificationError
        If a kept contact does not touch after its motion (the amount was too large).

    Examples
    --------
    >>> from apo_sym.spatial.witnesses import build_scene
    >>> scene = build_scene([((0, 0, 0), (0, 0, 1))])   # a box on one point: state A
    >>> sorted({(o.kind, o.target.name) for o in spatial_outcomes("A", scene)})
    [('detach', 'S'), ('screw', 'S')]
    """
    geom = SceneGeometry(scene)
    before = tuple((c.point, c.normal) for c in geom.contacts)
    source = classify(before).state
    if source.signature.lineality == 6:
        return []  # A* = {0} (dim A* = 6 − lineality): no motion at all
    out, seen = [], set()
    for motion, kept in _translation_motions(geom) + (_screw_motions(geom) if screws else []):
        key = (motion.motion, kept)
        if key in seen:
            continue
        after = []
        for i in kept:
            point, normal = moved_contact(geom.contacts[i], motion)
            if not _touching(geom, i, motion, point):
                raise VerificationError(f"{name}: contact {i} does not touch after {motion}")
            after.append((point, normal))
        target = classify(after).state
        at_start = classify([before[i] for i in kept]).state
        if target is not at_start:
            continue  # the finite motion does not show the infinitesimal outcome
        seen.add(key)
        if target is not source:
            out.append(
                SpatialOutcome(name, scene, source, target, motion, kept, before, tuple(after))
            )
    return out
