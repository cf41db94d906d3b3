"""Contacts of two convex polyhedra: the contact set, its normal, its modes."""

from __future__ import annotations

from fractions import Fraction

import pytest

from apo_sym.errors import InvalidInputError
from apo_sym.modes import contact_modes, polyhedron_contacts

from ..support.modes import cube_floor, cube_wall_x, keys

CUBE = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
TABLE = [(x, y, z) for x in (-2, 3) for y in (-2, 3) for z in (-1, 0)]
WALL = [(x, y, z) for x in (-1, 0) for y in (-2, 3) for z in (0, 3)]


def shifted(points, d):
    return [tuple(a + b for a, b in zip(p, d, strict=True)) for p in points]


def test_a_cube_on_a_table_and_against_a_wall():
    table = polyhedron_contacts(TABLE, CUBE)
    wall = polyhedron_contacts(WALL, CUBE)
    assert sorted(table) == sorted((tuple(map(Fraction, p)), (0, 0, 1)) for p, _ in cube_floor())
    assert {n for _, n in wall} == {(1, 0, 0)} and len(wall) == 4
    assert keys(contact_modes(table + wall, planes=2)) == keys(
        contact_modes(cube_floor() + cube_wall_x(), planes=2)
    )


def test_edges_and_vertices_on_faces_and_crossing_edges():
    wedge = [(0, 0, 0), (1, 0, 0), (0, 1, 1), (1, 1, 1), (0, -1, 1), (1, -1, 1)]
    assert [p for p, _ in polyhedron_contacts(TABLE, wedge)] == [(0, 0, 0), (1, 0, 0)]
    octahedron = [(0, 0, 0), (1, 0, 1), (-1, 0, 1), (0, 1, 1), (0, -1, 1), (0, 0, 2)]
    assert polyhedron_contacts(TABLE, octahedron) == [((0, 0, 0), (0, 0, 1))]
    below = [(-1, 0, 0), (1, 0, 0), (-1, -1, -1), (1, -1, -1), (-1, 1, -1), (1, 1, -1)]
    above = [(0, -1, 0), (0, 1, 0), (-1, -1, 1), (-1, 1, 1), (1, -1, 1), (1, 1, 1)]
    assert polyhedron_contacts(below, above) == [((0, 0, 0), (0, 0, 1))]  # edge on edge
    # a tilted face: the normal is the face's
    slab = [(x, y, z) for x in (-3, 3) for y in (-3, 3) for z in (-1, 0)]
    tilted = [(x, y, Fraction(x, 2) + z) for x, y, z in slab]
    block = [(x, y, Fraction(x, 2) + z) for x, y, z in shifted(CUBE, (0, 0, 0))]
    contacts = polyhedron_contacts(tilted, block)
    assert {n for _, n in contacts} == {(-1, 0, 2)} and len(contacts) == 4


def test_touching_is_required_and_normals_must_be_unique():
    with pytest.raises(InvalidInputError, match="do not touch"):
        polyhedron_contacts(TABLE, shifted(CUBE, (0, 0, 1)))
    with pytest.raises(InvalidInputError, match="overlap"):
        polyhedron_contacts(TABLE, shifted(CUBE, (0, 0, Fraction(-1, 2))))
    corner = [(0, 0, 0), (-1, 0, 0), (0, -1, 0), (0, 0, -1)]
    other = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
    with pytest.raises(InvalidInputError, match="no unique normal"):
        polyhedron_contacts(corner, other)  # vertex on vertex
    for bad, match in [("abc", "sequence"), ([(0, 0)], "3 coordinates"), (CUBE[:3], "solid")]:
        with pytest.raises(InvalidInputError, match=match):
            polyhedron_contacts(TABLE, bad)
    with pytest.raises(InvalidInputError, match="exact"):
        polyhedron_contacts(TABLE, [(0.5, 0, 0), *CUBE])
