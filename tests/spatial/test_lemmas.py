"""The spatial facts: proved (unsat), not vacuous (hypotheses sat), and false when weakened."""

from __future__ import annotations

import dataclasses

import pytest

from apo_sym.errors import VerificationError
from apo_sym.spatial.lemmas import FACTS, check_fact
from apo_sym.spatial.states import CONTACT_LEMMAS


@pytest.mark.parametrize("label", list(FACTS))
def test_facts_are_unsat_and_their_hypotheses_sat(label):
    fact = FACTS[label]
    assert check_fact(fact.script) == "unsat"
    assert check_fact(fact.hypotheses_script) == "sat"


def test_the_facts_serve_the_contact_lemmas_and_step_4():
    assert {f.serves for f in FACTS.values()} == set(CONTACT_LEMMAS) - {"no normal"} | {
        "contacts at infinity"
    }
    assert all(f.label == label for label, f in FACTS.items())


def _without(label: str, index: int):
    fact = FACTS[label]
    return dataclasses.replace(
        fact, hypotheses=fact.hypotheses[:index] + fact.hypotheses[index + 1 :]
    )


# Each hypothesis below is needed: without it the fact is false (z3 finds a counterexample).
NEEDED = [
    ("line rows", 0),  # n = 0: then p x n = 0 != m
    ("line rows", 1),  # n . m != 0: (n, m) is no line
    ("parallel moment", 0),  # n not parallel to u
    ("parallel vectors", 1),  # a not parallel to u
    ("moment plane", 0),  # u = 0: every vector is orthogonal to it
    ("moment plane", 3),  # c not orthogonal to u
    ("pointed normals", 0),  # n_1 may be -n_2
    ("pointed normals", 3),  # mu_1 < 0
]


@pytest.mark.parametrize(("label", "index"), NEEDED)
def test_a_fact_without_a_needed_hypothesis_is_sat(label, index):
    assert check_fact(_without(label, index).script) == "sat"


def test_a_weakened_inequality_is_sat():
    """c . n_1 >= 0 instead of > 0 lets c = 0, and then n_1 = -n_2 cancel."""
    fact = FACTS["pointed normals"]
    weak = (fact.hypotheses[0].replace("(> ", "(>= ", 1), *fact.hypotheses[1:])
    assert check_fact(dataclasses.replace(fact, hypotheses=weak).script) == "sat"


def test_the_three_normals_cover_two():
    """Setting mu_3 = 0 leaves the statement for two normals, still unsat."""
    fact = FACTS["pointed normals"]
    two = dataclasses.replace(fact, hypotheses=(*fact.hypotheses, "(= mu3 0.0)"))
    assert check_fact(two.script) == "unsat"
    assert check_fact(two.hypotheses_script) == "sat"


def test_contradictory_hypotheses_are_caught_by_the_sat_check():
    fact = FACTS["parallel moment"]
    vacuous = dataclasses.replace(fact, hypotheses=(*fact.hypotheses, "(= 0.0 1.0)"))
    assert check_fact(vacuous.script) == "unsat"  # proves nothing ...
    assert check_fact(vacuous.hypotheses_script) == "unsat"  # ... and is seen to


def test_a_script_z3_cannot_read_is_refused():
    with pytest.raises(VerificationError, match="cannot read"):
        check_fact("(assert (= x 1.0))\n(check-sat)\n")
