"""The spatial lemmas: facts are unsat, a weakened fact is sat."""

from __future__ import annotations

import pytest

from apo_sym.spatial.lemmas import FACTS, check_fact


@pytest.mark.parametrize("label", sorted(FACTS))
def test_facts_are_unsat(label):
    assert check_fact(FACTS[label][2]) == "unsat"


def test_a_weakened_fact_is_sat():
    script = FACTS["parallel moment"][2].replace("(assert (not (= lam 0.0)))\n", "")
    script = script.replace("(assert (= nx (* lam ux)))\n", "")
    assert check_fact(script) == "sat"
