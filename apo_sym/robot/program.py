"""Robot programs: a dialect-free program model and its emitters.

A :class:`Program` is a list of :class:`Section` s (disassembly at the parts
table, global motion, assembly at the work table, for each part in turn), each a
list of :class:`Command` s.  Every position is rounded to the robot's step, by
default :data:`STEPPER_RESOLUTION` (RobotWorld's steppers are accurate to 0.01
inch; a finer robot's step is given by :func:`program_step`), and every angle to
:data:`ANGLE_RESOLUTION` when the command is made, so what is emitted is what is
executed.

Emitters turn a program into text and are looked up in :data:`EMITTERS` by
dialect name; a new robot dialect is one more function there.  The RobotWorld
dialect follows the paper's Figure 26 (its numbers are lost in the extracted
text, so the argument lists are this project's reading of it)::

    OPEN(arm)                     open the gripper
    CLOSE(arm)                    close the gripper (grasp)
    MOVES(arm,[x, y, z])          straight-line move of the tool centre; tool angle kept
    APPROACHS(arm,[x, y, z, a])   straight-line approach to the pose (a = current angle):
                                  descents, retreats and guarded moves into contact
    ROTATES(arm,[x, y, z, a])     planar rotation of the tool, at constant z, to the pose
                                  (x, y, a): about the one fixed point that maps the
                                  current pose to it, turning through a - current angle

Positions are inches in the robot frame, ``a`` is the tool angle in degrees
(counter-clockwise about Z).  Lines starting with ``--`` are comments naming
the sections.

Examples
--------
>>> p = Program(1, (Section("grasp", "part1", (open_(1), moves(1, 2.854, 1, 3))),))
>>> print(emit(p, "robotworld"))
-- grasp: part1
OPEN(1)
MOVES(1,[2.85, 1.00, 3.00])
>>> parse_robotworld(emit(p, "robotworld")) == p
True
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Callable
from dataclasses import dataclass
from decimal import ROUND_HALF_EVEN, Decimal, localcontext
from fractions import Fraction
from typing import Any

from apo_sym.errors import InvalidInputError

__all__ = [
    "ANGLE_RESOLUTION",
    "EMITTERS",
    "OPS",
    "STEPPER_RESOLUTION",
    "STEP_DECIMALS",
    "Command",
    "Program",
    "Section",
    "approachs",
    "close",
    "emit",
    "emit_json",
    "emit_robotworld",
    "moves",
    "open_",
    "parse_robotworld",
    "program_from_json",
    "program_step",
    "program_to_json",
    "rotates",
]

#: RobotWorld's stepper accuracy (inch): every program position is a multiple of it.
STEPPER_RESOLUTION = Decimal("0.01")
#: Resolution of program angles (degrees).  The paper gives none for the wrist;
#: 0.01° moves a point 3 inches from the axis by 0.0005 inch, well inside the stepper's.
ANGLE_RESOLUTION = Decimal("0.01")
#: Decimal places of a program step (inch): a robot's resolution is written to the
#: micro-inch, so its multiples are exact decimals in the program text.
STEP_DECIMALS = 6

#: Operation name -> number of numeric arguments.
OPS: dict[str, int] = {"OPEN": 0, "CLOSE": 0, "MOVES": 3, "APPROACHS": 4, "ROTATES": 4}


def _round(value: float | Decimal, step: Decimal) -> Decimal:
    try:
        number = float(value)
    except (OverflowError, TypeError, ValueError):
        number = math.nan
    if not math.isfinite(number):
        raise InvalidInputError(f"a robot program number must be finite, got {value!r}"[:200])
    exact = Decimal(repr(number))
    # enough digits for any finite float divided by the step (the default 28 would
    # make quantize fail on e.g. -1e308)
    digits = max(28, exact.adjusted() - step.adjusted() + 3)
    with localcontext() as ctx:
        ctx.prec = digits
        q = (exact / step).quantize(Decimal(1), rounding=ROUND_HALF_EVEN)
        out = q * step
        return out + 0 if out != 0 else Decimal(0).quantize(step)  # no "-0.00"


@dataclass(frozen=True)
class Command:
    """One robot command; ``args`` are rounded decimals (positions, then the angle)."""

    op: str
    arm: int
    args: tuple[Decimal, ...] = ()

    def __post_init__(self) -> None:
        if self.op not in OPS:
            raise InvalidInputError(f"unknown robot command {self.op!r} (known: {', '.join(OPS)})")
        if len(self.args) != OPS[self.op]:
            raise InvalidInputError(
                f"{self.op} takes {OPS[self.op]} numbers, got {len(self.args)}: {self.args}"
            )

    @property
    def position(self) -> tuple[float, float, float] | None:
        """The target ``(x, y, z)`` in inches, or None for OPEN/CLOSE."""
        return tuple(float(a) for a in self.args[:3]) if self.args else None  # type: ignore[return-value]

    @property
    def angle(self) -> float | None:
        """The target tool angle (degrees) for APPROACHS/ROTATES, else None."""
        return float(self.args[3]) if len(self.args) == 4 else None


def program_step(resolution: float | Decimal | Fraction) -> Decimal:
    """The program's position step (inch) for a robot of ``resolution`` inch: the
    resolution to :data:`STEP_DECIMALS` places, so every position is an exact decimal.

    Raises
    ------
    InvalidInputError
        The resolution is not finite, or below 10**-STEP_DECIMALS inch (it would round
        to 0 or lose its meaning).

    Examples
    --------
    >>> program_step(Fraction(1, 100))
    Decimal('0.01')
    >>> program_step(Fraction(1, 100) / Fraction(254, 10))  # 0.01 mm
    Decimal('0.000394')
    >>> moves(1, 0.123456, 0, 1, step=program_step(Fraction(1, 2540))).args  # multiples of it
    (Decimal('0.123322'), Decimal('0.000000'), Decimal('0.999972'))
    """
    smallest = Decimal(1).scaleb(-STEP_DECIMALS)
    try:
        value = Fraction(resolution)
    except (OverflowError, TypeError, ValueError):
        value = None
    if value is None or value < Fraction(smallest):
        raise InvalidInputError(
            f"the robot's resolution must be a number of at least {smallest} inch, "
            f"got {resolution!r}"[:200]
        )
    step = _round(Decimal(value.numerator) / Decimal(value.denominator), smallest)
    return Decimal(format(step, "f").rstrip("0"))  # 0.010000 -> 0.01: its places are the text's


def _command(op: str, arm: int, *values: float, step: Decimal = STEPPER_RESOLUTION) -> Command:
    steps = [step] * 3 + [ANGLE_RESOLUTION]
    return Command(op, arm, tuple(_round(v, s) for v, s in zip(values, steps, strict=False)))


def open_(arm: int) -> Command:
    """``OPEN(arm)``."""
    return Command("OPEN", arm)


def close(arm: int) -> Command:
    """``CLOSE(arm)``."""
    return Command("CLOSE", arm)


def moves(arm: int, x: float, y: float, z: float, *, step: Decimal = STEPPER_RESOLUTION) -> Command:
    """``MOVES(arm,[x, y, z])`` with the numbers rounded to the robot's ``step`` (inch)."""
    return _command("MOVES", arm, x, y, z, step=step)


def approachs(
    arm: int, x: float, y: float, z: float, angle: float, *, step: Decimal = STEPPER_RESOLUTION
) -> Command:
    """``APPROACHS(arm,[x, y, z, angle])`` (angle in degrees), rounded."""
    return _command("APPROACHS", arm, x, y, z, angle, step=step)


def rotates(
    arm: int, x: float, y: float, z: float, angle: float, *, step: Decimal = STEPPER_RESOLUTION
) -> Command:
    """``ROTATES(arm,[x, y, z, angle])`` (angle in degrees), rounded."""
    return _command("ROTATES", arm, x, y, z, angle, step=step)


@dataclass(frozen=True)
class Section:
    """A titled group of commands for one part (e.g. "Disassembly at the parts table")."""

    title: str
    part: str
    commands: tuple[Command, ...]


@dataclass(frozen=True)
class Program:
    """A robot program: the arm it drives and its sections in execution order."""

    arm: int
    sections: tuple[Section, ...]

    @property
    def commands(self) -> tuple[Command, ...]:
        """All commands in execution order."""
        return tuple(c for s in self.sections for c in s.commands)


# --- RobotWorld --------------------------------------------------------------------------


def emit_robotworld(program: Program) -> str:
    """The program in the RobotWorld dialect of the paper's Figure 26."""
    lines = []
    for section in program.sections:
        lines.append(f"-- {section.title}: {section.part}")
        for c in section.commands:
            args = f",[{', '.join(str(a) for a in c.args)}]" if c.args else ""
            lines.append(f"{c.op}({c.arm}{args})")
    return "\n".join(lines)


_LINE = re.compile(r"^(?P<op>[A-Z]+)\((?P<arm>\d+)(?:,\[(?P<args>[^\]]*)\])?\)$")
_SECTION = re.compile(r"^-- (?P<title>.+): (?P<part>[^:]+)$")


def parse_robotworld(text: str) -> Program:
    """Read a RobotWorld program back into a :class:`Program`.

    Raises
    ------
    InvalidInputError
        A line is not a command, a section comment or blank; a command comes
        before any section; or the program drives more than one arm.
    """
    sections: list[Section] = []
    title = part = None
    cmds: list[Command] = []
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line:
            continue
        if m := _SECTION.match(line):
            if title is not None:
                sections.append(Section(title, part, tuple(cmds)))
            title, part, cmds = m["title"], m["part"], []
            continue
        m = _LINE.match(line)
        if m is None or title is None:
            why = "before any section comment" if m else "is not a RobotWorld command"
            raise InvalidInputError(f"program line {number} {why}: {raw!r}")
        try:
            args = tuple(Decimal(a.strip()) for a in m["args"].split(",")) if m["args"] else ()
        except ArithmeticError:
            raise InvalidInputError(f"program line {number} has a bad number: {raw!r}") from None
        cmds.append(Command(m["op"], int(m["arm"]), args))
    if title is not None:
        sections.append(Section(title, part, tuple(cmds)))
    arms = {c.arm for s in sections for c in s.commands}
    if len(arms) > 1:
        raise InvalidInputError(f"program drives several arms {sorted(arms)}; expected one")
    return Program(arms.pop() if arms else 1, tuple(sections))


# --- JSON ----------------------------------------------------------------------------------


def program_to_json(program: Program) -> dict[str, Any]:
    """The program as plain JSON data (numbers as JSON numbers)."""
    return {
        "arm": program.arm,
        "sections": [
            {
                "title": s.title,
                "part": s.part,
                "commands": [{"op": c.op, "args": [float(a) for a in c.args]} for c in s.commands],
            }
            for s in program.sections
        ],
    }


def program_from_json(data: dict[str, Any], step: Decimal = STEPPER_RESOLUTION) -> Program:
    """Inverse of :func:`program_to_json` (numbers re-rounded to the resolutions: positions
    to ``step`` inch, the robot's, angles to :data:`ANGLE_RESOLUTION`).

    Raises
    ------
    InvalidInputError
        The data does not have the shape :func:`program_to_json` produces.
    """
    try:
        return _program_from_sections(
            data, lambda c, arm: _command(c["op"], arm, *c["args"], step=step)
        )
    except InvalidInputError as exc:
        raise InvalidInputError(f"not a JSON robot program: {exc}") from None
    except KeyError as exc:
        raise InvalidInputError(f"not a JSON robot program: no {exc} entry") from None
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"not a JSON robot program: {exc}") from None


def _program_from_sections(data: Any, command: Callable[[Any, int], Any]) -> Program:
    """The program of JSON *data* in the layout both dialects' JSON share (``arm``, and
    ``sections`` of ``title``, ``part`` and ``commands``), each command entry read by
    ``command(entry, arm)``.

    The data's shape errors (``KeyError``, ``TypeError``, ``ValueError``) propagate:
    each reader names its format in the one error it raises.

    >>> data = {"arm": 2, "sections": [{"title": "t", "part": "p", "commands": [{"op": "OPEN"}]}]}
    >>> _program_from_sections(data, lambda c, arm: open_(arm)).commands
    (Command(op='OPEN', arm=2, args=()),)
    """
    arm = int(data["arm"])
    sections = tuple(
        Section(str(s["title"]), str(s["part"]), tuple(command(c, arm) for c in s["commands"]))
        for s in data["sections"]
    )
    return Program(arm, sections)


def emit_json(program: Program) -> str:
    """The program as indented JSON text."""
    return json.dumps(program_to_json(program), indent=2)


#: Dialect name -> emitter.  Add a dialect by adding a function ``Program -> str``.
EMITTERS: dict[str, Callable[[Program], str]] = {
    "robotworld": emit_robotworld,
    "json": emit_json,
}


def emit(program: Program, dialect: str = "robotworld") -> str:
    """The program's text in ``dialect`` (a key of :data:`EMITTERS`).

    Raises
    ------
    InvalidInputError
        Unknown dialect.
    """
    try:
        emitter = EMITTERS[dialect]
    except KeyError:
        raise InvalidInputError(
            f"unknown robot dialect {dialect!r} (known: {', '.join(EMITTERS)})"
        ) from None
    return emitter(program)
