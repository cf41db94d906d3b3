"""Empirical census of spatial contact states (an independent lower bound).

A spatial contact is a point ``p`` in R³ and a normal ``n`` in R³ (from the
environment into the object); its row is ``(n, p × n)`` in R⁶.  The feasible
twists ``x = (v, ω)`` form the cone ``A* = {x : r_i · x >= 0}``, and the
feasible translations ``A* ∩ T`` (``T = {ω = 0}``) are the cone
``{v : n_i · v >= 0}`` in R³.  A polyhedral cone of lineality ``d`` and
dimension ``k`` has faces of every dimension ``d … k`` (Tucker–Goldman), so its
face-dimension set is the *cone type* ``(d, k)``, and the spatial contact state
of a configuration is the pair (type of ``A*``, type of ``A* ∩ T``).

This script imports nothing from ``apo_sym``.  It generates exact (integer and
rational) contact configurations from many families, computes each state
exactly with the Parma Polyhedra Library (``pplpy``), and records for every
state seen how often it occurred, the fewest contacts seen and one smallest
witness.  It also records the signature ``(R, L, P, Λ)``: rank and lineality
(dimension of the largest linear subspace of the cone *generated* by the rows)
of the rows in R⁶ and of the normals in R³.  These are computed separately —
rank by exact Gaussian elimination, lineality from PPL's generator
representation of the generated cone — and duality says ``A*`` has type
``(6 - R, 6 - L)`` and ``A* ∩ T`` type ``(3 - P, 3 - Λ)``; every configuration
is checked against that, and a random subset (and every witness) against
cddlib's exact ``cdd.gmp``.  Any disagreement is counted and reported in the
output (it should be zero).

Families (each configuration carries its family name):

``random``
    Independent small-integer points and normals.
``coincident``
    Contacts drawn from tiny pools of points and normals with random signs, with
    structure flags: shared points, parallel / antiparallel normals, coplanar
    points, normals in a plane, concurrent lines, parallel lines in a plane.
``scene``
    Contacts of actual integer polyhedra (cube, boxes, tetrahedra, pyramid,
    prism, wedge, octahedron) against supporting half-space obstacles
    (vertex–face, edge–face and face–face contacts, all touching vertices
    included, so the contact regions are exactly those of the pose), environment
    vertices touching object faces (face–vertex), and environment edges crossing
    object edges on a supporting plane (edge–edge, normal ``±e1 × e2``).  Named
    set-ups (table, corner of two and three walls, slot, peg in a hole, wedge on
    a slope) and random sets of obstacles.  The witness keeps the scene.
``planar``
    Planar configurations embedded in 3-D (``z = 0``, normals in the plane),
    optionally with the lamina also resting on a table.
``translational``
    All contacts at one point (every rotation about it is free to first order),
    optionally with extra contacts elsewhere.
``exhaustive``
    Every subset, up to a size bound, of small pools of contacts, and random
    larger subsets of the same pools.

Every witness kept for a state is shrunk afterwards by deleting contacts (or,
for a scene, whole features, so it stays a physical scene) while the state is
unchanged.  Each state also gets the elementary lower bound on its number of
contacts, ``R`` if ``L = 0`` and ``R + 1`` otherwise, and the candidate
signatures allowed by a few elementary necessary conditions
(``elementary_candidates``) are compared with those seen.

This is an empirical lower bound on the number of realisable spatial states; it
proves nothing about states it does not find.

Usage::

    python benchmarks/spatial_census.py [--quick] [--seed S] [--out FILE]
                                        [--cdd-fraction F]

``--quick`` runs in well under 30 s; the default mode takes a few minutes and
reports progress on stderr.  One JSON object is written to stdout or, atomically,
to ``--out``.
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import os
import sys
import tempfile
import time
from collections import Counter
from collections.abc import Iterable, Iterator
from fractions import Fraction
from typing import Any

import cdd
import cdd.gmp
import numpy as np
import ppl

Vec = tuple[Fraction, ...]
Contact = tuple[Vec, Vec]  # (point, normal)

# --------------------------------------------------------------------------- #
# exact linear algebra


def vec(*xs: Any) -> Vec:
    """A tuple of Fractions."""
    return tuple(Fraction(x) for x in xs)


def cross(a: Vec, b: Vec) -> Vec:
    """Exact cross product in R³."""
    return (
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    )


def dot(a: Vec, b: Vec) -> Fraction:
    return sum((x * y for x, y in zip(a, b, strict=True)), Fraction(0))


def sub(a: Vec, b: Vec) -> Vec:
    return tuple(x - y for x, y in zip(a, b, strict=True))


def add(a: Vec, b: Vec) -> Vec:
    return tuple(x + y for x, y in zip(a, b, strict=True))


def scale(t: Any, a: Vec) -> Vec:
    return tuple(Fraction(t) * x for x in a)


def contact_row(p: Vec, n: Vec) -> Vec:
    """The row ``(n, p × n)`` of the contact ``(p, n)``."""
    return tuple(n) + cross(p, n)


def primitive(row: Iterable[Fraction]) -> tuple[int, ...]:
    """The primitive integer vector on the ray of ``row`` (positive multiple)."""
    row = list(row)
    if all(type(x) is int for x in row):
        ints = row
    else:
        row = [Fraction(x) for x in row]
        den = 1
        for x in row:
            den = den * x.denominator // math.gcd(den, x.denominator)
        ints = [x.numerator * (den // x.denominator) for x in row]
    g = 0
    for v in ints:
        g = math.gcd(g, v)
    if g == 0:
        return tuple(ints)
    return tuple(v // g for v in ints)


def rank(rows: Iterable[Iterable[Any]]) -> int:
    """Exact rank over the rationals (fraction-free elimination on integers)."""
    m = [list(primitive(r)) for r in rows]
    m = [r for r in m if any(r)]
    rk = 0
    while m:
        piv = m.pop()
        c = next(k for k, a in enumerate(piv) if a)
        rk += 1
        nxt = []
        for r in m:
            if r[c]:
                r = [a * piv[c] - b * r[c] for a, b in zip(r, piv, strict=True)]
                g = 0
                for a in r:
                    g = math.gcd(g, a)
                if g == 0:
                    continue
                r = [a // g for a in r]
            nxt.append(r)
        m = nxt
    return rk


# --------------------------------------------------------------------------- #
# exact cone computations


def ppl_dual_type(rows: list[tuple[int, ...]], dim: int) -> tuple[int, int]:
    """Type ``(lineality, dimension)`` of ``{x : r · x >= 0 for r in rows}`` (PPL)."""
    xs = [ppl.Variable(i) for i in range(dim)]
    poly = ppl.C_Polyhedron(dim, "universe")
    for r in rows:
        poly.add_constraint(
            sum((c * x for c, x in zip(r, xs, strict=True) if c), ppl.Linear_Expression(0)) >= 0
        )
    lines = sum(1 for g in poly.minimized_generators() if g.is_line())
    return lines, poly.affine_dimension()


def ppl_generated_lineality(rows: list[tuple[int, ...]], dim: int) -> int:
    """Lineality (dimension of the largest subspace) of the cone generated by ``rows``."""
    if not rows:
        return 0
    xs = [ppl.Variable(i) for i in range(dim)]
    poly = ppl.C_Polyhedron(dim, "empty")
    poly.add_generator(ppl.point())
    for r in rows:
        poly.add_generator(
            ppl.ray(sum((c * x for c, x in zip(r, xs, strict=True) if c), ppl.Linear_Expression(0)))
        )
    return sum(1 for g in poly.minimized_generators() if g.is_line())


def cdd_dual_type(rows: list[tuple[int, ...]], dim: int) -> tuple[int, int]:
    """Type of ``{x : r · x >= 0}`` by cddlib's exact double description.

    cddlib traps handled: no rows gives no generators (the whole space); the
    apex of a cone may be omitted or given as a vertex (ignored); each line is
    listed once, in ``lin_set``.
    """
    if not rows:
        return dim, dim
    mat = cdd.gmp.matrix_from_array([[0, *r] for r in rows], rep_type=cdd.RepType.INEQUALITY)
    gens = cdd.gmp.copy_generators(cdd.gmp.polyhedron_from_matrix(mat))
    lines, rays = [], []
    for i, g in enumerate(gens.array):
        if g[0] != 0:  # a vertex: the apex of the cone
            if any(x != 0 for x in g[1:]):
                raise AssertionError(f"cdd returned a non-zero vertex for a cone: {g}")
            continue
        (lines if i in gens.lin_set else rays).append(g[1:])
    return rank(lines), rank(lines + rays)


_ROWS: dict[Contact, tuple[int, ...]] = {}


def contact_primitive_row(p: Vec, n: Vec) -> tuple[int, ...]:
    """The primitive integer row of a contact (memoised)."""
    key = (tuple(p), tuple(n))
    r = _ROWS.get(key)
    if r is None:
        r = _ROWS[key] = primitive(contact_row(p, n))
    return r


def canonical_rows(contacts: list[Contact]) -> tuple[tuple[int, ...], ...]:
    """The set of rows up to positive scaling, sorted (the state depends only on it)."""
    return tuple(sorted({contact_primitive_row(p, n) for p, n in contacts}))


_CACHE: dict[tuple[tuple[int, ...], ...], dict[str, Any]] = {}
CHECKS: Counter = Counter()
MISMATCHES: list[dict[str, Any]] = []


def signature_of_rows(rows: tuple[tuple[int, ...], ...]) -> dict[str, Any]:
    """State and ``(R, L, P, Λ)`` of a canonical row set, checked by duality."""
    hit = _CACHE.get(rows)
    if hit is not None:
        return hit
    rows_l = list(rows)
    normals = sorted({primitive(r[:3]) for r in rows_l})
    a_type = ppl_dual_type(rows_l, 6)
    t_type = ppl_dual_type(normals, 3)
    R, P = rank(rows_l), rank(normals)
    L = ppl_generated_lineality(rows_l, 6)
    Lam = ppl_generated_lineality(normals, 3)
    CHECKS["duality_checked"] += 1
    if a_type != (6 - R, 6 - L) or t_type != (3 - P, 3 - Lam):
        CHECKS["duality_mismatch"] += 1
        MISMATCHES.append(
            {
                "rows": [list(map(str, r)) for r in rows_l],
                "astar": a_type,
                "trans": t_type,
                "RLPL": (R, L, P, Lam),
            }
        )
    sig = {"astar": a_type, "trans": t_type, "RLPL": (R, L, P, Lam)}
    _CACHE[rows] = sig
    return sig


def signature(contacts: list[Contact]) -> dict[str, Any]:
    """State and signature of a contact configuration (exact, PPL)."""
    return signature_of_rows(canonical_rows(contacts))


def cdd_state(contacts: list[Contact]) -> tuple[tuple[int, int], tuple[int, int]]:
    """The state computed independently with cddlib (no PPL, no cache)."""
    rows = [primitive(contact_row(p, n)) for p, n in contacts]
    normals = [primitive(n) for _, n in contacts]
    return cdd_dual_type(rows, 6), cdd_dual_type(normals, 3)


def face_dims(t: tuple[int, int]) -> list[int]:
    return list(range(t[0], t[1] + 1))


# --------------------------------------------------------------------------- #
# polyhedra


class Polytope:
    """A convex integer polytope in R³ with its facets and edges (via PPL)."""

    def __init__(self, name: str, vertices: list[tuple[int, int, int]]):
        self.name = name
        xs = [ppl.Variable(i) for i in range(3)]
        poly = ppl.C_Polyhedron(3, "empty")
        for v in vertices:
            poly.add_generator(
                ppl.point(
                    sum((c * x for c, x in zip(v, xs, strict=True)), ppl.Linear_Expression(0))
                )
            )
        self.vertices = [vec(*v) for v in vertices]
        # facets as (inward normal, offset): n · x >= offset on the polytope
        self.facets = []
        for c in poly.minimized_constraints():
            if not c.is_inequality():
                raise ValueError(f"{name} is not full-dimensional")
            n = vec(*[int(a) for a in c.coefficients()])
            self.facets.append((n, -Fraction(int(c.inhomogeneous_term()))))
        on = [
            frozenset(j for j, (n, b) in enumerate(self.facets) if dot(n, v) == b)
            for v in self.vertices
        ]
        self.edges = [
            (i, j)
            for i, j in itertools.combinations(range(len(self.vertices)), 2)
            if len(on[i] & on[j]) >= 2
        ]
        self.on = on

    def support_contacts(self, n: Vec) -> list[Contact]:
        """Contacts with the half-space obstacle ``{n · x <= min}`` touching it."""
        lo = min(dot(n, v) for v in self.vertices)
        return [(v, n) for v in self.vertices if dot(n, v) == lo]


def _box(a: int, b: int, c: int) -> list[tuple[int, int, int]]:
    return [(x, y, z) for x in (0, a) for y in (0, b) for z in (0, c)]


POLYTOPES = [
    Polytope("unit cube", _box(1, 1, 1)),
    Polytope("box 2x1x1", _box(2, 1, 1)),
    Polytope("box 2x3x1", _box(2, 3, 1)),
    Polytope("corner tetrahedron", [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]),
    Polytope("regular tetrahedron", [(0, 0, 0), (1, 1, 0), (1, 0, 1), (0, 1, 1)]),
    Polytope("square pyramid", [(0, 0, 0), (2, 0, 0), (0, 2, 0), (2, 2, 0), (1, 1, 1)]),
    Polytope(
        "triangular prism", [(0, 0, 0), (2, 0, 0), (0, 2, 0), (0, 0, 1), (2, 0, 1), (0, 2, 1)]
    ),
    Polytope("wedge", [(0, 0, 0), (2, 0, 0), (0, 0, 1), (0, 1, 0), (2, 1, 0), (0, 1, 1)]),
    Polytope("octahedron", [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]),
]

E = {
    "+x": vec(1, 0, 0),
    "-x": vec(-1, 0, 0),
    "+y": vec(0, 1, 0),
    "-y": vec(0, -1, 0),
    "+z": vec(0, 0, 1),
    "-z": vec(0, 0, -1),
}
# named set-ups: obstacle normals (from the obstacle into the object)
SETUPS = {
    "table": ["+z"],
    "table and wall": ["+z", "+x"],
    "corner of 3 walls": ["+z", "+x", "+y"],
    "slot": ["+z", "+x", "-x"],
    "slot with end wall": ["+z", "+x", "-x", "+y"],
    "peg in hole": ["+z", "+x", "-x", "+y", "-y"],
    "closed box": ["+z", "-z", "+x", "-x", "+y", "-y"],
    "channel": ["+x", "-x", "+y", "-y"],
    "between plates": ["+z", "-z"],
}
DIRS = [vec(*d) for d in itertools.product(range(-1, 2), repeat=3) if any(d)]
DIRS2 = [vec(*d) for d in itertools.product(range(-2, 3), repeat=3) if any(d)]


def scene_record(obj: Polytope, features: list[dict[str, Any]]) -> dict[str, Any]:
    """A JSON-ready scene: the object and its contact features (obstacles, spikes, edges)."""
    return {
        "object": obj.name,
        "object_vertices": [[str(x) for x in v] for v in obj.vertices],
        "features": features,
    }


def _fvec(xs: list[str]) -> Vec:
    return tuple(Fraction(x) for x in xs)


def feature_contacts(obj: Polytope, feat: dict[str, Any]) -> list[Contact]:
    """The contacts one scene feature makes with the object."""
    if feat["kind"] == "half-space obstacle":
        return obj.support_contacts(_fvec(feat["normal"]))
    if feat["kind"] == "face-vertex":
        return [(_fvec(feat["point"]), _fvec(feat["facet_normal"]))]
    if feat["kind"] == "edge-edge":
        return [(_fvec(feat["point"]), _fvec(feat["normal"]))]
    raise ValueError(f"unknown scene feature {feat['kind']!r}")


def scene_contacts(scene: dict[str, Any]) -> list[Contact]:
    """All contacts of a scene, regenerated from its features."""
    obj = next(p for p in POLYTOPES if p.name == scene["object"])
    out: list[Contact] = []
    for feat in scene["features"]:
        out += feature_contacts(obj, feat)
    return out


def reduce_scene(scene: dict[str, Any], rng: np.random.Generator, tries: int = 3) -> dict[str, Any]:
    """Delete whole features (an obstacle, a spike, an edge) while the state stays the
    same: the result is still a physical scene of the same state."""
    target = signature(scene_contacts(scene))
    key = (target["astar"], target["trans"])
    best = scene
    for _ in range(tries):
        order = rng.permutation(len(scene["features"])).tolist()
        cur = [scene["features"][i] for i in order]
        changed = True
        while changed:
            changed = False
            i = 0
            while i < len(cur):
                trial = {**scene, "features": cur[:i] + cur[i + 1 :]}
                sig = signature(scene_contacts(trial))
                if (sig["astar"], sig["trans"]) == key:
                    cur = trial["features"]
                    changed = True
                else:
                    i += 1
        cand = {**scene, "features": cur}
        if len(scene_contacts(cand)) < len(scene_contacts(best)):
            best = cand
    return best


def face_vertex_contact(
    rng: np.random.Generator,
    obj: Polytope,
    allowed: Any = None,
    facet: int | None = None,
    kind: int | None = None,
) -> tuple[Contact, dict[str, Any]] | None:
    """An environment vertex (a spike tip) touching an object facet at a rational
    point of it: a facet vertex, an edge midpoint, the centroid or a random convex
    combination (only facets whose normal passes ``allowed``, if given)."""
    facets = [j for j, (n, _) in enumerate(obj.facets) if allowed is None or allowed(n)]
    if facet is not None:
        facets = [facet]
    if not facets:
        return None
    j = facets[int(rng.integers(len(facets)))]
    n, _ = obj.facets[j]
    verts = [v for v, on in zip(obj.vertices, obj.on, strict=True) if j in on]
    if kind is None:
        kind = int(rng.integers(4))
    if kind == 0:
        q = verts[int(rng.integers(len(verts)))]
        where = "facet vertex"
    elif kind == 1:
        i, k = rng.choice(len(verts), size=2, replace=False)
        q = scale(Fraction(1, 2), add(verts[int(i)], verts[int(k)]))
        where = "midpoint of two facet vertices"
    elif kind == 2:
        q = scale(Fraction(1, len(verts)), tuple(sum(c) for c in zip(*verts, strict=True)))
        where = "facet centroid"
    else:
        w = rng.integers(0, 3, size=len(verts))
        if not w.any():
            w[0] = 1
        q = vec(0, 0, 0)
        for wi, x in zip(w.tolist(), verts, strict=True):
            q = add(q, scale(Fraction(wi, int(w.sum())), x))
        where = "convex combination of facet vertices"
    feat = {
        "kind": "face-vertex",
        "facet_normal": [str(x) for x in n],
        "point": [str(x) for x in q],
        "where": where,
    }
    return (q, n), feat


def unit(k: int) -> Vec:
    """The k-th unit vector of R³."""
    return tuple(Fraction(int(i == k)) for i in range(3))


# objects whose facet-centroid normals all pass through one centre
CENTRED = ("unit cube", "box 2x1x1", "box 2x3x1", "regular tetrahedron", "octahedron")


def edge_edge_contact(
    rng: np.random.Generator, obj: Polytope, allowed: Any = None
) -> tuple[Contact, dict[str, Any]] | None:
    """An environment edge crossing an object edge, on a plane supporting the object
    only along that edge, so the line meets the object at one point."""
    for _ in range(20):
        i, j = obj.edges[int(rng.integers(len(obj.edges)))]
        a, b = obj.vertices[i], obj.vertices[j]
        e1 = sub(b, a)
        e2 = DIRS2[int(rng.integers(len(DIRS2)))]
        m = cross(e1, e2)
        if not any(m):
            continue
        t = [Fraction(0), Fraction(1, 2), Fraction(1), Fraction(1, 3)][int(rng.integers(4))]
        q = add(a, scale(t, e1))
        side = [dot(m, sub(v, q)) for k, v in enumerate(obj.vertices) if k not in (i, j)]
        if all(s > 0 for s in side):
            n = m
        elif all(s < 0 for s in side):
            n = scale(-1, m)
        else:
            continue
        if allowed is not None and not allowed(n):
            continue
        feat = {
            "kind": "edge-edge",
            "object_edge": [[str(x) for x in a], [str(x) for x in b]],
            "environment_edge_direction": [str(x) for x in e2],
            "point": [str(x) for x in q],
            "normal": [str(x) for x in n],
        }
        return (q, n), feat
    return None


def scene_configs(rng: np.random.Generator, count: int) -> Iterator[tuple[str, list[Contact], Any]]:
    # every object in every named set-up, deterministically
    for obj in POLYTOPES:
        for name, dirs in SETUPS.items():
            contacts, feats = [], []
            for d in dirs:
                cs = obj.support_contacts(E[d])
                contacts += cs
                feats.append(
                    {"kind": "half-space obstacle", "normal": [str(x) for x in E[d]], "setup": name}
                )
            yield "scene", contacts, scene_record(obj, feats)
    filters = [
        ("any normal", None),
        ("normals orthogonal to z", lambda n: n[2] == 0),
        ("normals along z", lambda n: n[0] == 0 and n[1] == 0),
        ("normals orthogonal to x+y", lambda n: n[0] + n[1] == 0),
    ]
    for _ in range(count):
        obj = POLYTOPES[int(rng.integers(len(POLYTOPES)))]
        contacts, feats = [], []
        fname, allowed = (
            filters[0] if rng.random() < 0.6 else filters[int(rng.integers(1, len(filters)))]
        )
        mode = int(rng.integers(7))
        if mode == 6:  # a box pinched between pairs of spikes on opposite facets
            bname = ("unit cube", "box 2x1x1", "box 2x3x1")[int(rng.integers(3))]
            obj = next(p for p in POLYTOPES if p.name == bname)
            ext = [max(x[k] for x in obj.vertices) for k in range(3)]
            axes = [k for k in range(3) if allowed is None or allowed(unit(k))]
            for _ in range(int(rng.integers(1, 5)) if axes else 0):
                k = axes[int(rng.integers(len(axes)))]
                q = [Fraction(int(rng.integers(0, 2 * int(ext[i]) + 1)), 2) for i in range(3)]
                q[k] = Fraction(0)
                q2 = list(q)
                q2[k] = ext[k]
                for pt, nn in ((tuple(q), unit(k)), (tuple(q2), scale(-1, unit(k)))):
                    contacts.append((pt, nn))
                    feats.append(
                        {
                            "kind": "face-vertex",
                            "facet_normal": [str(x) for x in nn],
                            "point": [str(x) for x in pt],
                            "where": "pinch between opposite facets",
                        }
                    )
            dirs = [
                DIRS[int(i)]
                for i in rng.choice(len(DIRS), size=int(rng.integers(0, 3)), replace=False)
            ]
        elif mode == 4:  # spikes at facet centroids: concurrent normal lines
            cname = CENTRED[int(rng.integers(len(CENTRED)))]
            obj = next(p for p in POLYTOPES if p.name == cname)
            for _ in range(int(rng.integers(1, 9))):
                got = face_vertex_contact(rng, obj, allowed, kind=2)
                if got is not None:
                    contacts.append(got[0])
                    feats.append(got[1])
            dirs = [
                DIRS[int(i)]
                for i in rng.choice(len(DIRS), size=int(rng.integers(0, 3)), replace=False)
            ]
        elif mode == 5:  # a vertex in a polyhedral pit: supporting planes at one vertex
            vi = int(rng.integers(len(obj.vertices)))
            at = obj.vertices[vi]
            sup = [d for d in DIRS2 if all(dot(d, sub(x, at)) >= 0 for x in obj.vertices)]
            k = min(len(sup), int(rng.integers(1, 7)))
            dirs = [sup[int(i)] for i in rng.choice(len(sup), size=k, replace=False)]
        elif mode == 0:  # a named set-up, some obstacles possibly dropped
            name = list(SETUPS)[int(rng.integers(len(SETUPS)))]
            dirs = [E[d] for d in SETUPS[name]]
            dirs = [d for d in dirs if rng.random() < 0.8] or dirs[:1]
        else:
            pool = DIRS if mode < 3 else DIRS2
            k = int(rng.integers(0, 7))
            dirs = [pool[int(i)] for i in rng.choice(len(pool), size=k, replace=False)]
        if allowed is not None:
            dirs = [d for d in dirs if allowed(d)]
        for d in dirs:
            contacts += obj.support_contacts(d)
            feats.append({"kind": "half-space obstacle", "normal": [str(x) for x in d]})
        for _ in range(int(rng.integers(0, 5)) if rng.random() < 0.5 else 0):
            got = face_vertex_contact(rng, obj, allowed)
            if got is not None:
                contacts.append(got[0])
                feats.append(got[1])
        for _ in range(int(rng.integers(0, 5)) if rng.random() < 0.5 else 0):
            got = edge_edge_contact(rng, obj, allowed)
            if got is not None:
                contacts.append(got[0])
                feats.append(got[1])
        rec = scene_record(obj, feats)
        if allowed is not None:
            rec["normal_filter"] = fname
        if scene_contacts(rec) != contacts:
            raise AssertionError("scene features do not reproduce the scene's contacts")
        yield "scene", contacts, rec


# --------------------------------------------------------------------------- #
# random and structured families


def rint_vec(rng: np.random.Generator, lo: int, hi: int, nonzero: bool = False) -> Vec:
    while True:
        v = vec(*rng.integers(lo, hi + 1, size=3).tolist())
        if not nonzero or any(v):
            return v


def random_configs(
    rng: np.random.Generator, count: int
) -> Iterator[tuple[str, list[Contact], Any]]:
    for _ in range(count):
        m = int(rng.integers(0, 10))
        yield "random", [(rint_vec(rng, -2, 2), rint_vec(rng, -2, 2, True)) for _ in range(m)], None


def coincident_configs(
    rng: np.random.Generator, count: int
) -> Iterator[tuple[str, list[Contact], Any]]:
    for _ in range(count):
        m = int(rng.integers(1, 13))
        coplanar_points = rng.random() < 0.3
        planar_normals = rng.random() < 0.3
        pts = [rint_vec(rng, -1, 1) for _ in range(int(rng.integers(1, 4)))]
        nrm = [rint_vec(rng, -1, 1, True) for _ in range(int(rng.integers(1, 4)))]
        if coplanar_points:
            pts = [(p[0], p[1], Fraction(0)) for p in pts]
        if planar_normals:
            nrm = [(n[0], n[1], Fraction(0)) if n[0] or n[1] else vec(1, 0, 0) for n in nrm]
        structure = int(rng.integers(4))
        contacts = []
        for _ in range(m):
            n = nrm[int(rng.integers(len(nrm)))]
            if rng.random() < 0.5:
                n = scale(-1, n)
            if structure == 0:  # points and normals from the pools
                p = pts[int(rng.integers(len(pts)))]
            elif structure == 1:  # concurrent lines through one pool point
                p = add(pts[0], scale(int(rng.integers(-2, 3)), n))
            elif structure == 2:  # any point, pool normals (parallel families)
                p = rint_vec(rng, -1, 1)
                if coplanar_points:
                    p = (p[0], p[1], Fraction(0))
            else:  # lines through pool points moved along a fixed direction
                p = add(pts[int(rng.integers(len(pts)))], scale(int(rng.integers(-1, 2)), nrm[0]))
            contacts.append((p, n))
        yield "coincident", contacts, None


def planar_configs(
    rng: np.random.Generator, count: int
) -> Iterator[tuple[str, list[Contact], Any]]:
    for _ in range(count):
        m = int(rng.integers(0, 9))
        contacts = []
        for _ in range(m):
            p = vec(*rng.integers(-2, 3, size=2).tolist(), 0)
            while True:
                n = vec(*rng.integers(-2, 3, size=2).tolist(), 0)
                if any(n):
                    break
            contacts.append((p, n))
        if rng.random() < 0.3:  # the lamina also rests on a table (normal +z)
            for _ in range(int(rng.integers(1, 4))):
                contacts.append((vec(*rng.integers(-2, 3, size=2).tolist(), 0), vec(0, 0, 1)))
        yield "planar", contacts, None


def translational_configs(
    rng: np.random.Generator, count: int
) -> Iterator[tuple[str, list[Contact], Any]]:
    for _ in range(count):
        c = rint_vec(rng, -1, 1)
        m = int(rng.integers(1, 9))
        pool = (
            DIRS
            if rng.random() < 0.7
            else [vec(1, 0, 0), vec(-1, 0, 0), vec(0, 1, 0), vec(0, 0, 1)]
        )
        contacts = [(c, pool[int(rng.integers(len(pool)))]) for _ in range(m)]
        if rng.random() < 0.3:
            for _ in range(int(rng.integers(1, 4))):
                contacts.append((rint_vec(rng, -1, 1), pool[int(rng.integers(len(pool)))]))
        yield "translational", contacts, None


def exhaustive_pools() -> dict[str, list[Contact]]:
    axes = [E[k] for k in ("+x", "-x", "+y", "-y", "+z", "-z")]
    origin_axes = [vec(0, 0, 0), vec(1, 0, 0), vec(0, 1, 0), vec(0, 0, 1)]
    cube = Polytope("unit cube", _box(1, 1, 1))
    cube_pool = []
    for v, on in zip(cube.vertices, cube.on, strict=True):
        for j in on:
            cube_pool.append((v, cube.facets[j][0]))
    diag = [vec(1, 1, 0), vec(-1, 1, 0), vec(0, 1, 1), vec(1, 0, 1), vec(1, 1, 1), vec(-1, -1, -1)]
    mixed = [
        (vec(0, 0, 0), vec(0, 0, 1)),
        (vec(1, 0, 0), vec(0, 0, 1)),
        (vec(0, 1, 0), vec(0, 0, 1)),
        (vec(0, 0, 0), vec(1, 0, 0)),
        (vec(0, 0, 1), vec(-1, 0, 0)),
        (vec(0, 0, 0), diag[0]),
        (vec(1, 1, 1), diag[4]),
        (vec(0, 1, 0), diag[2]),
        (vec(1, 0, 1), diag[1]),
        (vec(0, 0, 0), diag[5]),
        (vec(1, 0, 0), vec(0, -1, 0)),
        (vec(0, 1, 1), vec(0, 1, 0)),
    ]
    planar = [
        (vec(x, y, 0), n)
        for (x, y) in ((0, 0), (1, 0), (0, 1))
        for n in (vec(1, 0, 0), vec(-1, 0, 0), vec(0, 1, 0), vec(1, 1, 0))
    ]
    return {
        "points {0,e1,e2,e3} x axis normals": [(p, n) for p in origin_axes for n in axes],
        "unit cube vertex-face pool": cube_pool,
        "mixed diagonal pool": mixed,
        "planar pool": planar,
    }


def exhaustive_configs(
    rng: np.random.Generator, max_size: int, random_count: int
) -> Iterator[tuple[str, list[Contact], Any]]:
    for name, pool in exhaustive_pools().items():
        k_max = min(max_size + (2 if len(pool) <= 12 else 0), len(pool))
        for k in range(k_max + 1):
            for subset in itertools.combinations(pool, k):
                yield "exhaustive", list(subset), {"pool": name}
        for _ in range(random_count):
            k = int(rng.integers(k_max + 1, len(pool) + 1)) if k_max < len(pool) else len(pool)
            idx = sorted(int(i) for i in rng.choice(len(pool), size=k, replace=False))
            yield "exhaustive", [pool[i] for i in idx], {"pool": name, "random_subset": True}


# --------------------------------------------------------------------------- #
# census


def witness_key(contacts: list[Contact], scene: Any) -> tuple:
    size = max((abs(x.numerator) + x.denominator for p, n in contacts for x in p + n), default=0)
    polyhedral = isinstance(scene, dict) and "object" in scene
    return (len(contacts), 0 if polyhedral else 1, size)


def contact_json(contacts: list[Contact]) -> dict[str, Any]:
    return {
        "contacts": [{"p": [str(x) for x in p], "n": [str(x) for x in n]} for p, n in contacts],
        "rows": [[str(x) for x in contact_row(p, n)] for p, n in contacts],
    }


MODES = {
    # configurations per family, exhaustive subset bound, random subsets per pool,
    # smallest configurations kept per state (each then reduced, with this many
    # random deletion orders)
    "quick": dict(
        random=400,
        coincident=900,
        scene=600,
        planar=200,
        translational=150,
        exh_size=2,
        exh_random=40,
        keep=1,
        tries=1,
    ),
    "default": dict(
        random=20000,
        coincident=40000,
        scene=30000,
        planar=10000,
        translational=6000,
        exh_size=4,
        exh_random=3000,
        keep=6,
        tries=3,
    ),
}


def reduce_witness(
    contacts: list[Contact], rng: np.random.Generator, tries: int = 3
) -> list[Contact]:
    """Delete contacts while the state stays the same (exact), to a fixpoint.

    Every result is itself a configuration of the same state, so it is a genuine
    (smaller) witness; it need not be a smallest one.
    """
    target = signature(contacts)
    key = (target["astar"], target["trans"])
    best = list(contacts)
    for _ in range(tries):
        cur = [contacts[i] for i in rng.permutation(len(contacts)).tolist()]
        changed = True
        while changed:  # passes of single deletions until none keeps the state
            changed = False
            i = 0
            while i < len(cur):
                trial = cur[:i] + cur[i + 1 :]
                sig = signature(trial)
                if (sig["astar"], sig["trans"]) == key:
                    cur = trial
                    changed = True
                else:
                    i += 1
        if len(cur) < len(best):
            best = cur
    return best


def elementary_candidates() -> set[tuple[int, int, int, int]]:
    """Signatures ``(R, L, P, Λ)`` passing elementary necessary conditions.

    Informal arguments (for comparison only; not machine-checked, not a proof):
    the normals span ``P`` dimensions and the rows ``(n, p × n)`` lie in a space
    of dimension 0, 3, 5, 6 for ``P`` = 0, 1, 2, 3 (parallel lines; lines
    orthogonal to a fixed direction); ``L <= R`` and ``Λ <= P``; a zero positive
    combination of rows is one of normals, so the rows spanning the lineality
    space have normals in the lineality space of the normal cone, whence
    ``L <= 0, 3, 5, 6`` for ``Λ`` = 0, 1, 2, 3; projecting to the normals,
    ``P - Λ <= R - L``; ``L = R`` forces ``Λ = P`` and ``R = P`` forces
    ``L = Λ`` (the projection is then an isomorphism of the cones).
    """
    cap = {0: 0, 1: 3, 2: 5, 3: 6}
    out = set()
    for R in range(7):
        for P in range(4):
            if P > R or R > cap[P]:
                continue
            for L in range(R + 1):
                for Lam in range(P + 1):
                    if L > cap[Lam] or P - Lam > R - L:
                        continue
                    if (L == R and Lam != P) or (R == P and L != Lam):
                        continue
                    out.add((R, L, P, Lam))
    return out


def run(
    mode: str,
    seed: int,
    cdd_fraction: float,
    progress: bool = True,
    sizes: dict[str, int] | None = None,
) -> dict[str, Any]:
    """Run the census and return the JSON-ready result."""
    rng = np.random.default_rng(seed)
    sz = dict(MODES[mode])
    if sizes:
        sz.update(sizes)
    sources = [
        exhaustive_configs(rng, sz["exh_size"], sz["exh_random"]),
        scene_configs(rng, sz["scene"]),
        coincident_configs(rng, sz["coincident"]),
        random_configs(rng, sz["random"]),
        planar_configs(rng, sz["planar"]),
        translational_configs(rng, sz["translational"]),
    ]
    states: dict[tuple, dict[str, Any]] = {}
    fam_counts: Counter = Counter()
    cdd_checked = 0
    cdd_disagree: list[Any] = []

    def cdd_check(contacts: list[Contact], key: tuple) -> None:
        nonlocal cdd_checked
        cdd_checked += 1
        got = cdd_state(contacts)
        if got != key:
            cdd_disagree.append({"ppl": key, "cdd": got, **contact_json(contacts)})

    t0 = time.monotonic()
    last = t0
    total = 0
    for src in sources:
        for family, contacts, scene in src:
            total += 1
            fam_counts[family] += 1
            sig = signature(contacts)
            key = (sig["astar"], sig["trans"])
            if rng.random() < cdd_fraction:
                cdd_check(contacts, key)
            rec = states.get(key)
            if rec is None:
                rec = states[key] = {
                    "sig": sig,
                    "count": 0,
                    "families": Counter(),
                    "min_by_family": {},
                    "keep": [],
                    "scene_keep": [],
                }
            rec["count"] += 1
            rec["families"][family] += 1
            mb = rec["min_by_family"]
            mb[family] = min(mb.get(family, len(contacts)), len(contacts))
            wk = witness_key(contacts, scene)
            keep = rec["keep"]
            if len(keep) < sz["keep"] or wk < keep[-1][0]:
                rows = canonical_rows(contacts)
                if all(canonical_rows(c) != rows for _, (_, c, _) in keep):
                    keep.append((wk, (family, contacts, scene)))
                    keep.sort(key=lambda t: t[0])
                    del keep[sz["keep"] :]
            skeep = rec["scene_keep"]
            if wk[1] == 0 and (len(skeep) < sz["keep"] or wk < skeep[-1][0]):
                skeep.append((wk, (family, contacts, scene)))
                skeep.sort(key=lambda t: t[0])
                del skeep[sz["keep"] :]
            now = time.monotonic()
            if progress and now - last > 10:
                last = now
                print(
                    f"[census] {total} configurations, {len(states)} states, "
                    f"{len(_CACHE)} distinct row sets, {now - t0:.0f} s",
                    file=sys.stderr,
                )
    sampled_seconds = time.monotonic() - t0
    if progress:
        print(
            f"[census] sampling done ({total} configurations); reducing witnesses", file=sys.stderr
        )
    out_states = []
    for key in sorted(states):
        rec = states[key]
        smallest_seen = rec["keep"][0][1]
        best = smallest_seen
        for _, (family, contacts, _scene) in rec["keep"]:
            red = reduce_witness(contacts, rng, sz["tries"])
            if len(red) < len(best[1]):  # a strictly smaller witness (no longer a full scene)
                best = (family + " (reduced)", red, None)
        scene_best = None
        for _, (family, _contacts, scene) in rec["scene_keep"]:
            red = reduce_scene(scene, rng, sz["tries"])
            red_contacts = scene_contacts(red)
            if scene_best is None or len(red_contacts) < len(scene_best[1]):
                label = family if red is scene else family + " (features reduced)"
                scene_best = (label, red_contacts, red)
        if scene_best is not None:
            # a physical scene as small as any witness is preferred; its contacts,
            # reduced further, are one more candidate for the smallest witness
            if len(scene_best[1]) <= len(best[1]):
                best = scene_best
            red = reduce_witness(scene_best[1], rng, sz["tries"])
            if len(red) < len(best[1]):
                best = (scene_best[0] + ", contacts reduced", red, None)
        entry: dict[str, Any] = {
            "astar_type": list(key[0]),
            "astar_face_dims": face_dims(key[0]),
            "translation_type": list(key[1]),
            "translation_face_dims": face_dims(key[1]),
            "R": rec["sig"]["RLPL"][0],
            "L": rec["sig"]["RLPL"][1],
            "P": rec["sig"]["RLPL"][2],
            "Lambda": rec["sig"]["RLPL"][3],
            "count": rec["count"],
            "min_contacts": len(best[1]),
            # a cone of rank R needs >= R generators, and >= R + 1 if it has
            # lineality L > 0 (R independent generators span a pointed cone)
            "contacts_lower_bound_elementary": rec["sig"]["RLPL"][0]
            + (1 if rec["sig"]["RLPL"][1] else 0),
            "min_contacts_sampled": len(smallest_seen[1]),
            "families": dict(sorted(rec["families"].items())),
            "min_contacts_by_family": dict(sorted(rec["min_by_family"].items())),
        }
        entry["min_contacts_scene"] = None if scene_best is None else len(scene_best[1])
        for label, w in (("witness", best), ("scene_witness", scene_best)):
            if w is None:
                entry[label] = None
                continue
            family, contacts, scene = w
            cdd_check(contacts, key)
            entry[label] = {
                "family": family,
                "num_contacts": len(contacts),
                **contact_json(contacts),
                "scene": scene,
            }
        out_states.append(entry)
    seen = {(e["R"], e["L"], e["P"], e["Lambda"]) for e in out_states}
    cand = elementary_candidates()
    return {
        "description": (
            "Empirical census of spatial contact states: A* in R^6 and A* cap T in R^3 "
            "by cone type (lineality, dimension); an empirical lower bound, not a proof."
        ),
        "mode": mode,
        "seed": seed,
        "configurations": total,
        "configurations_by_family": dict(sorted(fam_counts.items())),
        "distinct_row_sets": len(_CACHE),
        "duality_checks": CHECKS["duality_checked"],
        "duality_mismatches": CHECKS["duality_mismatch"],
        "duality_mismatch_examples": MISMATCHES[:20],
        "cdd_checked": cdd_checked,
        "cdd_disagreement_count": len(cdd_disagree),
        "cdd_disagreements": cdd_disagree[:20],
        "num_states": len(out_states),
        "states_meeting_elementary_contact_bound": sum(
            e["min_contacts"] == e["contacts_lower_bound_elementary"] for e in out_states
        ),
        "elementary_candidates": {
            "note": (
                "signatures passing informal necessary conditions "
                "(see elementary_candidates); not a proof"
            ),
            "count": len(cand),
            "not_seen": [list(c) for c in sorted(cand - seen)],
            "seen_but_excluded": [list(c) for c in sorted(seen - cand)],
        },
        "sampling_seconds": round(sampled_seconds, 1),
        "seconds": round(time.monotonic() - t0, 1),
        "states": out_states,
    }


def dumps(obj: Any, indent: int = 0) -> str:
    """JSON with one line per vector (lists of scalars stay on one line)."""
    pad, inner = " " * indent, " " * (indent + 1)
    if isinstance(obj, dict):
        if not obj:
            return "{}"
        items = [f"{inner}{json.dumps(str(k))}: {dumps(v, indent + 1)}" for k, v in obj.items()]
        return "{\n" + ",\n".join(items) + "\n" + pad + "}"
    if isinstance(obj, (list, tuple)):
        if all(not isinstance(x, (dict, list, tuple)) for x in obj):
            return json.dumps(list(obj))
        return "[\n" + ",\n".join(inner + dumps(x, indent + 1) for x in obj) + "\n" + pad + "]"
    return json.dumps(obj)


def write_atomic(path: str, text: str) -> None:
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=d, prefix=".spatial_census.")
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="a bounded run of a few seconds")
    ap.add_argument("--seed", type=int, default=20261215)
    ap.add_argument(
        "--cdd-fraction",
        type=float,
        default=0.02,
        help="share of configurations re-checked by cddlib",
    )
    ap.add_argument("--out", help="write the JSON here (atomically) instead of stdout")
    args = ap.parse_args(argv)
    result = run("quick" if args.quick else "default", args.seed, args.cdd_fraction)
    text = dumps(result) + "\n"
    if args.out:
        write_atomic(args.out, text)
    else:
        sys.stdout.write(text)
    print(
        f"[census] {result['configurations']} configurations, {result['num_states']} states, "
        f"{result['cdd_checked']} cdd checks ({result['cdd_disagreement_count']} disagreements), "
        f"{result['seconds']} s",
        file=sys.stderr,
    )
    return 1 if result["cdd_disagreement_count"] or result["duality_mismatches"] else 0


if __name__ == "__main__":
    raise SystemExit(main())
