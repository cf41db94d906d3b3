"""Extra witness scenes per spatial state: natural box scenes and embedded planar witnesses.

One certified witness per state (``spatial_states.json``) cannot show every outcome of
the motion model: the outcome of a motion depends on which contacts it keeps, and a
witness with the fewest contacts has no face of its cones that keeps, say, three
coplanar contacts (box on a table) while the others detach.  This module generates,
deterministically and exactly, more scenes per state:

* *natural scenes* (:func:`natural_scenes`): the cube ``[0, 4]³`` against environment
  blocks, each touching it face to face (a slab under a face: the face's four corners),
  edge to face (a wedge under an edge: its two ends) or vertex to face (a tetrahedron
  under a corner: one contact) — the table, walls and corners of an assembly.  The
  26 features of the cube are combined one, two, or three at a time (three only with
  at most one edge or corner among them), one combination per class of the cube's 48
  symmetries (the first in the enumeration order); a slab next to an earlier slab stops at
  the cube's face, so the two meet along a line and never overlap; combinations whose
  blocks overlap are dropped.
* *embedded planar scenes* (:func:`embedded_planar_scenes`): every planar witness
  scene (:data:`apo_sym.transitions.witnesses.WITNESS_SCENES`) with its object made a
  bipyramid over its polygon (apexes above and below an interior point) and every
  environment part extruded into a prism; the planar contacts stay point contacts in
  the plane ``z = 0`` with normals ``(a, b, 0)``, which is how
  :func:`apo_sym.spatial.planar_to_spatial` embeds the states (an extruded object
  prism would make every contact a segment, a different spatial state).  Scenes with a
  part that is not convex, or with an environment part that touches nothing, are left
  out (every body of a scene must carry a contact, so that executing a motion checks
  the whole environment).

Every scene is physical (no two bodies' interiors meet, exactly) and its contacts are
those :func:`apo_sym.solids.detect_contacts` finds, classified by
:func:`apo_sym.spatial.classify`.  :func:`extra_scenes` keeps per state the
:data:`EXTRA_SCENES_PER_STATE` scenes with the fewest contacts (natural before planar,
then in enumeration order), for the states that can move.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from fractions import Fraction
from math import lcm

from apo_sym.errors import VerificationError
from apo_sym.solids import ConvexPolyhedron, Solid, detect_contacts, penetrates, prism
from apo_sym.spatial import SpatialState, classify, planar_to_spatial
from apo_sym.spatial.witnesses import SpatialScene

__all__ = [
    "EXTRA_SCENES_PER_STATE",
    "NATURAL_BOX",
    "ExtraScene",
    "embedded_planar_scenes",
    "extra_scenes",
    "natural_scenes",
    "scene_from_bodies",
]

#: Extra scenes kept per state: the fewest contacts first (a bound on the derivation's
#: cost, which grows with the contacts of every scene).
EXTRA_SCENES_PER_STATE = 3

#: Edge length of the natural scenes' cube ``[0, NATURAL_BOX]³`` (scene units).
NATURAL_BOX = 4

Vec3 = tuple[int, int, int]
Sign = tuple[int, int, int]


@dataclass(frozen=True)
class ExtraScene:
    """A generated scene of ``state``: ``family`` ``"natural"`` or ``"planar"``."""

    name: str
    state: SpatialState
    family: str
    description: str
    scene: SpatialScene


_KINDS = {("vertex", "face"): "vertex-face", ("face", "vertex"): "face-vertex"}


def _kind(d) -> str:
    """The motion model's kind of a detected contact (the feature that carries it)."""
    if d.moving.kind == "vertex" and d.fixed_touching.kind == "face":
        return "vertex-face"  # the object's vertex moves on the fixed plane
    if d.fixed.kind == "vertex" and d.moving_touching.kind == "face":
        return "face-vertex"
    if (d.moving.kind, d.fixed.kind) == ("edge", "edge"):
        if (d.moving_touching.kind, d.fixed_touching.kind) == ("edge", "edge"):
            return "edge-edge"
    raise VerificationError(f"contact at {d.contact.point} is {d.kind}: not a point contact kind")


def _normal(n: Sequence[Fraction | int]) -> Vec3:
    """A detected contact's normal (a primitive integer vector) as ints."""
    if any(Fraction(x).denominator != 1 for x in n):
        raise VerificationError(f"contact normal {n} is not an integer vector")
    return (int(n[0]), int(n[1]), int(n[2]))


def _integer(points: Sequence[Sequence[Fraction]], den: int) -> tuple[Vec3, ...]:
    return tuple((int(p[0] * den), int(p[1] * den), int(p[2] * den)) for p in points)


def scene_from_bodies(
    object_vertices: Sequence[Sequence[Fraction | int]],
    bodies: Sequence[Solid | ConvexPolyhedron],
) -> SpatialScene:
    """The scene of a convex object among fixed bodies, its contacts detected exactly.

    The coordinates are scaled to integers (a uniform scaling changes no state);
    contact ``i``'s environment body is the convex piece it touches.

    Raises
    ------
    VerificationError
        If two bodies' interiors meet, a contact is of no point-contact kind, or a
        piece of the environment carries no contact.

    Examples
    --------
    >>> from apo_sym.solids import box
    >>> s = scene_from_bodies(box((0, 0, 0), (2, 2, 2)).vertices, [box((-1, -1, -1), (3, 3, 0))])
    >>> len(s.contacts), classify(s.contacts).name, set(s.kinds)
    (4, 'A2', {'vertex-face'})
    """
    obj = ConvexPolyhedron(object_vertices)
    solids = [b if isinstance(b, Solid) else Solid(f"body {k}", (b,)) for k, b in enumerate(bodies)]
    pieces = [p for s in solids for p in s.pieces]
    if any(penetrates(obj, p) for p in pieces) or any(
        penetrates(p, q) for p, q in itertools.combinations(pieces, 2)
    ):
        raise VerificationError("the bodies of the scene overlap")
    found = detect_contacts(obj, solids)
    index = {s.name: k for k, s in enumerate(solids)}
    touched = [solids[index[d.fixed.solid]].pieces[d.fixed.piece] for d in found]
    if any(all(p is not t for t in touched) for p in pieces):
        raise VerificationError("a piece of the environment carries no contact")
    every = [
        *obj.vertices,
        *(d.contact.point for d in found),
        *(v for p in touched for v in p.vertices),
    ]
    den = lcm(1, *(Fraction(x).denominator for v in every for x in v))
    return SpatialScene(
        _integer(obj.vertices, den),
        tuple((_integer([d.contact.point], den)[0], _normal(d.contact.normal)) for d in found),
        tuple(_integer(p.vertices, den) for p in touched),
        tuple(_kind(d) for d in found),
    )


# --- natural scenes ------------------------------------------------------------------------


def _features() -> list[Sign]:
    """The cube's 26 features as sign vectors (faces, then edges, then corners)."""
    signs = [s for s in itertools.product((-1, 0, 1), repeat=3) if any(s)]
    return sorted(signs, key=lambda s: (sum(map(abs, s)), s))


def _point(s: Sign, u: Sequence[int], tangential: dict[int, int]) -> Vec3:
    """The world point with outward coordinates *u* beyond feature *s*."""
    out, j = [], 0
    for k in range(3):
        if s[k]:
            out.append((0 if s[k] < 0 else NATURAL_BOX) + s[k] * u[j])
            j += 1
        else:
            out.append(tangential[k])
    return (out[0], out[1], out[2])


def _block(s: Sign, ranges: dict[int, tuple[int, int]]) -> ConvexPolyhedron:
    """The block under feature *s* (a slab, a wedge or a tetrahedron)."""
    free = [k for k in range(3) if not s[k]]
    cross = {
        1: [(0,), (2,)],
        2: [(2, -2), (-2, 2), (2, 2)],
        3: [(2, -1, -1), (-1, 2, -1), (-1, -1, 2), (2, 2, 2)],
    }[3 - len(free)]
    corners = itertools.product(*(ranges[k] for k in free))
    return ConvexPolyhedron(
        [_point(s, u, dict(zip(free, c, strict=True))) for c in corners for u in cross]
    )


def _blocks(combo: Sequence[Sign]) -> list[ConvexPolyhedron]:
    out = []
    for i, s in enumerate(combo):
        ranges = {k: (-1, NATURAL_BOX + 1) for k in range(3) if not s[k]}
        for t in combo[:i]:  # a slab next to an earlier slab stops at the cube's face
            k = next(k for k in range(3) if t[k])
            if sum(map(abs, s)) == sum(map(abs, t)) == 1 and k in ranges:
                lo, hi = ranges[k]
                ranges[k] = (0, hi) if t[k] < 0 else (lo, NATURAL_BOX)
        out.append(_block(s, ranges))
    return out


def _describe(combo: Sequence[Sign]) -> str:
    axes = "xyz"

    def name(s: Sign) -> str:
        part = "".join(("+" if v > 0 else "-") + axes[k] for k, v in enumerate(s) if v)
        return {1: "face", 2: "edge", 3: "corner"}[sum(map(abs, s))] + " " + part

    return "cube: blocks on " + ", ".join(name(s) for s in combo)


_SYMMETRIES = [
    (perm, signs)
    for perm in itertools.permutations(range(3))
    for signs in itertools.product((1, -1), repeat=3)
]


def _canonical(combo: Sequence[Sign]) -> tuple[Sign, ...]:
    """The least image of a combination under the cube's 48 symmetries."""
    images = []
    for perm, signs in _SYMMETRIES:
        image = []
        for s in combo:
            t = [0, 0, 0]
            for k in range(3):
                t[perm[k]] = signs[k] * s[k]
            image.append((t[0], t[1], t[2]))
        images.append(tuple(sorted(image)))
    return min(images)


def _combos() -> Iterator[tuple[Sign, ...]]:
    """One combination of features per orbit of the cube's symmetries."""
    feats, seen = _features(), set()
    for size in (1, 2, 3):
        for combo in itertools.combinations(feats, size):
            if size == 3 and sum(sum(map(abs, s)) > 1 for s in combo) > 1:
                continue
            key = _canonical(combo)
            if key not in seen:
                seen.add(key)
                yield combo


def natural_scenes() -> Iterator[tuple[str, SpatialScene]]:
    """``(description, scene)`` of every natural scene, in enumeration order (one
    combination of blocks per symmetry class of the cube).

    >>> desc, scene = next(natural_scenes())
    >>> desc, len(scene.contacts), classify(scene.contacts).name
    ('cube: blocks on face -x', 4, 'A2')
    """
    cube = [(x, y, z) for x in (0, NATURAL_BOX) for y in (0, NATURAL_BOX) for z in (0, NATURAL_BOX)]
    for combo in _combos():
        try:
            yield _describe(combo), scene_from_bodies(cube, _blocks(combo))
        except VerificationError:
            continue  # blocks that overlap: no scene


# --- embedded planar scenes ----------------------------------------------------------------


def _convex(poly: Sequence[tuple[Fraction, Fraction]]) -> bool:
    n = len(poly)
    turns = [
        (poly[(i + 1) % n][0] - poly[i][0]) * (poly[(i + 2) % n][1] - poly[i][1])
        - (poly[(i + 1) % n][1] - poly[i][1]) * (poly[(i + 2) % n][0] - poly[i][0])
        for i in range(n)
    ]
    return all(t > 0 for t in turns) or all(t < 0 for t in turns)


def embedded_planar_scenes() -> Iterator[tuple[str, SpatialScene]]:
    """``(description, scene)`` of every planar witness scene embedded in space.

    >>> desc, scene = next(embedded_planar_scenes())
    >>> desc, classify(scene.contacts).name
    ('planar A: triangle on one vertex', 'A')
    """
    from apo_sym.transitions.witnesses import WITNESS_SCENES

    for state, scenes in WITNESS_SCENES.items():
        for w in scenes:
            poly = [(Fraction(x), Fraction(y)) for x, y in w.scene.obj.world]
            parts = [[(Fraction(x), Fraction(y)) for x, y in p.world] for p in w.scene.environment]
            if not all(map(_convex, [poly, *parts])):
                continue  # every body one convex piece (the certificate's bodies)
            height = max(max(abs(x), abs(y)) for x, y in poly) + 1
            cx = sum(x for x, _ in poly) / len(poly)
            cy = sum(y for _, y in poly) / len(poly)
            obj = [(x, y, Fraction(0)) for x, y in poly]
            obj += [(cx, cy, height), (cx, cy, -height)]
            env = []
            for part in parts:
                (piece,) = prism(part, 2 * height).pieces
                env.append(ConvexPolyhedron([(x, y, z - height) for x, y, z in piece.vertices]))
            try:
                scene = scene_from_bodies(obj, env)
            except VerificationError:
                continue  # an environment piece far from the object: not embedded
            if classify(scene.contacts).state is planar_to_spatial(state.name):
                yield f"planar {state.name}: {w.name}", scene


# --- the bounded family --------------------------------------------------------------------


def extra_scenes(per_state: int = EXTRA_SCENES_PER_STATE) -> tuple[ExtraScene, ...]:
    """The extra scenes: per state that can move, the *per_state* with the fewest contacts.

    Scenes are named ``<state>/n<k>`` (natural) or ``<state>/p<k>`` (planar), ``k``
    their rank in the state's list; the result is sorted by state order, then rank.
    """
    from apo_sym.spatial import SPATIAL_STATES

    found: dict[str, list[tuple[int, int, int, str, str, SpatialScene]]] = {}
    families = (("natural", natural_scenes()), ("planar", embedded_planar_scenes()))
    for f, (family, scenes) in enumerate(families):
        for j, (desc, scene) in enumerate(scenes):
            state = classify(scene.contacts).state
            if state.signature.lineality == 6:
                continue  # A* = {0}: no motion to derive
            found.setdefault(state.name, []).append(
                (len(scene.contacts), f, j, family, desc, scene)
            )
    out = []
    for st in SPATIAL_STATES:
        for k, (_, _, _, family, desc, scene) in enumerate(
            sorted(found.get(st.name, []))[:per_state]
        ):
            out.append(ExtraScene(f"{st.name}/{family[0]}{k + 1}", st, family, desc, scene))
    return tuple(out)
