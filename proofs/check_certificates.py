#!/usr/bin/env python3
"""Standalone checker of the proof certificates in this directory; imports no apo_sym code.

Usage::

    python proofs/check_certificates.py [DIR] [--workers N] [--no-smt] [--dump SMTDIR]

It re-checks, from the JSON files alone:

* every witness (``theorem_a.json``, ``theorem_b.json`` row and contact witnesses,
  ``theorem_c.json``, ``states.json``) by face enumeration with cddlib (``cdd.gmp``,
  exact): the cone is built from the coordinates, every subset of its inequalities is
  set to equality, and the dimensions of all faces are collected;
* that the three lists of contact witnesses (``states.json``, ``theorem_b.json``,
  ``theorem_c.json``) are the same, state by state;
* every statement of the "no other state" half and of Theorem C's lower bound, as
  written in :data:`STATEMENTS` below: the certificate must carry the same text, the
  candidate set, lemma labels, exclusions and minima must follow from it, and every
  proof object (an SMT-LIB2 query, regenerated here and compared with the
  certificate's SHA-256) must be ``unsat`` in z3;
* every edge of ``transitions.json`` (:func:`check_transitions`): both witnesses
  classified by the same face enumeration to the edge's states, the witness motion
  in ``A*`` of the contacts it starts from, and the contacts after it the tangent ones
  that motion keeps, carried along.  The witness scenes' polygons are not in the
  certificate, so the sweep's freedom from penetration and where a run-off slide
  leaves its edge are the simulator's claims (``apo-sym prove`` executes every edge).

What it trusts: Python, cddlib (through pycddlib), z3, and the reduction argument
of REPORT.md ("Why the queries cover every row set") that turns "every finite row
set" into the finitely many queries generated below.  Exit status 0 when everything
checks, 1 (with the first failure) otherwise.
"""

from __future__ import annotations

import argparse
import hashlib
import itertools
import json
import sys
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from fractions import Fraction
from pathlib import Path

import cdd
import cdd.gmp
import z3


class Failure(Exception):
    """A certificate claim that does not check."""


def check(ok: bool, message: str) -> None:
    if not ok:
        raise Failure(message)


# -- the statements and their proof objects ---------------------------------------------

#: The statements over the invariants ``r, l, rN, lN`` (and ``m`` rows, ``atinf``), SMT-LIB2.
#: ``cand``: Step 2's candidate set; ``a``, ``b``, ``c``: the three lemmas of Theorem B;
#: ``inf``: the criterion for a contact at infinity; ``minc``: Theorem C's lower bound.
STATEMENTS: dict[str, str] = {
    "cand": "(and (<= l r) (<= lN rN) (<= rN r) (>= rN (- r 1)))",
    "a": "(=> (= l r) (= lN rN))",
    "b": "(>= lN (- l 1))",
    "c": "(=> (= rN r) (= lN l))",
    "inf": "(=> (and (= lN 0) (or (= l 1) (and (= r 1) (= rN 0)))) atinf)",
    "minc": "(>= m (+ r (ite (> l 0) 1 0)))",
}

#: The eight normal forms ``(x, x_T)`` of a relative-interior point of ``A*`` and one of
#: ``A* ∩ T`` under the invertible maps of twist space keeping ``T = {ω = 0}``.
NORMAL_FORMS: tuple[tuple[tuple[int, int, int], tuple[int, int, int]], ...] = (
    ((0, 0, 0), (0, 0, 0)),
    ((0, 0, 0), (1, 0, 0)),
    ((1, 0, 0), (0, 0, 0)),
    ((1, 0, 0), (1, 0, 0)),
    ((1, 0, 0), (-1, 0, 0)),
    ((1, 0, 0), (0, 1, 0)),
    ((0, 0, 1), (0, 0, 0)),
    ((0, 0, 1), (1, 0, 0)),
)

#: The statements whose tighter row bounds :func:`row_bound` uses (proved for these texts
#: only; any other text of the same label gets the generic bound).
PROVED_BOUNDS: dict[str, str] = {
    "cand": "(and (<= l r) (<= lN rN) (<= rN r) (>= rN (- r 1)))",
    "a": "(=> (= l r) (= lN rN))",
    "b": "(>= lN (- l 1))",
    "c": "(=> (= rN r) (= lN l))",
}

#: Milliseconds z3 may spend on one query; ``unknown`` is a failure, never a pass.
QUERY_TIMEOUT_MS = 60_000


def _dot(i: int, v: Sequence[int]) -> str:
    terms = []
    for coord, k in zip("abc", v, strict=True):
        if k == 1:
            terms.append(f"{coord}{i}")
        elif k == -1:
            terms.append(f"(- {coord}{i})")
    if not terms:
        return "0.0"
    return terms[0] if len(terms) == 1 else "(+ " + " ".join(terms) + ")"


def _nonzero(idx: Sequence[int], coords: str) -> str:
    """Some ``len(idx)``-minor of the rows *idx* (columns from *coords*) is non-zero."""
    k = len(idx)
    minors = []
    for cols in itertools.combinations(coords, k):
        if k == 1:
            minors.append(f"{cols[0]}{idx[0]}")
        elif k == 2:
            (i, j), (p, q) = idx, cols
            minors.append(f"(d2 {p}{i} {q}{i} {p}{j} {q}{j})")
        else:
            minors.append("(d3 " + " ".join(f"{c}{i}" for i in idx for c in cols) + ")")
    parts = [f"(not (= {x} 0.0))" for x in minors]
    return parts[0] if len(parts) == 1 else "(or " + " ".join(parts) + ")"


def _rank_defs(name: str, m: int, coords: str, select: str | None) -> list[str]:
    """``name<k>``: some ``k`` of the rows (columns *coords*) selected by ``select<i>`` are
    independent; and ``name``, the rank, as the number of ``k`` for which that holds."""
    out = []
    for k in range(1, len(coords) + 1):
        cases = []
        for idx in itertools.combinations(range(m), k):
            sel = [f"{select}{i}" for i in idx] if select else []
            cases.append("(and " + " ".join([*sel, _nonzero(idx, coords)]) + ")")
        body = "false" if not cases else cases[0] if len(cases) == 1 else f"(or {' '.join(cases)})"
        out.append(f"(define-fun {name}{k} () Bool {body})")
    terms = [f"(ite {name}{k} 1 0)" for k in range(1, len(coords) + 1)]
    out.append(f"(define-fun {name} () Int (+ {' '.join(terms)}))")
    return out


def _rank_is(name: str, value: int, m: int, coords: str, select: str | None) -> list[str]:
    """Assertions: the rank *name* of the selected rows is *value*.

    ``≥ value`` by a non-zero minor; ``≤ value`` twice over, by the vanishing of every
    larger minor and by ``n − value`` independent vectors orthogonal to every selected row
    (equivalent conditions; the second gives the solver linear facts to work with).
    """
    n = len(coords)
    out = [
        f"(assert {name}{k})" if k <= value else f"(assert (not {name}{k}))"
        for k in range(1, n + 1)
    ]
    if value == 0 or value >= n:
        return out
    ys = [[f"{name}y{j}{c}" for c in coords] for j in range(n - value)]
    out += [f"(declare-const {v} Real)" for y in ys for v in y]
    for i in range(m):
        for y in ys:
            dot = "(+ " + " ".join(f"(* {v} {c}{i})" for v, c in zip(y, coords, strict=True)) + ")"
            zero = f"(= {dot} 0.0)"
            out.append(f"(assert (=> {select}{i} {zero}))" if select else f"(assert {zero})")
    if len(ys) == 1:
        out.append("(assert (or " + " ".join(f"(not (= {v} 0.0))" for v in ys[0]) + "))")
    else:  # two vectors in R^3: some 2-minor non-zero
        (p0, p1, p2), (q0, q1, q2) = ys
        minors = [
            f"(d2 {p0} {p1} {q0} {q1})",
            f"(d2 {p0} {p2} {q0} {q2})",
            f"(d2 {p1} {p2} {q1} {q2})",
        ]
        out.append("(assert (or " + " ".join(f"(not (= {x} 0.0))" for x in minors) + "))")
    return out


def _sum(parts: Sequence[str]) -> str:
    if not parts:
        return "0.0"
    return parts[0] if len(parts) == 1 else "(+ " + " ".join(parts) + ")"


def query_text(label: str, m: int, form: int, invariants: Sequence[int] | None = None) -> str:
    """The SMT-LIB2 text of the negation of ``STATEMENTS[label]`` for *m* rows in *form*.

    >>> print(query_text("minc", 0, 0))  # doctest: +ELLIPSIS
    ; apo_sym proof object: statement minc, 0 rows, normal form x=(0, 0, 0) x_T=(0, 0, 0)
    ...
    (assert (not (>= m (+ r (ite (> l 0) 1 0)))))
    (check-sat)
    """
    x, xt = NORMAL_FORMS[form]
    out = [
        f"; apo_sym proof object: statement {label}, {m} rows, normal form x={x} x_T={xt}",
        "; rows (a_i, b_i, c_i); K = cone of the rows; expected answer: unsat",
        "(define-fun d2 ((p Real) (q Real) (s Real) (t Real)) Real (- (* p t) (* q s)))",
        "(define-fun d3 ((a1 Real) (a2 Real) (a3 Real) (b1 Real) (b2 Real) (b3 Real)"
        " (c1 Real) (c2 Real) (c3 Real)) Real"
        " (+ (* a1 (d2 b2 b3 c2 c3)) (- (* a2 (d2 b1 b3 c1 c3))) (* a3 (d2 b1 b2 c1 c2))))",
        f"(define-fun m () Int {m})",
    ]
    for i in range(m):
        out.append(f"(declare-const a{i} Real) (declare-const b{i} Real) (declare-const c{i} Real)")
        out.append(f"(declare-const nu{i} Real)")
    for i in range(m):
        # x is a relative-interior point of A*, x_T one of A* ∩ T; z: rows vanishing there.
        out.append(f"(define-fun z{i} () Bool (= {_dot(i, x)} 0.0))")
        out.append(f"(define-fun zt{i} () Bool (= {_dot(i, xt)} 0.0))")
        out.append(f"(assert (>= {_dot(i, x)} 0.0))")
        out.append(f"(assert (>= {_dot(i, xt)} 0.0))")
    # Two positive dependences certify the lineality spaces: of the rows vanishing at x
    # (they span lin K) and of the normals of the rows vanishing at x_T (they span
    # lin π(K)).  One of them is made a plain sum by rescaling its rows; the other keeps
    # multipliers nu >= 1.  The sum goes to the normals when x_T = 0 (then every row vanishes
    # at x_T), to the rows otherwise.
    unit_t = not any(xt)
    plain, weighted = ("zt", "z") if unit_t else ("z", "zt")
    plain_coords, weighted_coords = ("ab", "abc") if unit_t else ("abc", "ab")
    for i in range(m):
        out.append(f"(assert (ite {weighted}{i} (>= nu{i} 1.0) (= nu{i} 0.0)))")
    for c in plain_coords:
        terms = [f"(ite {plain}{i} {c}{i} 0.0)" for i in range(m)]
        out.append(f"(assert (= {_sum(terms)} 0.0))")
    for c in weighted_coords:
        out.append(f"(assert (= {_sum([f'(* nu{i} {c}{i})' for i in range(m)])} 0.0))")
    out += _rank_defs("r", m, "abc", None)
    out += _rank_defs("l", m, "abc", "z")
    out += _rank_defs("rN", m, "ab", None)
    out += _rank_defs("lN", m, "ab", "zt")
    atinf = [f"(and (= a{i} 0.0) (= b{i} 0.0))" for i in range(m)]
    out.append(f"(define-fun atinf () Bool {'(or ' + ' '.join(atinf) + ')' if atinf else 'false'})")
    out.append(f"(assert (not {STATEMENTS[label]}))")
    if invariants is not None:
        r, lin, rn, ln = invariants
        for name, value, coords, select in (
            ("r", r, "abc", None),
            ("l", lin, "abc", "z"),
            ("rN", rn, "ab", None),
            ("lN", ln, "ab", "zt"),
        ):
            out += _rank_is(name, value, m, coords, select)
    out.append("(check-sat)")
    return "\n".join(out) + "\n"


#: Every value ``(r, l, rN, lN)`` the encoding can take: ranks in ``R^3`` and ``R^2``.
BOX: tuple[tuple[int, int, int, int], ...] = tuple(
    itertools.product(range(4), range(4), range(3), range(3))
)


def _extra(label: str, m: int) -> str:
    if label == "inf":
        return "(define-fun atinf () Bool false)"
    if label == "minc":
        return f"(define-fun m () Int {m})"
    return ""


def candidates() -> tuple[tuple[int, int, int, int], ...]:
    """The values of :data:`BOX` that satisfy statement ``cand`` (Step 2): 34 of them.

    >>> len(candidates())
    34
    """
    return tuple(q for q in BOX if holds_for(STATEMENTS["cand"], q))


def row_bound(label: str, q: Sequence[int]) -> int:
    """Rows needed to refute statement *label* at invariants *q* (``proofs/REPORT.md``).

    A smallest row set with invariants *q* that violates the statement has at most this
    many rows.  For any statement about the invariants alone: ``r + l + lN + min(l, lN)``
    (rows positively spanning ``lin K`` and ``lin π(K)``, by Steinitz's theorem, and a
    basis: a subset with the same invariants).  The statements ``cand``, ``a``, ``b``,
    ``c`` *as written in* :data:`PROVED_BOUNDS` have the tighter bounds proved there.

    >>> row_bound("a", (3, 3, 2, 1)), row_bound("c", (2, 1, 2, 2)), row_bound("inf", (2, 1, 1, 0))
    (6, 4, 3)
    """
    r, lin, rn, ln = q
    generic = r + lin + ln + min(lin, ln)
    if STATEMENTS[label] != PROVED_BOUNDS.get(label):
        return generic
    if label == "cand":
        options = [generic]
        if not r - 1 <= rn <= r:
            options.append(r)  # a basis of span R keeps r and rN
        if lin > r:
            options.append(2 * lin)  # rows positively spanning lin K keep l
        if ln > rn:
            options.append(r + 2 * ln)  # ... spanning lin π(K), and a basis of span R
        return min(options)
    if label in ("a", "b"):
        return 2 * lin
    return r + max(lin, ln)  # "c"


def statement_queries(label: str) -> list[tuple[str, tuple[int, ...], int, int, str]]:
    """All proof objects of statement *label*, in a fixed order.

    ``cand`` is refuted over every value of :data:`BOX`, the others over the candidates;
    ``inf`` for every row count up to its bound (its rows cannot be zero, so a query over
    ``m`` rows does not cover fewer), ``minc`` for ``m = 0 … 3`` (with ``m ≥ 4`` the bound
    ``r + [l > 0] ≤ 4`` holds trivially).
    """
    values = BOX if label == "cand" else candidates()
    out = []
    counts = range(4) if label == "minc" else (None,)
    for fixed in counts:
        for q in values:
            if holds_for(STATEMENTS[label], q, _extra(label, fixed or 0)):
                continue
            if label == "minc":
                sizes: Sequence[int] = (int(fixed or 0),)
            elif label == "inf":
                sizes = range(row_bound(label, q) + 1)
            else:
                sizes = (row_bound(label, q),)
            for m in sizes:
                for f in range(len(NORMAL_FORMS)):
                    out.append((label, tuple(q), m, f, query_text(label, m, f, q)))
    return out


def holds_for(statement: str, invariants: Sequence[int], extra: str = "") -> bool:
    """Does the SMT-LIB2 *statement* hold at ``(r, l, rN, lN)`` = *invariants*?"""
    r, lin, rn, ln = (int(v) for v in invariants)
    text = (
        f"(define-fun r () Int {r}) (define-fun l () Int {lin})"
        f" (define-fun rN () Int {rn}) (define-fun lN () Int {ln}) {extra}"
        f" (assert {statement})"
    )
    solver = z3.Solver()
    solver.add(z3.parse_smt2_string(text))
    return str(solver.check()) == "sat"


def run_query(text: str) -> str:
    """z3's answer to one query: the default solver briefly, then nlsat."""
    answer = "unknown"
    for make, share in ((z3.Solver, 0.1), (lambda: z3.Tactic("qfnra-nlsat").solver(), 0.9)):
        solver = make()
        solver.set("timeout", max(1, int(QUERY_TIMEOUT_MS * share)))
        solver.add(z3.parse_smt2_string(text))
        answer = str(solver.check())
        if answer != "unknown":
            return answer
    return answer


def digest_line(q: tuple[str, tuple[int, ...], int, int, str]) -> str:
    """``"r l rN lN m form sha256"``: how a certificate lists one proof object."""
    _, inv, m, form, text = q
    sha = hashlib.sha256(text.encode("utf-8")).hexdigest()
    return " ".join(str(v) for v in (*inv, m, form)) + " " + sha


def check_proof_objects(
    labels: Sequence[str], listed: dict, workers: int, run: bool, dump: Path | None
) -> int:
    """Regenerate the queries of *labels*, compare with the certificate, run them in z3."""
    texts = []
    for label in labels:
        queries = statement_queries(label)
        check(
            listed.get(label) == [digest_line(q) for q in queries],
            f"proof objects of statement {label!r} differ from the ones generated here",
        )
        for q in queries:
            texts.append((label, q[4]))
            if dump is not None:
                inv = "".join(map(str, q[1]))
                name = f"{label}_{inv}_m{q[2]}_f{q[3]}.smt2"
                (dump / name).write_text(q[4], encoding="utf-8")
    if not run:
        return len(texts)
    if workers > 1:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            answers = list(pool.map(run_query, [t for _, t in texts], chunksize=8))
    else:
        answers = [run_query(t) for _, t in texts]
    for (label, text), answer in zip(texts, answers, strict=True):
        check(answer == "unsat", f"a proof object of {label!r} is {answer}:\n{text[:300]}")
    return len(texts)


# -- face enumeration with cddlib ------------------------------------------------------


def rank(vectors: Sequence[Sequence[Fraction]]) -> int:
    """Exact rank by Gaussian elimination over the rationals."""
    rows = [list(map(Fraction, v)) for v in vectors]
    rk, col = 0, 0
    width = len(rows[0]) if rows else 0
    while rk < len(rows) and col < width:
        pivot = next((i for i in range(rk, len(rows)) if rows[i][col] != 0), None)
        if pivot is None:
            col += 1
            continue
        rows[rk], rows[pivot] = rows[pivot], rows[rk]
        for i in range(rk + 1, len(rows)):
            f = rows[i][col] / rows[rk][col]
            rows[i] = [a - f * b for a, b in zip(rows[i], rows[rk], strict=True)]
        rk, col = rk + 1, col + 1
    return rk


def cone_dim(ineqs: Sequence[Sequence[Fraction]], eqs: Sequence[Sequence[Fraction]], n: int) -> int:
    """Dimension of ``{x ∈ R^n : g·x ≥ 0 (g in ineqs), e·x = 0 (e in eqs)}`` by cddlib."""
    if not ineqs and not eqs:
        return n
    array = [[0, *g] for g in ineqs] + [[0, *e] for e in eqs]
    lin = set(range(len(ineqs), len(array)))
    mat = cdd.gmp.matrix_from_array(array, lin_set=lin, rep_type=cdd.RepType.INEQUALITY)
    gens = cdd.gmp.copy_generators(cdd.gmp.polyhedron_from_matrix(mat))
    vecs = [row[1:] for row in gens.array if row[0] == 0]  # rays and lines; the apex is skipped
    return rank(vecs) if vecs else 0


def face_dims(rows: Sequence[Sequence[Fraction]], n: int, eqs: Sequence = ()) -> list[int]:
    """Dimensions of all faces of ``{x : rows·x ≥ 0, eqs·x = 0}``: each subset of the rows
    set to equality gives a face, and every face arises so (from the rows tight on it)."""
    dims = set()
    for k in range(len(rows) + 1):
        for tight in itertools.combinations(range(len(rows)), k):
            ineqs = [r for i, r in enumerate(rows) if i not in tight]
            dims.add(cone_dim(ineqs, [rows[i] for i in tight] + list(eqs), n))
    return sorted(dims)


OMEGA = (Fraction(0), Fraction(0), Fraction(1))


def parse(values: Sequence[str], width: int, what: str) -> tuple[Fraction, ...]:
    check(isinstance(values, list) and len(values) == width, f"{what}: need {width} numbers")
    try:
        return tuple(Fraction(v) for v in values)
    except (TypeError, ValueError, ZeroDivisionError) as exc:
        raise Failure(f"{what}: {values!r} is not a list of exact rationals") from exc


def contact_rows(witness: Sequence, what: str) -> list[tuple[Fraction, ...]]:
    """Rows ``(nx, ny, px·ny − py·nx)`` of contacts ``[px, py, nx, ny]``, from the numbers."""
    rows = []
    for c in witness:
        px, py, nx, ny = parse(c, 4, what)
        check(nx != 0 or ny != 0, f"{what}: a contact with a zero normal")
        rows.append((nx, ny, px * ny - py * nx))
    return rows


def pair_dims(rows: Sequence[Sequence[Fraction]]) -> tuple[list[int], list[int]]:
    """Face dimensions of ``A*`` and of ``A* ∩ T`` (``T = {ω = 0}``; dimensions are intrinsic)."""
    return face_dims(rows, 3), face_dims(rows, 3, [OMEGA])


# -- the transition certificate ----------------------------------------------------------

Vec2 = tuple[Fraction, Fraction]


def _same_direction(a: Sequence[Fraction], b: Sequence[Fraction]) -> bool:
    """``a = λ b`` for some ``λ > 0`` (plane vectors)."""
    return a[0] * b[1] == a[1] * b[0] and a[0] * b[0] + a[1] * b[1] > 0


def show(point: Sequence[Fraction]) -> str:
    """``(17/8, 0)``: a point as the certificates write it."""
    return "(" + ", ".join(str(v) for v in point) + ")"


def contacts(witness: Sequence, what: str) -> list[tuple[Vec2, Vec2]]:
    """``(point, normal)`` of contacts ``[px, py, nx, ny]``."""
    check(isinstance(witness, list), f"{what}: contacts must be a list")
    out = []
    for c in witness:
        px, py, nx, ny = parse(c, 4, what)
        check(nx != 0 or ny != 0, f"{what}: a contact with a zero normal")
        out.append(((px, py), (nx, ny)))
    return out


def finite_motion(entry, twist: Sequence[Fraction], what: str):
    """The executed motion of a transition as two maps, of points and of directions,
    after checking that it is the finite motion of ``twist`` (``entry["motion"]``:
    ``"T"`` a translation along ``(vx, vy)``, ``"R"`` a turn about the twist's centre
    ``(-vy/ω, vx/ω)`` in the sense of ``ω``, by ``2 atan(half_tan)``)."""
    motion, vx, vy, w = entry["finite_motion"], *twist
    check(isinstance(motion, dict), f"{what}: finite_motion must be an object")
    if entry["motion"] == "T":
        check(w == 0 and (vx, vy) != (0, 0), f"{what}: a translation's twist is (vx, vy, 0)")
        check(set(motion) == {"translation"}, f"{what}: a translation needs its vector")
        d = parse(motion["translation"], 2, what)
        check(_same_direction(d, (vx, vy)), f"{what}: the translation is not along the twist")
        return (lambda p: (p[0] + d[0], p[1] + d[1])), (lambda n: n)
    check(w != 0, f"{what}: a rotation's twist has ω ≠ 0")
    check(set(motion) == {"centre", "half_tan"}, f"{what}: a rotation needs centre and half_tan")
    c = parse(motion["centre"], 2, what)
    (t,) = parse([motion["half_tan"]], 1, what)
    check(c == (-vy / w, vx / w), f"{what}: the centre {show(c)} is not the twist's")
    check(t != 0 and (t > 0) == (w > 0), f"{what}: the turn is not in the twist's sense")
    cos, sin = (1 - t * t) / (1 + t * t), 2 * t / (1 + t * t)

    def turn(v):
        return (cos * v[0] - sin * v[1], sin * v[0] + cos * v[1])

    def carry(p):
        x, y = turn((p[0] - c[0], p[1] - c[1]))
        return (c[0] + x, c[1] + y)

    return carry, turn


def check_transition(entry, faces: dict, what: str) -> None:
    """One edge: its witnesses classify to its states, its motion is feasible for the
    witness and keeps exactly the contacts the motion model says (see
    :func:`check_transitions`)."""
    source, target, kind = entry["source"], entry["target"], entry["kind"]
    check(source in faces and target in faces and source != target, f"{what}: states")
    check(entry["motion"] in ("T", "R"), f"{what}: motion must be 'T' or 'R'")
    label = entry["macro"]
    check(label[:1] == entry["motion"] and label[1:].isdigit(), f"{what}: macro label {label}")
    for key, state in (("witness", target), ("witness_after", source)):
        dims = pair_dims(contact_rows(entry[key], f"{what}, {key}"))
        named = [name for name, f in faces.items() if f == dims]
        check(named == [state], f"{what}: the {key} is state {named or dims}, not {state}")
    before = contacts(entry["witness"], what)
    after = contacts(entry["witness_after"], what)
    twist = parse(entry["twist"], 3, what)
    rows = contact_rows(entry["witness"], what)
    speeds = [sum(a * b for a, b in zip(r, twist, strict=True)) for r in rows]  # n · velocity
    check(all(v >= 0 for v in speeds), f"{what}: the twist is not in A* of the witness")
    carry, turn = finite_motion(entry, twist, what)
    kept = [i for i, v in enumerate(speeds) if v == 0]  # tangent to the motion
    if entry["motion"] == "R":  # M3: only a contact at the centre can stay on its edge
        vx, vy, w = twist
        kept = [i for i in kept if before[i][0] == (-vy / w, vx / w)]
        check(len(kept) <= 1, f"{what}: a rotation keeps at most the one contact at its centre")
    matched = []
    for p, n in after:
        # a vertex of the part is carried along the environment's edge (its normal stays),
        # or a vertex of the environment stays on the part's edge (the normal turns)
        hit = [
            i
            for i in kept
            if (p == carry(before[i][0]) and _same_direction(n, before[i][1]))
            or (p == before[i][0] and _same_direction(n, turn(before[i][1])))
        ]
        check(len(hit) == 1, f"{what}: the contact at {show(p)} after it is no kept one moved")
        matched += hit
    check(len(set(matched)) == len(matched), f"{what}: two after-contacts from one contact")
    if kind == "run-off":  # M2: every feasible translation slides, until a contact runs off
        check(entry["motion"] == "T" and faces[target][1] == [1], f"{what}: no run-off slide")
        check(len(matched) < len(kept), f"{what}: the slide lost no contact")
    else:
        check(kind == ("detach" if entry["motion"] == "T" else "rotate"), f"{what}: kind {kind}")
        check(sorted(matched) == kept, f"{what}: a tangent contact was not kept")


def check_transitions(transitions, faces: dict) -> int:
    """Every edge of ``transitions.json`` (assembly direction; the witness motion goes
    from ``witness``, state ``target``, to ``witness_after``, state ``source``).

    Both witnesses are classified by face enumeration (:func:`pair_dims`) to the states
    of ``states.json``; the twist lies in ``A*`` of the witness (no contact penetrates
    to first order) and the finite motion is the twist's (a translation along it, or a
    turn about its centre in its sense); the contacts after it are the tangent
    contacts carried along by that motion -- all of them (a detaching translation),
    all but the ones that ran off (a run-off slide, allowed only where ``A* ∩ T`` is a
    line), or the one at the centre (a rotation).  Returns the number of edges.
    """
    check(isinstance(transitions, list) and transitions, "transitions.json: need a list of edges")
    seen = set()
    for i, entry in enumerate(transitions):
        what = f"transitions.json, edge {i} ({entry['macro']})"
        check_transition(entry, faces, what)
        key = (entry["source"], entry["target"], entry["motion"])
        check(key not in seen and entry["macro"] not in seen, f"{what}: a repeated edge")
        seen |= {key, entry["macro"]}
    return len(transitions)


# -- the certificates -------------------------------------------------------------------


def load(directory: Path, name: str):
    try:
        return json.loads((directory / name).read_text(encoding="utf-8"))
    except FileNotFoundError as exc:
        raise Failure(f"{name} is missing") from exc
    except json.JSONDecodeError as exc:
        raise Failure(f"{name} is not valid JSON: {exc}") from exc


def check_theorem_a(cert) -> None:
    for n in (2, 3):
        types = cert["types"][str(n)]
        pairs = sorted((d, k) for d in range(n + 1) for k in range(d, n + 1))
        check(
            sorted((t["lineality_dim"], t["dim"]) for t in types) == pairs,
            f"theorem A: the types of R^{n} are not the pairs 0 <= d <= k <= {n}",
        )
        check(cert["counts"][str(n)] == len(pairs), f"theorem A: count for R^{n}")
        for t in types:
            what = f"theorem A, R^{n} type {t['name']}"
            rows = [parse(r, n, what) for r in t["witness_rows"]]
            expected = list(range(t["lineality_dim"], t["dim"] + 1))
            check(t["face_dims"] == expected, f"{what}: claimed faces")
            check(face_dims(rows, n) == expected, f"{what}: the witness has other faces")
            d, k = t["lineality_dim"], t["dim"]
            check(len(rows) == t["min_rows"] == (n - d) + (1 if k < n else 0), f"{what}: rows")


def check_states(states, theorem_c) -> dict[str, list]:
    check(isinstance(states, list) and len(states) == 18, "states.json: need 18 entries")
    names = [s["name"] for s in states]
    check(len(set(names)) == 18, "states.json: names repeat")
    witnesses = {}
    bounds = {e["name"]: e["lower_bound"] for e in theorem_c["states"]}
    pairs = set()
    for s in states:
        what = f"states.json, state {s['name']}"
        rows = contact_rows(s["witness"], what)
        astar, t = pair_dims(rows)
        check(astar == s["astar_face_dims"], f"{what}: A* has faces {astar}")
        check(t == s["t_face_dims"], f"{what}: A* ∩ T has faces {t}")
        check(s["rank"] == 3 - min(astar), f"{what}: rank")
        check(len(rows) == s["min_contacts"] == bounds.get(s["name"]), f"{what}: min contacts")
        pairs.add((tuple(astar), tuple(t)))
        witnesses[s["name"]] = s["witness"]
    check(len(pairs) == 18, "states.json: two states have the same faces")
    return witnesses


def check_theorem_b(cert, state_faces: dict, workers: int, run: bool, dump: Path | None) -> int:
    labels = ("cand", "a", "b", "c", "inf")
    check(
        cert["statements"] == {k: STATEMENTS[k] for k in labels},
        "theorem B: the statements differ from the ones this checker certifies",
    )
    check(
        [tuple(map(tuple, f)) for f in cert["normal_forms"]] == list(NORMAL_FORMS),
        "theorem B: normal forms",
    )
    entries = cert["candidates"]
    cands = candidates()
    check([tuple(e["invariants"]) for e in entries] == list(cands), "theorem B: candidate set")
    found = {}
    for q, e in zip(cands, entries, strict=True):
        what = f"theorem B, candidate {list(q)}"
        r, lin, rn, ln = q
        astar, t = list(range(3 - r, 4 - lin)), list(range(2 - rn, 3 - ln))
        check((e["astar_face_dims"], e["t_face_dims"]) == (astar, t), f"{what}: faces")
        broken = [k for k in ("a", "b", "c") if not holds_for(STATEMENTS[k], q)]
        check(e["lemmas"] == broken, f"{what}: lemma labels {e['lemmas']}, expected {broken}")
        if broken:
            check(e["status"] == "impossible", f"{what}: a lemma rules it out")
            continue
        rows = [parse(v, 3, what) for v in e["row_witness"]]
        check(pair_dims(rows) == (astar, t), f"{what}: the row witness has other faces")
        at_inf = not holds_for(STATEMENTS["inf"], q, "(define-fun atinf () Bool false)")
        if at_inf:
            check(e["status"] == "contact at infinity", f"{what}: needs a contact at infinity")
            check(e["contact_witness"] is None, f"{what}: a contact witness at infinity")
            continue
        check(e["status"] == "contact state", f"{what}: status {e['status']!r}")
        crow = contact_rows(e["contact_witness"], what)
        check(pair_dims(crow) == (astar, t), f"{what}: the contact witness has other faces")
        check(state_faces.get(e["state"]) == (astar, t), f"{what}: not state {e['state']}")
        found[e["state"]] = e["contact_witness"]
    check(sorted(found) == sorted(state_faces), "theorem B: the contact states are not the 18")
    check(
        cert["counts"]["contact states"] == 18 and cert["counts"]["candidates"] == len(cands),
        "theorem B: counts",
    )
    cert_objects = cert["proof_objects"]
    n = check_proof_objects(labels, cert_objects, workers, run, dump)
    return n, found


def check_theorem_c(cert, state_faces: dict, workers: int, run: bool, dump: Path | None) -> int:
    check(cert["statement"] == STATEMENTS["minc"], "theorem C: the statement differs")
    check([e["name"] for e in cert["states"]] == list(state_faces), "theorem C: state list")
    for e in cert["states"]:
        what = f"theorem C, state {e['name']}"
        astar, t = state_faces[e["name"]]
        r, lin = 3 - min(astar), 3 - max(astar)
        check((e["rank"], e["generated_lineality"]) == (r, lin), f"{what}: invariants")
        least = next(
            m
            for m in range(5)
            if holds_for(STATEMENTS["minc"], (r, lin, 0, 0), f"(define-fun m () Int {m})")
        )
        check(
            e["lower_bound"] == least, f"{what}: lower bound {e['lower_bound']}, statement {least}"
        )
        rows = contact_rows(e["witness"], what)
        check(pair_dims(rows) == (astar, t), f"{what}: the witness has other faces")
        check(len(rows) == least, f"{what}: the witness has {len(rows)} contacts")
    return check_proof_objects(("minc",), {"minc": cert["proof_objects"]}, workers, run, dump)


def check_all(directory: Path, workers: int = 1, run: bool = True, dump: Path | None = None):
    """Check every certificate in *directory*; returns one line per file."""
    if dump is not None:
        dump.mkdir(parents=True, exist_ok=True)
    a, b, c, s, transitions = (
        load(directory, f"{x}.json")
        for x in ("theorem_a", "theorem_b", "theorem_c", "states", "transitions")
    )
    try:
        check_theorem_a(a)
        state_witness = check_states(s, c)
        faces = {e["name"]: (e["astar_face_dims"], e["t_face_dims"]) for e in s}
        nb, b_witness = check_theorem_b(b, faces, workers, run, dump)
        nc = check_theorem_c(c, faces, workers, run, dump)
        c_witness = {e["name"]: e["witness"] for e in c["states"]}
        check(
            state_witness == b_witness == c_witness,
            "the contact witnesses of states.json, theorem_b.json and theorem_c.json differ",
        )
        nt = check_transitions(transitions, faces)
    except (KeyError, TypeError, ValueError, AttributeError, StopIteration) as exc:
        raise Failure(f"malformed certificate ({exc!r})") from exc
    verdict = "unsat, all of them" if run else "not run (--no-smt)"
    return [
        "theorem_a.json: every witness has its faces (cddlib)",
        "states.json: 18 witnesses with their faces, at their minima (cddlib)",
        f"theorem_b.json: statements, labels, witnesses; {nb} proof objects {verdict}",
        f"theorem_c.json: bounds from the statement, witnesses; {nc} proof objects {verdict}",
        "the three witness lists agree",
        f"transitions.json: {nt} edges, both witnesses of each in their states (cddlib), "
        "each motion in A* of its witness keeping the contacts it should",
    ]


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("directory", nargs="?", type=Path, default=Path(__file__).parent)
    parser.add_argument("--workers", type=int, default=1, help="processes for the z3 queries")
    parser.add_argument("--no-smt", action="store_true", help="check digests, do not run z3")
    parser.add_argument("--dump", type=Path, help="write every proof object as .smt2 here")
    args = parser.parse_args(argv)
    try:
        lines = check_all(args.directory, max(1, args.workers), not args.no_smt, args.dump)
    except Failure as exc:
        print(f"FAILED: {exc}", file=sys.stderr)
        return 1
    for line in lines:
        print(line)
    print(f"all certificates in {args.directory} check")
    return 0


if __name__ == "__main__":
    sys.exit(main())
