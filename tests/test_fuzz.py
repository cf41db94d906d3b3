"""Bounded fuzzing of every entry point (strategies and properties in ``tests/fuzzing.py``).

Each target must answer or raise one ApoSymError; the command line must exit 0
with an empty stderr or 2 with one error line.  ``benchmarks/fuzz.py`` runs the
same targets for longer and lists every failure.
"""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings

from .support.fuzzing import TARGETS

#: Examples per target in the suite (the hypothesis profile may lower it).
EXAMPLES = {"apo-sym plan": 25, "apo-sym classify": 40, "execute": 40}


@pytest.mark.parametrize("target", sorted(TARGETS))
def test_fuzz(target):
    strategy, check = TARGETS[target]
    limit = min(EXAMPLES.get(target, 60), settings().max_examples)
    run = settings(
        max_examples=limit,
        deadline=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
    )(given(strategy)(check))
    run()
