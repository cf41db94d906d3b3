"""The reference enumerators (brute force, LP refinement) against the enumerator."""

from __future__ import annotations

from itertools import product

import numpy as np
import pytest

from apo_sym.modes import (
    contact_modes,
    enumerate_modes,
)
from apo_sym.modes.reference import brute_force_modes

from ..support.modes import (
    cube_floor,
    cube_wall_x,
    cube_wall_y,
    exact_check,
    keys,
)


def test_brute_force_reference_is_exhaustive_on_a_known_case():
    # independent hand count: box on two vertices, 10 frictional modes
    ref = brute_force_modes([(0, 1, 0), (0, 1, 1)], [(1, 0, 0), (1, 0, 0)], 1)
    assert len(ref) == 10
    assert all(len(w) == 3 for w in ref.values())
    assert sum(1 for _ in product("0-", repeat=2)) == 4


@pytest.mark.parametrize(
    ("contacts", "planes"), [("table", 2), ("table+wall", 1), ("corner", None)]
)
def test_cube_scenes_agree_with_the_lp_refinement(contacts, planes):
    """The whole mode set of the standard scenes, against an independent LP method."""
    from apo_sym.modes.reference import lp_refinement_modes

    scene = {
        "table": cube_floor(),
        "table+wall": cube_floor() + cube_wall_x(),
        "corner": cube_floor() + cube_wall_x() + cube_wall_y(),
    }[contacts]
    ms = contact_modes(scene, planes=planes)
    assert keys(ms) == set(lp_refinement_modes(ms.rows, ms.tangent_rows, ms.k))


@pytest.mark.parametrize(("seed", "planes"), [(0, 1), (1, 2), (2, 4), (3, 2)])
def test_random_spatial_contacts_agree_with_the_lp_refinement(seed, planes):
    from apo_sym.modes.reference import lp_refinement_modes

    rng = np.random.default_rng(seed)
    normals = [(0, 0, 1), (1, 0, 0), (0, 1, 0), (0, 0, -1), (3, 0, 4), (0, -4, 3)]
    contacts = [
        (tuple(int(v) for v in rng.integers(-2, 3, size=3)), normals[int(rng.integers(6))])
        for _ in range(3)
    ]
    ms = contact_modes(contacts, planes=planes)
    assert keys(ms) == set(lp_refinement_modes(ms.rows, ms.tangent_rows, ms.k))
    exact_check(ms)


def test_coupled_bodies_agree_with_the_lp_refinement():
    """Two planar boxes side by side on a table, touching each other: coupled, 6-D twists."""
    from apo_sym.modes.reference import lp_refinement_modes

    def planar(p, n):
        return [n[0], n[1], p[0] * n[1] - p[1] * n[0]]

    rows, tangents = [], []
    for p in ((0, 0), (1, 0)):  # box A on the table
        rows.append([*planar(p, (0, 1)), 0, 0, 0])
        tangents.append([*planar(p, (1, 0)), 0, 0, 0])
    rows.append([0, 0, 0, *planar((3, 0), (0, 1))])  # box B on the table
    tangents.append([0, 0, 0, *planar((3, 0), (1, 0))])
    for p in ((1, 0), (1, 1)):  # B's left face against A's right face, normal from A into B
        r, t = planar(p, (1, 0)), planar(p, (0, -1))
        rows.append([*(-v for v in r), *r])
        tangents.append([*(-v for v in t), *t])
    ms = enumerate_modes(rows, tangents, feasible="ge")
    assert keys(ms) == set(lp_refinement_modes(ms.rows, ms.tangent_rows, 1))
    assert len(ms._product.blocks) == 1  # genuinely coupled
    exact_check(ms)
