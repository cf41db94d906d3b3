import math
from fractions import Fraction

import pytest
import sympy as sp

from apo_sym import Contact, InexactInputError, InvalidContactError
from apo_sym.core import as_contacts


def test_exact_contact_keeps_fractions_and_row():
    c = Contact(point=(sp.Rational(1, 2), 3), normal=(Fraction(1, 3), 2))
    assert c.exact
    assert all(isinstance(v, Fraction) for v in (*c.point, *c.normal))
    # row = (nx, ny, px*ny - py*nx)
    assert c.row == (Fraction(1, 3), Fraction(2), Fraction(1, 2) * 2 - 3 * Fraction(1, 3))


def test_any_float_makes_the_contact_inexact():
    c = Contact(point=(0.5, 1), normal=(0, 1))
    assert not c.exact
    assert all(isinstance(v, float) for v in (*c.point, *c.normal))


@pytest.mark.parametrize("normal", [(0, 0), (0.0, 0.0), (Fraction(0), sp.Integer(0))])
def test_zero_normal_is_an_error(normal):
    with pytest.raises(InvalidContactError, match="normal must be non-zero"):
        Contact(point=(1, 2), normal=normal)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_coordinates(bad):
    with pytest.raises(InvalidContactError, match="must be finite"):
        Contact(point=(bad, 0), normal=(0, 1))
    with pytest.raises(InvalidContactError, match="must be finite"):
        Contact(point=(0, 0), normal=(1, bad))


@pytest.mark.parametrize("bad", ["1", None, [1], True, complex(1, 1)])
def test_non_numbers(bad):
    with pytest.raises(InvalidContactError, match="must be a number"):
        Contact(point=(bad, 0), normal=(0, 1))


@pytest.mark.parametrize("point", [(1,), (1, 2, 3), 5, "ab", None])
def test_wrong_shapes(point):
    with pytest.raises(InvalidContactError, match=r"pair of numbers|2 coordinates"):
        Contact(point=point, normal=(0, 1))


def test_as_contacts_accepts_pairs_and_names_the_bad_index():
    out = as_contacts([Contact((0, 0), (0, 1)), ((1, 0), (0, 1))])
    assert len(out) == 2 and out[1] == Contact((1, 0), (0, 1))
    with pytest.raises(InvalidContactError, match=r"^contact 1: contact normal must be non-zero"):
        as_contacts([((0, 0), (0, 1)), ((1, 0), (0, 0))])
    with pytest.raises(InvalidContactError, match="contact 0: expected a \\(point, normal\\) pair"):
        as_contacts([((0, 0), (0, 1), (1, 1))])
    with pytest.raises(InvalidContactError, match="contact 0: expected Contact"):
        as_contacts([42])


@pytest.mark.parametrize("bad", [None, 3, "contacts", Contact((0, 0), (0, 1))])
def test_as_contacts_needs_an_iterable_of_contacts(bad):
    with pytest.raises(InvalidContactError, match="must be an iterable of contacts"):
        as_contacts(bad)


def test_flipped_negates_the_row():
    c = Contact((2, 1), (1, 3))
    assert c.flipped().row == tuple(-x for x in c.row)


def test_as_strings_is_the_exact_certificate_format():
    c = Contact((Fraction(-3, 6), 2), (sp.Rational(1, 3), 0))
    assert c.as_strings() == ["-1/2", "2", "1/3", "0"]
    with pytest.raises(InexactInputError, match="certificate needs an exact contact"):
        Contact((0.5, 0), (0, 1)).as_strings()


def test_one_bounded_reader_serves_every_entry_point():
    import itertools

    from apo_sym.core.contact import read_contacts, read_coordinates

    assert read_contacts([((0, 0), (0, 1))], lambda p, n: (p, n)) == (((0, 0), (0, 1)),)
    with pytest.raises(InvalidContactError, match=r"contact 0: .*more than 3"):
        read_contacts([(itertools.count(), (0, 0, 1))], lambda p, n: read_coordinates(p, 3, "p"))
    with pytest.raises(InvalidContactError, match="CONTACT_ITERATOR_LIMIT"):
        read_contacts(itertools.repeat(((0, 0), (0, 1))), lambda p, n: (p, n))
    with pytest.raises(InvalidContactError, match="more than 2"):
        read_coordinates(itertools.count(), 2, "point")
