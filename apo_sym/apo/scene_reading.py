"""Reading a scene file: YAML or JSON text to plain data, exact numbers, collected problems.

Loading is safe (``yaml.safe_load`` with duplicate keys refused; ``json`` with
NaN refused) and bounded: a text is at most :data:`SCENE_SIZE_LIMIT` characters,
nested at most 100 levels, with at most :data:`SCENE_VALUES_LIMIT` values (YAML
aliases counted at every use).  A decimal stays the decimal written
(``Decimal``), so that it becomes the exact ``Fraction`` it says; ``1e300`` is a
number as in YAML 1.2 and JSON (YAML 1.1 reads it as a string for want of a dot).

A number must be below ``10**SCENE_NUMBER_DIGITS`` in magnitude with at most
:data:`SCENE_DECIMALS_LIMIT` decimal places, checked before it is converted (so
``1e999999999`` is refused at once rather than expanded).  Problems are
collected, not raised one by one: each names its field, an item with a problem
is skipped, and building goes on, so that every problem of a file is reported
at once (the first one becomes the :class:`~apo_sym.errors.SceneFileError` of
:func:`~apo_sym.apo.scene_building.scene_from_data`).
"""

from __future__ import annotations

import json
import math
import numbers
import re
import sys
from collections.abc import Callable, Mapping, Sequence
from decimal import Decimal
from fractions import Fraction
from pathlib import Path
from typing import Any

import yaml

from apo_sym.apo.scene_spec import Number, ObservationNoise, Point
from apo_sym.errors import InputFileError, SceneFileError

__all__ = [
    "SCENE_DECIMALS_LIMIT",
    "SCENE_NUMBER_DIGITS",
    "SCENE_SIZE_LIMIT",
    "SCENE_VALUES_LIMIT",
    "read_scene_data",
]

#: Largest scene file read (bytes, or characters of a text).
SCENE_SIZE_LIMIT = 2**20
#: Most values in a scene (YAML aliases counted at every use: no "billion laughs").
SCENE_VALUES_LIMIT = 100_000
#: Scene numbers are below ``10**SCENE_NUMBER_DIGITS`` in magnitude.
SCENE_NUMBER_DIGITS = 12
#: Most decimal places of a scene number (every float's shortest repr fits: the
#: smallest, ``5e-324``, has 324).
SCENE_DECIMALS_LIMIT = 400


# --- text to data ------------------------------------------------------------------------


class _StrictSafeLoader(yaml.SafeLoader):
    """``yaml.SafeLoader`` that refuses duplicate mapping keys and deep nesting."""

    _depth = 0

    def compose_node(self, parent, index):  # type: ignore[no-untyped-def]
        from apo_sym._io import INPUT_DEPTH_LIMIT

        if self._depth >= INPUT_DEPTH_LIMIT:
            mark = self.peek_event().start_mark
            raise yaml.composer.ComposerError(
                None, None, f"nested deeper than {INPUT_DEPTH_LIMIT} levels", mark
            )
        self._depth += 1
        try:
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


def _construct_mapping(loader: _StrictSafeLoader, node: yaml.MappingNode, deep: bool = False):
    seen: set[Any] = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if not isinstance(key, str | int | float | Decimal | bool | None):
            raise yaml.constructor.ConstructorError(
                None,
                None,
                f"a mapping key must be a scalar, got a {type(key).__name__}",
                key_node.start_mark,
            )
        if key in seen:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {key!r}", key_node.start_mark
            )
        seen.add(key)
    return loader.construct_mapping(node, deep=deep)


_StrictSafeLoader.add_constructor(
    yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping
)


def _construct_decimal(loader: _StrictSafeLoader, node: yaml.ScalarNode) -> Decimal | float:
    """A YAML float as the exact decimal written (``0.1`` is 1/10, and a long decimal keeps
    every digit); infinities and NaN stay floats, refused later as not finite."""
    text = str(loader.construct_scalar(node)).replace("_", "")
    if text.lower().lstrip("+-") in (".inf", ".nan") or ":" in text:
        return loader.construct_yaml_float(node)
    return Decimal(text)


_StrictSafeLoader.add_constructor("tag:yaml.org,2002:float", _construct_decimal)
# YAML 1.1 wants a dot in a float, so ``1e300`` would be the string '1e300' (and the
# schema would say it is not a number): read it as YAML 1.2 and JSON do, a number
_StrictSafeLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?[0-9][0-9_]*[eE][-+]?[0-9]+$"),
    list("-+0123456789"),
)


def _refuse_constant(name: str) -> float:
    raise ValueError(f"{name} is not a number a scene may contain")


def _value_problem(exc: ValueError) -> str:
    if "integer string conversion" in str(exc):
        return f"an integer of more than {sys.get_int_max_str_digits()} digits (the limit)"
    return " ".join(str(exc).split())


def _yaml_problem(exc: yaml.YAMLError) -> str:
    """One readable line: where the parser stopped and why (no echoed source excerpt)."""
    mark = getattr(exc, "problem_mark", None)
    problem = getattr(exc, "problem", None) or str(exc)
    where = f"line {mark.line + 1} column {mark.column + 1}: " if mark is not None else ""
    return where + " ".join(problem.split())


def _parse_json(text: str, source: str) -> Any:
    try:
        return json.loads(text, parse_float=Decimal, parse_constant=_refuse_constant)
    except RecursionError:
        raise SceneFileError(f"{source}: malformed JSON: nested too deeply") from None
    except (json.JSONDecodeError, ValueError) as exc:
        raise SceneFileError(f"{source}: malformed JSON: {_value_problem(exc)}") from None


def _parse_yaml(text: str, source: str) -> Any:
    try:
        return yaml.load(text, Loader=_StrictSafeLoader)
    except yaml.YAMLError as exc:
        raise SceneFileError(f"{source}: malformed YAML: {_yaml_problem(exc)}") from None
    except RecursionError:
        raise SceneFileError(f"{source}: malformed YAML: nested too deeply") from None
    except ValueError as exc:  # an integer of more digits than Python reads
        raise SceneFileError(f"{source}: malformed YAML: {_value_problem(exc)}") from None


#: The text formats of a scene file: name -> parser ``(text, source) -> data``.
_PARSERS: dict[str, Callable[[str, str], Any]] = {"json": _parse_json, "yaml": _parse_yaml}


def read_scene_data(text: str, fmt: str = "yaml", source: str = "<text>") -> Any:
    """Parse the text of a scene file into plain data (no validation).

    Raises
    ------
    SceneFileError
        Malformed YAML/JSON or an unknown ``fmt``.

    Examples
    --------
    >>> read_scene_data("robot: {safe_height: 0.1}")
    {'robot': {'safe_height': Decimal('0.1')}}
    """
    from apo_sym._io import check_structure

    if len(text) > SCENE_SIZE_LIMIT:
        raise SceneFileError(f"{source}: larger than {SCENE_SIZE_LIMIT} characters; refused")
    if fmt not in _PARSERS:
        raise SceneFileError(f"{source}: unknown scene format {fmt!r} (expected 'yaml' or 'json')")
    data = _PARSERS[fmt](text, source)
    try:
        check_structure(data, source, values_limit=SCENE_VALUES_LIMIT)
    except InputFileError as exc:  # a scene file's problem is a SceneFileError
        raise SceneFileError(str(exc)) from None
    return data


def _format_of(path: Path) -> str:
    return "json" if path.suffix.lower() == ".json" else "yaml"


def _scene_file_text(path: Path) -> str:
    """The text of the scene file *path*, read with :data:`SCENE_SIZE_LIMIT`: a file too
    large or not UTF-8 is a :class:`~apo_sym.errors.SceneFileError` (what a scene
    file's problem is); an unreadable one an :class:`OSError`."""
    from apo_sym._io import read_text_limited

    try:
        return read_text_limited(path, SCENE_SIZE_LIMIT, "scene file")
    except InputFileError as exc:
        raise SceneFileError(str(exc)) from None


# --- numbers and problems ----------------------------------------------------------------


class _Problem(Exception):
    """A recorded problem: stop building the current item, go on with the next."""


class _Reader:
    """Reads the values of schema-valid data, recording every problem in :attr:`problems`.

    ``scale`` is the size of the file's length unit in inches, ``angle_unit`` its
    angle unit.
    """

    def __init__(self, source: str) -> None:
        self.source = source
        self.problems: list[str] = []
        self.scale = Fraction(1)
        self.angle_unit = "deg"

    def fail(self, field: str, problem: str) -> _Problem:
        """Record a problem of ``field``; the caller raises the result to skip the item."""
        message = f"{self.source}: {field}: {problem}"
        self.problems.append(message)
        return _Problem(message)

    def attempt(self, fn: Callable[..., Any], *args: Any) -> Any:
        """``fn(*args)``, or None when it recorded a problem."""
        try:
            return fn(*args)
        except _Problem:
            return None

    def number(self, value: Any, field: str) -> Fraction:
        """A file number as the exact rational written, bounded before it is converted."""
        if isinstance(value, numbers.Integral):  # NumPy's integers too, in data from Python
            value = int(value)
        elif isinstance(value, numbers.Real) and not isinstance(value, Decimal | Fraction):
            value = float(value)  # NumPy's floats: repr(np.float64(0.5)) is no decimal
        if isinstance(value, float) and not math.isfinite(value):
            raise self.fail(field, f"{value} is not a finite number")
        if isinstance(value, float):
            value = Decimal(repr(value))  # the decimal written in the file, not the binary float
        if isinstance(value, Decimal):
            self._check_decimal(value, field)
        elif abs(value) >= 10**SCENE_NUMBER_DIGITS:
            raise self.fail(field, f"an integer out of range (|x| < 1e{SCENE_NUMBER_DIGITS})")
        return Fraction(value)

    def _check_decimal(self, value: Decimal, field: str) -> None:
        if not value.is_finite():
            raise self.fail(field, f"{value} is not a finite number")
        # bound the size before converting: Fraction(Decimal("1e999999999")) would not end
        if not value.is_zero() and value.adjusted() >= SCENE_NUMBER_DIGITS:
            raise self.fail(field, f"{value:.6E} is out of range (|x| < 1e{SCENE_NUMBER_DIGITS})")
        exponent = value.as_tuple().exponent
        assert isinstance(exponent, int)
        if not value.is_zero() and -exponent > SCENE_DECIMALS_LIMIT:
            raise self.fail(
                field, f"{value:.6E} has more than {SCENE_DECIMALS_LIMIT} decimal places"
            )

    def length(self, value: Any, field: str) -> Fraction:
        """A length in inches."""
        return self.number(value, field) * self.scale

    def point(self, value: Sequence[Any], field: str) -> Point:
        """An ``[x, y]`` point in inches."""
        return (self.length(value[0], f"{field}[0]"), self.length(value[1], f"{field}[1]"))

    def noise(self, value: Mapping[str, Any]) -> ObservationNoise:
        """A file's ``observation_noise`` (planar or spatial): ``position`` in inches,
        ``angle`` in degrees; a bound left out keeps :class:`ObservationNoise`'s default.

        >>> r = _Reader("s")
        >>> r.scale = Fraction(5, 127)  # millimetres
        >>> r.noise({"position": Decimal("0.05")})
        ObservationNoise(position=Fraction(1, 508), angle=Fraction(1, 10))
        """
        default = ObservationNoise()
        position = default.position
        if "position" in value:
            position = self.length(value["position"], "observation_noise.position")
        angle = default.angle
        if "angle" in value:
            angle = self.number(value["angle"], "observation_noise.angle")
            if self.angle_unit == "rad":
                angle = Fraction(math.degrees(angle))
        return ObservationNoise(position, angle)


def _num(v: Number) -> str:
    """A number as a message shows it: an integer as such, anything else ``%g``."""
    if isinstance(v, Fraction):
        return str(v.numerator) if v.denominator == 1 else f"{float(v):g}"
    return f"{v:g}"
