"""Six-axis robot programs: tool poses in space, the ``apo6`` text dialect and JSON.

A six-axis program is a :class:`~apo_sym.robot.program.Program` (the planar model's
sections, one arm) whose commands are :class:`SixAxisCommand` s.  A tool pose is a
position (inch, robot frame) and an orientation as a quaternion ``(w, x, y, z)``;
every position is rounded to the robot's step (default
:data:`~apo_sym.robot.program.STEPPER_RESOLUTION`, 0.01 inch) and every quaternion
component to :data:`QUATERNION_RESOLUTION` when the command is made, as exact
decimals, so what is emitted is what is executed: the executed rotation is the exact
rotation of the rounded (not renormalised) quaternion.

Operations (:data:`SIX_AXIS_OPS`):

* ``OPEN`` / ``CLOSE``: release / grasp;
* ``MOVEL``: a straight-line move of the tool centre to the pose, orientation kept
  (a pose with another orientation is refused by the executor);
* ``SCREW``: the screw motion (Chasles) that maps the current tool pose to the target:
  a turn about one axis with a constant advance along it; a pure turn when the axis
  passes through the pose's change of position only.

Each motion has a **mode** (:data:`MODES`) that the macros give: ``free`` (position
control), ``guarded`` (stop on the reaction of a contact being made) or
``compliant`` (hold a light force along the contacts being kept).

The ``apo6`` dialect, one command per line, ``--`` section comments as in RobotWorld,
after a header comment (:data:`APO6_HEADER`) that gives the units::

    -- apo6 program (positions in inch, robot frame; orientations as quaternions w x y z)
    -- Disassembly at the parts table: peg
    OPEN(1)
    MOVEL(1,[2.00, 2.00, 5.00],[1.000000, 0.000000, 0.000000, 0.000000],free)
    SCREW(1,[2.00, 2.00, 5.00],[0.707107, 0.000000, 0.000000, 0.707107],free)
    CLOSE(1)

Examples
--------
>>> from apo_sym.robot.program import Program, Section
>>> c = movel(1, (1.234, 0, 5), (1, 0, 0, 0), "guarded")
>>> c.args[:3], c.mode
((Decimal('1.23'), Decimal('0.00'), Decimal('5.00')), 'guarded')
>>> p = Program(1, (Section("Assembly at the work table", "peg", (open6(1), c)),))
>>> print(emit_apo6(p))
-- apo6 program (positions in inch, robot frame; orientations as quaternions w x y z)
-- Assembly at the work table: peg
OPEN(1)
MOVEL(1,[1.23, 0.00, 5.00],[1.000000, 0.000000, 0.000000, 0.000000],guarded)
>>> parse_apo6(emit_apo6(p)) == p, program6_from_json(program6_to_json(p)) == p
(True, True)
"""

from __future__ import annotations

import json
import re
from collections.abc import Sequence
from dataclasses import dataclass
from decimal import Decimal
from fractions import Fraction
from typing import Any

from apo_sym.errors import InvalidInputError
from apo_sym.robot.program import (
    STEPPER_RESOLUTION,
    Program,
    Section,
    _program_from_sections,
    _round,
)

__all__ = [
    "APO6_HEADER",
    "MODES",
    "QUATERNION_RESOLUTION",
    "SIX_AXIS_DIALECTS",
    "SIX_AXIS_OPS",
    "SixAxisCommand",
    "close6",
    "emit6",
    "emit_apo6",
    "movel",
    "open6",
    "parse_apo6",
    "program6_from_json",
    "program6_to_json",
    "screw",
]

#: Resolution of a tool quaternion's components (unit: dimensionless): 1e-6 turns a point
#: 10 inches from the tool centre by at most about 4e-5 inch, far inside the 0.01 inch step.
QUATERNION_RESOLUTION = Decimal("0.000001")
#: Operation name -> whether it takes a pose.
SIX_AXIS_OPS: dict[str, bool] = {"OPEN": False, "CLOSE": False, "MOVEL": True, "SCREW": True}
#: Motion modes: position control, stop on a contact's reaction, comply along kept contacts.
MODES = ("free", "guarded", "compliant")


@dataclass(frozen=True)
class SixAxisCommand:
    """One command: ``args`` are ``(x, y, z, qw, qx, qy, qz)`` rounded decimals for a
    motion, empty for ``OPEN``/``CLOSE``; ``mode`` is one of :data:`MODES` (motions)."""

    op: str
    arm: int
    args: tuple[Decimal, ...] = ()
    mode: str = "free"

    def __post_init__(self) -> None:
        if self.op not in SIX_AXIS_OPS:
            known = ", ".join(SIX_AXIS_OPS)
            raise InvalidInputError(f"unknown six-axis command {self.op!r} (known: {known})")
        wanted = 7 if SIX_AXIS_OPS[self.op] else 0
        if len(self.args) != wanted:
            raise InvalidInputError(f"{self.op} takes {wanted} numbers, got {len(self.args)}")
        if self.mode not in MODES:
            raise InvalidInputError(
                f"unknown motion mode {self.mode!r} (known: {', '.join(MODES)})"
            )
        if wanted and not any(self.args[3:]):
            raise InvalidInputError(f"{self.op}: the quaternion (0, 0, 0, 0) is no orientation")

    @property
    def position(self) -> tuple[Fraction, Fraction, Fraction] | None:
        """The tool centre's target (inch, robot frame), exact; None for OPEN/CLOSE."""
        return tuple(Fraction(a) for a in self.args[:3]) if self.args else None  # type: ignore[return-value]

    @property
    def quaternion(self) -> tuple[Fraction, Fraction, Fraction, Fraction] | None:
        """The tool orientation's quaternion ``(w, x, y, z)`` as rounded, exact."""
        return tuple(Fraction(a) for a in self.args[3:]) if self.args else None  # type: ignore[return-value]


def _motion(op: str, arm: int, position: Sequence[Any], quaternion: Sequence[Any], mode: str,
            step: Decimal) -> SixAxisCommand:  # fmt: skip
    if len(position) != 3 or len(quaternion) != 4:
        raise InvalidInputError(f"{op} takes a position (3 numbers) and a quaternion (4)")
    q = [float(v) for v in quaternion]
    norm = sum(v * v for v in q) ** 0.5
    if not norm:
        raise InvalidInputError(f"{op}: the quaternion (0, 0, 0, 0) is no orientation")
    if q[0] < 0 or (q[0] == 0 and next(v for v in q if v) < 0):
        q = [-v for v in q]  # one sign: w >= 0
    args = [_round(float(v), step) for v in position]
    args += [_round(v / norm, QUATERNION_RESOLUTION) for v in q]
    return SixAxisCommand(op, arm, tuple(args), mode)


def movel(arm: int, position: Sequence[Any], quaternion: Sequence[Any], mode: str = "free", *,
          step: Decimal = STEPPER_RESOLUTION) -> SixAxisCommand:  # fmt: skip
    """``MOVEL``: straight to *position* (inch) with the orientation *quaternion* (any
    non-zero one; normalised, then rounded)."""
    return _motion("MOVEL", arm, position, quaternion, mode, step)


def screw(arm: int, position: Sequence[Any], quaternion: Sequence[Any], mode: str = "free", *,
          step: Decimal = STEPPER_RESOLUTION) -> SixAxisCommand:  # fmt: skip
    """``SCREW``: the screw motion from the current tool pose to this one."""
    return _motion("SCREW", arm, position, quaternion, mode, step)


def open6(arm: int) -> SixAxisCommand:
    """``OPEN(arm)``."""
    return SixAxisCommand("OPEN", arm)


def close6(arm: int) -> SixAxisCommand:
    """``CLOSE(arm)``."""
    return SixAxisCommand("CLOSE", arm)


# --- the apo6 dialect ----------------------------------------------------------------------


def _line(c: SixAxisCommand) -> str:
    if not c.args:
        return f"{c.op}({c.arm})"
    pos, quat = (", ".join(str(a) for a in part) for part in (c.args[:3], c.args[3:]))
    return f"{c.op}({c.arm},[{pos}],[{quat}],{c.mode})"


#: The first line of an ``apo6`` text: the units of its numbers (a comment, no ``:``, so
#: it is no section; :func:`parse_apo6` reads it and refuses another header).
APO6_HEADER = (
    "-- apo6 program (positions in inch, robot frame; orientations as quaternions w x y z)"
)


def emit_apo6(program: Program) -> str:
    """The program's text in the ``apo6`` dialect (module text)."""
    lines = [APO6_HEADER]
    for section in program.sections:
        lines.append(f"-- {section.title}: {section.part}")
        lines += [_line(c) for c in section.commands]
    return "\n".join(lines)


_LINE6 = re.compile(
    r"^(?P<op>[A-Z]+)\((?P<arm>\d+)(?:,\[(?P<pos>[^\]]*)\],\[(?P<quat>[^\]]*)\],(?P<mode>[a-z]+))?\)$"
)
_SECTION = re.compile(r"^-- (?P<title>.+): (?P<part>[^:]+)$")


def _numbers(text: str | None) -> tuple[Decimal, ...]:
    return tuple(Decimal(a.strip()) for a in text.split(",")) if text else ()


def parse_apo6(text: str) -> Program:
    """Read an ``apo6`` program back (the inverse of :func:`emit_apo6`).

    Raises
    ------
    InvalidInputError
        A line is not a command, a section comment, the header or blank (the header
        is optional; one giving other units is refused); a command comes before
        any section; a number or mode is bad; or more than one arm is driven.
    """
    sections: list[Section] = []
    title = part = None
    cmds: list[SixAxisCommand] = []
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line == APO6_HEADER:
            continue
        if line.startswith("-- apo6 program"):
            raise InvalidInputError(
                f"program line {number}: not the apo6 header {APO6_HEADER!r}: {raw!r}"[:300]
            )
        if m := _SECTION.match(line):
            if title is not None:
                sections.append(Section(title, part, tuple(cmds)))  # type: ignore[arg-type]
            title, part, cmds = m["title"], m["part"], []
            continue
        m = _LINE6.match(line)
        if m is None or title is None:
            why = "before any section comment" if m else "is not an apo6 command"
            raise InvalidInputError(f"program line {number} {why}: {raw!r}"[:300])
        try:
            args = _numbers(m["pos"]) + _numbers(m["quat"])
            cmds.append(SixAxisCommand(m["op"], int(m["arm"]), args, m["mode"] or "free"))
        except ArithmeticError:
            raise InvalidInputError(f"program line {number} has a bad number: {raw!r}") from None
        except InvalidInputError as exc:
            raise InvalidInputError(f"program line {number}: {exc}") from None
    if title is not None:
        sections.append(Section(title, part, tuple(cmds)))  # type: ignore[arg-type]
    arms = {c.arm for s in sections for c in s.commands}
    if len(arms) > 1:
        raise InvalidInputError(f"program drives several arms {sorted(arms)}; expected one")
    return Program(arms.pop() if arms else 1, tuple(sections))


# --- JSON ------------------------------------------------------------------------------------


def _command_json(c: SixAxisCommand) -> dict[str, Any]:
    if not c.args:
        return {"op": c.op}
    return {
        "op": c.op,
        "position": [str(a) for a in c.args[:3]],
        "quaternion": [str(a) for a in c.args[3:]],
        "mode": c.mode,
    }


def program6_to_json(program: Program) -> dict[str, Any]:
    """The program as JSON data; numbers as decimal strings, exactly as emitted."""
    return {
        "arm": program.arm,
        "length_unit": "inch",
        "sections": [
            {"title": s.title, "part": s.part, "commands": [_command_json(c) for c in s.commands]}
            for s in program.sections
        ],
    }


def _decimals(*parts: Sequence[Any]) -> tuple[Decimal, ...]:
    return tuple(Decimal(str(v)) for part in parts for v in part)


def program6_from_json(data: dict[str, Any]) -> Program:
    """Inverse of :func:`program6_to_json`.

    Raises
    ------
    InvalidInputError
        The data does not have the shape :func:`program6_to_json` produces.
    """
    try:
        return _program_from_sections(data, _command_from_json)
    except (KeyError, TypeError, ValueError, ArithmeticError) as exc:
        raise InvalidInputError(f"not a JSON six-axis program: {exc!r}"[:300]) from None


def _command_from_json(c: dict[str, Any], arm: int) -> SixAxisCommand:
    """The command of one entry :func:`_command_json` wrote (numbers as decimal strings)."""
    op = c["op"]  # first: an entry that is no mapping is a TypeError, which the reader names
    numbers = _decimals((*c.get("position", ()), *c.get("quaternion", ())))
    return SixAxisCommand(op, arm, numbers, c.get("mode", "free"))


def _emit_json(program: Program) -> str:
    return json.dumps(program6_to_json(program), indent=2)


#: Dialect name -> emitter of six-axis programs.
SIX_AXIS_DIALECTS = {"apo6": emit_apo6, "json": _emit_json}


def emit6(program: Program, dialect: str = "apo6") -> str:
    """The six-axis program's text in *dialect* (a key of :data:`SIX_AXIS_DIALECTS`).

    Raises
    ------
    InvalidInputError
        Unknown dialect.
    """
    try:
        return SIX_AXIS_DIALECTS[dialect](program)
    except KeyError:
        known = ", ".join(SIX_AXIS_DIALECTS)
        raise InvalidInputError(f"unknown six-axis dialect {dialect!r} (known: {known})") from None
