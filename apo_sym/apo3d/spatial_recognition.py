"""Recognition in space: the exact contacts and spatial contact state of each key frame.

Every key frame — a part's storage pose on the parts table and each observed pose at
the work table — goes through the steps of the planar recognition
(:mod:`apo_sym.apo.recognition`), in 3-D (:func:`recognise_spatial_frame`):

1. **noise**: the declared bounds (``observation_noise``: a position error per
   coordinate and a rotation angle) move a part vertex ``v`` at most
   ``δ = √3 · position + angle · |v|`` (:func:`spatial_noise_reach`);
2. **refusal of the impossible**: at the observed pose no piece of the part may
   penetrate a body by more than :data:`SPATIAL_NOISE_GATE` ``· δ``
   (:func:`apo_sym.solids.penetration_depth`, exact separating axes) — such an
   observation is not noise but an error, and it is refused;
3. **candidate contacts**: :func:`apo_sym.solids.detect_contacts` with the tolerance
   ``SPATIAL_NOISE_GATE · δ``, grouped by contact plane (which features of which
   bodies touch);
4. **hypotheses**: sets of candidate planes taken as real contacts, largest first.
   A hypothesis *fits* when fine localisation
   (:func:`~apo_sym.apo3d.spatial_localisation.localise_spatial`) makes its contacts
   exact with a correction that moves no vertex more than ``SPATIAL_NOISE_GATE · δ``,
   and the exact pose (:func:`~apo_sym.apo3d.spatial_localisation.rational_spatial_pose`)
   overlaps nothing.  **Ties**: of the hypotheses that fit, those with the most
   contact planes win (a contact the noise explains is taken as real); if several of
   that size fit and they disagree (other contacts, or other poses), the key frame is
   refused as ambiguous, never guessed;
5. **contacts and state**: the contacts are detected exactly at the exact pose
   (tolerance 0; where the exact pose cannot make a contact exact — an irrational
   rotation — within :data:`SPATIAL_CONFIRM_TOLERANCE`, their points projected onto
   the contact plane as :func:`~apo_sym.solids.detect_contacts` does) and classified
   exactly by :func:`apo_sym.spatial.classify` into one of the 95 spatial states.

Everything happens in the table's own frame; lengths are inches, and messages give
them in the scene's unit, named (:func:`~apo_sym.apo.units.length_text`; the unit set
by :func:`recognise_spatial` and the planner, inch otherwise).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from apo_sym.apo.scene_spec import ObservationNoise
from apo_sym.apo.units import length_text, scene_units
from apo_sym.apo3d.spatial_localisation import (
    ContactEquation,
    FloatPose,
    localise_spatial,
    rational_spatial_pose,
)
from apo_sym.apo3d.spatial_spec import SpatialSceneSpec
from apo_sym.errors import InvalidInputError, PlanningError
from apo_sym.solids import (
    ConvexPolyhedron,
    Solid,
    SpatialDetectedContact,
    SpatialPose,
    detect_contacts,
    penetration_depth,
)
from apo_sym.spatial import SpatialClassification, classify

__all__ = [
    "MAX_SPATIAL_HYPOTHESES",
    "SPATIAL_CONFIRM_TOLERANCE",
    "SPATIAL_DEPTH_TOLERANCE",
    "SPATIAL_NOISE_GATE",
    "SpatialKeyFrame",
    "recognise_spatial",
    "recognise_spatial_frame",
    "spatial_noise_reach",
]

#: Candidate contacts are searched, corrections accepted and overlaps at the observed
#: pose tolerated up to this many noise reaches ``δ`` (unit: noise reaches; ``δ``
#: already bounds the worst error, the factor is margin for the rounding of the
#: observation itself), as :data:`apo_sym.apo.recognition.NOISE_GATE` in the plane.
SPATIAL_NOISE_GATE = 2.0
#: Overlap (inch) a localised exact pose may keep: rounding of the float localisation,
#: not a physical allowance.
SPATIAL_DEPTH_TOLERANCE = 1e-9
#: Distance (inch) within which a hypothesised contact counts as made at the exact pose
#: when the pose cannot make it exact (an irrational rotation rounded to a rational one).
SPATIAL_CONFIRM_TOLERANCE = Fraction(1, 10**8)
#: Most hypotheses tried for one key frame (more candidates than this allows is refused).
MAX_SPATIAL_HYPOTHESES = 256


@dataclass(frozen=True)
class SpatialKeyFrame:
    """A recognised key frame.

    Attributes
    ----------
    part, label
        The part and which frame (``"storage"``, ``"frames[2]"``).
    observed, pose
        The pose as observed and as localised (exact).
    contacts
        ``(body, contact)`` pairs at the exact pose, the body's name first.
    state
        The exact spatial classification of the contacts.
    correction
        How far localisation moved the farthest vertex (inch).
    snapped
        True when some contact is made within :data:`SPATIAL_CONFIRM_TOLERANCE` rather
        than exactly (its points projected onto its plane).
    """

    part: str
    label: str
    observed: SpatialPose
    pose: SpatialPose
    contacts: tuple[tuple[str, SpatialDetectedContact], ...]
    state: SpatialClassification
    correction: float
    snapped: bool = False

    @property
    def state_name(self) -> str:
        """The spatial state's name (``"S"`` when free)."""
        return self.state.name


def spatial_noise_reach(solid: Solid, noise: ObservationNoise) -> float:
    """The farthest (inch) the declared noise can move a vertex of *solid* (module text).

    >>> from fractions import Fraction as F
    >>> from apo_sym.solids import box
    >>> cube = Solid("c", (box((0, 0, 0), (1, 1, 1)),))
    >>> round(spatial_noise_reach(cube, ObservationNoise(F(1, 100), F(0))), 6)
    0.017321
    """
    radius = max(math.sqrt(sum(float(c) ** 2 for c in v)) for p in solid.pieces for v in p.vertices)
    return math.sqrt(3) * float(noise.position) + math.radians(float(noise.angle)) * radius


# --- overlap depth ---------------------------------------------------------------------


def _deepest(solid: Solid, bodies: Mapping[str, Solid]) -> tuple[float, str | None]:
    """The deepest exact penetration of *solid* into a body (inch) and that body's name."""
    best: tuple[float, str | None] = (0.0, None)
    for name, body in bodies.items():
        depth = penetration_depth(solid, body)
        if depth > best[0]:
            best = (depth, name)
    return best


# --- candidate planes and their equations ------------------------------------------------

_Group = tuple[str, tuple]  # (body, key of the touching features)


def _vertex_ids(piece: ConvexPolyhedron, kind: str, index: int) -> tuple[int, ...]:
    if kind == "vertex":
        return (index,)
    if kind == "edge":
        return piece.edges[index]
    return piece.faces[index].vertices


def _equation(d: SpatialDetectedContact, part: Solid, body: Solid) -> ContactEquation:
    """The equations of a candidate plane (part in its body frame, body in the world)."""
    mt, ft = d.moving_touching, d.fixed_touching
    mp, fp = part.pieces[mt.piece], body.pieces[ft.piece]
    mverts = tuple(mp.vertices[i] for i in _vertex_ids(mp, mt.kind, mt.index))
    fverts = tuple(fp.vertices[i] for i in _vertex_ids(fp, ft.kind, ft.index))
    if ft.kind == "face":
        f = fp.faces[ft.index]
        return ContactEquation("fixed-face", f.normal, float(f.offset), mverts)
    if mt.kind == "face":
        g = mp.faces[mt.index]
        return ContactEquation("moving-face", g.normal, float(g.offset), fverts)
    if mt.kind == "edge" and ft.kind == "edge":
        return ContactEquation("edge-edge", (1, 0, 0), 0.0, (*mverts, *fverts))
    n = d.contact.normal
    support = max(sum(float(a) * float(b) for a, b in zip(n, w, strict=True)) for w in fp.vertices)
    return ContactEquation("fixed-face", tuple(float(c) for c in n), support, mverts)  # type: ignore[arg-type]


def _candidates(placed: Solid, part: Solid, bodies: Mapping[str, Solid], tol: Fraction):
    """Candidate planes: ``{(body, touching features): (equation, a contact)}``."""
    out: dict[_Group, tuple[ContactEquation, SpatialDetectedContact]] = {}
    for name, body in bodies.items():
        for d in detect_contacts(placed, body, tol):
            key = (name, (d.moving_touching, d.fixed_touching))
            if key not in out:
                out[key] = (_equation(d, part, body), d)
    return out


# --- one key frame -------------------------------------------------------------------------


def _float_pose(pose: SpatialPose) -> FloatPose:
    return (
        np.array([[float(v) for v in row] for row in pose.rotation]),
        np.array([float(v) for v in pose.translation]),
    )


def _correction(part: Solid, a: FloatPose, b: FloatPose) -> float:
    pts = np.array([[float(c) for c in v] for p in part.pieces for v in p.vertices])
    return float(np.max(np.linalg.norm(pts @ a[0].T + a[1] - (pts @ b[0].T + b[1]), axis=1)))


def _exact_contacts(placed: Solid, bodies: Mapping[str, Solid], wanted: set[_Group]):
    """The contacts at an exact pose, and whether every wanted plane needed the tolerance."""
    found = [(n, d) for n, b in bodies.items() for d in detect_contacts(placed, b)]
    keys = {(n, (d.moving_touching, d.fixed_touching)) for n, d in found}
    if wanted <= keys:
        return tuple(found), False
    near = [
        (n, d)
        for n, b in bodies.items()
        for d in detect_contacts(placed, b, SPATIAL_CONFIRM_TOLERANCE)
    ]
    keys = {(n, (d.moving_touching, d.fixed_touching)) for n, d in near}
    return (tuple(near), True) if wanted <= keys else (None, True)


def _hull(part: Solid) -> ConvexPolyhedron:
    return ConvexPolyhedron(v for p in part.pieces for v in p.vertices)


def _try(
    part: Solid,
    observed: SpatialPose,
    bodies: Mapping[str, Solid],
    chosen,
    gate: float,
    hull: ConvexPolyhedron,
):
    """The exact pose and contacts of one hypothesis, or None if it does not fit."""
    try:
        local = localise_spatial(observed, [eq for _, (eq, _) in chosen], hull)
    except PlanningError:
        return None
    correction = _correction(part, local, _float_pose(observed))
    if correction > gate:
        return None
    exact = rational_spatial_pose(local)
    placed = part.transformed(exact)
    if _deepest(placed, bodies)[0] > SPATIAL_DEPTH_TOLERANCE:
        return None
    contacts, snapped = _exact_contacts(placed, bodies, {k for k, _ in chosen})
    if contacts is None:
        return None
    return exact, contacts, snapped, correction


def recognise_spatial_frame(
    part: Solid,
    observed: SpatialPose,
    bodies: Mapping[str, Solid],
    noise: ObservationNoise,
    label: str = "frame",
) -> SpatialKeyFrame:
    """Recognise one key frame of *part* (body-frame solid) observed at *observed* among
    the fixed *bodies* (table frame), under the declared *noise* (module text).

    Raises
    ------
    PlanningError
        The part overlaps a body beyond what the noise explains, no hypothesis fits, or
        the best ones disagree (ambiguous).
    """
    reach = spatial_noise_reach(part, noise)
    gate = SPATIAL_NOISE_GATE * reach
    placed = part.transformed(observed)
    depth, body = _deepest(placed, bodies)
    if depth > gate:
        raise PlanningError(
            f"{part.name} {label}: overlaps {body} by {length_text(depth)}, more "
            f"than the declared noise explains ({length_text(gate)})"
        )
    tol = Fraction(gate).limit_denominator(10**9)
    try:
        candidates = _candidates(placed, part, bodies, tol)
    except InvalidInputError:  # a noise reach beyond the part's own size
        raise PlanningError(
            f"{part.name} {label}: the declared observation_noise reaches "
            f"{length_text(gate)}, more than the part's own size: no contact can be told "
            "from another; is the unit right?"
        ) from None
    groups = sorted(candidates.items(), key=lambda kv: repr(kv[0]))
    hull = _hull(part)
    tried = 0
    for size in range(len(groups), -1, -1):
        winners = []
        for chosen in itertools.combinations(groups, size):
            tried += 1
            if tried > MAX_SPATIAL_HYPOTHESES:
                raise PlanningError(
                    f"{part.name} {label}: more than MAX_SPATIAL_HYPOTHESES = "
                    f"{MAX_SPATIAL_HYPOTHESES} contact hypotheses"
                )
            result = _try(part, observed, bodies, chosen, gate, hull)
            if result is not None:
                winners.append(result)
        if winners:
            return _one(part, label, observed, winners)
    raise PlanningError(
        f"{part.name} {label}: no contact hypothesis fits the observation within the declared noise"
    )


def _signature(contacts: Sequence[tuple[str, SpatialDetectedContact]]) -> frozenset:
    return frozenset((n, d.moving_touching, d.fixed_touching) for n, d in contacts)


def _one(part: Solid, label: str, observed: SpatialPose, winners: list) -> SpatialKeyFrame:
    first = winners[0]
    for other in winners[1:]:
        if other[0] != first[0] or _signature(other[1]) != _signature(first[1]):
            raise PlanningError(
                f"{part.name} {label}: ambiguous: {len(winners)} contact hypotheses of "
                f"{len(_signature(first[1]))} planes fit the observation within the noise "
                "and disagree; observe it more precisely or declare less noise"
            )
    pose, contacts, snapped, correction = first
    state = classify([d.contact for _, d in contacts])
    return SpatialKeyFrame(part.name, label, observed, pose, contacts, state, correction, snapped)


def recognise_spatial(spec: SpatialSceneSpec) -> tuple[SpatialKeyFrame, ...]:
    """Every key frame of a spatial scene: each part's storage pose (among the parts
    table's bodies and the parts stored before it), then each observation's frames
    (among the work table's bodies and the parts assembled before it, at their
    recognised final poses).

    Examples
    --------
    >>> from apo_sym.apo3d import EXAMPLE_SPATIAL_SCENE, spatial_scene_from_data
    >>> frames = recognise_spatial(spatial_scene_from_data(EXAMPLE_SPATIAL_SCENE))
    >>> [(f.label, f.state_name, len(f.contacts)) for f in frames]
    [('storage', 'A2', 4), ('frames[0]', 'S', 0), ('frames[1]', 'A2', 4)]
    """
    with scene_units(spec.units[0]):  # messages in the scene's length unit
        return _recognise_all(spec)


def _recognise_all(spec: SpatialSceneSpec) -> tuple[SpatialKeyFrame, ...]:
    out: list[SpatialKeyFrame] = []
    bodies = dict(spec.parts_table.bodies())
    for p in spec.parts:
        frame = recognise_spatial_frame(
            p.solid, p.storage.pose, bodies, spec.observation_noise, "storage"
        )
        out.append(frame)
        bodies[p.name] = p.solid.transformed(frame.pose)
    bodies = dict(spec.work_table.bodies())
    for obs in spec.observations:
        part = spec.part(obs.part)
        last = None
        for j, f in enumerate(obs.frames):
            last = recognise_spatial_frame(
                part.solid, f.pose, bodies, spec.observation_noise, f"frames[{j}]"
            )
            out.append(last)
        assert last is not None
        bodies[part.name] = part.solid.transformed(last.pose)
    return tuple(out)
