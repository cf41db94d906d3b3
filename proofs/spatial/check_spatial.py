#!/usr/bin/env python3
"""Standalone checker of the spatial contact-state certificates; imports no apo_sym code.

Usage: ``python check_spatial.py [DIR] [--no-smt]`` (default DIR: this file's directory).

It uses only pycddlib (exact GMP arithmetic), z3 and the standard library, and
recomputes from the certificate files alone:

* the lemmas: the certificate must state exactly the lemmas of :data:`GENERAL_LEMMAS`
  and :data:`CONTACT_LEMMAS` below, word for word;
* the facts: the certificate must list exactly the facts of :data:`FACTS` below, in
  that order, each with the same statement, variables, hypotheses, conclusion and
  SMT-LIB script — the script is rebuilt here from the fact's hypotheses and
  conclusion, so a missing, reworded, weakened, relabelled or vacuous fact fails; z3
  must answer ``unsat`` for each rebuilt script and ``sat`` for its hypotheses alone
  (no fact holds only because its hypotheses contradict each other);
* the 280 candidate pairs and, from this file's own transcription of the lemmas into
  inequalities (:data:`INEQUALITIES`), which are impossible, which need a contact at
  infinity, which are contact states, and which lemmas each violates; that the clauses
  of :data:`IMPLIED_CLAUSES` remove nothing the general lemmas leave;
* for every contact at infinity: every row is a contact row ``(n, m)`` with ``n != 0``,
  ``n . m = 0`` (facts *moment orthogonal* and *line rows*: exactly the rows of
  contacts) or a pure moment ``(0, m)``, at least one is a pure moment, and the rows
  have the claimed signature;
* for every state: the witness scene is physical (solid object; each contact a
  face-vertex, vertex-face or edge-edge contact of the object and an environment
  tetrahedron on opposite sides of the contact plane, meeting only at the contact
  point), its rows ``(n, p x n)`` give the claimed face dimensions of ``A*`` and
  ``A* ∩ T`` by cddlib's double description, the closed contacts are the implicit
  equalities, the recorded witness lines are the scene's contacts up to one scaling
  of space, and the minimum number of contacts equals Theorem M's lower bound and the
  witness size;
* every state has its own name, whose letter is the type of its cone ``A* ∩ T``;
* if ``spatial_transitions.json`` is present, every extra scene it carries (scenes
  of a state besides its witness, some bodies touching the object face to face or
  edge to face): a solid object, each contact on the object and on its body with the
  two on opposite sides of the contact plane, the contact a vertex of the object
  (``vertex-face``), a vertex of the body (``face-vertex``) or on an edge of each and
  a vertex of neither (``edge-edge``), each body meeting the object in exactly the
  hull of its contacts (the vertices of the intersection, by cddlib, are the contact
  points: the interiors do not meet and no contact is missing), no two bodies'
  interiors meeting, and its rows of the claimed state by the double description;
* then every transition: its witness is a scene of the target state (its witness
  or an extra scene), both witnesses (before and after the motion) are classified
  by the double description to their states, the twist lies in ``A*`` of the
  witness, the kept contacts are tight and kept by the motion's rule (a translation
  keeps exactly the tight ones, a run-off loses the ones whose point left its body, a
  screw keeps contacts on its axis or turning in their plane and opens the others at
  first or second order), the finite motion's parameters are the twist's (axis point,
  pitch, the rational rotation of the quaternion ``(1, s omega)``, the advance
  ``2 h s omega``), and the after-contacts are exactly the kept contacts moved by the
  motion, still touching both bodies; the sweep is recorded as proved (``exact`` for a
  translation, ``certified`` for a screw: a sampled or unproved sweep is no
  transition), and the states listed as in no edge are exactly the states in none.

The motion of each transition must be the model's on its scene: a detach's kept set a
face of ``A* ∩ T`` and its direction the sum of the face's extreme rays (M1), a
run-off's direction one of M2's slides, a screw's twist one of M3's candidates (scaled
to max-norm 1).  And the certificate must be the whole derivation: per motion kind
the counts are the lists' (derived = the edges' motions + skipped + blocked + sweep
unproved + re-detected otherwise), rule M4 holds among the edges and the skipped
outcomes, and every translation M1 and M2 derive on every scene (faces of ``A* ∩ T``
and M2's slides, the model's finite translation applied, the outcomes that change the
state) is listed, per kind, state and target — a dropped edge fails even with its
count edited.  It does not re-derive the screws that are not listed (M3's
second-order verdicts) nor the proof of the sweep (M5).

What it trusts: Python, cddlib (through pycddlib), z3, the transcription of each lemma
into the inequality beside it, and the written proofs of ``REPORT.md`` ("What is
machine-checked"): the duality and face facts of Step 1, the linear algebra of Step 2,
the steps from the facts to the contact lemmas in Step 3, and Theorem M's lower bound.

Exit status 0 when everything checks, 1 with a message otherwise.
"""

from __future__ import annotations

import argparse
import json
import sys
from fractions import Fraction
from pathlib import Path

import cdd
import cdd.gmp


class CheckError(Exception):
    pass


def check(ok, message):
    if not ok:
        raise CheckError(message)


# -- the lemmas this checker certifies, and their inequalities ---------------------------

#: The general lemmas (any rows of R^6; pi drops the moment part), as the certificate
#: must state them.
GENERAL_LEMMAS = {
    "span": "P <= R <= P + 3: pi maps span K onto span N with a kernel inside "
    "ker pi = {(0, m)}, of dimension 3",
    "subspace": "L = R implies Λ = P: if K is a subspace, so is its image N = pi(K)",
    "lineality": "Λ >= L - (R - P): pi(lin K) lies in lin N and loses at most R - P dimensions",
    "injective": "R = P implies L = Λ: pi is injective on span K and maps K onto N",
}

#: The contact lemmas (rows (n, p x n) with n != 0), as the certificate must state them.
CONTACT_LEMMAS = {
    "no normal": "P = 0 implies R = 0: every contact row has a non-zero normal",
    "parallel lines": "P = 1 implies R <= 3: lines of one direction u have moments "
    "orthogonal to u, so their rows lie in a 3-dimensional subspace",
    "closed contacts": "Λ = 0 implies L = 0, and Λ = 1 implies L <= 3: lin K is "
    "generated by the rows inside it, whose normals lie in lin N",
}

#: Each lemma as an inequality on the signature (R, L, P, Λ): true when it holds.
INEQUALITIES = {
    "span": lambda R, L, P, Lm: P <= R <= P + 3,
    "subspace": lambda R, L, P, Lm: L != R or Lm == P,
    "lineality": lambda R, L, P, Lm: Lm >= L - (R - P),
    "injective": lambda R, L, P, Lm: R != P or L == Lm,
    "no normal": lambda R, L, P, Lm: P != 0 or R == 0,
    "parallel lines": lambda R, L, P, Lm: P != 1 or R <= 3,
    "closed contacts": lambda R, L, P, Lm: (Lm != 0 or L == 0) and (Lm != 1 or L <= 3),
}

#: Clauses that apo_sym applies with *closed contacts* (L <= 5 for Λ = 2, L <= 6 for
#: Λ = 3); both follow from *lineality* and *span* (L <= Λ + (R - P) <= Λ + 3), and this
#: checker confirms that they remove no candidate the general lemmas leave.
IMPLIED_CLAUSES = {
    "Λ = 2 implies L <= 5": lambda R, L, P, Lm: Lm != 2 or L <= 5,
    "Λ = 3 implies L <= 6": lambda R, L, P, Lm: Lm != 3 or L <= 6,
}


def violated(labels, sig):
    return [k for k in labels if not INEQUALITIES[k](*sig)]


# -- the facts and their SMT-LIB scripts, rebuilt here ----------------------------------


def vec(name):
    return (f"{name}x", f"{name}y", f"{name}z")


def op(name, *terms):
    return terms[0] if len(terms) == 1 else f"({name} {' '.join(terms)})"


def s_dot(a, b):
    return op("+", *(f"(* {x} {y})" for x, y in zip(a, b, strict=True)))


def s_cross(a, b):
    def minor(i, j):
        return f"(- (* {a[i]} {b[j]}) (* {a[j]} {b[i]}))"

    return (minor(1, 2), minor(2, 0), minor(0, 1))


def s_scale(s, a):
    return tuple(f"(* {s} {x})" for x in a)


def s_add(*vectors):
    return tuple(op("+", *(v[k] for v in vectors)) for k in range(3))


def s_equal(a, b):
    return op("and", *(f"(= {x} {y})" for x, y in zip(a, b, strict=True)))


def s_zero(a):
    return s_equal(a, ("0.0", "0.0", "0.0"))


def s_variables(vectors, scalars=()):
    return [c for v in vectors.split() for c in vec(v)] + list(scalars)


P_, N_, M_, U_, A_, B_, C_ = (vec(v) for v in "pnmuabc")
N1, N2, N3 = (vec(f"n{i}") for i in (1, 2, 3))

#: The facts this checker certifies: label, what it serves, statement, variables,
#: hypotheses and conclusion (SMT-LIB terms).  Read each formula against its statement.
FACTS = [
    {
        "label": "moment orthogonal",
        "serves": "contacts at infinity",
        "statement": "For every contact (p, n), n . (p x n) = 0: the moment part of a contact "
        "row (n, p x n) is orthogonal to its normal part.",
        "variables": s_variables("p n"),
        "hypotheses": [],
        "conclusion": f"(= {s_dot(N_, s_cross(P_, N_))} 0.0)",
    },
    {
        "label": "line rows",
        "serves": "contacts at infinity",
        "statement": "If n != 0, n . m = 0 and (n . n) p = n x m, then p x n = m: every row "
        "(n, m) with n != 0 and n . m = 0 is the row of a contact, at the point "
        "p = (n x m) / (n . n) with normal n.",
        "variables": s_variables("n m p"),
        "hypotheses": [
            f"(not {s_zero(N_)})",
            f"(= {s_dot(N_, M_)} 0.0)",
            s_equal(s_scale(s_dot(N_, N_), P_), s_cross(N_, M_)),
        ],
        "conclusion": s_equal(s_cross(P_, N_), M_),
    },
    {
        "label": "parallel moment",
        "serves": "parallel lines",
        "statement": "If n = lam u, then u . (p x n) = 0: the moment of a contact whose normal "
        "is parallel to u is orthogonal to u.",
        "variables": s_variables("p n u", ["lam"]),
        "hypotheses": [s_equal(N_, s_scale("lam", U_))],
        "conclusion": f"(= {s_dot(U_, s_cross(P_, N_))} 0.0)",
    },
    {
        "label": "parallel vectors",
        "serves": "parallel lines",
        "statement": "If u != 0 and a x u = 0, then (u . u) a = (a . u) u: a vector parallel to "
        "u is the multiple ((a . u) / (u . u)) u, so such vectors span at most the line of u.",
        "variables": s_variables("u a"),
        "hypotheses": [f"(not {s_zero(U_)})", s_zero(s_cross(A_, U_))],
        "conclusion": s_equal(s_scale(s_dot(U_, U_), A_), s_scale(s_dot(A_, U_), U_)),
    },
    {
        "label": "moment plane",
        "serves": "parallel lines",
        "statement": "If u != 0 and a . u = b . u = c . u = 0, then a . (b x c) = 0: any three "
        "vectors orthogonal to u are linearly dependent, so the vectors orthogonal to u span "
        "at most a plane (a set of vectors contains a basis of its span, and three vectors "
        "spanning R^3 have a non-zero determinant a . (b x c)).",
        "variables": s_variables("u a b c"),
        "hypotheses": [f"(not {s_zero(U_)})"] + [f"(= {s_dot(v, U_)} 0.0)" for v in (A_, B_, C_)],
        "conclusion": f"(= {s_dot(A_, s_cross(B_, C_))} 0.0)",
    },
    {
        "label": "pointed normals",
        "serves": "closed contacts",
        "statement": "If c . n_j > 0 and mu_j >= 0 for j = 1, 2, 3, then mu_1 n_1 + mu_2 n_2 + "
        "mu_3 n_3 = 0 only if mu_1 = mu_2 = mu_3 = 0: normals on one side of a plane have no "
        "vanishing non-negative combination but the zero one.  This covers one and two "
        "normals (some mu_j = 0); more than three follow from the same sum, "
        "c . (sum_j mu_j n_j) = sum_j mu_j (c . n_j) > 0 once some mu_j > 0.",
        "variables": s_variables("c n1 n2 n3", ["mu1", "mu2", "mu3"]),
        "hypotheses": [f"(> {s_dot(C_, n)} 0.0)" for n in (N1, N2, N3)]
        + [f"(>= mu{i} 0.0)" for i in (1, 2, 3)]
        + [s_zero(s_add(s_scale("mu1", N1), s_scale("mu2", N2), s_scale("mu3", N3)))],
        "conclusion": "(and (= mu1 0.0) (= mu2 0.0) (= mu3 0.0))",
    },
]


def script(fact, negated=True):
    """The fact's negation (hypotheses and not the conclusion), or its hypotheses alone."""
    expected = "unsat" if negated else "sat"
    asserts = fact["hypotheses"] + ([f"(not {fact['conclusion']})"] if negated else [])
    return (
        f"; apo_sym spatial fact {fact['label']!r} (serves {fact['serves']!r}); "
        f"expected answer: {expected}\n"
        f"; {fact['statement']}\n"
        "(set-logic QF_NRA)\n"
        + "".join(f"(declare-const {v} Real)\n" for v in fact["variables"])
        + "".join(f"(assert {a})\n" for a in asserts)
        + "(check-sat)\n"
    )


def expected_fact(fact):
    return {**fact, "smtlib": script(fact), "expected": "unsat", "hypotheses_expected": "sat"}


def z3_answer(text):
    try:
        import z3
    except ImportError as exc:
        raise CheckError("z3 (z3-solver) is needed to run the facts; --no-smt skips them") from exc
    solver = z3.Solver()
    solver.set("timeout", 60000)
    solver.from_string(text)
    return str(solver.check())


def check_lemmas(data, run_smt):
    check(data["general"] == GENERAL_LEMMAS, "the general lemmas differ from this checker's")
    check(data["contact"] == CONTACT_LEMMAS, "the contact lemmas differ from this checker's")
    labels = [f.get("label") for f in data["facts"]]
    wanted = [f["label"] for f in FACTS]
    check(labels == wanted, f"the facts are {labels}, this checker certifies {wanted}")
    for got, fact in zip(data["facts"], FACTS, strict=True):
        want = expected_fact(fact)
        for key in sorted(set(want) | set(got)):
            check(got.get(key) == want.get(key), f"fact {fact['label']!r}: {key} differs")
        if run_smt:
            answer = z3_answer(script(fact))
            check(answer == "unsat", f"fact {fact['label']!r}: z3 says {answer}, not unsat")
            answer = z3_answer(script(fact, negated=False))
            check(answer == "sat", f"fact {fact['label']!r}: hypotheses are {answer}, not sat")
    return len(FACTS)


# -- cones by cddlib ---------------------------------------------------------------------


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


def sig_of(entry):
    s = entry["signature"]
    sig = (s["R"], s["L"], s["P"], s["Lambda"])
    R, L, P, Lm = sig
    check(s["astar_face_dims"] == list(range(6 - R, 6 - L + 1)), f"{sig}: faces of A*")
    check(s["translation_face_dims"] == list(range(3 - P, 3 - Lm + 1)), f"{sig}: faces of T")
    return sig


# -- the partition -----------------------------------------------------------------------


def check_partition(partition):
    """Every candidate's status and lemma labels from :data:`INEQUALITIES`; returns the states."""
    candidates = [
        (R, L, P, Lm)
        for R in range(7)
        for L in range(R + 1)
        for P in range(4)
        for Lm in range(P + 1)
    ]
    check(len(candidates) == 280, "candidate count")
    entries = {sig_of(e): e for e in partition["candidates"]}
    check(len(entries) == len(partition["candidates"]), "a candidate is listed twice")
    check(sorted(entries) == sorted(candidates), "the candidates are not the 280 pairs")
    counts = {"candidates": 280}
    states = {}
    for sig, e in entries.items():
        general, contact = violated(GENERAL_LEMMAS, sig), violated(CONTACT_LEMMAS, sig)
        if not general:
            for clause, holds in IMPLIED_CLAUSES.items():
                check(holds(*sig), f"{sig}: passes the general lemmas but not {clause}")
        status, labels = (
            ("impossible", general)
            if general
            else ("contact at infinity", contact)
            if contact
            else ("contact state", None)
        )
        check(e["status"] == status, f"{sig}: status {e['status']!r}, should be {status!r}")
        check(e.get("lemmas") == labels, f"{sig}: lemmas {e.get('lemmas')}, should be {labels}")
        if status == "contact at infinity":
            check_rows_at_infinity(sig, e["rows"])
        elif status == "contact state":
            states[sig] = e["state"]
        counts[status] = counts.get(status, 0) + 1
    check(partition["counts"] == counts, f"counts {partition['counts']}, should be {counts}")
    return states, counts


def check_rows_at_infinity(sig, rows):
    rows = [tuple(Fraction(x) for x in r) for r in rows]
    check(all(len(r) == 6 for r in rows), f"{sig}: a row without six entries")
    pure = [r for r in rows if not any(r[:3])]
    check(pure and all(any(r[3:]) for r in pure), f"{sig}: no pure moment, or a zero row")
    check(all(dot(r[:3], r[3:]) == 0 for r in rows if any(r[:3])), f"{sig}: a row is not a line")
    got, _, _ = signature(rows)
    check(got == sig, f"{sig}: rows at infinity give {got}")


# -- the witness scenes ------------------------------------------------------------------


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


def check_lines(name, lines, contacts):
    """The witness lines are the scene's contacts (normals equal, moments scaled by one s > 0)."""
    check(len(lines) == len(contacts), f"{name}: {len(lines)} lines, {len(contacts)} contacts")
    scale = None
    for (p, n), (q, k) in zip(lines, contacts, strict=True):
        check(list(n) == list(k), f"{name}: a witness line has another normal than its contact")
        for x, y in zip(cross(p, n), cross(q, k), strict=True):
            ratio = Fraction(y, x) if x else None
            ok = (y == 0) if x == 0 else ratio > 0 and scale in (None, ratio)
            check(ok, f"{name}: the witness lines are not the scene's contact lines")
            scale = ratio or scale


def check_states(states, partition_states):
    seen = {}
    for entry in states["states"]:
        name = entry["name"]
        sig = sig_of(entry)
        check(sig in partition_states, f"{name}: {sig} is not a contact state")
        check(sig not in seen, f"{name}: same signature as {seen.get(sig)}")
        check(name not in seen.values(), f"{name}: the name of two states")
        check(name[:1] == LETTERS[(3 - sig[2], 3 - sig[3])], f"{name}: letter is not A* ∩ T's")
        seen[sig] = name
        rows = check_scene(name, entry["scene"])
        check_lines(name, entry["lines"], entry["scene"]["contacts"])
        got, closed, closed_t = signature(rows)
        check(got == sig, f"{name}: scene gives {got}, claimed {sig}")
        check(sorted(closed) == entry["closed"], f"{name}: closed contacts")
        check(
            sorted(closed_t) == entry["closed_by_translations"], f"{name}: closed by translations"
        )
        R, L, P, Lm = sig
        bound = max(R + (L > 0), P + (Lm > 0))  # Theorem M
        check(entry["lower_bound"] == bound, f"{name}: lower bound")
        check(entry["witness_contacts"] == len(rows), f"{name}: witness size")
        check(entry["min_contacts"] == (bound if len(rows) == bound else None), f"{name}: minimum")
        check(partition_states[sig] == name, f"{name}: partition calls it {partition_states[sig]}")
    check(set(seen) == set(partition_states), "some contact state has no witness scene")
    return [s["name"] for s in states["states"] if s["min_contacts"] is None]


# -- the transitions ---------------------------------------------------------------------


def quaternion_matrix(s, w):
    """Rotation matrix of the quaternion (1, s w), exact."""
    x, y, z = (s * c for c in w)
    n = 1 + x * x + y * y + z * z
    rows = (
        (1 + x * x - y * y - z * z, 2 * (x * y - z), 2 * (x * z + y)),
        (2 * (x * y + z), 1 - x * x + y * y - z * z, 2 * (y * z - x)),
        (2 * (x * z - y), 2 * (y * z + x), 1 - x * x - y * y + z * z),
    )
    return [[Fraction(v) / n for v in r] for r in rows]


def mat_vec(m, v):
    return tuple(dot(r, v) for r in m)


def frac(values):
    return tuple(Fraction(v) for v in values)


def edge_direction(vertices, p):
    """Direction of the edge of conv(vertices) through p (two tight facets)."""
    tight = [f[1:] for f in facets(vertices) if f[0] + dot(f[1:], p) == 0]
    for i, a in enumerate(tight):
        for b in tight[i + 1 :]:
            d = cross(a, b)
            if any(d):
                return frac(d)
    raise CheckError(f"no edge through {p}")


class Motion:
    """The finite motion x -> R (x - c) + c + t of a transition, read and checked."""

    def __init__(self, where, t):
        self.twist = frac(t["twist"])
        check(len(self.twist) == 6, f"{where}: twist has not six entries")
        v, w = self.twist[:3], self.twist[3:]
        self.omega, zero = w, (Fraction(0),) * 3
        if t["motion"] == "T":
            check(not any(w) and any(v), f"{where}: a translation with a rotation")
            check(t["kind"] in ("detach", "run-off"), f"{where}: kind of a translation")
            check(frac(t["direction"]) == v, f"{where}: direction is not the twist's")
            d = frac(t["displacement"])
            ratios = {a / b for a, b in zip(d, v, strict=True) if b} | {
                None for a, b in zip(d, v, strict=True) if not b and a
            }
            check(
                len(ratios) == 1 and None not in ratios and min(ratios) > 0,
                f"{where}: the displacement is not a positive multiple of the direction",
            )
            self.rotation, self.centre, self.shift, self.pitch = None, zero, d, Fraction(0)
        else:
            check(t["motion"] == "R" and any(w), f"{where}: a screw without rotation")
            check(t["kind"] == "screw", f"{where}: kind of a screw")
            ww = dot(w, w)
            c = tuple(x / ww for x in cross(w, v))
            self.pitch = dot(w, v) / ww
            check(frac(t["axis_point"]) == c, f"{where}: axis point is not the twist's")
            check(frac(t["axis_direction"]) == w, f"{where}: axis direction is not omega")
            check(Fraction(t["pitch"]) == self.pitch, f"{where}: pitch is not the twist's")
            s = Fraction(t["cayley"])
            check(s > 0, f"{where}: Cayley parameter not positive")
            self.rotation = quaternion_matrix(s, w)
            check(
                [frac(r) for r in t["rotation"]] == [tuple(r) for r in self.rotation],
                f"{where}: rotation matrix is not the quaternion's",
            )
            self.shift = tuple(2 * self.pitch * s * x for x in w)
            check(frac(t["advance"]) == self.shift, f"{where}: advance is not 2 h s omega")
            self.centre = c

    def rotate(self, v):
        return tuple(v) if self.rotation is None else mat_vec(self.rotation, v)

    def apply(self, x):
        c = self.centre
        r = self.rotate([a - b for a, b in zip(x, c, strict=True)])
        return tuple(a + b + e for a, b, e in zip(r, c, self.shift, strict=True))

    def unapply(self, y):
        c = self.centre
        u = [a - b - e for a, b, e in zip(y, self.shift, c, strict=True)]
        back = (
            u
            if self.rotation is None
            else [dot(col, u) for col in zip(*self.rotation, strict=True)]
        )
        return tuple(a + b for a, b in zip(back, c, strict=True))


def line_meet(p, a, q, b):
    w = [y - x for x, y in zip(p, q, strict=True)]
    aa, ab, bb, wa, wb = dot(a, a), dot(a, b), dot(b, b), dot(w, a), dot(w, b)
    det = aa * bb - ab * ab
    if det == 0:
        return None
    s, u = (wa * bb - wb * ab) / det, (wa * ab - wb * aa) / det
    x = tuple(pi + s * ai for pi, ai in zip(p, a, strict=True))
    return x if x == tuple(qi + u * bi for qi, bi in zip(q, b, strict=True)) else None


def moved(kind, p, n, edges, m):
    """A kept contact after the motion: by its kind (which body's feature is fixed)."""
    if kind == "face-vertex":
        return p, m.rotate(n)
    if kind == "vertex-face":
        return m.apply(p), n
    a, b = m.rotate(edges[0]), edges[1]
    meet = line_meet(m.apply(p), a, p, b)
    if meet is None:
        return None, None
    k = cross(a, b)
    return meet, k if dot(k, n) > 0 else tuple(-x for x in k)


def touches(point, m, verts, body):
    local = m.unapply(point)
    return all(f[0] + dot(f[1:], local) >= 0 for f in facets(verts)) and all(
        f[0] + dot(f[1:], point) >= 0 for f in facets(body)
    )


def opens_at_second_order(kind, p, n, m):
    """Sign test of the gap's second derivative (vertex-face: n.(w x v_p); face-vertex: minus)."""
    if kind == "edge-edge":
        return False
    w = m.omega
    vp = tuple(a + b for a, b in zip(m.twist[:3], cross(w, p), strict=True))
    g = dot(n, cross(w, vp))
    return g > 0 if kind == "vertex-face" else g < 0


def screw_keeps(kind, p, n, m):
    """The model's rule M3: on the axis (pitch 0, or not edge-edge), or turning in its plane."""
    on_axis = not any(cross([a - b for a, b in zip(p, m.centre, strict=True)], m.omega))
    if on_axis:
        return m.pitch == 0 or kind != "edge-edge"
    return m.pitch == 0 and not any(cross(n, m.omega))


def same_contact(got, want):
    (p, n), (q, k) = got, want
    if p is None or tuple(p) != tuple(q) or rank([n, k]) != 1:
        return False
    return dot(n, k) > 0


def meet_vertices(a, b):
    """The vertices of conv(a) ∩ conv(b) (empty if they do not meet), exact."""
    rows = [list(f) for f in facets(a)] + [list(f) for f in facets(b)]
    mat = cdd.gmp.matrix_from_array(rows, rep_type=cdd.RepType.INEQUALITY)
    gen = cdd.gmp.copy_generators(cdd.gmp.polyhedron_from_matrix(mat)).array
    return {tuple(Fraction(x) for x in g[1:]) for g in gen if g[0] == 1}


def check_extra_kind(name, i, kind, verts, body, p):
    on_obj = tuple(p) in {tuple(v) for v in verts}
    on_env = tuple(p) in {tuple(v) for v in body}
    if kind == "vertex-face":
        check(on_obj, f"{name}: contact {i} is no vertex of the object")
    elif kind == "face-vertex":
        check(on_env, f"{name}: contact {i} is no vertex of its body")
    else:
        check(kind == "edge-edge" and not on_obj and not on_env, f"{name}: contact {i} kind")
        edge_direction(verts, p), edge_direction(body, p)  # on an edge of each


def check_extra_scene(e, name_of):
    """An extra scene: physical, contacts exactly where the bodies meet the object, its state."""
    name = f"extra scene {e['name']}"
    verts = [tuple(v) for v in e["object_vertices"]]
    check(rank(affine_directions(verts)) == 3, f"{name}: flat object")
    cs, envs, kinds = e["contacts"], e["environment"], e["kinds"]
    check(len(cs) == len(envs) == len(kinds), f"{name}: lists differ in length")
    bodies = {}
    for i, ((p, n), body, kind) in enumerate(zip(cs, envs, kinds, strict=True)):
        body = tuple(tuple(v) for v in body)
        check(any(n), f"{name}: contact {i} has a zero normal")
        check(min(dot(n, [a - b for a, b in zip(v, p, strict=True)]) for v in verts) >= 0,
              f"{name}: contact {i} plane cuts the object")  # fmt: skip
        check(max(dot(n, [a - b for a, b in zip(w, p, strict=True)]) for w in body) <= 0,
              f"{name}: body of contact {i} crosses the contact plane")  # fmt: skip
        for vs, what in ((verts, "object"), (body, "body")):
            ok = all(f[0] + dot(f[1:], p) >= 0 for f in facets(vs))
            check(ok, f"{name}: contact {i} is not on the {what}")
        check_extra_kind(name, i, kind, verts, body, p)
        bodies.setdefault(body, set()).add(frac(p))
    for body, points in bodies.items():
        got = meet_vertices(verts, body)
        check(got == points, f"{name}: the object meets a body at {sorted(got)}, not its contacts")
    listed = list(bodies)
    for i, a in enumerate(listed):
        for b in listed[i + 1 :]:
            got = sorted(meet_vertices(a, b))
            check(len(got) < 4 or rank(affine_directions(got)) < 3, f"{name}: two bodies overlap")
    rows = [(*n, *cross(p, n)) for p, n in cs]
    state = name_of.get(signature(rows)[0])
    check(state == e["state"], f"{name}: its contacts are {state}, not {e['state']}")


def check_transition(t, entry, name_of):
    """One transition: witnesses' states by face enumeration, motion feasible, kept = after."""
    where = f"transition {t['macro']} ({t['source']} -> {t['target']})"
    check(entry["state"] == t["target"], f"{where}: witness scene is not the target's")
    scene = entry["scene"]
    verts = [tuple(v) for v in scene["object_vertices"]]
    before = [(frac(c[:3]), frac(c[3:])) for c in t["witness"]]
    after = [(frac(c[:3]), frac(c[3:])) for c in t["witness_after"]]
    check(
        before == [(frac(p), frac(n)) for p, n in scene["contacts"]],
        f"{where}: witness is not the scene's contacts",
    )
    rows = [(*n, *cross(p, n)) for p, n in before]
    check(name_of.get(signature(rows)[0]) == t["target"], f"{where}: witness is not {t['target']}")
    after_rows = [(*n, *cross(p, n)) for p, n in after]
    check(
        name_of.get(signature(after_rows)[0]) == t["source"],
        f"{where}: the contacts after the motion are not {t['source']}",
    )
    proved = "exact" if t["motion"] == "T" else "certified"
    check(t.get("sweep") == proved, f"{where}: the sweep is {t.get('sweep')!r}, not {proved}")
    m = Motion(where, t)
    check_model_motion(where, t, scene)
    x = m.twist
    check(all(dot(r, x) >= 0 for r in rows), f"{where}: the twist is not in A*")
    kept = t["kept"]
    check(kept == sorted(set(kept)) and all(0 <= i < len(rows) for i in kept), f"{where}: kept")
    check(len(kept) == len(after), f"{where}: after-contacts are not the kept ones")
    moves = []
    for i, ((p, n), kind, body) in enumerate(
        zip(before, scene["kinds"], scene["environment"], strict=True)
    ):
        body = [tuple(v) for v in body]
        edges = (edge_direction(verts, p), edge_direction(body, p)) if kind == "edge-edge" else ()
        tight = dot(rows[i], x) == 0
        if i in kept:
            check(tight, f"{where}: kept contact {i} opens at first order")
            if t["kind"] == "screw":
                check(screw_keeps(kind, p, n, m), f"{where}: the screw does not keep contact {i}")
            got = moved(kind, p, n, edges, m)
            check(
                got[0] is not None and touches(got[0], m, verts, body),
                f"{where}: kept contact {i} does not touch after the motion",
            )
            moves.append(got)
        elif t["kind"] == "detach":
            check(not tight, f"{where}: contact {i} is tight but not kept")
        elif t["kind"] == "run-off":
            check(tight, f"{where}: a run-off that is no slide of contact {i}")
            got = moved(kind, p, n, edges, m)
            check(
                got[0] is None or not touches(got[0], m, verts, body),
                f"{where}: contact {i} has not run off",
            )
        else:
            check(
                not tight or opens_at_second_order(kind, p, n, m),
                f"{where}: contact {i} is neither kept nor opened by the screw",
            )
    check(
        all(same_contact(g, w) for g, w in zip(moves, after, strict=True)),
        f"{where}: after-contacts are not the kept contacts moved",
    )


# -- the model's motions and the completeness of the graph -------------------------------


def generators(rows, n):
    """Extreme rays and lineality basis of {x in R^n : r . x >= 0}, as cddlib gives them."""
    if not rows:
        return [], [tuple(Fraction(int(i == j)) for j in range(n)) for i in range(n)]
    mat = cdd.gmp.matrix_from_array(
        [[0, *(Fraction(x) for x in r)] for r in rows], rep_type=cdd.RepType.INEQUALITY
    )
    gen = cdd.gmp.copy_generators(cdd.gmp.polyhedron_from_matrix(mat))
    rays, lines = [], []
    for i, (t, *v) in enumerate(gen.array):
        g = tuple(Fraction(x) for x in v)
        if t == 0 and any(g):
            (lines if i in gen.lin_set else rays).append(g)
    return rays, lines


def faces(rows, n):
    """{equality set: sum of its extreme rays} for every face of {x : rows x >= 0}.

    A face's equality set is an intersection of the rays' tight sets (or all rows: the
    lineality space); the sum of its rays is a point of its relative interior."""
    rays, _ = generators(rows, n)
    everything = frozenset(range(len(rows)))
    tights = [frozenset(i for i, r in enumerate(rows) if dot(r, g) == 0) for g in rays]
    sets, frontier = {everything, *tights}, {everything, *tights}
    while frontier:
        frontier = {a & b for a in frontier for b in sets} - sets
        sets |= frontier
    out = {}
    for eq in sets:
        members = [g for g, t in zip(rays, tights, strict=True) if eq <= t]
        if members or eq == everything:
            out[eq] = tuple(sum((g[k] for g in members), Fraction(0)) for k in range(n))
    return out


def detach_faces(scene):
    """M1's detach motions of a scene: {kept set: direction} (lineality space excluded)."""
    normals = [frac(n) for _, n in scene["contacts"]]
    everything = frozenset(range(len(normals)))
    return {k: d for k, d in faces(normals, 3).items() if k != everything and any(d)}


#: M1's amount: the largest displacement (max-norm) of a detach, as a fraction of the
#: scene's smallest body extent (max-norm), capped at half the first run-off of a kept
#: contact; the model's value, re-applied here to find which faces show their outcome.
DETACH_AMOUNT = Fraction(1, 16)


def leave(facet_rows, x, rate):
    times = [(f[0] + dot(f[1:], x)) / -dot(f[1:], rate) for f in facet_rows if dot(f[1:], rate) < 0]
    return min(times) if times else None


def exit_time(scene, i, d):
    """How far the object slides along *d* before contact *i* runs off its features."""
    verts = [frac(v) for v in scene["object_vertices"]]
    body = [frac(v) for v in scene["environment"][i]]
    p, kind = frac(scene["contacts"][i][0]), scene["kinds"][i]
    world = {"face-vertex": (Fraction(0),) * 3, "vertex-face": d}.get(kind)
    if world is None:  # edge-edge: the meeting point moves along the body's edge
        a, b = edge_direction(verts, p), edge_direction(body, p)
        aa, ab, bb, da, db = dot(a, a), dot(a, b), dot(b, b), dot(d, a), dot(d, b)
        u = (da * ab - db * aa) / (ab * ab - aa * bb)
        world = tuple(u * x for x in b)
    times = [leave(facets(verts), p, [w - x for w, x in zip(world, d, strict=True)]),
             leave(facets(body), p, world)]  # fmt: skip
    times = [t for t in times if t is not None]
    return min(times) if times else None


def run_off(scene, d):
    """M2's slide along *d*: just past the first run-off, and the contacts still on."""
    times = {i: exit_time(scene, i, d) for i in range(len(scene["contacts"]))}
    finite = sorted({t for t in times.values() if t is not None})
    if not finite:
        return None
    first = finite[0]
    gap = (finite[1] - first) / 2 if len(finite) > 1 else first
    amount = first + min(first / 8, gap)
    return amount, frozenset(i for i, t in times.items() if t is None or t > amount)


def translation_outcomes(scene):
    """The translation outcomes M1 and M2 derive on a scene, as (kind, target signature):
    the motions whose kept contacts, moved by the model's finite translation, are the
    state they are at the start (the derivation drops a finite motion that does not
    show its outcome), another than the scene's; one per kept set, detaches first."""
    cs = [(frac(p), frac(n)) for p, n in scene["contacts"]]
    rows = [(*n, *cross(p, n)) for p, n in cs]
    verts = [frac(v) for v in scene["object_vertices"]]
    here = signature(rows)[0]
    bodies = (verts, *([frac(v) for v in b] for b in scene["environment"]))
    scale = min(max(max(v[k] for v in vs) - min(v[k] for v in vs) for k in range(3))
                for vs in bodies)  # fmt: skip
    motions = []
    for kept, d in detach_faces(scene).items():
        amount = DETACH_AMOUNT * scale / max(abs(x) for x in d)
        exits = [t for i in kept if (t := exit_time(scene, i, d)) is not None]
        motions.append(("detach", kept, d, min([amount, *(t / 2 for t in exits)])))
    rays, lines = generators([n for _, n in cs], 3)
    if not rays and lines and cs:
        for d in slide_directions(lines):
            if (run := run_off(scene, d)) is not None:
                motions.append(("run-off", run[1], d, run[0]))
    out, seen = [], set()
    for kind, kept, d, amount in motions:
        if kept in seen:
            continue
        m = Motion("M1", {"twist": [*d, 0, 0, 0], "motion": "T", "kind": kind,
                          "direction": d, "displacement": [amount * x for x in d]})  # fmt: skip
        after = []
        for i in sorted(kept):
            (p, n), how = cs[i], scene["kinds"][i]
            body = [frac(v) for v in scene["environment"][i]]
            edges = (
                (edge_direction(verts, p), edge_direction(body, p)) if how == "edge-edge" else ()
            )
            after.append(moved(how, p, n, edges, m))
        at_start = signature([rows[i] for i in sorted(kept)])[0]
        if signature([(*n, *cross(p, n)) for p, n in after])[0] != at_start:
            continue
        seen.add(kept)
        if at_start != here:
            out.append((kind, at_start))
    return out


def slide_directions(lines):
    out = [tuple(s * x for x in g) for g in lines for s in (1, -1)]
    if len(lines) == 2:
        out += [tuple(a * x + b * y for x, y in zip(*lines, strict=True)) for a in (1, -1)
                for b in (1, -1)]  # fmt: skip
    return out


def ray_key(x):
    m = max(abs(v) for v in x)
    return tuple(v / m for v in x)


def screw_twists(scene):
    """M3's candidate twists of a scene (each scaled to max-norm 1), as the model lists them."""
    cs = [(frac(p), frac(n)) for p, n in scene["contacts"]]
    rows = [(*n, *cross(p, n)) for p, n in cs]
    twists = set()

    def add(x):
        if any(x[3:]) and all(dot(r, x) >= 0 for r in rows):
            twists.add(ray_key(x))

    _, lines = generators(rows, 6)
    for point in faces(rows, 6).values():
        if any(point[3:]):
            add(point)
        for g in lines:
            for s in (1, -1):
                add(tuple(a + s * b for a, b in zip(point, g, strict=True)))
    for p, _ in cs:  # rotations about an axis through a contact point
        moments = [tuple(r[3 + k] + cross(r[:3], p)[k] for k in range(3)) for r in rows]
        _, axis_lines = generators(moments, 3)
        for w in faces(moments, 3).values():
            for u in [w] if any(w) else slide_directions(axis_lines):
                add((*cross(p, u), *u))
    for i, (p, _) in enumerate(cs):
        for q, _ in cs[i + 1 :]:
            w = tuple(b - a for a, b in zip(p, q, strict=True))
            for s in (1, -1) if any(w) else ():
                ws = tuple(s * x for x in w)
                add((*cross(p, ws), *ws))
    return twists


def check_model_motion(where, t, scene):
    """The motion is one the model takes on this scene: M1's face point, M2's slide, M3's twist."""
    x = frac(t["twist"])
    if t["kind"] == "detach":
        got = detach_faces(scene).get(frozenset(t["kept"]))
        check(got is not None, f"{where}: the kept contacts are no face of A* ∩ T (M1)")
        check(x[:3] == got, f"{where}: the direction is not the sum of its face's rays (M1)")
    elif t["kind"] == "run-off":
        rays, lines = generators([frac(n) for _, n in scene["contacts"]], 3)
        check(not rays and lines, f"{where}: a run-off where A* ∩ T is no subspace (M2)")
        check(x[:3] in slide_directions(lines), f"{where}: the direction is none of M2's")
    else:
        check(x == ray_key(x), f"{where}: the twist is not scaled to max-norm 1 (M3)")
        check(x in screw_twists(scene), f"{where}: the twist is none of M3's candidates")


KINDS = ("detach", "run-off", "screw")
LISTS = ("skipped", "blocked", "sweep unproved", "re-detected otherwise")


def check_counts(data):
    """The counts per kind are the lists': derived = edges' motions + the listed outcomes."""
    got = data["counts"]
    check(sorted(got) == sorted(KINDS), f"counts are given for {sorted(got)}")
    for kind in KINDS:
        c, n = got[kind], {k: sum(o["kind"] == kind for o in data[k]) for k in LISTS}
        motions = [t["motions"] for t in data["transitions"] if t["kind"] == kind]
        check(all(type(m) is int and m >= 1 for m in motions), f"{kind}: an edge's motions")
        for k in LISTS:
            check(c[k] == n[k], f"{kind}: count {k} is {c[k]}, the list has {n[k]}")
        derived = sum(motions) + sum(n.values())
        check(c["derived"] == derived, f"{kind}: {c['derived']} derived, the lists give {derived}")
        check(c["executed"] == derived - n["sweep unproved"], f"{kind}: executed count")


def outcomes(data):
    """Every listed outcome in the disassembly direction: (from, to, letter, kind, scene)."""
    out = [(t["target"], t["source"], t["motion"], t["kind"], t["witness_scene"], t)
           for t in data["transitions"]]  # fmt: skip
    for k in LISTS:
        out += [(o["from"], o["to"], o["motion"], o["kind"], o["witness_scene"], None)
                for o in data[k]]  # fmt: skip
    return out


def check_gradual(data, level):
    """Rule M4: per (state, letter) the edges reach the highest level, the skipped ones less."""
    best, edges_and_skipped = {}, len(data["transitions"]) + len(data["skipped"])
    for a, b, letter, *_ in outcomes(data)[:edges_and_skipped]:
        best[a, letter] = max(best.get((a, letter), -1), level[b])
    for t in data["transitions"]:
        where = f"transition {t['macro']} ({t['source']} -> {t['target']})"
        check(level[t["source"]] == best[t["target"], t["motion"]],
              f"{where}: another edge from {t['target']} keeps more contacts (M4)")  # fmt: skip
    for o in data["skipped"]:
        top = best.get((o["from"], o["motion"]), -1)
        check(level[o["to"]] < top, f"skipped {o['from']} -> {o['to']} ({o['motion']}, "
              f"{o['witness_scene']}) is at the highest level: it is an edge (M4)")  # fmt: skip


def check_complete(data, scenes, name_of):
    """Every translation M1–M2 derive on every scene is listed: per (kind, state, target)
    the listed outcomes (an edge counts the motions merged into it) are the scenes'."""
    derived, listed = {}, {}
    for name, (state, scene) in scenes.items():
        for kind, sig in translation_outcomes(scene):
            derived.setdefault((kind, state, name_of.get(sig, str(sig))), []).append(name)
    for a, b, _l, kind, _where, t in outcomes(data):
        if kind != "screw":
            listed[kind, a, b] = listed.get((kind, a, b), 0) + (t["motions"] if t else 1)
    for kind, a, b in sorted(set(derived) | set(listed)):
        got, on = listed.get((kind, a, b), 0), derived.get((kind, a, b), [])
        rule = "M1" if kind == "detach" else "M2"
        check(got == len(on), f"the {kind} {a} -> {b} (assembly edge {b} -> {a}, T): {rule} "
              f"derives {len(on)} on {', '.join(on) or 'no scene'}, the certificate lists "
              f"{got} (a dropped or invented transition)")  # fmt: skip


def check_completeness(data, states):
    """The lists are the whole derivation: M1–M2's translations all listed, counts, M4."""
    name_of = {sig_of(e): e["name"] for e in states["states"]}
    scenes = {e["name"]: (e["name"], e["scene"]) for e in states["states"]}
    scenes |= {e["name"]: (e["state"], e) for e in data.get("extra scenes", [])}
    level = {}
    for e in states["states"]:
        R, L, P, Lm = sig_of(e)
        level[e["name"]] = max(R + (L > 0), P + (Lm > 0))  # Theorem M's bound
    check_complete(data, scenes, name_of)
    check_counts(data)
    check_gradual(data, level)


def check_transitions(data, states, complete=True):
    """Every extra scene and transition of spatial_transitions.json; returns
    (transitions, T, R, extra scenes).  With *complete* (a whole certificate, not a
    sample of its edges) also the counts, rule M4 and M1's completeness."""
    by_name = {e["name"]: {"scene": e["scene"], "state": e["name"]} for e in states["states"]}
    name_of = {sig_of(e): e["name"] for e in states["states"]}
    for e in data.get("extra scenes", []):
        check(e["name"] not in by_name, f"extra scene {e['name']} is listed twice")
        check_extra_scene(e, name_of)
        by_name[e["name"]] = {"scene": e, "state": e["state"]}
    edges = data["transitions"]
    keys = [(t["source"], t["target"], t["motion"]) for t in edges]
    check(len(set(keys)) == len(keys), "a transition is listed twice")
    check(len({t["macro"] for t in edges}) == len(edges), "two transitions share a macro")
    for t in edges:
        check(t["macro"][:1] == t["motion"], f"macro {t['macro']}: letter is not the motion's")
        check(t["witness_scene"] in by_name, f"macro {t['macro']}: unknown witness scene")
        check_transition(t, by_name[t["witness_scene"]], name_of)
    if complete:
        check_completeness(data, states)
    if "states without edges" in data:
        used = {t["source"] for t in edges} | {t["target"] for t in edges}
        alone = [e["name"] for e in states["states"] if e["name"] not in used]
        listed = [r["state"] for r in data["states without edges"]]
        check(listed == alone, f"states listed in no edge {listed}, should be {alone}")
    n_t = sum(t["motion"] == "T" for t in edges)
    return len(edges), n_t, len(edges) - n_t, len(data.get("extra scenes", []))


def load(directory, name):
    try:
        return json.loads((Path(directory) / name).read_text(encoding="utf-8"))
    except FileNotFoundError as exc:
        raise CheckError(f"{name} is missing") from exc
    except json.JSONDecodeError as exc:
        raise CheckError(f"{name} is not valid JSON: {exc}") from exc


def check_all(directory, run_smt=True):
    """Check the certificates in *directory* (the transitions if present); a summary line."""
    lemmas = load(directory, "spatial_lemmas.json")
    partition = load(directory, "spatial_partition.json")
    states = load(directory, "spatial_states.json")
    try:
        facts = check_lemmas(lemmas, run_smt)
        partition_states, counts = check_partition(partition)
        open_minima = check_states(states, partition_states)
        transitions = None
        if (Path(directory) / "spatial_transitions.json").exists():
            transitions = check_transitions(load(directory, "spatial_transitions.json"), states)
    except (KeyError, TypeError, ValueError, AttributeError, ZeroDivisionError) as exc:
        raise CheckError(f"malformed certificate ({exc!r})") from exc
    verdict = "unsat, hypotheses sat" if run_smt else "as certified, not run (--no-smt)"
    n = len(partition_states)
    return (
        f"spatial certificates OK: {facts} facts {verdict}; 280 candidates, "
        f"{counts.get('impossible', 0)} impossible, "
        f"{counts.get('contact at infinity', 0)} at infinity, "
        f"{n} contact states with physical witness scenes; "
        f"minimum contacts proved for {n - len(open_minima)}"
        + (f", open: {', '.join(open_minima)}" if open_minima else "")
        + (
            f"; {transitions[0]} transitions ({transitions[1]} T, {transitions[2]} R) re-checked"
            f" on the witnesses and {transitions[3]} extra scenes"
            if transitions
            else "; no spatial_transitions.json"
        )
    )


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("directory", nargs="?", type=Path, default=Path(__file__).resolve().parent)
    parser.add_argument("--no-smt", action="store_true", help="check the facts, do not run z3")
    args = parser.parse_args(argv)
    try:
        print(check_all(args.directory, run_smt=not args.no_smt))
    except CheckError as exc:
        print(f"check_spatial: FAILED: {exc}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
