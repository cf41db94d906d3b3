"""Lengths as a person reads them: in the scene file's length unit, the unit named.

The planner, its checks and the execution check compute in inches (the robot's
unit).  Every length they put into a message goes through :func:`length_text`,
which writes it in the unit of the scene being worked on -- set for the duration
of the work by :func:`scene_units` (a context variable, so nested and concurrent
work each keep theirs) -- and names the unit: a millimetre scene reads
``0.127 mm``, never ``0.005 inch``.

Examples
--------
>>> length_text(0.005)
'0.005 inch'
>>> with scene_units("mm"):
...     length_text(0.005), point_text((1, 0.5)), area_text(1)
('0.127 mm', '(25.4, 12.7) mm', '645.2 mm²')
>>> length_text(0.005)
'0.005 inch'
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from contextvars import ContextVar

from apo_sym.apo.scene_schema import LENGTH_UNITS
from apo_sym.errors import InvalidInputError

__all__ = ["area_text", "current_unit", "length_text", "point_text", "scene_units"]

_UNIT: ContextVar[str] = ContextVar("apo_sym_length_unit", default="inch")


@contextmanager
def scene_units(unit: str) -> Iterator[None]:
    """Write lengths in ``unit`` (a key of :data:`~apo_sym.apo.scene_schema.LENGTH_UNITS`)
    inside the block."""
    if unit not in LENGTH_UNITS:
        raise InvalidInputError(f"unknown length unit {unit!r} (known: {', '.join(LENGTH_UNITS)})")
    token = _UNIT.set(unit)
    try:
        yield
    finally:
        _UNIT.reset(token)


def current_unit() -> str:
    """The length unit messages are written in now."""
    return _UNIT.get()


def _per_unit() -> float:
    return float(LENGTH_UNITS[_UNIT.get()])


def length_text(inches: float, spec: str = ".3g") -> str:
    """``inches`` in the current unit, formatted by ``spec``, the unit named."""
    return f"{float(inches) / _per_unit():{spec}} {_UNIT.get()}"


def point_text(point: Sequence[float], spec: str = ".6g") -> str:
    """A point (inch) in the current unit, the unit named once."""
    per = _per_unit()
    x, y = (float(v) / per for v in point[:2])
    return f"({x:{spec}}, {y:{spec}}) {_UNIT.get()}"


def area_text(square_inches: float, spec: str = ".4g") -> str:
    """An area (square inch) in the current unit squared, the unit named."""
    return f"{float(square_inches) / _per_unit() ** 2:{spec}} {_UNIT.get()}²"
