"""The scene-file schema: what a scene file may say, as JSON Schema 2020-12.

Every field has a ``description``; the reference page :doc:`/scenefile` is
generated from them (``docs/_ext/sceneschema.py``).  A new shape primitive
needs an entry in ``$defs`` and in ``_SHAPE_PROPERTIES`` here, and its builder in
:mod:`apo_sym.apo.scene_shapes`; a new placement rule needs a property of the
pose here and its function in :mod:`apo_sym.apo.scene_rules`.

A document's violations are reported one line each, naming the field
(``parts[1].polygon``).  What every scene file of the family has -- the header, the
``units``, the ``observation_noise`` and the two tables -- and the wording of a
violation are defined here once; the spatial schema
(:mod:`apo_sym.apo3d.spatial_schema`) takes them from here.

Examples
--------
>>> sorted(SCENE_SCHEMA["$defs"]["pose"]["properties"])
['frame', 'offset', 'rest_on', 'side', 'theta', 'touch', 'turn', 'x', 'y']
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from fractions import Fraction
from typing import Any

import jsonschema
import jsonschema.exceptions

__all__ = [
    "ANGLE_UNITS",
    "LENGTH_UNITS",
    "MM_PER_INCH",
    "SCENE_FORMAT",
    "SCENE_SCHEMA",
]

#: The value of a scene file's ``format`` field.
SCENE_FORMAT = "apo-sym-scene"
#: Millimetres per inch, exactly (the international inch).
MM_PER_INCH = Fraction(254, 10)
#: Length units a scene may be written in, with their size in inches (exact).
LENGTH_UNITS: dict[str, Fraction] = {"inch": Fraction(1), "mm": 1 / MM_PER_INCH}
#: Angle units a scene may be written in.
ANGLE_UNITS = ("deg", "rad")


def _d(text: str, schema: dict[str, Any]) -> dict[str, Any]:
    """``schema`` with a description (the docs page is generated from them)."""
    return {"description": text, **schema}


def _object(properties: dict[str, Any], **rules: Any) -> dict[str, Any]:
    """A closed object: these ``properties`` only, then ``rules`` (``required``, ``oneOf``...)."""
    return {"type": "object", "properties": properties, **rules, "additionalProperties": False}


_NUMBER = {"type": "number"}
_POSITIVE = {"type": "number", "exclusiveMinimum": 0}


# --- the parts every scene file has (the spatial schema takes them from here) ----------
_HEADER = {
    "format": _d("the file format, this exact string", {"const": SCENE_FORMAT}),
    "version": _d("the format version", {"const": 1}),
}
_TABLES = _d(
    "both tables",
    _object(
        {"parts_table": {"$ref": "#/$defs/table"}, "work_table": {"$ref": "#/$defs/table"}},
        required=["parts_table", "work_table"],
    ),
)


def _units(note: str = "") -> dict[str, Any]:
    """The ``units`` property: a length unit alone, or a length and an angle unit; *note*
    ends its description.

    >>> _units()["oneOf"][0]
    {'enum': ['inch', 'mm']}
    """
    return _d(
        "units of every length and angle in the file (default inch and deg)" + note,
        {
            "oneOf": [
                {"enum": sorted(LENGTH_UNITS)},
                _object(
                    {"length": {"enum": sorted(LENGTH_UNITS)}, "angle": {"enum": list(ANGLE_UNITS)}}
                ),
            ]
        },
    )


def _observation_noise(bounds: str) -> dict[str, Any]:
    """The ``observation_noise`` property: a position and an angle bound, *bounds* saying
    of what and in which units."""
    return _d(
        f"how far observed and stored poses may be off: {bounds}; default 0.005 inch and "
        "0.1 degree",
        _object({"position": _POSITIVE, "angle": _POSITIVE}),
    )


# --- the planar scene file -------------------------------------------------------------
_FRICTION = {"type": "number", "minimum": 0}
_NAME_PATTERN = {"type": "string", "pattern": "^[A-Za-z_][A-Za-z0-9_.-]*$"}
_NAME = _d("a name: letters, digits, ``_ . -``", _NAME_PATTERN)
_NAME_REF = {"$ref": "#/$defs/name"}
_POINT_REF = {"$ref": "#/$defs/point"}
_EDGE = {"$ref": "#/$defs/edge"}
_POINT = _d(
    "``[x, y]`` (length unit)",
    {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2},
)
_EDGE_REF = _d(
    "an edge: ``body`` (its ``top`` edge) or ``body.edge``; body is a fixture or, for an "
    "observation, a part already assembled (for a storage pose, a part stored earlier in "
    "``parts``); edge is top, bottom, left, right, e<i> or a primitive's own edge name",
    _NAME_PATTERN,
)
_TURN = _d(
    "last: rotate by ``angle``, or in the ``sense`` ``ccw``/``cw`` ``until`` the "
    "part first touches an edge (a latch swung shut: no angle to solve), about "
    "``about``: ``[x, y]`` (table frame), ``origin`` (the part frame's origin, the "
    "default) or ``v<i>`` (vertex i)",
    _object(
        {
            "angle": _NUMBER,
            "until": _EDGE,
            "sense": {"enum": ["ccw", "cw"]},
            "about": {"oneOf": [_POINT_REF, {"type": "string", "pattern": "^(origin|v[0-9]+)$"}]},
        },
        oneOf=[
            {"required": ["angle"], "not": {"required": ["until"]}},
            {"required": ["until", "sense"], "not": {"required": ["angle"]}},
        ],
    ),
)
_POSE = _d(
    "a pose of a part: position of its frame and angle (CCW), optionally snapped by rules",
    _object(
        {
            "x": _d("x of the part frame's origin (length unit)", _NUMBER),
            "y": _d("y of the part frame's origin (length unit)", _NUMBER),
            "theta": _d("angle (angle unit, CCW); not with ``side``", _NUMBER),
            "frame": _d("name of a table frame ``x, y, theta`` are given in", _NAME_REF),
            "rest_on": _d(
                "snap: move along the edge's outward normal until the part rests on it", _EDGE
            ),
            "side": _d(
                "with ``rest_on``: the part's own edge that lies flat on it; sets the angle",
                {"type": "string", "pattern": "^[A-Za-z_][A-Za-z0-9_]*$"},
            ),
            "touch": _d(
                "with ``rest_on``: then slide along the resting edge until touching this edge",
                _EDGE,
            ),
            "offset": _d(
                "after snapping: move by ``[dx, dy]`` (e.g. lift a key frame off its contact)",
                _POINT_REF,
            ),
            "turn": _TURN,
        },
        dependentRequired={"side": ["rest_on"], "touch": ["rest_on"]},
    ),
)
_RECTANGLE = _d(
    "a ``width`` by ``height`` rectangle, centred on ``centre`` (default the origin) or with "
    "its lower-left corner at ``corner``",
    _object(
        {"width": _POSITIVE, "height": _POSITIVE, "centre": _POINT_REF, "corner": _POINT_REF},
        required=["width", "height"],
        **{"not": {"required": ["centre", "corner"]}},
    ),
)
_REGULAR = _d(
    "a regular polygon of ``sides`` sides on a circle of ``radius`` about ``centre`` (default "
    "the origin), one edge at the bottom, horizontal",
    _object(
        {
            "sides": {"type": "integer", "minimum": 3, "maximum": 64},
            "radius": _POSITIVE,
            "centre": _POINT_REF,
        },
        required=["sides", "radius"],
    ),
)
_LSHAPE = _d(
    "an L: a foot ``width`` long and ``thickness`` thick, with an upright ``height`` tall "
    "(``upright_thickness`` thick, default ``thickness``) at its left end; the outer corner "
    "at ``corner`` (default the origin)",
    _object(
        {
            "width": _POSITIVE,
            "height": _POSITIVE,
            "thickness": _POSITIVE,
            "upright_thickness": _POSITIVE,
            "corner": _POINT_REF,
        },
        required=["width", "height", "thickness"],
    ),
)
_SHAPES = ("polygon", "rectangle", "regular_polygon", "l_shape")
_SHAPE_PROPERTIES = {
    "polygon": _d(
        "vertex list ``[[x, y], ...]`` (either orientation)", {"$ref": "#/$defs/polygon"}
    ),
    "rectangle": {"$ref": "#/$defs/rectangle"},
    "regular_polygon": {"$ref": "#/$defs/regular_polygon"},
    "l_shape": {"$ref": "#/$defs/l_shape"},
}
_ONE_SHAPE = {"oneOf": [{"required": [s]} for s in _SHAPES]}
_FIXTURE = _d(
    "a named fixed body: exactly one of ``polygon``, ``rectangle``, ``regular_polygon``, "
    "``l_shape`` (table frame, or the named ``frame``)",
    _object(
        {
            "name": _NAME_REF,
            **_SHAPE_PROPERTIES,
            "frame": _d("a table frame the shape is given in", _NAME_REF),
            "friction": _d(
                "its own Coulomb friction coefficient (default the scene's ``friction``); "
                "a pair of bodies takes the larger of their two",
                _FRICTION,
            ),
        },
        required=["name"],
        **_ONE_SHAPE,
    ),
)
_FRAME = _d(
    "a named frame: ``x, y`` and ``theta`` (a multiple of 90 degrees, so that it is exact) "
    "in the table frame",
    _object({"x": _NUMBER, "y": _NUMBER, "theta": _NUMBER}),
)
_TABLE = _d(
    "a table: its frame's origin in the robot frame, its top outline and fixtures",
    _object(
        {
            "origin": _d("the table frame's origin in the robot frame", _POINT_REF),
            "outline": _d(
                "the table top (table frame): a vertex list or one shape",
                {
                    "oneOf": [
                        {"$ref": "#/$defs/polygon"},
                        _object(dict(_SHAPE_PROPERTIES), **_ONE_SHAPE),
                    ]
                },
            ),
            "frames": _d(
                "named frames on this table",
                {
                    "type": "object",
                    "propertyNames": _NAME_REF,
                    "additionalProperties": {"$ref": "#/$defs/frame"},
                },
            ),
            "fixtures": _d(
                "the fixed environment on the table",
                {"type": "array", "items": {"$ref": "#/$defs/fixture"}},
            ),
        },
        required=["origin", "outline"],
    ),
)
_UNITS = _units("; ``inch`` or ``mm`` alone set the length")
_ROBOT = _d(
    "the manipulator",
    _object(
        {
            "arm": _d("manipulator number used in the program", {"type": "integer", "minimum": 1}),
            "safe_height": _d("Z of free motion above everything (length unit)", _POSITIVE),
            "grasp_height": _d("Z of the gripper holding a part on a table", _POSITIVE),
            "gripper_radius": _d(
                "the fingers' footprint around a grasp point (default 0.25 inch)",
                {"type": "number", "minimum": 0},
            ),
            "max_penetration": _d(
                "the deepest penetration the execution check accepts (default 0.01 inch, "
                "the robot's step; the program's rounding puts a part up to about 0.007 "
                "inch off its planned pose)",
                {"type": "number", "minimum": 0},
            ),
            "resolution": _d(
                "the robot's step: program positions are multiples of it, and the check "
                "places a part only to within 0.6 of it (default and largest 0.01 inch, the "
                "paper's RobotWorld; at least 1e-6 inch, written to the micro-inch)",
                {"type": "number", "exclusiveMinimum": 0},
            ),
        },
        required=["arm", "safe_height", "grasp_height"],
    ),
)
_GRASPS = _d(
    "grasp points (part frame); default: one at the centroid",
    {
        "type": "array",
        "minItems": 1,
        "items": _object(
            {"x": _NUMBER, "y": _NUMBER, "angle": _d("direction of the gripper jaws", _NUMBER)},
            required=["x", "y"],
        ),
    },
)
_PART = _d(
    "a part: a name, exactly one shape (part frame), grasps and storage pose",
    _object(
        {
            "name": _NAME_REF,
            **_SHAPE_PROPERTIES,
            "grasps": _GRASPS,
            "storage": _d("the pose on the parts table (table frame)", {"$ref": "#/$defs/pose"}),
            "friction": _d(
                "its own Coulomb friction coefficient (default the scene's ``friction``); "
                "a pair of bodies takes the larger of their two, and so does the part and "
                "a table",
                _FRICTION,
            ),
        },
        required=["name", "storage"],
        **_ONE_SHAPE,
    ),
)
_OBSERVATION = _object(
    {
        "part": _d("the part's name", _NAME_REF),
        "frames": _d(
            "observed key-frame poses at the work table (table frame); the last is the final pose",
            {"type": "array", "minItems": 1, "items": {"$ref": "#/$defs/pose"}},
        ),
    },
    required=["part", "frames"],
)

#: JSON Schema (2020-12) of a scene file; every field has a ``description``
#: (the reference page :doc:`/scenefile` is generated from it).
SCENE_SCHEMA: dict[str, Any] = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "title": "apo-sym scene file",
    "type": "object",
    "$defs": {
        "name": _NAME,
        "point": _POINT,
        "polygon": _d(
            "``[[x, y], ...]``, at least 3 vertices",
            {"type": "array", "items": _POINT_REF, "minItems": 3},
        ),
        "edge": _EDGE_REF,
        "pose": _POSE,
        "rectangle": _RECTANGLE,
        "regular_polygon": _REGULAR,
        "l_shape": _LSHAPE,
        "fixture": _FIXTURE,
        "frame": _FRAME,
        "table": _TABLE,
    },
    "properties": {
        **_HEADER,
        "units": _UNITS,
        "robot": _ROBOT,
        "workspace": _d(
            "what lies between the tables",
            _object(
                {
                    "obstacles": _d(
                        "tall obstacles the global path goes around (robot frame)",
                        {"type": "array", "items": {"$ref": "#/$defs/fixture"}},
                    )
                }
            ),
        ),
        "tables": _TABLES,
        "parts": _d(
            "the manipulated parts, at least one",
            {"type": "array", "minItems": 1, "items": _PART},
        ),
        "observation_noise": _observation_noise(
            "bounds on each coordinate's error (file length unit) and on the angle's "
            "(file angle unit)"
        ),
        "friction": _d(
            "Coulomb friction coefficient (>= 0) of every body -- parts, fixtures, "
            "obstacles, the tables' tops -- that gives none of its own; default 0.3 "
            "between bodies and 0.25 between a part and a table (used by the physics run)",
            _FRICTION,
        ),
        "observations": _d(
            "assembly order, one entry per manipulated part",
            {"type": "array", "minItems": 1, "items": _OBSERVATION},
        ),
    },
    "required": ["format", "version", "robot", "tables", "parts", "observations"],
    "additionalProperties": False,
}

_VALIDATOR = jsonschema.Draft202012Validator(SCENE_SCHEMA)
_DECIMAL_REPR = re.compile(r"Decimal\('([^']*)'\)")


def _field(path: Sequence[Any]) -> str:
    """A schema path as the scene's field name: ``parts[1].polygon``."""
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out or "(top level)"


def _message(error: jsonschema.exceptions.ValidationError) -> str:
    """The schema's message with decimals shown as written (``1.5``, not ``Decimal('1.5')``)."""
    message = _DECIMAL_REPR.sub(r"\1", error.message)
    return message if len(message) <= 300 else message[:280] + " ..."


def _line(source: str, error: jsonschema.exceptions.ValidationError) -> str:
    return f"{source}: {_field(error.absolute_path)}: {_message(error)}"


def _first_schema_problem(data: Any, source: str) -> str | None:
    """The line of the violation that best explains why ``data`` is invalid, or None.

    Examples
    --------
    >>> _first_schema_problem({"format": "apo-sym-scene"}, "s")
    "s: (top level): 'version' is a required property"
    """
    error = jsonschema.exceptions.best_match(_VALIDATOR.iter_errors(data))
    return None if error is None else _line(source, error)


def _schema_problems(data: Any, source: str) -> list[str]:
    """One line per schema violation, the most specific error of each field first."""
    out = []
    for error in sorted(_VALIDATOR.iter_errors(data), key=lambda e: list(map(str, e.path))):
        out.append(_line(source, jsonschema.exceptions.best_match([error])))
    return out
