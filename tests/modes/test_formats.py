"""The anchors' mode formats: round trips."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from apo_sym.errors import InvalidInputError
from apo_sym.modes import (
    MODE_FORMATS,
    contact_modes,
    from_contact_modes,
    from_matlab,
    from_modus,
    read_modes,
    to_contact_modes,
    to_matlab,
    to_modus,
)

from ..support.modes import (
    BOX,
    cube_floor,
)


def test_formats_round_trip():
    ms = contact_modes(BOX, friction=True)
    assert from_modus(to_modus(ms), 2, 1) == [m.key for m in ms]
    assert from_contact_modes(to_contact_modes(ms), 2, 1) == [m.key for m in ms]
    assert from_matlab(to_matlab(ms)) == [m.key for m in ms]
    cs = contact_modes(BOX)
    assert from_contact_modes(to_contact_modes(cs), 2) == [m.key for m in cs]
    assert from_modus(to_modus(cs), 2) == [m.key for m in cs]
    spatial = contact_modes(cube_floor(), planes=2)
    assert from_contact_modes(to_contact_modes(spatial), 4, 2) == [m.key for m in spatial]
    with pytest.raises(InvalidInputError):
        to_matlab(spatial)
    with pytest.raises(InvalidInputError):
        from_modus(["0+"], 2, 1)


def test_the_parsers_refuse_junk_with_one_error():
    nan = float("nan")
    for call in [
        lambda: from_contact_modes([[nan, 0, 0, 0]], 2, 1),
        lambda: from_contact_modes([[float("inf"), 0, 0, 0]], 2, 1),
        lambda: from_contact_modes([[True, 0, 0, 0]], 2, 1),
        lambda: from_contact_modes([["c", ["s"]]], 2),
        lambda: from_contact_modes(5, 2),
        lambda: from_contact_modes([5], 2, 1),
        lambda: from_contact_modes([[0, 0]], 0),
        lambda: from_modus([5], 2),
        lambda: from_modus("00", 2),
        lambda: from_modus([b"00"], 2),
        lambda: from_modus(["00"], 2.0),
        lambda: from_modus(["00"], 2, -1),
        lambda: from_matlab([[[1]]]),
        lambda: from_matlab([[1.5]]),
        lambda: from_matlab([[nan]]),
        lambda: from_matlab([None]),
        lambda: from_matlab(None),
        lambda: read_modes([5], "modus", 2),
        lambda: read_modes([None], "apo", 2),
    ]:
        with pytest.raises(InvalidInputError):
            call()
    import numpy as np

    assert from_matlab(np.array([[0, 2]])) == from_matlab([[0.0, 2.0]]) == [("-0", ((), (1,)))]


junk_entries = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-5, 5),
    st.integers(),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=6),
    st.binary(max_size=3),
    st.sampled_from(["c", "s", "0", "-", "+"]),
)
junk_rows = st.one_of(
    junk_entries,
    st.lists(junk_entries, max_size=8),
    st.lists(st.lists(junk_entries, max_size=3), max_size=3),
)


@given(
    st.one_of(junk_entries, st.lists(junk_rows, max_size=4)),
    st.one_of(st.integers(-1, 4), junk_entries),
    st.one_of(st.integers(-1, 3), junk_entries),
)
def test_fuzzed_parsers_return_mode_keys_or_raise_invalid_input(data, n, k):
    for name, call in [
        ("modus", lambda: from_modus(data, n, k)),
        ("contact_modes", lambda: from_contact_modes(data, n, k)),
        ("matlab", lambda: from_matlab(data)),
        *[(f, lambda f=f: read_modes(data, f, n, k)) for f in MODE_FORMATS],
    ]:
        try:
            out = call()
        except InvalidInputError:
            continue
        assert isinstance(out, list), name
        for cs, tangents in out:
            assert set(cs) <= {"0", "-"} and len(tangents) == len(cs), name


@pytest.mark.parametrize(
    "read",
    [
        lambda it: from_modus(it, 2),
        lambda it: from_contact_modes(it, 2),
        lambda it: from_matlab(it),
        lambda it: read_modes(it, "modus", 2),
    ],
)
def test_endless_iterators_of_modes_are_refused(read):
    import itertools

    from apo_sym.modes import MODE_ITERATOR_LIMIT

    with pytest.raises(InvalidInputError, match="MODE_ITERATOR_LIMIT"):
        read(itertools.repeat("0-"))  # the bound comes before any check of the items
    assert MODE_ITERATOR_LIMIT >= 10**5
