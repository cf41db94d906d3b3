"""The schema of a spatial (3-D) scene file, as JSON Schema 2020-12.

A spatial scene is a scene file of the same family as the planar one (``format:
apo-sym-scene``, ``version: 1``, ``units``) that says ``space: 3d``.  Bodies are
solids (:mod:`apo_sym.apo3d.spatial_shapes`), poses are positions ``x, y, z`` and a
rotation (roll–pitch–yaw or a quaternion), and gravity is along −z of each table
frame.  Every field has a ``description``; :doc:`/scenefile3d` documents the format.

Examples
--------
>>> sorted(SPATIAL_SCENE_SCHEMA["$defs"]["pose"]["properties"])
['offset', 'quaternion', 'rest_on', 'rpy', 'touch', 'x', 'y', 'z']
>>> is_spatial_scene({"format": "apo-sym-scene", "space": "3d"})
True
"""

from __future__ import annotations

from typing import Any

import jsonschema
import jsonschema.exceptions

from apo_sym.apo.scene_schema import (
    _HEADER,
    _NUMBER,
    _POSITIVE,
    _TABLES,
    _d,
    _field,
    _message,
    _object,
    _observation_noise,
    _units,
)

__all__ = ["SPACE_3D", "SPATIAL_SCENE_SCHEMA", "is_spatial_scene"]

#: The value of the ``space`` field that makes a scene file spatial.
SPACE_3D = "3d"


def _numbers(n: int, what: str) -> dict[str, Any]:
    return _d(what, {"type": "array", "items": {"type": "number"}, "minItems": n, "maxItems": n})


_NAME_PATTERN = {"type": "string", "pattern": "^[A-Za-z_][A-Za-z0-9_-]*$"}
_FACE_PATTERN = {"type": "string", "pattern": "^[A-Za-z_][A-Za-z0-9_-]*([.][A-Za-z0-9_]+)?$"}
_POINT3 = _numbers(3, "``[x, y, z]`` (length unit)")
_POINT2 = _numbers(2, "``[x, y]`` (length unit)")
_FACE = _d(
    "a face: ``body`` (its ``top`` face) or ``body.face``; body is ``table`` (the table "
    "itself), a fixture or a part placed before (for an observation, a part already "
    "assembled); face is top, bottom, left (−x), right (+x), front (−y), back (+y) — the "
    "outermost face whose outward normal is that axis — or f<i> (face i of the body's "
    "pieces, counted piece after piece)",
    _FACE_PATTERN,
)
_POSE = _d(
    "a pose of a body: position of its frame and rotation, optionally snapped by rules",
    _object(
        {
            "x": _d("x of the body frame's origin (length unit)", _NUMBER),
            "y": _d("y of the body frame's origin (length unit)", _NUMBER),
            "z": _d(
                "z of the body frame's origin (length unit); may be left out with ``rest_on``",
                _NUMBER,
            ),
            "rpy": _numbers(
                3,
                "roll, pitch, yaw (angle unit): rotations about the fixed x, then y, then z "
                "axis; exact for multiples of 90 degrees",
            ),
            "quaternion": _numbers(
                4,
                "``[w, x, y, z]``, any non-zero one (it is normalised exactly: a rational "
                "quaternion gives an exact rotation)",
            ),
            "rest_on": _d(
                "snap: move along the face's outward normal until the body rests on it",
                {"$ref": "#/$defs/face"},
            ),
            "touch": _d(
                "with ``rest_on``: then slide in the resting plane towards this face until "
                "touching it",
                {"$ref": "#/$defs/face"},
            ),
            "offset": _d(
                "after snapping: move by ``[dx, dy, dz]`` (e.g. lift a key frame off its contact)",
                {"$ref": "#/$defs/point3"},
            ),
        },
        required=["x", "y"],
        anyOf=[{"required": ["z"]}, {"required": ["rest_on"]}],
        dependentRequired={"touch": ["rest_on"]},
        **{"not": {"required": ["rpy", "quaternion"]}},
    ),
)
_FIXED_POSE = _d(
    "where a fixture's shape is put (table frame): ``x, y, z`` and ``rpy`` or "
    "``quaternion`` as in a pose, no rules",
    _object(
        {
            "x": _NUMBER,
            "y": _NUMBER,
            "z": _NUMBER,
            "rpy": _numbers(3, "roll, pitch, yaw (angle unit)"),
            "quaternion": _numbers(4, "``[w, x, y, z]``"),
        },
        **{"not": {"required": ["rpy", "quaternion"]}},
    ),
)
_SHAPE_DEFS: dict[str, Any] = {
    "box": _d(
        "a box of ``size`` ``[dx, dy, dz]``, centred on ``centre`` (default the origin) or with "
        "its lowest corner at ``corner``",
        _object(
            {
                "size": _numbers(3, "edge lengths"),
                "centre": {"$ref": "#/$defs/point3"},
                "corner": {"$ref": "#/$defs/point3"},
            },
            required=["size"],
            **{"not": {"required": ["centre", "corner"]}},
        ),
    ),
    "prism": _d(
        "a simple polygon of the plane z = ``base`` (default 0) extruded up by ``height``; a "
        "non-convex one is cut into triangles (exact ear clipping), each one convex piece",
        _object(
            {
                "polygon": {"type": "array", "items": {"$ref": "#/$defs/point2"}, "minItems": 3},
                "height": _POSITIVE,
                "base": _NUMBER,
            },
            required=["polygon", "height"],
        ),
    ),
    "regular_prism": _d(
        "a regular polygon of ``sides`` sides on a circle of ``radius`` about the z axis (one "
        "edge parallel to x, at the bottom: −y), from z = ``base`` (default 0) up by ``height``",
        _object(
            {
                "sides": {"type": "integer", "minimum": 3, "maximum": 64},
                "radius": _POSITIVE,
                "height": _POSITIVE,
                "base": _NUMBER,
            },
            required=["sides", "radius", "height"],
        ),
    ),
    "wedge": _d(
        "a right wedge: ``length`` along x, ``width`` along y, ``height`` along z at x = 0, "
        "sloping down to nothing at x = length; its corner at ``corner`` (default the origin)",
        _object(
            {
                "length": _POSITIVE,
                "width": _POSITIVE,
                "height": _POSITIVE,
                "corner": {"$ref": "#/$defs/point3"},
            },
            required=["length", "width", "height"],
        ),
    ),
    "hull": _d(
        "the convex hull of ``[[x, y, z], ...]`` (at least 4 points not on one plane)",
        {"type": "array", "items": {"$ref": "#/$defs/point3"}, "minItems": 4},
    ),
    "mesh": _d(
        "a closed, consistently oriented triangle mesh file (``.stl`` or ``.obj``, read with "
        "trimesh) in the length unit, times ``scale``; the path is relative to the scene "
        "file; a convex mesh is one piece, a non-convex one is split exactly into convex "
        "pieces by its face planes",
        _object(
            {"file": {"type": "string", "minLength": 1}, "scale": _POSITIVE}, required=["file"]
        ),
    ),
}
_SHAPES = (*_SHAPE_DEFS, "union")
_ONE_SHAPE = {"oneOf": [{"required": [s]} for s in _SHAPES]}
_SHAPE_PROPERTIES: dict[str, Any] = {s: {"$ref": f"#/$defs/{s}"} for s in _SHAPE_DEFS}
_SHAPE_PROPERTIES["union"] = _d(
    "a union of shapes (each convex or cut into convex pieces), in one body frame",
    {"type": "array", "minItems": 1, "items": {"$ref": "#/$defs/shape"}},
)
_SHAPE = _d("exactly one shape", _object(dict(_SHAPE_PROPERTIES), **_ONE_SHAPE))
_FIXTURE = _d(
    "a named fixed solid: exactly one shape, optionally placed by ``pose`` (table frame)",
    _object(
        {"name": {"$ref": "#/$defs/name"}, **_SHAPE_PROPERTIES, "pose": _FIXED_POSE},
        required=["name"],
        **_ONE_SHAPE,
    ),
)
_TABLE = _d(
    "a table: its frame's origin in the robot frame, the table itself as a solid (named "
    "``table``; its top is usually the plane z = 0) and its fixtures",
    _object(
        {
            "origin": _d("the table frame's origin in the robot frame", {"$ref": "#/$defs/point3"}),
            "solid": _d("the table's own solid (table frame)", {"$ref": "#/$defs/shape"}),
            "fixtures": _d(
                "the fixed environment on the table",
                {"type": "array", "items": {"$ref": "#/$defs/fixture"}},
            ),
        },
        required=["origin", "solid"],
    ),
)
_PART = _d(
    "a part: a name, exactly one shape (part frame) and its storage pose",
    _object(
        {
            "name": {"$ref": "#/$defs/name"},
            **_SHAPE_PROPERTIES,
            "storage": _d("the pose on the parts table (table frame)", {"$ref": "#/$defs/pose"}),
        },
        required=["name", "storage"],
        **_ONE_SHAPE,
    ),
)
_OBSERVATION = _object(
    {
        "part": _d("the part's name", {"$ref": "#/$defs/name"}),
        "frames": _d(
            "observed key-frame poses at the work table (table frame); the last is the final pose",
            {"type": "array", "minItems": 1, "items": {"$ref": "#/$defs/pose"}},
        ),
    },
    required=["part", "frames"],
)
_ROBOT = _d(
    "the robot; every field optional, the defaults are the planar robot's",
    _object(
        {
            "resolution": _d(
                "the robot's step: program positions are multiples of it (length unit; "
                "default and largest 0.01 inch, at least 1e-6 inch)",
                _POSITIVE,
            ),
            "max_penetration": _d(
                "the deepest penetration the execution check accepts (length unit; "
                "default 0.01 inch)",
                {"type": "number", "minimum": 0},
            ),
            "safe_height": _d(
                "the height (robot frame, length unit) the part's frame is carried at in a "
                "global move; default the highest body plus the part's reach plus 1 inch, "
                "and never lower than the highest body plus the part's reach",
                _POSITIVE,
            ),
            "detach_distance": _d(
                "how far (length unit) a stored part is taken off its storage contacts, "
                "along the sum of their normals, before it is lifted; default 0.5 inch",
                _POSITIVE,
            ),
        }
    ),
)

#: JSON Schema (2020-12) of a spatial scene file (``space: 3d``).
SPATIAL_SCENE_SCHEMA: dict[str, Any] = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "title": "apo-sym spatial scene file",
    "type": "object",
    "$defs": {
        "name": _d("a name: letters, digits, ``_ -``", _NAME_PATTERN),
        "point2": _POINT2,
        "point3": _POINT3,
        "face": _FACE,
        "pose": _POSE,
        "shape": _SHAPE,
        **_SHAPE_DEFS,
        "fixture": _FIXTURE,
        "table": _TABLE,
    },
    "properties": {
        **_HEADER,
        "space": _d("``3d``: a spatial scene (z up, gravity along −z)", {"const": SPACE_3D}),
        "units": _units(),
        "tables": _TABLES,
        "parts": _d(
            "the manipulated parts, at least one", {"type": "array", "minItems": 1, "items": _PART}
        ),
        "observation_noise": _observation_noise(
            "a bound on each coordinate's error (length unit) and on the rotation angle's "
            "(angle unit)"
        ),
        "observations": _d(
            "assembly order, one entry per manipulated part",
            {"type": "array", "minItems": 1, "items": _OBSERVATION},
        ),
        "robot": _ROBOT,
    },
    "required": ["format", "version", "space", "tables", "parts", "observations"],
    "additionalProperties": False,
}

_VALIDATOR = jsonschema.Draft202012Validator(SPATIAL_SCENE_SCHEMA)


def is_spatial_scene(data: Any) -> bool:
    """True when parsed scene data declares a ``space`` (whatever else it says).

    Only ``space: 3d`` is valid, but a planar scene has no ``space`` at all, so a
    scene saying ``space: 4d`` is checked as a spatial one and told that space must
    be 3d (not that a planar scene's ``robot`` is missing).

    >>> is_spatial_scene({"space": "4d"}), is_spatial_scene({"robot": {}})
    (True, False)
    """
    return isinstance(data, dict) and "space" in data


def _plain(error: jsonschema.exceptions.ValidationError) -> str | None:
    """A plainer message for the spatial schema's own combinations, or None."""
    if error.validator == "const" and list(error.absolute_path) == ["space"]:
        return f"space must be {SPACE_3D} (a planar scene leaves space out), not {error.instance!r}"
    if error.validator == "anyOf" and {"z", "rest_on"} <= set(error.schema.get("properties", {})):
        return "give z, or rest_on to snap it onto a face"
    if error.validator == "not" and error.validator_value == {"required": ["rpy", "quaternion"]}:
        return "give rpy or quaternion, not both"
    if error.validator == "oneOf" and isinstance(error.instance, dict):
        keys = [k for k in _SHAPES if k in error.instance]
        if len(keys) != 1 and all("required" in o for o in error.validator_value):
            got = ", ".join(keys) or "none"
            return f"exactly one shape of {', '.join(_SHAPES)} (got {got})"
    return None


def _schema_problems(data: Any, source: str) -> list[str]:
    """One line per schema violation (the most specific error of each), field named.

    >>> _schema_problems({"format": "apo-sym-scene", "version": 1, "space": "3d"}, "s")[0]
    "s: (top level): 'tables' is a required property"
    """
    try:
        errors = sorted(_VALIDATOR.iter_errors(data), key=lambda e: list(map(str, e.path)))
    except ArithmeticError:  # data from Python holding Decimal("sNaN"): no comparison works
        return [f"{source}: (top level): a number that cannot be compared (a signalling NaN)"]
    out = []
    for error in errors:
        best = jsonschema.exceptions.best_match([error])
        message = _plain(best) or _plain(error) or _message(best)
        out.append(f"{source}: {_field(best.absolute_path)}: {message}")
    return out
