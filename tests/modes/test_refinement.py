"""The ss-mode refinement: the same cells, in the same order, as the route before it
(``benchmarks/refinement_before.py``), which visited every cell for every row."""

from __future__ import annotations

import importlib.util
import sys

from hypothesis import given
from hypothesis import strategies as st

from ..support.paths import ROOT

_spec = importlib.util.spec_from_file_location("cliffs", ROOT / "benchmarks" / "cliffs.py")
cliffs = importlib.util.module_from_spec(_spec)
sys.modules.setdefault("cliffs", cliffs)
_spec.loader.exec_module(cliffs)

_point = st.tuples(st.integers(-3, 3), st.integers(-3, 3), st.integers(-1, 1))
_normal = st.tuples(st.integers(-1, 1), st.integers(-1, 1), st.integers(-1, 1)).filter(any)


@given(st.lists(st.tuples(_point, _normal), min_size=1, max_size=4), st.integers(1, 4))
def test_spatial_contacts_give_the_modes_of_the_route_before(contacts, planes):
    assert cliffs.modes_answer(contacts, planes, False) == cliffs.modes_answer(
        contacts, planes, True
    )


@given(
    st.lists(st.tuples(st.integers(-4, 4), st.integers(-4, 4)), min_size=1, max_size=7),
    st.integers(1, 4),
)
def test_coplanar_contacts_give_the_modes_of_the_route_before(points, planes):
    # one face with many rows (the cliff): every contact kept, planes · m tangent rows
    contacts = [((x, y, 0), (0, 0, 1)) for x, y in points]
    assert cliffs.modes_answer(contacts, planes, False) == cliffs.modes_answer(
        contacts, planes, True
    )


def test_the_benchmark_of_the_mode_cliff_runs_quickly():
    [row] = cliffs.modes_rows((5,), 2, 1)
    assert row["same_answer"] and row["modes"] > 100
