"""Force balance of modes with friction: against an independent planar Coulomb LP."""

from __future__ import annotations

from fractions import Fraction

import cdd
import cdd.gmp
import pytest
from hypothesis import given
from hypothesis import strategies as st

from apo_sym.errors import InvalidInputError
from apo_sym.modes import balanced_modes, contact_modes, force_balance

from ..support.modes import BOX, cube_floor, planar_contacts

F = Fraction


def coulomb_balanced(ms, mode, wrench, mu):
    """Planar Coulomb written out independently: f_i = λ n_i + β t_i per kept contact."""
    kept = [i for i, c in enumerate(mode.contacts) if c == "0"]
    if not kept:
        return not any(wrench)
    # variables (λ_i, β_i) per kept contact: rows are b + a·x >= 0
    size = 2 * len(kept)
    rows, lin = [], []
    for a, i in enumerate(kept):
        lam, beta = 2 * a, 2 * a + 1
        rows.append([0] + [int(j == lam) for j in range(size)])  # λ >= 0
        s = mode.tangents[i][0]
        if s == 0:  # |β| <= μ λ
            rows.append([0] + [mu * (j == lam) - (j == beta) for j in range(size)])
            rows.append([0] + [mu * (j == lam) + (j == beta) for j in range(size)])
        else:  # β = −s μ λ
            lin.append(len(rows))
            rows.append([0] + [s * mu * (j == lam) + (j == beta) for j in range(size)])
    for axis in range(3):  # Σ λ r_i + β t_i + w = 0
        lin.append(len(rows))
        row = [wrench[axis]]
        for i in kept:
            row += [ms.rows[i][axis], ms.tangent_rows[i][axis]]
        rows.append(row)
    mat = cdd.gmp.matrix_from_array(
        rows,
        lin_set=lin,
        rep_type=cdd.RepType.INEQUALITY,
        obj_type=cdd.LPObjType.MAX,
        obj_func=[0] * (size + 1),
    )
    lp = cdd.gmp.linprog_from_matrix(mat)
    cdd.gmp.linprog_solve(lp)
    return lp.status == cdd.LPStatusType.OPTIMAL


@given(
    planar_contacts,
    st.tuples(*[st.fractions(-2, 2, max_denominator=3)] * 3),
    st.sampled_from([F(0), F(1, 3), F(1, 2), F(1), F(2)]),
)
def test_planar_balance_is_coulomb(contacts, wrench, mu):
    ms = contact_modes(contacts, friction=True)
    got = {b.mode.key for b in balanced_modes(ms, wrench, mu)}
    assert got == {m.key for m in ms if coulomb_balanced(ms, m, wrench, mu)}


def test_balanced_forces_cancel_the_wrench_and_respect_friction():
    ms = contact_modes(BOX, friction=True)
    wrench = (F(1, 2), -1, F(-3, 4))
    [stick, slide] = balanced_modes(ms, wrench, F(1, 2))
    for b in (stick, slide):
        total = [sum(f[a] for f in b.forces) + wrench[a] for a in range(3)]
        assert total == [0, 0, 0]
        for fx, fy, _ in b.forces:
            assert fy >= 0 and abs(fx) <= fy / 2
    assert all(f[0] == -f[1] / 2 for f in slide.forces)  # sliding: full friction, backwards


def test_a_cube_pushed_on_a_table_slides_at_the_friction_limit():
    ms = contact_modes(cube_floor(), planes=2)
    # weight 1 at the centre (1/2, 1/2, 1/2), pushed along +x by 1/2 at the centre
    f = (F(1, 2), 0, -1)
    c = (F(1, 2), F(1, 2), F(1, 2))
    tau = (c[1] * f[2] - c[2] * f[1], c[2] * f[0] - c[0] * f[2], c[0] * f[1] - c[1] * f[0])
    wrench = (*f, *tau)
    sliding_x = [m for m in ms if m.contacts == "0000" and all(t == (-1, 0) for t in m.tangents)]
    assert len(sliding_x) == 1  # u1 = (-1, 0, 0): slipping along +x is '-' on u1, 0 on u2
    assert force_balance(ms, sliding_x[0], wrench, F(1, 2)) is not None
    assert force_balance(ms, sliding_x[0], wrench, F(2, 3)) is None
    assert force_balance(ms, ms[0], wrench, F(1, 3)) is None  # sticking needs μ >= 1/2
    assert force_balance(ms, ms[0], wrench, F(1, 2)) is not None


def test_k_planes_balance_on_a_cube():
    for k in (3, 4):
        ms = contact_modes(cube_floor(), planes=k)
        assert [b.mode.string for b in balanced_modes(ms, (0, 0, -1, F(-1, 2), F(1, 2), 0), 1)] == [
            ms[0].string
        ]


def test_bad_balance_input():
    ms = contact_modes(BOX, friction=True)
    for wrench, mu, match in [
        ((0, 1), 1, "wrench"),
        ((0, 1, 0.5), 1, "exact"),
        ((0, 1, 0), -1, "mu"),
        ((0, 1, 0), 0.5, "exact"),
    ]:
        with pytest.raises(InvalidInputError, match=match):
            balanced_modes(ms, wrench, mu)
    with pytest.raises(InvalidInputError, match="ModeSet"):
        balanced_modes([], (0, 1, 0), 1)


@pytest.mark.parametrize("limit", [0, -1, "2", 1.0, True])
def test_a_limit_is_a_positive_int(limit):
    with pytest.raises(InvalidInputError, match="limit must be a positive int or None"):
        balanced_modes(contact_modes(BOX, friction=True), (0, -1, 0), 1, limit=limit)


def test_force_balance_takes_a_mode_of_the_set():
    ms = contact_modes(BOX, friction=True)
    other = contact_modes(cube_floor(), friction=True)
    for mode, match in [
        (None, "mode must be a Mode of the set, got NoneType"),
        ("00++", "got str"),
        (other[0], "is not one of this set's modes"),
        (contact_modes(BOX)[0], "is not one of this set's modes"),
    ]:
        with pytest.raises(InvalidInputError, match=match):
            force_balance(ms, mode, (0, -1, 0), 1)
    assert force_balance(ms, ms[0], (0, -1, 0), 1) is not None
