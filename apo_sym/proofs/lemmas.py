"""The "no other state" half as proof objects: SMT-LIB2 queries over the reals, run by z3.

Every impossibility statement of Theorems B and C (:data:`STATEMENTS`, SMT-LIB2
formulas over the invariants ``r = rank R``, ``l = dim lin K``, ``rN = rank N``,
``lN = dim lin π(K)``) is refuted by finitely many queries: for each value
``(r, l, rN, lN)`` that violates it, and each of the eight :data:`NORMAL_FORMS`, the
SMT-LIB2 text saying "some ``m`` rows have exactly these invariants and violate the
statement", which must come back ``unsat``.  The reduction from "every finite row
set" to these queries is proved in ``proofs/REPORT.md`` (section *Why the queries
cover every row set*); in short:

* **Bounded rows** (:func:`row_bound`; Steinitz's theorem: a set positively spanning
  a ``d``-space has a subset of at most ``2d`` elements that does, and lineality
  spaces only shrink on subsets): a smallest violating row set with invariants
  ``q`` has at most ``row_bound(q)`` rows.  Zero rows change nothing, so a query over
  ``m`` rows covers fewer, except for ``inf`` (its rows are contact rows, never zero),
  which is queried for every count.
* **Normal form**: take a relative-interior point ``x`` of ``A*`` and one, ``x_T``, of
  ``A* ∩ T``; an invertible map of twist space keeping ``T``, and positive scalings,
  send ``(x, x_T)`` to one of eight pairs.  Rows are rescaled so that one of the two
  positive dependences that certify the lineality spaces is a plain sum.  Every sign
  condition is then linear in the rows.

The encoding is exact (ranks by minors, and by orthogonal vectors), so a ``sat``
answer is a genuine row set contradicting the statement.  z3 is imported only when
a query is run.

>>> q = [x for x in statement_queries("b") if x.invariants == (3, 2, 2, 0)]
>>> len(q), q[0].rows, "(assert (not (>= lN (- l 1))))" in q[0].text.splitlines()
(8, 4, True)
"""

from __future__ import annotations

import hashlib
import itertools
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from apo_sym.errors import VerificationError

__all__ = [
    "BOX",
    "NORMAL_FORMS",
    "PROVED_BOUNDS",
    "QUERY_TIMEOUT_MS",
    "STATEMENTS",
    "SmtQuery",
    "candidates",
    "holds_for",
    "query_digest",
    "query_text",
    "row_bound",
    "run_queries",
    "run_query",
    "statement_queries",
]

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


@dataclass(frozen=True)
class SmtQuery:
    """One proof object: statement *label* refuted at *invariants* for *rows* rows in *form*.

    ``text`` is complete SMT-LIB2 ending in ``(check-sat)``; the expected answer is ``unsat``.
    """

    label: str
    invariants: tuple[int, ...]
    rows: int
    form: int
    text: str

    @property
    def line(self) -> str:
        """``"r l rN lN m form sha256"``: how the certificates list this proof object."""
        return " ".join(str(v) for v in (*self.invariants, self.rows, self.form)) + (
            " " + query_digest(self.text)
        )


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

    >>> text = query_text("minc", 0, 0)
    >>> text.splitlines()[0]
    '; apo_sym proof object: statement minc, 0 rows, normal form x=(0, 0, 0) x_T=(0, 0, 0)'
    >>> text.splitlines()[-2:]
    ['(assert (not (>= m (+ r (ite (> l 0) 1 0)))))', '(check-sat)']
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


def statement_queries(label: str) -> tuple[SmtQuery, ...]:
    """All proof objects of statement *label*, in a fixed order.

    ``cand`` is refuted over every value of :data:`BOX`, the others over the candidates;
    ``inf`` for every row count up to its bound (its rows cannot be zero, so a query over
    ``m`` rows does not cover fewer), ``minc`` for ``m = 0 … 3`` (with ``m ≥ 4`` the bound
    ``r + [l > 0] ≤ 4`` holds trivially).
    """
    if label not in STATEMENTS:
        raise VerificationError(f"no statement {label!r}; known: {sorted(STATEMENTS)}")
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
                    out.append(SmtQuery(label, tuple(q), m, f, query_text(label, m, f, q)))
    return tuple(out)


def query_digest(text: str) -> str:
    """SHA-256 of a query's text: the certificates pin each proof object by it."""
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _answer(text: str) -> str:
    return run_query(text)


def run_queries(
    texts: Sequence[str], workers: int = 1, progress: Callable[[int, int], None] | None = None
) -> list[str]:
    """Answers of many queries, in order, on *workers* processes."""
    if workers <= 1:
        answers = []
        for k, t in enumerate(texts, 1):
            answers.append(run_query(t))
            if progress is not None and (k % 50 == 0 or k == len(texts)):
                progress(k, len(texts))
        return answers
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(max_workers=workers) as pool:
        answers = []
        for k, a in enumerate(pool.map(_answer, texts, chunksize=8), 1):
            answers.append(a)
            if progress is not None and (k % 50 == 0 or k == len(texts)):
                progress(k, len(texts))
    return answers


def run_query(text: str, timeout_ms: int = QUERY_TIMEOUT_MS) -> str:
    """Run one SMT-LIB2 query in z3: ``"sat"``, ``"unsat"`` or ``"unknown"``.

    Two strategies in turn, each on a fresh solver: z3's default solver for a
    tenth of the time, then its nlsat procedure for non-linear real arithmetic.
    """
    import z3

    answer = "unknown"
    for make, share in ((z3.Solver, 0.1), (lambda: z3.Tactic("qfnra-nlsat").solver(), 0.9)):
        solver = make()
        solver.set("timeout", max(1, int(timeout_ms * share)))
        solver.add(z3.parse_smt2_string(text))
        answer = str(solver.check())
        if answer != "unknown":
            return answer
    return answer


def holds_for(statement: str, invariants: Sequence[int], extra: str = "") -> bool:
    """Does the SMT-LIB2 *statement* hold at ``(r, l, rN, lN)`` = *invariants* (z3 decides)?

    >>> holds_for(STATEMENTS["b"], (3, 2, 2, 0)), holds_for(STATEMENTS["b"], (3, 2, 2, 1))
    (False, True)
    """
    import z3

    r, lin, rn, ln = (int(v) for v in invariants)
    text = (
        f"(define-fun r () Int {r}) (define-fun l () Int {lin})"
        f" (define-fun rN () Int {rn}) (define-fun lN () Int {ln}) {extra}"
        f" (assert {statement})"
    )
    solver = z3.Solver()
    try:
        solver.add(z3.parse_smt2_string(text))
    except z3.Z3Exception as exc:
        raise VerificationError(f"statement {statement!r} is not valid SMT-LIB2: {exc}") from exc
    return str(solver.check()) == "sat"
