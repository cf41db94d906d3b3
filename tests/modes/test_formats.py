"""The anchors' mode formats: round trips."""

from __future__ import annotations

import pytest

from apo_sym.errors import InvalidInputError
from apo_sym.modes import (
    contact_modes,
    from_contact_modes,
    from_matlab,
    from_modus,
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
