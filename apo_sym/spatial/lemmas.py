"""Machine-checked algebraic facts behind the contact lemmas and Step 4, as SMT-LIB text.

Each fact is a universally quantified statement over the reals: hypotheses
``H_1 … H_k`` (SMT-LIB terms) imply a conclusion ``C``.  Its *negation* is written as
an SMT-LIB 2 script (``QF_NRA``: quantifier-free non-linear real arithmetic) that
asserts every ``H_i`` and ``not C``; z3 must answer ``unsat``.  The hypotheses alone
must be ``sat``, so that no fact holds only because its hypotheses contradict each
other.  The scripts are stored in the certificates and re-checked both by
``apo-sym prove --spatial`` and by the standalone ``proofs/spatial/check_spatial.py``,
which rebuilds every script from its own copy of the facts and refuses a certificate
whose facts are not exactly these.

The facts are about single contacts and fixed vectors, never about the states: the
steps from them to the lemmas (rank–nullity, faces of cones) are written out in the
report, and the elimination of candidates is recomputed from the lemma inequalities.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from apo_sym.errors import VerificationError

__all__ = ["FACTS", "SpatialFact", "check_fact"]

Vector = tuple[str, str, str]


def _vec(name: str) -> Vector:
    return (f"{name}x", f"{name}y", f"{name}z")


def _op(op: str, *terms: str) -> str:
    return terms[0] if len(terms) == 1 else f"({op} {' '.join(terms)})"


def _dot(a: Vector, b: Vector) -> str:
    return _op("+", *(f"(* {x} {y})" for x, y in zip(a, b, strict=True)))


def _cross(a: Vector, b: Vector) -> Vector:
    def minor(i: int, j: int) -> str:
        return f"(- (* {a[i]} {b[j]}) (* {a[j]} {b[i]}))"

    return (minor(1, 2), minor(2, 0), minor(0, 1))


def _scale(s: str, a: Vector) -> Vector:
    return (f"(* {s} {a[0]})", f"(* {s} {a[1]})", f"(* {s} {a[2]})")


def _add(*vectors: Vector) -> Vector:
    return (
        _op("+", *(v[0] for v in vectors)),
        _op("+", *(v[1] for v in vectors)),
        _op("+", *(v[2] for v in vectors)),
    )


def _equal(a: Vector, b: Vector) -> str:
    return _op("and", *(f"(= {x} {y})" for x, y in zip(a, b, strict=True)))


def _zero(a: Vector) -> str:
    return _equal(a, ("0.0", "0.0", "0.0"))


@dataclass(frozen=True)
class SpatialFact:
    """One algebraic fact: for all real *variables*, the *hypotheses* imply the *conclusion*.

    *serves* names the contact lemma (or the step of the proof) the fact is used in.

    >>> fact = FACTS["parallel moment"]
    >>> fact.serves, fact.hypotheses
    ('parallel lines', ('(and (= nx (* lam ux)) (= ny (* lam uy)) (= nz (* lam uz)))',))
    >>> check_fact(fact.script), check_fact(fact.hypotheses_script)
    ('unsat', 'sat')
    """

    label: str
    serves: str
    statement: str
    variables: tuple[str, ...]
    hypotheses: tuple[str, ...]
    conclusion: str

    def _text(self, assertions: Sequence[str], expected: str) -> str:
        head = (
            f"; apo_sym spatial fact {self.label!r} (serves {self.serves!r}); "
            f"expected answer: {expected}\n"
            f"; {self.statement}\n"
            "(set-logic QF_NRA)\n"
        )
        decls = "".join(f"(declare-const {v} Real)\n" for v in self.variables)
        body = "".join(f"(assert {a})\n" for a in assertions)
        return f"{head}{decls}{body}(check-sat)\n"

    @property
    def script(self) -> str:
        """The negation: every hypothesis and ``not`` the conclusion (``unsat`` proves it)."""
        return self._text([*self.hypotheses, f"(not {self.conclusion})"], "unsat")

    @property
    def hypotheses_script(self) -> str:
        """The hypotheses alone (``sat``: the fact is not vacuous)."""
        return self._text(self.hypotheses, "sat")

    def certificate(self) -> dict[str, object]:
        """The fact as ``spatial_lemmas.json`` lists it."""
        return {
            "label": self.label,
            "serves": self.serves,
            "statement": self.statement,
            "variables": list(self.variables),
            "hypotheses": list(self.hypotheses),
            "conclusion": self.conclusion,
            "smtlib": self.script,
            "expected": "unsat",
            "hypotheses_expected": "sat",
        }


def _variables(vectors: str, scalars: Sequence[str] = ()) -> tuple[str, ...]:
    return tuple(c for v in vectors.split() for c in _vec(v)) + tuple(scalars)


_P, _N, _M, _U, _A, _B, _C = (_vec(v) for v in "pnmuabc")
_N1, _N2, _N3 = (_vec(f"n{i}") for i in (1, 2, 3))

_FACT_LIST = (
    SpatialFact(
        "moment orthogonal",
        "contacts at infinity",
        "For every contact (p, n), n . (p x n) = 0: the moment part of a contact row "
        "(n, p x n) is orthogonal to its normal part.",
        _variables("p n"),
        (),
        f"(= {_dot(_N, _cross(_P, _N))} 0.0)",
    ),
    SpatialFact(
        "line rows",
        "contacts at infinity",
        "If n != 0, n . m = 0 and (n . n) p = n x m, then p x n = m: every row (n, m) "
        "with n != 0 and n . m = 0 is the row of a contact, at the point "
        "p = (n x m) / (n . n) with normal n.",
        _variables("n m p"),
        (
            f"(not {_zero(_N)})",
            f"(= {_dot(_N, _M)} 0.0)",
            _equal(_scale(_dot(_N, _N), _P), _cross(_N, _M)),
        ),
        _equal(_cross(_P, _N), _M),
    ),
    SpatialFact(
        "parallel moment",
        "parallel lines",
        "If n = lam u, then u . (p x n) = 0: the moment of a contact whose normal is "
        "parallel to u is orthogonal to u.",
        _variables("p n u", ["lam"]),
        (_equal(_N, _scale("lam", _U)),),
        f"(= {_dot(_U, _cross(_P, _N))} 0.0)",
    ),
    SpatialFact(
        "parallel vectors",
        "parallel lines",
        "If u != 0 and a x u = 0, then (u . u) a = (a . u) u: a vector parallel to u is "
        "the multiple ((a . u) / (u . u)) u, so such vectors span at most the line of u.",
        _variables("u a"),
        (f"(not {_zero(_U)})", _zero(_cross(_A, _U))),
        _equal(_scale(_dot(_U, _U), _A), _scale(_dot(_A, _U), _U)),
    ),
    SpatialFact(
        "moment plane",
        "parallel lines",
        "If u != 0 and a . u = b . u = c . u = 0, then a . (b x c) = 0: any three vectors "
        "orthogonal to u are linearly dependent, so the vectors orthogonal to u span at "
        "most a plane (a set of vectors contains a basis of its span, and three vectors "
        "spanning R^3 have a non-zero determinant a . (b x c)).",
        _variables("u a b c"),
        (
            f"(not {_zero(_U)})",
            f"(= {_dot(_A, _U)} 0.0)",
            f"(= {_dot(_B, _U)} 0.0)",
            f"(= {_dot(_C, _U)} 0.0)",
        ),
        f"(= {_dot(_A, _cross(_B, _C))} 0.0)",
    ),
    SpatialFact(
        "pointed normals",
        "closed contacts",
        "If c . n_j > 0 and mu_j >= 0 for j = 1, 2, 3, then mu_1 n_1 + mu_2 n_2 + "
        "mu_3 n_3 = 0 only if mu_1 = mu_2 = mu_3 = 0: normals on one side of a plane "
        "have no vanishing non-negative combination but the zero one.  This covers one "
        "and two normals (some mu_j = 0); more than three follow from the same sum, "
        "c . (sum_j mu_j n_j) = sum_j mu_j (c . n_j) > 0 once some mu_j > 0.",
        _variables("c n1 n2 n3", ["mu1", "mu2", "mu3"]),
        (
            *(f"(> {_dot(_C, n)} 0.0)" for n in (_N1, _N2, _N3)),
            *(f"(>= mu{i} 0.0)" for i in (1, 2, 3)),
            _zero(_add(_scale("mu1", _N1), _scale("mu2", _N2), _scale("mu3", _N3))),
        ),
        "(and (= mu1 0.0) (= mu2 0.0) (= mu3 0.0))",
    ),
)

#: The facts by label, in the order the certificate lists them.
FACTS: dict[str, SpatialFact] = {f.label: f for f in _FACT_LIST}


def check_fact(script: str, timeout_ms: int = 60_000) -> str:
    """Run z3 on an SMT-LIB script and return its answer (``'unsat'`` proves the fact).

    >>> check_fact(FACTS["moment plane"].script)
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
    try:
        solver.from_string(script)
    except z3.Z3Exception as exc:
        raise VerificationError(f"z3 cannot read the script: {exc}") from exc
    return str(solver.check())
