"""Contact modes of contacts between bodies: the textbook and the anchors' scenes, invariances."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import apo_sym
from apo_sym.errors import InvalidInputError
from apo_sym.modes import (
    contact_modes,
    enumerate_modes,
)
from apo_sym.modes.reference import brute_force_modes

from ..support.geometry import move_contact, rational_rotation
from ..support.modes import (
    BOX,
    _rotate3,
    cube_floor,
    cube_wall_x,
    cube_wall_y,
    exact_check,
    keys,
    planar_contacts,
    stacked_rows,
)


def test_box_on_two_vertices_has_the_ten_textbook_modes():
    ms = contact_modes(BOX, friction=True)
    assert sorted(ms.letters()) == "ff fs ll ls rr rs sf sl sr ss".split()
    exact_check(ms)


def test_box_cs_modes_name_the_states_of_their_kept_contacts():
    ms = contact_modes(BOX)
    assert [(m.contacts, m.state, m.dim) for m in ms] == [
        ("00", "A1", 1),
        ("0-", "A", 2),
        ("-0", "A", 2),
        ("--", "S", 3),
    ]
    assert ms.find("00").witness == (1, 0, 0)  # the mode of sliding along the table


def test_top_level_name():
    assert apo_sym.contact_modes is contact_modes


def test_zero_and_separating_options():
    ms = contact_modes(BOX, friction=True, include_zero=False, include_separating=False)
    assert sorted(ms.letters()) == "fs ll ls rr rs sf sl sr".split()
    # a box in a corner can lift off the floor and the wall at once; a box in a slot cannot
    corner = [((0, 0), (0, 1)), ((0, 0), (1, 0)), ((0, 1), (1, 0)), ((1, 0), (0, 1))]
    assert "----" in {m.contacts for m in contact_modes(corner)}
    wedge = [((0, 0), (0, 1)), ((0, 1), (0, -1))]  # a slot: both walls
    assert "--" not in {m.contacts for m in contact_modes(wedge)}


@pytest.mark.parametrize(("planes", "count"), [(None, 10), (1, 46), (2, 196), (4, 708)])
def test_cube_on_a_table(planes, count):
    ms = contact_modes(cube_floor(), planes=planes)
    assert len(ms) == count
    exact_check(ms)


def test_cube_in_a_corner_and_table_with_wall_are_exact():
    for contacts in (cube_floor() + cube_wall_x(), cube_floor() + cube_wall_x() + cube_wall_y()):
        for planes in (None, 2):
            exact_check(contact_modes(contacts, planes=planes))


def test_two_stacked_cubes_are_the_product_of_one_cube_on_a_table():
    rows, tangents = stacked_rows(1)
    ms = enumerate_modes(rows, tangents, feasible="ge")
    single = contact_modes(cube_floor(), planes=1)
    assert len(ms) == len(single) ** 2 == 46**2
    assert keys(ms) == {
        (a.contacts + b.contacts, a.tangents + b.tangents) for a in single for b in single
    }
    exact_check(ms)


@pytest.mark.parametrize("seed", range(4))
def test_agrees_with_brute_force_on_planar_friction(seed):
    rng = np.random.default_rng(seed)
    contacts = []
    for _ in range(3):
        p = tuple(Fraction(int(v), 2) for v in rng.integers(-3, 4, size=2))
        n = tuple(int(v) for v in rng.integers(-1, 2, size=2))
        if n == (0, 0):
            n = (0, 1)
        contacts.append((p, n))
    ms = contact_modes(contacts, friction=True)
    assert keys(ms) == set(brute_force_modes(ms.rows, ms.tangent_rows, 1))


@given(
    planar_contacts,
    st.fractions(-3, 3, max_denominator=4),
    st.tuples(st.integers(-5, 5), st.integers(-5, 5)),
    st.lists(st.integers(1, 4), min_size=4, max_size=4),
)
def test_invariant_under_rigid_motions_and_row_scaling(contacts, t, shift, scales):
    base = contact_modes(contacts, friction=True)
    moved = [move_contact(c, rational_rotation(t), shift) for c in contacts]
    assert keys(contact_modes(moved, friction=True)) == keys(base)
    rows = [[s * v for v in r] for r, s in zip(base.rows, scales, strict=False)]
    tangents = [[s * v for v in r] for r, s in zip(base.tangent_rows, scales[::-1], strict=False)]
    assert keys(enumerate_modes(rows, tangents, feasible="ge")) == keys(base)


@given(planar_contacts, st.booleans())
def test_planar_modes_equal_the_modes_of_the_planar_embedding(contacts, friction):
    planar = contact_modes(contacts, friction=friction)
    spatial = contact_modes(
        [((px, py, 0), (nx, ny, 0)) for (px, py), (nx, ny) in contacts],
        friction=friction,
        planes=1 if friction else None,
    )
    assert keys(planar) == keys(spatial)
    dims = {m.key: m.dim for m in planar}
    assert all(m.dim == dims[m.key] + 3 for m in spatial)  # vz, ωx, ωy are free


def test_bad_contacts():
    with pytest.raises(InvalidInputError, match="planes"):
        contact_modes(cube_floor(), planes=0)
    with pytest.raises(InvalidInputError, match="spatial"):
        contact_modes(BOX, planes=2)
    with pytest.raises(InvalidInputError, match="mix"):
        contact_modes([((0, 0, 0), (0, 0, 1)), *BOX])
    with pytest.raises(InvalidInputError, match="non-zero"):
        contact_modes([((0, 0, 0), (0, 0, 0))])
    with pytest.raises(InvalidInputError, match="feasible"):
        enumerate_modes([[1, 0]], feasible="lt")


@given(
    st.tuples(st.integers(-3, 3), st.integers(-3, 3), st.integers(-3, 3), st.integers(-3, 3)),
    st.tuples(st.integers(-4, 4), st.integers(-4, 4), st.integers(-4, 4)),
)
def test_spatial_modes_invariant_under_rigid_motions(q, shift):
    scene = cube_floor() + cube_wall_x()
    if not any(q):
        q = (1, 0, 0, 0)
    moved = [
        (tuple(a + b for a, b in zip(_rotate3(q, p), shift, strict=True)), _rotate3(q, n))
        for p, n in scene
    ]
    assert keys(contact_modes(moved)) == keys(contact_modes(scene))
    # tangent directions are fixed to the axes, so with friction: translations only
    shifted = [(tuple(a + b for a, b in zip(p, shift, strict=True)), n) for p, n in scene]
    assert keys(contact_modes(shifted, planes=2)) == keys(contact_modes(scene, planes=2))


def test_large_float_coordinates_give_the_exact_modes():
    floats = [((3e10, 0.0), (1.0, 0.0)), ((2e10, 1e10), (-1.0, 1.0))]
    ints = [((3 * 10**10, 0), (1, 0)), ((2 * 10**10, 10**10), (-1, 1))]
    assert keys(contact_modes(floats, friction=True)) == keys(contact_modes(ints, friction=True))
    assert len(contact_modes(ints, friction=True)) == 8


@given(
    planar_contacts, st.integers(-40, 40), st.lists(st.integers(-20, 20), min_size=4, max_size=4)
)
def test_float_contacts_with_exact_values_give_the_exact_modes(contacts, e, normal_scales):
    """The scene scaled by 2^e, each normal by its own power of two, as floats (exact)."""
    scene = Fraction(2) ** e
    exact = [
        ((px * scene, py * scene), (nx * Fraction(2) ** s, ny * Fraction(2) ** s))
        for ((px, py), (nx, ny)), s in zip(contacts, normal_scales, strict=False)
    ]
    floats = [(tuple(map(float, p)), tuple(map(float, n))) for p, n in exact]
    ms = contact_modes(floats, friction=True)
    assert keys(ms) == keys(contact_modes(contacts, friction=True))
    assert not ms.snapped


def test_endless_and_odd_contact_input_is_refused():
    import itertools

    from apo_sym.errors import InvalidContactError

    for bad, match in [
        ([(itertools.count(), (0, 1))], "2 or 3 coordinates, got more than 3"),
        ([((0, 0), itertools.count())], "got more than 3"),
        (itertools.repeat(((0, 0), (0, 1))), "CONTACT_ITERATOR_LIMIT"),
        (itertools.repeat(((0, 0, 0), (0, 0, 1))), "CONTACT_ITERATOR_LIMIT"),
        ({((0, 0), (0, 1))}, "in order"),
        (iter([]), "at least one"),
        ([((0, 0, 0), (0, 0, 1)), ((0, 0), (0, 1))], "mix planar"),
        ([((0, 0), (0, 1)), ((0, 0, 0), (0, 0, 1))], "2 coordinates"),
    ]:
        with pytest.raises(InvalidContactError, match=match):
            contact_modes(bad)
    generated = ((p, (0, 1)) for p in [(0, 0), (1, 0)])
    assert keys(contact_modes(generated)) == keys(contact_modes(BOX))
    lazy = [(iter(p), iter(n)) for p, n in cube_floor()]  # items read once
    assert len(contact_modes(lazy)) == 10


def test_row_builders_read_boundedly_and_refuse_junk():
    import itertools

    from apo_sym.errors import InvalidContactError, InvalidInputError
    from apo_sym.modes import planar_rows, spatial_rows

    with pytest.raises(InvalidContactError, match="more than 3"):
        spatial_rows(itertools.count(), (0, 0, 1))  # was endless
    with pytest.raises(InvalidContactError, match="more than 2"):
        planar_rows(itertools.count(), (0, 1))  # was a ValueError
    with pytest.raises(InvalidInputError, match="point must be a number"):
        planar_rows((0.5, "x"), (0, 1))
    with pytest.raises(InvalidInputError, match="tangent directions"):
        spatial_rows((0, 0, 0), (0, 0, 1), directions=itertools.repeat((1, 0, 0)))
    row, _ = spatial_rows((0, 0, 0.5), (0, 0, 1))  # a float is its exact binary value
    assert row == (0, 0, 1, 0, 0, 0)
