from fractions import Fraction

import pytest
from hypothesis import given
from hypothesis import strategies as st

from apo_sym import InexactInputError, InvalidInputError, polyhedral_cone
from apo_sym.core import primitive, rank

from ..support.geometry import dot
from ..support.strategies import vec3


@pytest.mark.parametrize(
    ("rows", "equalities", "n", "faces", "implicit"),
    [
        ([], [], 3, (3,), set()),
        ([(0, 1, 0)], [], None, (2, 3), set()),
        ([(0, 1, 0), (0, -2, 0)], [], None, (2,), {0, 1}),
        ([(1, 0, 1), (-1, 0, 1), (0, 1, -1), (0, -1, -1)], [], None, (0,), {0, 1, 2, 3}),
        ([(1, 0, 1), (0, 1, 1), (-1, -1, 1)], [], None, (0, 1, 2, 3), set()),
        ([(0, 1, 0)], [(0, 0, 1)], None, (1, 2), set()),
        ([], [(0, 0, 1)], 3, (2,), set()),
        ([(1, 0), (-1, 0), (0, 1)], [], None, (0, 1), {0, 1}),  # a ray in R^2
        ([(1,)], [], None, (0, 1), set()),
        ([(0, 0, 0)], [], None, (3,), {0}),
        ([(1, 0, 0, 0), (0, 1, 0, 0), (-1, -1, 0, 0)], [], None, (2,), {0, 1, 2}),
    ],
)
def test_face_structure_of_known_cones(rows, equalities, n, faces, implicit):
    cone = polyhedral_cone(rows, equalities=equalities, ambient_dim=n)
    assert cone.face_dims == faces
    assert set(cone.implicit_equalities) == implicit


def test_generators_are_primitive_sorted_and_satisfy_the_rows():
    cone = polyhedral_cone([(2, 0, 1), (0, 3, 1), (-1, -1, 1)])
    assert cone.is_pointed and len(cone.rays) == 3
    assert list(cone.rays) == sorted(cone.rays)
    for ray in cone.rays:
        assert ray == primitive(ray)
        assert all(dot(r, ray) >= 0 for r in cone.rows)


@given(rows=st.lists(vec3, max_size=6), x=vec3)
def test_membership_agrees_with_generators(rows, x):
    cone = polyhedral_cone(rows, ambient_dim=3)
    for g in cone.lines + tuple(cone.rays):
        assert cone.contains(g)
    for g in cone.lines:
        assert cone.contains(tuple(-v for v in g))
    # the face dimensions are those of Tucker-Goldman: from lineality to dimension
    assert cone.face_dims[0] == 3 - rank(rows) if rows else cone.face_dims == (3,)
    assert cone.dim >= cone.lineality_dim


@given(rows=st.lists(vec3, min_size=1, max_size=6))
def test_implicit_equalities_are_exactly_the_rows_zero_on_the_cone(rows):
    cone = polyhedral_cone(rows)
    gens = cone.lines + cone.rays
    for i, r in enumerate(cone.rows):
        assert (i in cone.implicit_equalities) == all(dot(r, g) == 0 for g in gens)
    # dim = n - rank(implicit equalities)
    eq_rows = [cone.rows[i] for i in cone.implicit_equalities]
    assert cone.dim == 3 - rank(eq_rows)


def test_exact_end_to_end():
    cone = polyhedral_cone([(Fraction(1, 3), Fraction(2, 7), 1)])
    assert all(isinstance(v, Fraction) for g in cone.lines + cone.rays for v in g)


def test_errors():
    with pytest.raises(InexactInputError, match="must be exact"):
        polyhedral_cone([(0.5, 0, 0)])
    with pytest.raises(InvalidInputError, match="one length"):
        polyhedral_cone([(1, 0), (1, 0, 0)])
    with pytest.raises(InvalidInputError, match="needs ambient_dim"):
        polyhedral_cone([])
    with pytest.raises(InvalidInputError, match="must have length 3"):
        polyhedral_cone([(1, 0)], ambient_dim=3)
    with pytest.raises(InvalidInputError, match="positive int"):
        polyhedral_cone([], ambient_dim=0)
    with pytest.raises(InvalidInputError, match="sequence of numbers"):
        polyhedral_cone([5])
    with pytest.raises(InvalidInputError, match="zero vector"):
        primitive((0, 0))
