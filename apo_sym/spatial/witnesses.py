"""Witnesses for the spatial partition: contact lines, rows at infinity, polyhedral scenes.

* :func:`search_witnesses` finds, by a deterministic randomised search over small
  integer contact lines, a configuration of each spatial state with the fewest
  contacts the lower bound :func:`min_contacts_lower_bound` allows.
* :func:`search_infinity_witnesses` does the same for the candidates that need a
  pure moment ``(0, m)`` among the rows (a contact at infinity).
* :func:`build_scene` turns contact lines into a physical scene: a convex polyhedral
  object with integer vertices and at each contact a small integer tetrahedron of the
  environment, touching in a face–vertex, vertex–face or edge–edge contact.
  :func:`verify_scene` checks it exactly.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from math import isqrt, lcm

import cdd
import cdd.gmp
import numpy as np

from apo_sym.errors import VerificationError
from apo_sym.linalg import cross3, dot, primitive_int, rank
from apo_sym.spatial.classification import signature_of_rows
from apo_sym.spatial.contact import spatial_row
from apo_sym.spatial.states import (
    SPATIAL_STATES,
    SpatialSignature,
    candidate_signatures,
    contact_lemmas_violated,
    general_lemmas_violated,
)

__all__ = [
    "SEARCH_SEED",
    "Line",
    "SpatialScene",
    "build_scene",
    "contact_kind",
    "infinity_candidates",
    "min_contacts_lower_bound",
    "search_infinity_witnesses",
    "search_witnesses",
    "verify_scene",
]

Vec3 = tuple[int, int, int]
Line = tuple[Vec3, Vec3]
"""A contact line ``(point, normal)`` with integer coordinates."""

#: Seed of the witness search (any seed works; this one is recorded in the certificates).
SEARCH_SEED = 20260515

_DIRS: tuple[Vec3, ...] = tuple(d for d in itertools.product((-1, 0, 1), repeat=3) if any(d))
_POINTS: tuple[Vec3, ...] = tuple(itertools.product((-1, 0, 1), repeat=3))


def min_contacts_lower_bound(sig: SpatialSignature) -> int:
    """``max(R + [L > 0], P + [Λ > 0])``: fewer contacts cannot have signature *sig*.

    A cone with a lineality space of dimension ``l > 0`` inside a span of dimension
    ``r`` needs ``r + 1`` generators (``l + 1`` inside the lineality space, which they
    must positively span, and ``r − l`` outside it); applied to the rows in ``R⁶`` and
    to the normals in ``R³``.

    >>> min_contacts_lower_bound(SpatialSignature(6, 6, 3, 3))
    7
    """
    r, lo, p, lam = sig
    return max(r + (lo > 0), p + (lam > 0))


def _random_lines(rng: np.random.Generator, k: int) -> list[Line]:
    ndirs = int(rng.integers(1, k + 1))
    base = [_DIRS[int(rng.integers(len(_DIRS)))] for _ in range(ndirs)]
    concurrent = rng.random() < 0.25
    lines = []
    for _ in range(k):
        n = base[int(rng.integers(ndirs))]
        if rng.random() < 0.35:
            n = (-n[0], -n[1], -n[2])
        p = (0, 0, 0) if concurrent else _POINTS[int(rng.integers(len(_POINTS)))]
        lines.append((p, n))
    return lines


def _float_ranks(lines: Sequence[Line]) -> tuple[int, int]:
    arr = np.array([(*n, *cross3(p, n)) for p, n in lines], dtype=float).reshape(-1, 6)
    if not len(arr):
        return (0, 0)
    return int(np.linalg.matrix_rank(arr)), int(np.linalg.matrix_rank(arr[:, :3]))


def _rows(lines: Sequence[Line]) -> list[tuple[Fraction, ...]]:
    return [spatial_row(p, n) for p, n in lines]


def search_witnesses(
    seed: int = SEARCH_SEED,
    max_tries: int = 400_000,
    progress: Callable[[int, int], None] | None = None,
) -> dict[SpatialSignature, list[Line]]:
    """A minimum-size configuration of contact lines for each spatial state.

    Sizes are tried from 0 up; for each state the first configuration found with
    exactly :func:`min_contacts_lower_bound` contacts is kept (a larger one only if
    the search runs out of tries, which the certificates then report).

    >>> w = search_witnesses(max_tries=2000)
    >>> w[SpatialSignature(1, 0, 1, 0)]
    [((0, 0, 0), (0, 0, 1))]
    """
    rng = np.random.default_rng(seed)
    wanted = {s.signature for s in SPATIAL_STATES}
    found: dict[SpatialSignature, list[Line]] = {SpatialSignature(0, 0, 0, 0): []}
    # Deterministic seeds for the smallest cases: one contact, and its opposite.
    for lines in ([((0, 0, 0), (0, 0, 1))], [((0, 0, 0), (0, 0, 1)), ((0, 0, 0), (0, 0, -1))]):
        found.setdefault(signature_of_rows(_rows(lines)), lines)
    best = {s: len(w) for s, w in found.items()}
    tries = 0
    total = len(wanted)
    while tries < max_tries and any(best.get(s, 99) > min_contacts_lower_bound(s) for s in wanted):
        missing = [s for s in wanted if best.get(s, 99) > min_contacts_lower_bound(s)]
        target = missing[int(rng.integers(len(missing)))]
        k = min_contacts_lower_bound(target)
        lines = _random_lines(rng, max(k, 1))
        tries += 1
        # Cheap filter (float ranks); every kept witness is recomputed exactly below.
        if _float_ranks(lines) not in {(s.rank, s.normal_rank) for s in missing}:
            continue
        sig = signature_of_rows(_rows(lines))
        if sig in wanted and len(lines) < best.get(sig, 99):
            found[sig], best[sig] = lines, len(lines)
            if progress is not None:
                progress(sum(best[s] == min_contacts_lower_bound(s) for s in best), total)
    return found


def infinity_candidates() -> tuple[SpatialSignature, ...]:
    """Candidates allowed by the general lemmas but ruled out for contact rows (35).

    >>> len(infinity_candidates())
    35
    """
    return tuple(
        s
        for s in candidate_signatures()
        if not general_lemmas_violated(s) and contact_lemmas_violated(s)
    )


_E = ((1, 0, 0), (0, 1, 0), (0, 0, 1))
_MOMENT_SETS: tuple[tuple[Vec3, ...], ...] = (
    _E[:1],
    _E[:2],
    _E,
    (_E[0], (-1, 0, 0)),
    (*_E[:2], (0, -1, 0)),
    (*_E[:2], (-1, -1, 0)),
    (*_E, (0, 0, -1)),
    (*_E, (0, -1, -1)),
    (*_E, (-1, -1, -1)),
)


def search_infinity_witnesses(
    seed: int = SEARCH_SEED, max_tries: int = 200_000
) -> dict[SpatialSignature, list[tuple[int, ...]]]:
    """Rows realising each :func:`infinity_candidates` entry: contact rows and pure moments.

    Every row is ``(n, p × n)`` of an integer line or ``(0, m)`` with ``m ≠ 0`` (a
    contact at infinity); at least one row of each witness is of the second kind
    (necessarily, by the contact lemmas).

    >>> w = search_infinity_witnesses(max_tries=3000)
    >>> len(w), w[SpatialSignature(1, 0, 0, 0)]
    (35, [(0, 0, 0, 1, 0, 0)])
    """
    rng = np.random.default_rng(seed)
    wanted = set(infinity_candidates())
    found: dict[SpatialSignature, list[tuple[int, ...]]] = {}
    tries = 0
    while tries < max_tries and wanted - set(found):
        tries += 1
        k = int(rng.integers(0, 7))
        lines = _random_lines(rng, k) if k else []
        rows = [tuple(int(x) for x in r) for r in _rows(lines)]
        # The pure moments: one of the minimal generating sets of the cone types of R³.
        moments = _MOMENT_SETS[int(rng.integers(len(_MOMENT_SETS)))]
        rows.extend((0, 0, 0, *m) for m in moments)
        rows.sort()
        missing = wanted - set(found)
        arr = np.array(rows, dtype=float)
        ranks = (int(np.linalg.matrix_rank(arr)), int(np.linalg.matrix_rank(arr[:, :3])))
        if ranks not in {(s.rank, s.normal_rank) for s in missing}:
            continue
        sig = signature_of_rows(rows)
        if sig in wanted and (sig not in found or len(rows) < len(found[sig])):
            found[sig] = rows
    return found


@dataclass(frozen=True)
class SpatialScene:
    """A physical scene: a convex polyhedral object and one environment body per contact.

    Attributes
    ----------
    object_vertices
        Integer vertices of the convex object.
    contacts
        ``(point, normal)`` per contact, integer; ``point`` lies on a face of the object
        whose inward normal is ``normal``.
    environment
        Per contact, the four integer vertices of a tetrahedron of the environment.
    kinds
        Per contact, ``face-vertex`` (the environment's vertex on the object's face),
        ``vertex-face`` (the object's vertex on the environment's face) or
        ``edge-edge``.
    """

    object_vertices: tuple[Vec3, ...]
    contacts: tuple[Line, ...]
    environment: tuple[tuple[Vec3, ...], ...]
    kinds: tuple[str, ...] = ()


def _upper_norm(d: Sequence[int], k: int = 10**6) -> Fraction:
    """A rational upper bound of the Euclidean norm with denominator *k* (exact if it can be)."""
    sq = dot(d, d)
    root = isqrt(sq)
    if root * root == sq:
        return Fraction(root)
    return Fraction(isqrt(sq * k * k) + 1, k)


def _vertices(ineqs: list[list[Fraction]]) -> list[tuple[Fraction, ...]]:
    mat = cdd.gmp.matrix_from_array(ineqs, rep_type=cdd.RepType.INEQUALITY)
    gen = cdd.gmp.copy_generators(cdd.gmp.polyhedron_from_matrix(mat))
    out = []
    for t, *v in gen.array:
        if t != 1:
            raise VerificationError("scene object is unbounded")  # pragma: no cover
        out.append(tuple(Fraction(x) for x in v))
    return sorted(set(out))


def build_scene(lines: Sequence[Line]) -> SpatialScene:
    """A polyhedral scene whose contacts are the given lines (up to sliding along them).

    Contacts with the same normal direction share one face of the object; each face
    ``d · x ≥ −T |d|`` is pushed out far enough (``T`` doubled until it works) that
    every contact point lies strictly inside every other face's half-space.  The scene
    is then scaled to integer coordinates (a uniform scaling changes no contact state).

    >>> s = build_scene([((0, 0, 0), (0, 0, 1))])
    >>> len(s.object_vertices), s.contacts[0][1]
    (8, (0, 0, 1))
    """
    dirs = sorted({primitive_int(n) for _, n in lines})
    found = None
    for precision in (2, 8, 64, 10**6):
        norms = {d: _upper_norm(d, precision) for d in dirs}
        big = 2
        while big <= 2**16 and found is None:
            planes = {d: -big * norms[d] for d in dirs}
            points = []
            for p, n in lines:
                d = primitive_int(n)
                t = (planes[d] - dot(d, p)) / dot(d, n)
                points.append(tuple(Fraction(x) + t * y for x, y in zip(p, n, strict=True)))
            if all(
                dot(e, q) > planes[e]
                for q, (_, n) in zip(points, lines, strict=True)
                for e in dirs
                if e != primitive_int(n)
            ):
                found = planes, points
            big *= 2
        if found is not None:
            break
    if found is None:  # pragma: no cover - precision 1e-6 separates integer directions
        raise VerificationError("could not place the contact faces")
    planes, points = found
    big //= 2
    box = max((abs(x) for q in points for x in q), default=0) + big
    ineqs = [[-c, *d] for d, c in planes.items()]
    for k in range(3):
        for s in (1, -1):
            e = [0, 0, 0]
            e[k] = -s
            ineqs.append([box, *e])
    verts = _vertices([[Fraction(x) for x in row] for row in ineqs])
    # Contact kinds: a contact alone on its face may stand on a vertex or an edge of the
    # object, pushed out along its own line (the row is unchanged).
    share = {d: sum(primitive_int(n) == d for _, n in lines) for d in dirs}
    size = Fraction(big, 2)
    env, bumps, kinds, contact_points = [], [], [], []
    for i, (q, (_, n)) in enumerate(zip(points, lines, strict=True)):
        a = min(((1, 0, 0), (0, 1, 0), (0, 0, 1)), key=lambda e: abs(dot(e, n)))
        e1 = cross3(n, a)
        e2 = cross3(n, e1)  # e1 × e2 is a positive multiple of n
        depth = size / Fraction(dot(n, n))
        s1 = size / max(abs(x) for x in e1)
        s2 = size / max(abs(x) for x in e2)
        kind = "face-vertex"
        if share[primitive_int(n)] == 1 and i % 3:
            kind = "vertex-face" if i % 3 == 1 else "edge-edge"
        if kind == "face-vertex":
            c = q
            body = [c]
            for u, w in ((1, 0), (0, 1), (-1, -1)):
                body.append(
                    tuple(c[k] - depth * n[k] + s1 * u * e1[k] + s2 * w * e2[k] for k in range(3))
                )
        else:
            shrink = Fraction(1, 4)
            while True:
                c = tuple(q[k] - shrink * depth * n[k] for k in range(3))
                extra = (
                    [c]
                    if kind == "vertex-face"
                    else [tuple(c[k] + t * shrink * s1 * e1[k] for k in range(3)) for t in (1, -1)]
                )
                own = primitive_int(n)
                if all(dot(e, x) > planes[e] for x in extra for e in dirs if e != own):
                    break
                shrink /= 2
            bumps += extra
            if kind == "vertex-face":
                body = [
                    tuple(c[k] + s1 * u * e1[k] + s2 * w * e2[k] for k in range(3))
                    for u, w in ((1, 0), (0, 1), (-1, -1))
                ]
                body.append(tuple(c[k] - depth * n[k] for k in range(3)))
            else:
                body = [tuple(c[k] + t * s2 * e2[k] for k in range(3)) for t in (1, -1)]
                body += [
                    tuple(c[k] - depth * n[k] + t * s1 * e1[k] for k in range(3)) for t in (1, -1)
                ]
        env.append(tuple(body))
        kinds.append(kind)
        contact_points.append(c)
    if bumps:
        verts = _hull_vertices([*verts, *bumps])
    every = (*verts, *contact_points, *(b for e in env for b in e))
    den = lcm(1, *(x.denominator for v in every for x in v))

    def scale(v: Sequence[Fraction]) -> Vec3:
        return (int(v[0] * den), int(v[1] * den), int(v[2] * den))

    return SpatialScene(
        tuple(scale(v) for v in verts),
        tuple((scale(c), tuple(n)) for c, (_, n) in zip(contact_points, lines, strict=True)),  # type: ignore[misc]
        tuple(tuple(scale(b) for b in e) for e in env),
        tuple(kinds),
    )


def _hull_vertices(points: Sequence[Sequence[Fraction]]) -> list[tuple[Fraction, ...]]:
    mat = cdd.gmp.matrix_from_array([[1, *p] for p in points], rep_type=cdd.RepType.GENERATOR)
    ineqs = cdd.gmp.copy_inequalities(cdd.gmp.polyhedron_from_matrix(mat))
    return _vertices([list(r) for r in ineqs.array])


def _facets(vertices: Sequence[Sequence[int]]) -> list:
    mat = cdd.gmp.matrix_from_array([[1, *v] for v in vertices], rep_type=cdd.RepType.GENERATOR)
    return cdd.gmp.copy_inequalities(cdd.gmp.polyhedron_from_matrix(mat)).array


def contact_kind(
    object_vertices: Sequence[Vec3], body: Sequence[Vec3], point: Vec3, normal: Vec3
) -> str:
    """The kind of a contact between two convex bodies, checked exactly.

    Both bodies must lie on their own side of the plane through *point* with
    normal *normal* (the object on the side *normal* points to), and contain
    *point*.  The kind is read off the affine dimensions of the two bodies'
    intersections with the plane: ``face-vertex`` (2, 0), ``vertex-face`` (0, 2) or
    ``edge-edge`` (1, 1, the two edges not parallel).  In each case the bodies meet
    in the single point *point*: they do not interpenetrate.  Anything else raises
    :class:`~apo_sym.errors.VerificationError`.
    """

    def side(vs: Sequence[Vec3]) -> list:
        return [dot(normal, [x - y for x, y in zip(v, point, strict=True)]) for v in vs]

    obj_off, env_off = side(object_vertices), side(body)
    if min(obj_off) < 0:
        raise VerificationError(f"the contact plane at {point} cuts the object")
    if max(env_off) > 0:
        raise VerificationError(f"the environment body at {point} crosses the contact plane")
    for vs, what in ((object_vertices, "object"), (body, "environment body")):
        if any(f[0] + dot(f[1:], point) < 0 for f in _facets(vs)):
            raise VerificationError(f"contact point {point} is not on the {what}")
    on_obj = [v for v, o in zip(object_vertices, obj_off, strict=True) if o == 0]
    on_env = [v for v, o in zip(body, env_off, strict=True) if o == 0]

    def directions(vs: list) -> list:
        return [[x - y for x, y in zip(v, vs[0], strict=True)] for v in vs[1:]]

    dims = (rank(directions(on_obj)), rank(directions(on_env)))
    if dims == (2, 0):
        return "face-vertex"
    if dims == (0, 2):
        return "vertex-face"
    if dims == (1, 1) and rank(directions(on_obj) + directions(on_env)) == 2:
        return "edge-edge"
    raise VerificationError(f"contact at {point} is not a vertex, edge or face contact: {dims}")


def verify_scene(scene: SpatialScene) -> None:
    """Check a scene exactly; raise :class:`~apo_sym.errors.VerificationError` if wrong.

    The object must be a solid (its vertices span R³), and each contact must be a
    face–vertex, vertex–face or edge–edge contact of the object and its environment
    body, of the recorded kind, with the bodies meeting only at the contact point
    (:func:`apo_sym.spatial.witnesses.contact_kind`).
    """
    verts = scene.object_vertices
    if rank([[x - y for x, y in zip(v, verts[0], strict=True)] for v in verts]) != 3:
        raise VerificationError("scene object is not a solid")
    if not len(scene.contacts) == len(scene.environment) == len(scene.kinds):
        raise VerificationError("scene lists differ in length")
    for i, ((p, n), body, kind) in enumerate(
        zip(scene.contacts, scene.environment, scene.kinds, strict=True)
    ):
        got = contact_kind(verts, body, p, n)
        if got != kind:
            raise VerificationError(f"contact {i} is {got}, recorded as {kind}")
