"""Rule M5: every spatial outcome executed on its polyhedral scene, then re-detected.

The witness scene becomes solids (:mod:`apo_sym.solids`): the object, and one convex
piece per environment tetrahedron.  :func:`execute_outcome` moves the object by the
outcome's exact finite motion and

* checks the sweep: for a translation exactly
  (:func:`apo_sym.solids.swept_by_translation`), for a screw by the certified
  :func:`apo_sym.solids.screw_motion_is_free` along the path rational in the Cayley
  parameter (rotation by ``(1, u ω)`` and advance ``(u / s) t`` for ``u`` from 0 to
  ``s``: the screw's own first and second derivatives at the start, so the
  derivation's second-order decisions hold for it).  A sweep that is not proved is
  no execution: it is ``blocked`` if one of :data:`SCREW_SWEEP_SAMPLES` exact poses of
  the path penetrates, and otherwise ``unproved`` (rule M5 refuses what it cannot
  prove);
* re-detects the contacts after the motion exactly
  (:func:`apo_sym.solids.detect_contacts`, independent of the derivation's own
  prediction) and classifies them (:func:`apo_sym.spatial.classify`).

The sampled poses are tested exactly by the separating-axis theorem
(:func:`interiors_meet`, with a float pre-test for speed).
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from functools import cached_property, lru_cache

import numpy as np

from apo_sym.linalg import cross3, dot
from apo_sym.solids import (
    ConvexPolyhedron,
    Screw,
    Solid,
    SpatialPose,
    detect_contacts,
    penetrates,
    screw_motion_is_free,
    swept_by_translation,
)
from apo_sym.spatial import classify
from apo_sym.spatial.witnesses import SpatialScene
from apo_sym.transitions.spatial_derivation import SpatialOutcome
from apo_sym.transitions.spatial_graph import Execution
from apo_sym.transitions.spatial_motion import SpatialMotion

__all__ = [
    "SCREW_SWEEP_SAMPLES",
    "SEPARATION_FILTER_TOLERANCE",
    "execute_outcome",
    "interiors_meet",
]

#: Intermediate poses (besides the end) at which a screw's sweep is checked exactly.
SCREW_SWEEP_SAMPLES = 8


#: Relative size (unit: the sum of the absolute products ``|axis_i| |v_i|`` along each
#: separating axis) of the band in which the floating-point pre-test of
#: :func:`interiors_meet` defers to exact arithmetic; its own rounding error is below
#: 1e-13 of that sum, so outside the band the float answer is the exact one.
SEPARATION_FILTER_TOLERANCE = 1e-9


class _Body:
    """A convex body's vertices and face normals, as floats and (computed when first
    needed) exactly, and its edges."""

    def __init__(self, exact, floats, edges) -> None:
        self._exact = exact  # () -> (vertices, normals), exact
        self.floats, self.float_normals = floats
        self.edges = edges

    @classmethod
    def of(cls, p: ConvexPolyhedron) -> _Body:
        verts = [tuple(Fraction(x) for x in v) for v in p.vertices]
        normals = [tuple(Fraction(x) for x in f.normal) for f in p.faces]
        floats = (np.array(verts, dtype=float), np.array(normals, dtype=float))
        return cls(lambda: (verts, normals), floats, p.edges)

    @cached_property
    def exact(self) -> tuple[list, list]:
        """Vertices and face normals, exact."""
        return self._exact()

    def moved(self, m: SpatialMotion, fraction: Fraction) -> _Body:
        part = _part(m, fraction)
        r = np.array(part.rotation, dtype=float)
        c = np.array(part.axis_point, dtype=float)
        t = np.array(part.translation, dtype=float)
        floats = ((self.floats - c) @ r.T + c + t, self.float_normals @ r.T)

        def exact() -> tuple[list, list]:
            verts, normals = self.exact
            return [part.apply(v) for v in verts], [part.rotate(n) for n in normals]

        return _Body(exact, floats, self.edges)

    def edge_vectors(self, exact: bool) -> list:
        vs = self.exact[0] if exact else self.floats
        return [tuple(vs[j][k] - vs[i][k] for k in range(3)) for i, j in self.edges]


def _part(m: SpatialMotion, fraction: Fraction) -> SpatialMotion:
    return SpatialMotion(
        m.kind,
        m.twist,
        tuple(fraction * x for x in m.translation),
        m.axis_point,
        fraction * m.cayley,
    )


def _separated_along(axis, a: Sequence, b: Sequence) -> bool:
    pa = [dot(axis, v) for v in a]
    pb = [dot(axis, v) for v in b]
    return max(pa) <= min(pb) or max(pb) <= min(pa)


def interiors_meet(a: ConvexPolyhedron, b: ConvexPolyhedron) -> bool:
    """True when the interiors of two convex polyhedra intersect (exact).

    The interiors are disjoint iff ``0`` is not interior to ``a − b``, whose facet
    normals are among the face normals of both and the cross products of an edge of
    each: so iff the projections onto one of those axes overlap in at most a point
    (the separating-axis theorem, touching allowed).  Each axis is tried in floats
    first; only an axis inside the :data:`SEPARATION_FILTER_TOLERANCE` band is decided again
    exactly, so the answer is exact.

    >>> from apo_sym.solids import box
    >>> interiors_meet(box((0, 0, 0), (1, 1, 1)), box((1, 0, 0), (2, 1, 1)))  # touching
    False
    >>> interiors_meet(box((0, 0, 0), (1, 1, 1)), box((0, 0, 0), (1, 1, 1)))
    True
    """
    return _meet(_Body.of(a), _Body.of(b))


def _meet(a: _Body, b: _Body) -> bool:
    """:func:`interiors_meet` of two bodies already prepared (moved ones, in the sweep)."""
    fa, fb = np.array(a.edge_vectors(False)), np.array(b.edge_vectors(False))
    pairs = [(i, j) for i in range(len(fa)) for j in range(len(fb))]
    cross = np.cross(fa[:, None, :], fb[None, :, :]).reshape(-1, 3)
    axes = np.vstack([a.float_normals, b.float_normals, cross])
    pa, pb = axes @ a.floats.T, axes @ b.floats.T
    gap = np.maximum(pa.min(axis=1) - pb.max(axis=1), pb.min(axis=1) - pa.max(axis=1))
    scale = np.abs(axes) @ np.abs(np.vstack([a.floats, b.floats])).max(axis=0)
    band = SEPARATION_FILTER_TOLERANCE * (scale + 1.0)
    if np.any(gap > band):
        return False  # separated along an axis, beyond any rounding
    ea, eb = None, None
    for k in np.flatnonzero(np.abs(gap) <= band):
        n_faces = len(a.float_normals) + len(b.float_normals)
        if k < n_faces:
            axis = (*a.exact[1], *b.exact[1])[k]
        else:
            if ea is None:
                ea, eb = a.edge_vectors(True), b.edge_vectors(True)
            i, j = pairs[k - n_faces]
            axis = cross3(ea[i], eb[j])
            if not any(axis):
                continue
        if _separated_along(axis, a.exact[0], b.exact[0]):
            return False
    return True


@lru_cache(maxsize=128)
def _bodies(scene: SpatialScene) -> tuple[ConvexPolyhedron, tuple[ConvexPolyhedron, ...]]:
    # Each body once: contacts of one face-face or edge-face contact share their body.
    return ConvexPolyhedron(scene.object_vertices), tuple(
        ConvexPolyhedron(b) for b in dict.fromkeys(scene.environment)
    )


def _pose(m: SpatialMotion) -> SpatialPose:
    """The end pose ``x ↦ R (x − c) + c + t``."""
    r, c = m.rotation, m.axis_point
    shift = tuple(c[k] - dot(r[k], c) + m.translation[k] for k in range(3))
    return SpatialPose(r, shift)


def _sweep_hits(
    obj: ConvexPolyhedron, env: Sequence[ConvexPolyhedron], m: SpatialMotion
) -> tuple[str, str]:
    """``(what the sweep runs into or "", how it was checked)``.

    A translation's sweep is exact; a screw's is proved free by
    :func:`apo_sym.solids.screw_motion_is_free` (``"certified"``); where that cannot
    certify it, the exact poses sampled on the path tell a penetration (blocked) from
    a sweep that is only not proved (``"unproved"``).
    """
    if m.motion == "T":
        swept = swept_by_translation(obj, m.translation)
        hit = [i for i, e in enumerate(env) if penetrates(swept, e)]
        return (f"the translation's sweep enters environment body {hit[0]}" if hit else ""), "exact"
    screw = Screw(m.axis_point, m.omega, m.cayley, 2 * m.pitch * m.cayley, "cayley")
    if screw_motion_is_free(obj, list(env), screw):
        return "", "certified"
    bodies = [_Body.of(e) for e in env]
    start = _Body.of(obj)
    steps = SCREW_SWEEP_SAMPLES + 1
    for j in range(1, steps + 1):
        moved = start.moved(m, Fraction(j, steps))
        hit = [i for i, e in enumerate(bodies) if _meet(moved, e)]
        if hit:
            return f"the screw enters environment body {hit[0]} at step {j} of {steps}", "sampled"
    return "", "unproved"


def _same(got: Sequence, want: Sequence) -> bool:
    def key(c) -> tuple:
        p, n = c
        m = max(abs(Fraction(x)) for x in n)
        return (tuple(Fraction(x) for x in p), tuple(Fraction(x) / m for x in n))

    return sorted(map(key, got)) == sorted(map(key, want))


def execute_outcome(o: SpatialOutcome) -> Execution:
    """Execute one outcome (M5): the sweep, then the contacts re-detected and classified.

    The execution confirms the outcome when the sweep is free and the re-detected
    contacts are exactly the outcome's predicted after-contacts; ``note`` says why not.
    """
    obj, env = _bodies(o.scene)
    hit, sweep = _sweep_hits(obj, env, o.motion)
    if hit:
        return Execution(True, None, 0, hit, sweep)
    if sweep == "unproved":
        return Execution(False, None, 0, "the screw's sweep is not proved free", sweep)
    moved = Solid("object", (obj.transformed(_pose(o.motion)),))
    found = detect_contacts(moved, Solid("environment", env)) if env else ()
    contacts = [(d.contact.point, d.contact.normal) for d in found]
    state = classify(contacts).state
    if not _same(contacts, o.after):
        return Execution(
            False,
            state,
            len(contacts),
            f"re-detected {len(contacts)} contacts ({state.name}), "
            f"predicted {len(o.after)} ({o.target.name})",
            sweep,  # the sweep was proved: only the contacts after it differ
        )
    return Execution(False, state, len(contacts), "", sweep)
