"""Which contacts an observed motion keeps, and the mode that follows.

A contact of the end key frame is **kept** from the start key frame when the same
pair of bodies touches along the same feature region and the contact stays tight
along the motion:

* the end contact and some start contact are between the same body and the same
  pieces, and each touching feature of one contains the other's (by their vertices:
  an edge of a face, or the face itself) — a face–face contact that becomes edge–face
  as the part tips about that edge is the same contact, shrunk;
* the end contact's point stays in its contact plane along the whole motion (exact):
  a translation along the plane, or a screw that leaves the point's distance to the
  plane unchanged at every angle — a point on the axis of a turn about a kept edge.

A contact of the end frame that is not kept is **made**.  The mode is ``guarded``
when the motion makes a contact (stop on its reaction), ``compliant`` when it only
keeps some (hold a light force along them), ``free`` otherwise.  Poses are the key
frames' localised poses in the work table's frame.

>>> from fractions import Fraction
>>> from apo_sym.solids import Screw
>>> from apo_sym.apo3d.spatial_motions import SpatialMotion
>>> from apo_sym.solids import SpatialPose
>>> turn = Screw((0, 0, 0), (0, 1, 0), Fraction(1, 3))  # about the y axis
>>> m = SpatialMotion("screw", SpatialPose(), turn.pose(), screw=turn)
>>> stays_tight(m, (5, 0, 0), (0, 0, 1)), stays_tight(m, (0, 7, 0), (0, 0, 1))
(False, True)
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from fractions import Fraction

from apo_sym.apo3d.spatial_motions import SpatialMotion
from apo_sym.apo3d.spatial_recognition import _vertex_ids
from apo_sym.linalg import cross3, dot
from apo_sym.solids import Feature, Solid, SpatialDetectedContact

__all__ = ["contact_mode", "stays_tight"]

_Pair = tuple[str, SpatialDetectedContact]


def stays_tight(motion: SpatialMotion, point: Sequence, normal: Sequence) -> bool:
    """Does *point*, moved by *motion*, stay in the plane through it with *normal*
    at every instant (exact)?  *point* may be any point of its trajectory."""
    n = tuple(Fraction(c) for c in normal)
    if motion.kind == "none":
        return True
    if motion.screw is None:
        return dot(n, motion.vector) == 0
    s = motion.screw
    u = tuple(Fraction(c) for c in s.axis_direction)
    if s.advance and dot(n, u):
        return False
    r = tuple(Fraction(p) - Fraction(c) for p, c in zip(point, s.axis_point, strict=True))
    along = dot(u, r) / dot(u, u)
    perp = tuple(a - along * b for a, b in zip(r, u, strict=True))
    # n·R(θ)r = (u·r)(n·u)/|u|² + cos θ n·r⊥ + sin θ n·(û×r): constant iff both vanish
    return dot(n, perp) == 0 and dot(n, cross3(u, perp)) == 0


def _ids(solid: Solid, f: Feature) -> frozenset[int]:
    return frozenset(_vertex_ids(solid.pieces[f.piece], f.kind, f.index))


def _related(part: Solid, body: Solid, a: SpatialDetectedContact, b: SpatialDetectedContact):
    """The smaller of two contacts on the same feature region (one's touching features
    inside the other's), or None when they are different contacts."""
    fa = (a.moving_touching, a.fixed_touching)
    fb = (b.moving_touching, b.fixed_touching)
    if any(x.piece != y.piece for x, y in zip(fa, fb, strict=True)):
        return None
    ia = (_ids(part, fa[0]), _ids(body, fa[1]))
    ib = (_ids(part, fb[0]), _ids(body, fb[1]))
    if ib[0] <= ia[0] and ib[1] <= ia[1]:
        return b
    if ia[0] <= ib[0] and ia[1] <= ib[1]:
        return a
    return None


def contact_mode(
    part: Solid,
    bodies: Mapping[str, Solid],
    start: Sequence[_Pair],
    end: Sequence[_Pair],
    motion: SpatialMotion,
) -> tuple[str, tuple[str, ...]]:
    """The mode and the contacts kept (``"body: kind"``) of *motion* from the contacts
    *start* to *end* (module text); *motion* maps the start key frame's pose onto the
    end's in the frame of *bodies*."""
    kept: list[str] = []
    made = False
    for name, d in end:
        smaller = None
        if stays_tight(motion, d.contact.point, d.contact.normal):
            for other, c in start:
                if other == name:
                    smaller = smaller or _related(part, bodies[name], c, d)
        if smaller is None:
            made = True
        else:
            kept.append(f"{name}: {smaller.kind}")
    kept_t = tuple(dict.fromkeys(kept))
    return ("guarded" if made else "compliant" if kept_t else "free"), kept_t
