#!/usr/bin/env python3
"""Standalone checker of the spatial contact-state certificates.

Usage: ``python check_spatial.py [DIR]`` (default: this file's directory).

It imports no apo_sym code: only pycddlib (exact GMP arithmetic), z3 and the
standard library.  It recomputes, from the certificate files alone:

* every lemma fact: z3 answers ``unsat`` for its negation;
* the 280 candidate pairs and, from its own copy of the lemma inequalities, which
  are impossible, which need a contact at infinity, which are contact states;
* for every contact at infinity: every row is a contact row ``(n, m)`` with
  ``n != 0``, ``n . m = 0`` or a pure moment ``(0, m)``, at least one is a pure
  moment, and the rows have the claimed signature;
* for every state: the witness scene is physical (solid object; each contact a
  face-vertex, vertex-face or edge-edge contact of the object and an environment
  tetrahedron on opposite sides of the contact plane, meeting only at the contact
  point), its rows ``(n, p x n)`` give the claimed face
  dimensions of ``A*`` and ``A* ∩ T`` by cddlib's double description, the closed
  contacts are the implicit equalities, and the minimum number of contacts equals
  the lower bound and the witness size;
* every state has its own name, whose letter is the type of its cone ``A* ∩ T``.

Exit status 0 when everything checks, 1 with a message otherwise.
"""

from __future__ import annotations

import json
import sys
from fractions import Fraction
from pathlib import Path

import cdd
import cdd.gmp
import z3


class CheckError(Exception):
    pass


def check(ok, message):
    if not ok:
        raise CheckError(message)


def frac(s):
    return Fraction(s)


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return sum(x * y for x, y in zip(a, b, strict=True))


def rank(vectors):
    vs = [list(v) for v in vectors if any(v)]
    if not vs:
        return 0
    mat = cdd.gmp.matrix_from_array([[0, *v] for v in vs], rep_type=cdd.RepType.GENERATOR)
    return cdd.gmp.matrix_rank(mat)[2]


def cone(rows, n, equalities=()):
    """(lineality dim, dim, implicit equality indices) of {x : rows x >= 0, eq x = 0}."""
    ineq = [list(r) for r in rows if any(r)]
    eqs = [list(e) for e in equalities]
    if not ineq and not eqs:
        return n, n, set()
    arr = [[0, *r] for r in ineq] + [[0, *e] for e in eqs]
    mat = cdd.gmp.matrix_from_array(
        arr, lin_set=set(range(len(ineq), len(arr))), rep_type=cdd.RepType.INEQUALITY
    )
    gen = cdd.gmp.copy_generators(cdd.gmp.polyhedron_from_matrix(mat))
    lines, rays = [], []
    for i, (t, *v) in enumerate(gen.array):
        if t == 0 and any(v):
            (lines if i in gen.lin_set else rays).append(v)
    implicit = {i for i, r in enumerate(rows) if all(dot(r, g) == 0 for g in lines + rays)}
    return rank(lines), rank(lines + rays), implicit


T_EQ = [[0, 0, 0, 1, 0, 0], [0, 0, 0, 0, 1, 0], [0, 0, 0, 0, 0, 1]]


def signature(rows):
    """(R, L, P, Λ) and closed sets from the double description of A* and A* ∩ T."""
    lin_a, dim_a, closed = cone(rows, 6)
    lin_t, dim_t, closed_t = cone(rows, 6, T_EQ)
    # A* has lineality 6 - R and dimension 6 - L; A* ∩ T (in T) 3 - P and 3 - Λ.
    return (6 - lin_a, 6 - dim_a, 3 - lin_t, 3 - dim_t), closed, closed_t


# letter of each cone type (lineality, dimension) of A* ∩ T in R^3
LETTERS = {
    (3, 3): "S",
    (2, 3): "A",
    (2, 2): "C",
    (1, 3): "B",
    (1, 2): "D",
    (1, 1): "E",
    (0, 3): "G",
    (0, 2): "H",
    (0, 1): "J",
    (0, 0): "K",
}


def general_ok(R, L, P, Lm):
    return P <= R <= P + 3 and (L != R or Lm == P) and Lm >= L - (R - P) and (R != P or L == Lm)


def contact_ok(R, L, P, Lm):
    max_line_rank = {0: 0, 1: 3, 2: 5, 3: 6}
    return (P > 0 or R == 0) and (P != 1 or R <= 3) and L <= max_line_rank[Lm]


def sig_of(entry):
    s = entry["signature"]
    sig = (s["R"], s["L"], s["P"], s["Lambda"])
    R, L, P, Lm = sig
    check(s["astar_face_dims"] == list(range(6 - R, 6 - L + 1)), f"{sig}: faces of A*")
    check(s["translation_face_dims"] == list(range(3 - P, 3 - Lm + 1)), f"{sig}: faces of T")
    return sig


def check_lemmas(data):
    for fact in data["facts"]:
        solver = z3.Solver()
        solver.set("timeout", 60000)
        solver.from_string(fact["smtlib"])
        answer = str(solver.check())
        check(answer == "unsat", f"fact {fact['label']}: z3 says {answer}")
    return len(data["facts"])


def facets(vertices):
    mat = cdd.gmp.matrix_from_array([[1, *v] for v in vertices], rep_type=cdd.RepType.GENERATOR)
    return cdd.gmp.copy_inequalities(cdd.gmp.polyhedron_from_matrix(mat)).array


def affine_directions(points):
    return [[a - b for a, b in zip(v, points[0], strict=True)] for v in points[1:]]


def contact_kind(name, i, verts, body, p, n):
    """face-vertex, vertex-face or edge-edge, with the bodies meeting only at p."""
    obj_off = [dot(n, [a - b for a, b in zip(v, p, strict=True)]) for v in verts]
    env_off = [dot(n, [a - b for a, b in zip(w, p, strict=True)]) for w in body]
    check(min(obj_off) >= 0, f"{name}: contact {i} plane cuts the object")
    check(max(env_off) <= 0, f"{name}: environment body {i} crosses the contact plane")
    check(all(f[0] + dot(f[1:], p) >= 0 for f in facets(verts)), f"{name}: {i} off the object")
    check(all(f[0] + dot(f[1:], p) >= 0 for f in facets(body)), f"{name}: {i} off the body")
    on_obj = [v for v, o in zip(verts, obj_off, strict=True) if o == 0]
    on_env = [w for w, o in zip(body, env_off, strict=True) if o == 0]
    # The bodies lie on opposite sides of the plane, so they meet inside it, where they
    # are conv(on_obj) and conv(on_env), both containing p.
    dims = (rank(affine_directions(on_obj)), rank(affine_directions(on_env)))
    if dims == (2, 0):
        return "face-vertex"  # on_env is the single vertex p
    if dims == (0, 2):
        return "vertex-face"  # on_obj is the single vertex p
    both = affine_directions(on_obj) + affine_directions(on_env)
    if dims == (1, 1) and rank(both) == 2:
        return "edge-edge"  # two non-parallel segments through p meet only there
    raise CheckError(f"{name}: contact {i} is no vertex, edge or face contact ({dims})")


def check_scene(name, scene):
    verts = [tuple(v) for v in scene["object_vertices"]]
    check(rank(affine_directions(verts)) == 3, f"{name}: flat object")
    rows = []
    triples = zip(scene["contacts"], scene["environment"], scene["kinds"], strict=True)
    for i, ((p, n), body, kind) in enumerate(triples):
        check(any(n), f"{name}: contact {i} has a zero normal")
        got = contact_kind(name, i, verts, [tuple(w) for w in body], p, n)
        check(got == kind, f"{name}: contact {i} is {got}, recorded as {kind}")
        rows.append((*n, *cross(p, n)))
    return rows


def main(directory):
    d = Path(directory)
    lemmas = json.loads((d / "spatial_lemmas.json").read_text(encoding="utf-8"))
    partition = json.loads((d / "spatial_partition.json").read_text(encoding="utf-8"))
    states = json.loads((d / "spatial_states.json").read_text(encoding="utf-8"))
    facts = check_lemmas(lemmas)

    candidates = [
        (R, L, P, Lm)
        for R in range(7)
        for L in range(R + 1)
        for P in range(4)
        for Lm in range(P + 1)
    ]
    check(len(candidates) == 280, "candidate count")
    entries = {sig_of(e): e for e in partition["candidates"]}
    check(sorted(entries) == sorted(candidates), "the candidates are not the 280 pairs")
    expected_states = {c for c in candidates if general_ok(*c) and contact_ok(*c)}
    for sig, e in entries.items():
        if not general_ok(*sig):
            check(e["status"] == "impossible", f"{sig}: should be impossible")
        elif not contact_ok(*sig):
            check(e["status"] == "contact at infinity", f"{sig}: should be at infinity")
            rows = [tuple(frac(x) for x in r) for r in e["rows"]]
            pure = [r for r in rows if not any(r[:3])]
            check(pure and all(any(r[3:]) for r in pure), f"{sig}: no pure moment")
            check(
                all(dot(r[:3], r[3:]) == 0 for r in rows if any(r[:3])),
                f"{sig}: a row is not a line",
            )
            got, _, _ = signature(rows)
            check(got == sig, f"{sig}: rows at infinity give {got}")
        else:
            check(e["status"] == "contact state", f"{sig}: should be a contact state")

    seen = {}
    for entry in states["states"]:
        name = entry["name"]
        sig = sig_of(entry)
        check(sig in expected_states, f"{name}: {sig} is not a contact state")
        check(sig not in seen, f"{name}: same signature as {seen.get(sig)}")
        check(name not in seen.values(), f"{name}: the name of two states")
        check(name[:1] == LETTERS[(3 - sig[2], 3 - sig[3])], f"{name}: letter is not A* ∩ T's")
        seen[sig] = name
        rows = check_scene(name, entry["scene"])
        got, closed, closed_t = signature(rows)
        check(got == sig, f"{name}: scene gives {got}, claimed {sig}")
        check(sorted(closed) == entry["closed"], f"{name}: closed contacts")
        check(
            sorted(closed_t) == entry["closed_by_translations"], f"{name}: closed by translations"
        )
        R, L, P, Lm = sig
        bound = max(R + (L > 0), P + (Lm > 0))
        check(entry["lower_bound"] == bound, f"{name}: lower bound")
        check(entry["witness_contacts"] == len(rows), f"{name}: witness size")
        check(entry["min_contacts"] == (bound if len(rows) == bound else None), f"{name}: minimum")
        name_of_state = entries[sig].get("state")
        check(name_of_state == name, f"{name}: partition calls it {name_of_state}")
    check(set(seen) == expected_states, "some contact state has no witness scene")
    open_minima = [s["name"] for s in states["states"] if s["min_contacts"] is None]
    print(
        f"spatial certificates OK: {facts} facts unsat; 280 candidates, "
        f"{sum(not general_ok(*c) for c in candidates)} impossible, "
        f"{sum(general_ok(*c) and not contact_ok(*c) for c in candidates)} at infinity, "
        f"{len(seen)} contact states with physical witness scenes; "
        f"minimum contacts proved for {len(seen) - len(open_minima)}"
        + (f", open: {', '.join(open_minima)}" if open_minima else "")
    )


if __name__ == "__main__":
    target = sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent
    try:
        main(target)
    except (CheckError, KeyError, TypeError, ValueError, OSError) as exc:
        print(f"check_spatial: FAILED: {exc}", file=sys.stderr)
        sys.exit(1)
