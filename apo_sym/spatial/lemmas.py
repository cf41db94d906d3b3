"""Machine-checked algebraic facts behind the contact lemmas, as SMT-LIB text.

Each fact is a universally quantified statement over the reals; its *negation* is
written as an SMT-LIB 2 script (``QF_NRA``: quantifier-free non-linear real
arithmetic) and must be ``unsat``.  The scripts are stored in the certificates and
re-checked by z3 both by ``apo-sym prove --spatial`` and by the standalone checker.
The facts are about single contacts and fixed vectors, never about the states: the
steps from them to the lemmas (rank–nullity, faces of cones) are written out in the
report, and the elimination of candidates is recomputed from the lemma inequalities.
"""

from __future__ import annotations

from apo_sym.errors import VerificationError

__all__ = ["FACTS", "check_fact"]

_DECL = "".join(
    f"(declare-const {v} Real)\n"
    for v in ("px", "py", "pz", "nx", "ny", "nz", "ux", "uy", "uz", "ax", "ay", "az", "lam")
)

_MOMENT = {  # the moment p × n of the row (n, p × n), as derived in apo_sym.spatial.screw
    "mx": "(- (* py nz) (* pz ny))",
    "my": "(- (* pz nx) (* px nz))",
    "mz": "(- (* px ny) (* py nx))",
}


def _script(assertions: list[str]) -> str:
    body = "".join(f"(assert {a})\n" for a in assertions)
    return f"(set-logic QF_NRA)\n{_DECL}{body}(check-sat)\n"


_NONZERO_U = "(not (and (= ux 0.0) (= uy 0.0) (= uz 0.0)))"

#: The facts: label → (statement in words, the lemma it serves, SMT-LIB of its negation).
FACTS: dict[str, tuple[str, str, str]] = {
    "moment orthogonal": (
        "For every contact (p, n), n . (p x n) = 0: a contact row is a line, with "
        "normal part n and moment part orthogonal to it.",
        "parallel lines",
        _script(
            [
                f"(not (= (+ (* nx {_MOMENT['mx']}) (* ny {_MOMENT['my']}) "
                f"(* nz {_MOMENT['mz']})) 0.0))"
            ]
        ),
    ),
    "parallel moment": (
        "If n = lam u with u != 0 and lam != 0, then u . (p x n) = 0: the moments of "
        "contacts whose normals are parallel to u are orthogonal to u.",
        "parallel lines",
        _script(
            [
                _NONZERO_U,
                "(not (= lam 0.0))",
                "(= nx (* lam ux))",
                "(= ny (* lam uy))",
                "(= nz (* lam uz))",
                f"(not (= (+ (* ux {_MOMENT['mx']}) (* uy {_MOMENT['my']}) "
                f"(* uz {_MOMENT['mz']})) 0.0))",
            ]
        ),
    ),
    "parallel vectors": (
        "If u != 0 and a x u = 0, then (u . u) a = (a . u) u: a vector parallel to u is "
        "a multiple of u, so the normal parts of such rows span at most one dimension.",
        "parallel lines",
        _script(
            [
                _NONZERO_U,
                "(= (- (* ay uz) (* az uy)) 0.0)",
                "(= (- (* az ux) (* ax uz)) 0.0)",
                "(= (- (* ax uy) (* ay ux)) 0.0)",
                "(not (and "
                "(= (* (+ (* ux ux) (* uy uy) (* uz uz)) ax) "
                "(* (+ (* ax ux) (* ay uy) (* az uz)) ux)) "
                "(= (* (+ (* ux ux) (* uy uy) (* uz uz)) ay) "
                "(* (+ (* ax ux) (* ay uy) (* az uz)) uy)) "
                "(= (* (+ (* ux ux) (* uy uy) (* uz uz)) az) "
                "(* (+ (* ax ux) (* ay uy) (* az uz)) uz))))",
            ]
        ),
    ),
    "moment plane": (
        "If u != 0, the vectors orthogonal to u span at most a plane: for m, a with "
        "m . u = a . u = 0, the cross product m x a is parallel to u.",
        "parallel lines",
        _script(
            [
                _NONZERO_U,
                "(= (+ (* px ux) (* py uy) (* pz uz)) 0.0)",
                "(= (+ (* ax ux) (* ay uy) (* az uz)) 0.0)",
                "(not (and "
                "(= (- (* (- (* pz ax) (* px az)) uz) (* (- (* px ay) (* py ax)) uy)) 0.0) "
                "(= (- (* (- (* px ay) (* py ax)) ux) (* (- (* py az) (* pz ay)) uz)) 0.0) "
                "(= (- (* (- (* py az) (* pz ay)) uy) (* (- (* pz ax) (* px az)) ux)) 0.0)))",
            ]
        ),
    ),
    "normal non-zero": (
        "A contact has n != 0, so its row has a non-zero normal part; a positive "
        "combination of normals lying in a pointed cone (c . n > 0 for all of them) "
        "is zero only if every coefficient is zero (shown here for two and three "
        "normals; the general case is the same sum of positive terms).",
        "closed contacts",
        _script(
            [
                "(> (+ (* ux nx) (* uy ny) (* uz nz)) 0.0)",
                "(> (+ (* ux ax) (* uy ay) (* uz az)) 0.0)",
                "(>= lam 0.0)",
                "(>= px 0.0)",
                "(> (+ lam px) 0.0)",
                "(= (+ (* lam nx) (* px ax)) 0.0)",
                "(= (+ (* lam ny) (* px ay)) 0.0)",
                "(= (+ (* lam nz) (* px az)) 0.0)",
            ]
        ),
    ),
}


def check_fact(script: str, timeout_ms: int = 60_000) -> str:
    """Run z3 on an SMT-LIB script and return its answer (``'unsat'`` proves the fact).

    >>> check_fact(FACTS["parallel moment"][2])
    'unsat'
    """
    try:
        import z3
    except ImportError as exc:  # pragma: no cover - z3 is in the proofs and test extras
        raise VerificationError(
            "checking the spatial lemmas needs z3 (z3-solver, a dependency of apo-sym)"
        ) from exc

    solver = z3.Solver()
    solver.set("timeout", timeout_ms)
    solver.from_string(script)
    return str(solver.check())
