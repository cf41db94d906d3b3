"""Mode sets: compact storage, lazy modes and witnesses, counting, streaming, one cs mode."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from apo_sym.errors import InvalidInputError
from apo_sym.modes import (
    ModeChunk,
    contact_modes,
    count_modes,
    enumerate_modes,
    iter_modes,
    to_contact_modes,
)
from apo_sym.modes.reference import brute_force_modes

from ..support.modes import (
    BOX,
    cube_floor,
    cube_wall_x,
    exact_check,
    keys,
    small_rows,
    stacked_rows,
)


def test_a_product_is_kept_as_its_factors():
    rows, tangents = stacked_rows(2)
    ms = enumerate_modes(rows, tangents, feasible="ge")
    assert len(ms) == 196**2 and len(ms._product.blocks) == 2
    assert sum(len(b) for b in ms._product.blocks) == 2 * 196  # not 38416 objects
    assert "modes" not in ms.__dict__  # nothing materialised by len
    single = contact_modes(cube_floor(), planes=2)
    # product order: the second body varies fastest
    a, b = single[0], single[1]
    assert ms[1].key == (a.contacts + b.contacts, a.tangents + b.tangents)
    assert ms[-1].key == (single[-1].contacts * 2, single[-1].tangents * 2)
    assert ms[197].witness == ms.witness(197)
    exact_check(contact_modes(cube_floor(), planes=2))


def test_chunks_are_the_modes_as_arrays():
    ms = contact_modes(cube_floor() + cube_wall_x(), planes=2)
    chunks = list(ms.chunks(100))
    assert [len(c) for c in chunks] == [100, 100, 28]
    assert all(isinstance(c, ModeChunk) for c in chunks)
    signs = np.concatenate([c.signs for c in chunks])
    assert signs.dtype == np.int8 and signs.tolist() == to_contact_modes(ms).tolist()
    assert np.concatenate([c.dims for c in chunks]).tolist() == [m.dim for m in ms]
    with pytest.raises(InvalidInputError, match="size"):
        next(ms.chunks(0))


def test_indexing_and_find():
    ms = contact_modes(BOX, friction=True)
    assert ms[-1] == ms[len(ms) - 1] and ms[2:4] == (ms[2], ms[3])
    assert [ms.find(m.string) for m in ms] == list(ms)
    with pytest.raises(IndexError):
        ms[len(ms)]
    with pytest.raises(TypeError):
        ms["0"]
    with pytest.raises(InvalidInputError, match="no mode"):
        ms.find("0+-0")
    rows, tangents = stacked_rows(1)
    big = enumerate_modes(rows, tangents, feasible="ge", include_zero=False)
    picks = (0, 1000, len(big) - 1)
    assert [big.find(big[i].string) for i in picks] == [big[i] for i in picks]


@given(small_rows, st.booleans(), st.booleans())
def test_counting_and_streaming_agree_with_the_mode_set(case, zero, separating):
    d, rows, k = case
    tangents = [[(i + j) % 3 - 1 for j in range(d)] for i in range(len(rows) * k)]
    options = dict(feasible="ge", include_zero=zero, include_separating=separating)
    ms = enumerate_modes(rows, tangents or None, **options)
    assert count_modes(rows, tangents or None, **options) == len(ms)
    streamed = list(iter_modes(rows, tangents or None, **options))
    assert sorted(m.key for m in streamed) == sorted(m.key for m in ms)
    chunked = list(iter_modes(rows, tangents or None, chunks=True, **options))
    assert sum(len(c) for c in chunked) == len(ms)


def test_streaming_a_product_keeps_only_the_factors():
    rows, tangents = stacked_rows(1)
    it = iter_modes(rows, tangents, feasible="ge")
    first = [next(it) for _ in range(3)]
    assert all(m.key in keys(enumerate_modes(rows, tangents, feasible="ge")) for m in first)
    assert count_modes(rows, tangents, feasible="ge") == 46**2
    assert count_modes(rows, tangents, feasible="ge", include_zero=False) == 46**2 - 1


@pytest.mark.parametrize("cs", ["00", "0-", "-0", "--"])
def test_the_sliding_modes_of_one_cs_mode(cs):
    ms = contact_modes(BOX, friction=True)
    one = contact_modes(BOX, friction=True, cs=cs)
    assert keys(one) == {m.key for m in ms if m.contacts == cs}
    exact_check(one)


def test_the_sliding_modes_of_one_cs_mode_of_coupled_and_decoupled_bodies():
    scene = cube_floor() + cube_wall_x()
    full = contact_modes(scene, planes=2)
    for cs in {m.contacts for m in full}:
        one = contact_modes(scene, planes=2, cs=cs)
        assert keys(one) == {m.key for m in full if m.contacts == cs}
    rows, tangents = stacked_rows(1)
    everything = enumerate_modes(rows, tangents, feasible="ge")
    cs = "0-0-" + "0000"
    assert keys(enumerate_modes(rows, tangents, feasible="ge", cs=cs)) == {
        m.key for m in everything if m.contacts == cs
    }
    assert count_modes(rows, tangents, feasible="ge", cs=cs) == len(
        [m for m in everything if m.contacts == cs]
    )


def test_a_cs_string_that_is_no_mode_is_refused():
    # two contacts on one line with the same normal: one cannot separate alone... here it can;
    # a slot (both walls) cannot lift off both at once
    wedge = [((0, 0), (0, 1)), ((0, 1), (0, -1))]
    with pytest.raises(InvalidInputError, match="not a cs mode"):
        contact_modes(wedge, cs="--")
    for bad in ("0", "0+", 5, "000"):
        with pytest.raises(InvalidInputError, match="cs must be"):
            contact_modes(BOX, cs=bad)


def test_one_cs_mode_agrees_with_brute_force():
    rows = [(0, 1, 0), (0, 1, 1), (1, 1, 0)]
    tangents = [(1, 0, 0), (1, 0, 1), (0, 0, 1)]
    reference = brute_force_modes(rows, tangents, 1)
    for cs in {key[0] for key in reference}:
        got = enumerate_modes(rows, tangents, feasible="ge", cs=cs)
        assert keys(got) == {key for key in reference if key[0] == cs}
