"""Faces glued inside a union are no contacts: a body on a cut slab reads as on a whole one."""

from __future__ import annotations

import itertools
from fractions import Fraction

from hypothesis import given
from hypothesis import strategies as st

from apo_sym.solids import Solid, box, detect_contacts
from apo_sym.spatial import classify


def _state(moving, fixed) -> str:
    return classify([c.contact for c in detect_contacts(moving, fixed)]).name


def test_block_on_a_seam_of_a_cut_slab_is_on_a_face():
    """Its edge on the seam: the inner face x = 1 gave a second normal (B3, not A2)."""
    slab = Solid("slab", (box((0, 0, 0), (1, 1, 1)), box((1, 0, 0), (2, 1, 1))))
    block = box((1, 0, 1), (Fraction(3, 2), 1, 2))
    contacts = detect_contacts(block, slab)
    assert {c.contact.normal for c in contacts} == {(0, 0, 1)}
    assert _state(block, slab) == "A2"


def test_a_cut_moving_body_on_a_table_is_on_a_face():
    body = Solid("body", (box((0, 0, 1), (1, 1, 2)), box((1, 0, 1), (2, 1, 2))))
    table = box((Fraction(1, 2), 0, 0), (1, 1, 1))
    assert _state(body, table) == "A2"


def test_concave_corner_of_a_union_keeps_both_faces():
    """The glued-face rule must not drop real contacts at a union's concave corner."""
    ell = Solid("L", (box((0, 0, 0), (2, 1, 1)), box((0, 0, 1), (1, 1, 2))))
    contacts = detect_contacts(box((1, 0, 1), (2, 1, 2)), ell)
    assert {c.contact.normal for c in contacts} == {(0, 0, 1), (1, 0, 0)}


fractions = st.fractions(min_value=Fraction(1, 8), max_value=Fraction(31, 8), max_denominator=8)


@given(cuts=st.lists(fractions, min_size=1, max_size=3, unique=True), x0=fractions, w=fractions)
def test_cutting_the_slab_never_changes_the_contacts_state(cuts, x0, w):
    """Independent of where the slab is cut (at the block's edges too), as uncut."""
    edges = [Fraction(0), *sorted(cuts), Fraction(4)]
    pieces = tuple(box((a, 0, 0), (b, 1, 1)) for a, b in itertools.pairwise(edges))
    block = box((x0, 0, 1), (min(x0 + w, 4), 1, 2))
    whole = box((0, 0, 0), (4, 1, 1))
    assert _state(block, Solid("cut", pieces)) == _state(block, whole)
