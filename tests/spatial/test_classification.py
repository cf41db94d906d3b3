"""Spatial classification: constructive cases, invariances, exact agreement, errors."""

from __future__ import annotations

import importlib.util
import itertools
import sys
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from apo_sym import State
from apo_sym.errors import InvalidContactError
from apo_sym.spatial import (
    SpatialContact,
    classify,
    classify_by_double_description,
    contact_lemmas_violated,
    exact_rank,
    general_lemmas_violated,
    lineality_support,
    planar_to_spatial,
    translation_type_to_spatial,
)

from ..support.paths import ROOT
from ..support.spatial_cases import WITNESSES
from ..support.spatial_strategies import (
    TYPES,
    concurrent_contacts,
    embedded_planar,
    move,
    rigid_motions3,
    table_supports,
)
from ..support.strategies import configurations, positive


@given(st.sampled_from(TYPES).flatmap(lambda t: st.tuples(st.just(t), concurrent_contacts(t))))
def test_concurrent_contacts_have_the_translation_state(case):
    t, contacts = case
    c = classify(contacts)
    assert c.state == translation_type_to_spatial(tuple(range(t[0], t[1] + 1)))
    assert c.t_face_dims == tuple(range(t[0], t[1] + 1))
    assert c.maintained == c.maintained_by_translations  # rows (n, q × n) ≅ normals


@given(
    st.sampled_from(list(State)).flatmap(lambda s: st.tuples(st.just(s), embedded_planar(s))),
    rigid_motions3(),
)
def test_embedded_planar_configurations(case, motion):
    state, contacts = case
    assert classify(move(contacts, motion)).state == planar_to_spatial(state.value)


@given(st.sampled_from(list(State)).flatmap(configurations))
def test_the_spatial_result_speaks_the_planar_vocabulary(planar):
    from apo_sym import classify as classify_planar

    flat = classify_planar(planar)
    space = classify([((p[0], p[1], 0), (n[0], n[1], 0)) for p, n in planar])
    assert space.state == planar_to_spatial(flat.state)
    assert space.name == space.state.name == str(space)
    assert space.name == flat.name or flat.name == "F"
    assert space.rank == flat.rank  # the rows (a, b, 0, 0, 0, c) of the rows (a, b, c)
    assert space.maintained == flat.maintained
    assert space.maintained_by_translations == flat.maintained_by_translations
    assert space.astar_face_dims == space.astar.face_dims == space.state.astar_face_dims
    assert space.t_face_dims == space.translations.face_dims == space.state.t_face_dims
    assert space.lineality == space.signature.lineality and space.exact == flat.exact


@given(st.sampled_from([1, 2, 3]).flatmap(lambda k: st.tuples(st.just(k), table_supports(k))))
def test_resting_on_a_table(case):
    k, contacts = case
    assert classify(contacts).name == {1: "A", 2: "A1", 3: "A2"}[k]


def test_seven_contacts_can_fix_a_cube():
    # The cube [0, 2]³ held by seven contacts: three on the bottom, two on a side,
    # one on the front, and one pushing on the top-opposite corner region.
    contacts = [
        ((0, 0, 0), (0, 0, 1)),
        ((2, 0, 0), (0, 0, 1)),
        ((0, 2, 0), (0, 0, 1)),
        ((0, 0, 1), (1, 0, 0)),
        ((0, 2, 1), (1, 0, 0)),
        ((1, 0, 1), (0, 1, 0)),
        ((2, 2, 2), (-1, -1, -1)),
    ]
    c = classify(contacts)
    assert c.name == classify_by_double_description(contacts).name
    assert c.signature.rank == c.rank == 6


@given(st.sampled_from(sorted(WITNESSES)), rigid_motions3(), st.data())
def test_rigid_motion_scaling_permutation_invariance(name, motion, data):
    contacts = WITNESSES[name]
    scales = [data.draw(positive) for _ in contacts]
    perm = data.draw(st.permutations(range(len(contacts))))
    moved = move(contacts, motion, scales)
    moved = [moved[i] for i in perm]
    base, got = classify(contacts), classify(moved)
    assert got.name == name == base.name
    assert got.maintained == tuple(sorted(perm.index(i) for i in base.maintained))
    assert got.maintained_by_translations == tuple(
        sorted(perm.index(i) for i in base.maintained_by_translations)
    )


@given(st.sampled_from(sorted(WITNESSES)), st.data())
def test_a_repeated_contact_slid_along_its_line_changes_nothing(name, data):
    contacts = list(WITNESSES[name])
    if not contacts:
        return
    i = data.draw(st.integers(0, len(contacts) - 1))
    (p, n), t = contacts[i], data.draw(st.fractions(-3, 3, max_denominator=6))
    contacts.append((tuple(a + t * b for a, b in zip(p, n, strict=True)), n))
    base, got = classify(WITNESSES[name]), classify(contacts)
    assert got.state == base.state
    extra = (len(contacts) - 1,) if i in base.maintained else ()
    assert got.maintained == base.maintained + extra


@pytest.mark.parametrize("name", sorted(WITNESSES))
def test_lp_decision_agrees_with_double_description(name):
    a, b = classify(WITNESSES[name]), classify_by_double_description(WITNESSES[name])
    assert (a.signature, a.maintained, a.maintained_by_translations) == (
        b.signature,
        b.maintained,
        b.maintained_by_translations,
    )


@given(
    st.lists(
        st.tuples(st.tuples(*[st.integers(-2, 2)] * 3), st.tuples(*[st.integers(-1, 1)] * 3)),
        max_size=8,
    )
)
def test_random_integer_configurations_agree(raw):
    contacts = [(p, n) for p, n in raw if any(n)]
    a, b = classify(contacts), classify_by_double_description(contacts)
    assert (a.signature, a.maintained, a.maintained_by_translations) == (
        b.signature,
        b.maintained,
        b.maintained_by_translations,
    )
    assert not contact_lemmas_violated(a.signature) and not general_lemmas_violated(a.signature)


@given(st.sampled_from(sorted(WITNESSES)), st.integers(0, 6))
def test_float_input_agrees_with_exact(name, shift):
    exact = [(tuple(Fraction(x, 2**shift) for x in p), n) for p, n in WITNESSES[name]]
    floats = [(tuple(float(x) for x in p), tuple(float(x) for x in n)) for p, n in exact]
    a, b = classify(exact), classify(floats)
    assert a.state == b.state and a.maintained == b.maintained and a.exact
    assert b.exact is (not floats)  # no contact: nothing inexact to decide


def test_floats_are_decided_on_their_binary_values():
    contacts = [((0.1, 0.2, 0.0), (0.0, 0.0, 1.0)), ((0.3, 0.7, 0.0), (0.0, 0.0, 1.0))]
    exact = [(tuple(Fraction(x) for x in p), tuple(Fraction(x) for x in n)) for p, n in contacts]
    assert classify(contacts).signature == classify(exact).signature


def test_bad_input():
    with pytest.raises(InvalidContactError):
        classify([((0, 0, 0), (0, 0, 0))])
    with pytest.raises(InvalidContactError):
        classify([((0, 0), (0, 1))])
    with pytest.raises(InvalidContactError):
        classify("abc")
    with pytest.raises(InvalidContactError):
        SpatialContact((0, 0, float("nan")), (0, 0, 1))
    assert classify([]).name == "S"


# --- huge coordinates: what reaches cddlib is normalised, and never crashes it ---------------

_HUGE_SCRIPT = r"""
import json, random, sys
from apo_sym.spatial import classify, classify_by_double_description

S = 10**30
reported = [((-2*S, 0, 2*S), (2, -1, 1)), ((S, -S, -2*S), (0, 0, 1)), ((-S, 2*S, S), (0, 0, -1)),
            ((2*S, 0, 0), (0, 0, -1)), ((2*S, -2*S, 0), (-2, 1, -1))]
rng = random.Random(int(sys.argv[1]))
cases = [reported]
for _ in range(int(sys.argv[2])):
    m = rng.randint(1, 7)
    scale = 10 ** rng.choice([20, 22, 30, 60, 200])
    cases.append([
        (tuple(rng.randint(-2, 2) * scale for _ in range(3)),
         tuple(rng.randint(-2, 2) or 1 for _ in range(3)))
        for _ in range(m)
    ])
out = []
for contacts in cases:
    big = classify(contacts)
    # the same configuration scaled down by the common factor of the points (exact)
    import math
    g = math.gcd(*(x for p, _ in contacts for x in p)) or 1
    down = classify([(tuple(x // g for x in p), n) for p, n in contacts])
    dd = classify_by_double_description(contacts)
    out.append([big.name, down.name, dd.name, list(big.maintained), list(down.maintained),
                list(dd.maintained), list(big.maintained_by_translations),
                list(dd.maintained_by_translations)])
print(json.dumps(out))
"""


@pytest.mark.parametrize("seed", [0, 1])
def test_huge_coordinates_never_crash_and_agree(seed):
    """In a subprocess, so a crash inside cddlib fails this test instead of killing pytest."""
    import json
    import subprocess
    import sys

    from ..support.paths import ROOT

    run = subprocess.run(
        [sys.executable, "-c", _HUGE_SCRIPT, str(seed), "25"],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=300,
    )
    assert run.returncode == 0, f"exit {run.returncode}: {run.stderr[-500:]}"
    results = json.loads(run.stdout)
    assert results[0][0] == "E9"  # the reported case (its scaled-down twin is E9 too)
    for big, down, dd, keep, keep_down, keep_dd, keep_t, keep_t_dd in results:
        assert big == down == dd
        assert keep == keep_down == keep_dd
        assert keep_t == keep_t_dd


def test_rows_are_normalised_before_cddlib():
    from apo_sym.spatial import normalised_rows

    S = 5**40  # odd: the first row stays primitive
    rows = [(0, 0, 2, 3 * S, 0, 0), (Fraction(1, 2), 0, 0, 0, S, -S)]
    assert normalised_rows(rows) == [(0, 0, 2, 3, 0, 0), (1, 0, 0, 0, 2, -2)]
    assert normalised_rows([(0, 0, 0, 0, 0, 0)]) == [(0, 0, 0, 0, 0, 0)]


def test_entries_beyond_the_lp_bound_are_refused():
    from apo_sym.errors import InvalidInputError
    from apo_sym.spatial import LP_ENTRY_BITS

    huge = 2 ** (LP_ENTRY_BITS + 8)
    with pytest.raises(InvalidInputError, match="LP_ENTRY_BITS"):
        classify([((huge, 0, 0), (0, 0, 1)), ((1, 0, 0), (0, 1, 0))])


def test_a_huge_exact_coordinate_next_to_a_float_is_one_clear_error():
    with pytest.raises(InvalidContactError, match="too large for a float"):
        classify([((10**400, 0.5, 0), (0, 0, 1))])
    # all exact: decided exactly, however large
    assert classify([((10**400, 1, 0), (0, 0, 1))]).name == "A"


@pytest.mark.parametrize(
    "contacts",
    [
        [(itertools.count(), (0, 0, 1))],
        [((0, 0, 0), itertools.count())],
        [iter([(0, 0, 0), (0, 0, 1), (1, 1, 1)])],
        itertools.repeat(((0, 0, 0), (0, 0, 1))),
    ],
    ids=["endless-point", "endless-normal", "three-parts", "endless-contacts"],
)
def test_endless_input_is_refused_not_read_forever(contacts):
    with pytest.raises(InvalidContactError):
        classify(contacts)


# --- the lineality LPs: as few as the rank allows, the same answer as the route before ----

_CLIFFS = ROOT / "benchmarks" / "cliffs.py"
_spec = importlib.util.spec_from_file_location("cliffs", _CLIFFS)
cliffs = importlib.util.module_from_spec(_spec)
sys.modules["cliffs"] = cliffs
_spec.loader.exec_module(cliffs)

_small_vectors = st.lists(
    st.tuples(*[st.integers(-2, 2)] * 4).map(lambda v: tuple(Fraction(x) for x in v)), max_size=12
)


@given(_small_vectors, st.lists(st.tuples(st.integers(0, 11), st.integers(1, 3)), max_size=6))
def test_lineality_support_and_rank_agree_with_the_route_before(vectors, copies):
    # positive multiples of rows already there: the merged constraints of the new route
    vectors = vectors + [tuple(k * x for x in vectors[i]) for i, k in copies if i < len(vectors)]
    assert lineality_support(vectors) == cliffs.old_lineality_support(vectors)
    assert exact_rank(vectors) == cliffs.old_exact_rank(vectors)


@given(
    st.lists(
        st.tuples(st.tuples(*[st.integers(-2, 2)] * 3), st.tuples(*[st.integers(-1, 1)] * 3)),
        min_size=1,
        max_size=10,
    ),
    st.integers(-3, 3),
)
def test_exact_batch_decision_agrees_with_the_route_before(raw, shift):
    raw = [(p, n) for p, n in raw if any(n)] or [((0, 0, 0), (0, 0, 1))]
    raw = raw + raw[: len(raw) // 2]  # repeated contacts: one constraint each
    p = np.array([q for q, _ in raw], dtype=float) * 2.0**shift
    n = np.array([v for _, v in raw], dtype=float) * 2.0 ** (-shift)
    assert cliffs.new_spatial_decision(p, n) == cliffs.old_spatial_decision(p, n)


def test_the_lineality_lps_are_bounded_by_the_rank_not_the_rows(monkeypatch):
    from apo_sym.spatial import classification

    calls = []
    lp = classification._lineality_lp
    monkeypatch.setattr(
        classification, "_lineality_lp", lambda *a: calls.append(len(a[0])) or lp(*a)
    )
    rng = np.random.default_rng(5)
    rows = [tuple(int(x) for x in r) for r in rng.integers(-9, 10, size=(300, 6))]
    assert lineality_support(rows) == frozenset(range(300))  # random rows: all closed
    assert len(calls) <= 7  # the route before: one LP per few rows, about 50 here


def test_the_benchmark_of_the_cliffs_runs_quickly():
    rows = cliffs.spatial_rows((6,), 1)
    assert rows and all(r["same_answer"] for r in rows)
