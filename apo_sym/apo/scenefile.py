"""Scene files for Assembly Plan from Observation: YAML or JSON, schema-checked.

A scene file describes one observed assembly (paper section 4): the polygons of
the parts and of the fixed environment on the two tables, where each part is
stored on the parts table, its predefined grasp points, the robot's heights,
and, in assembly order, the observed key-frame poses of each manipulated part
at the work table (the last key frame is the final pose).  The field-by-field
reference, generated from :data:`SCENE_SCHEMA`, is :doc:`/scenefile`.

Loading is safe (``yaml.safe_load`` with duplicate keys refused; ``json`` with
NaN refused) and every file is validated against :data:`SCENE_SCHEMA` (JSON
Schema 2020-12), then checked for what a schema cannot say (unique and known
names, simple polygons, heights).  :func:`scene_from_data` raises one
:class:`~apo_sym.errors.SceneFileError` whose message names the field, e.g.
``parts[1].polygon``; :func:`check_scene_data` collects *every* problem, one
line each, and adds the geometric checks of :func:`scene_problems` (parts
inside their tables, grasps inside parts, nothing overlapping at storage).

**Numbers are exact.**  A decimal ``0.1`` in the file becomes ``Fraction(1, 10)``,
never the binary float nearest to it.  Lengths in millimetres become inches
exactly (``25.4 mm = 1 inch``), so ``units: {length: mm}`` changes no contact.
Angles stay as written (degrees or radians, :class:`ObservedPose`); a rotation
by a multiple of 90 degrees is exact, and so is every rotation a placement
rule computes (``rest_on`` with ``side``) when its cosine and sine are rational.
Where a computed value cannot be rational, it is a ``float`` (never a
``Fraction`` that only looks exact), and the planner's fine localisation makes
the pose exact from its contacts.

**Bounded input.**  A number must be below ``1e12`` in magnitude with at most 400
decimal places (checked before it is converted, so ``1e999999999`` is refused
at once rather than expanded), and a file is at most 1 MiB, nested at most 100
levels, with at most 100,000 values (YAML aliases counted at every use).

**Writing scenes without solving anything.**  Besides vertex lists, a polygon
may be a primitive (``rectangle``, ``regular_polygon``, ``l_shape``) given by
its dimensions; tables may declare named ``frames`` that poses and fixtures
are given in; and a pose may be *snapped*: ``rest_on: shelf.top`` moves the
part along that edge's normal until it rests on the edge, ``side: bottom``
also turns it so that its own bottom edge lies flat on it (no angle to solve),
``touch: post.left`` slides it along the resting edge until it touches a
second edge, and ``turn: {until: catch.bottom, sense: ccw, about: v0}`` swings
it about a vertex until it first touches an edge.  Edge names are ``top``,
``bottom``, ``left``, ``right`` (the outermost horizontal or vertical edge
facing that way), ``e0``, ``e1``, ... (edge ``i`` runs from vertex ``i`` to
vertex ``i + 1``, counter-clockwise) and the extra names of a primitive
(``l_shape``: ``foot_top``, ``inner``).

Where things are: the schema in :mod:`~apo_sym.apo.scene_schema`, the spec
dataclasses in :mod:`~apo_sym.apo.scene_spec`, text to data and exact numbers
in :mod:`~apo_sym.apo.scene_reading`, the shape primitives and edge names in
:mod:`~apo_sym.apo.scene_shapes`, the placement rules in
:mod:`~apo_sym.apo.scene_rules`, building and the entry points in
:mod:`~apo_sym.apo.scene_building` and the geometric checks in
:mod:`~apo_sym.apo.scene_checks`.  This module holds the two example scenes and
re-exports every public name of those modules.

Examples
--------
>>> spec = scene_from_data(EXAMPLE_MINIMAL_SCENE)
>>> [p.name for p in spec.parts], spec.observations[0].final
(['block'], ObservedPose(x=Fraction(2, 1), y=Fraction(1, 1), theta=Fraction(0, 1)))

A peg resting in a slot, in millimetres, placed by rules instead of numbers:

>>> spec = parse_scene_text(EXAMPLE_STARTER_SCENE, source="starter.yaml")
>>> peg = spec.observations[0].final
>>> peg.x, peg.y, peg.theta
(Fraction(4, 1), Fraction(2, 1), Fraction(0, 1))
"""

from __future__ import annotations

from typing import Any

# Every name of the format, re-exported from the module of its concern.
from apo_sym.apo import (
    scene_building,
    scene_checks,
    scene_reading,
    scene_rules,
    scene_schema,
    scene_shapes,
    scene_spec,
)
from apo_sym.apo.scene_building import *  # noqa: F403
from apo_sym.apo.scene_checks import *  # noqa: F403
from apo_sym.apo.scene_reading import *  # noqa: F403
from apo_sym.apo.scene_rules import *  # noqa: F403
from apo_sym.apo.scene_schema import *  # noqa: F403
from apo_sym.apo.scene_schema import SCENE_FORMAT
from apo_sym.apo.scene_shapes import *  # noqa: F403
from apo_sym.apo.scene_spec import *  # noqa: F403

__all__ = ["EXAMPLE_MINIMAL_SCENE", "EXAMPLE_STARTER_SCENE"]
__all__ += scene_building.__all__
__all__ += scene_checks.__all__
__all__ += scene_reading.__all__
__all__ += scene_rules.__all__
__all__ += scene_schema.__all__
__all__ += scene_shapes.__all__
__all__ += scene_spec.__all__

#: A small valid scene (one block placed against a fence), used in examples and tests.
EXAMPLE_MINIMAL_SCENE: dict[str, Any] = {
    "format": SCENE_FORMAT,
    "version": 1,
    "robot": {"arm": 1, "safe_height": 3, "grasp_height": 1},
    "tables": {
        "parts_table": {
            "origin": [0, 0],
            "outline": [[0, 0], [10, 0], [10, 10], [0, 10]],
            "fixtures": [{"name": "fence", "polygon": [[0, 0], [10, 0], [10, 1], [0, 1]]}],
        },
        "work_table": {
            "origin": [20, 0],
            "outline": [[0, 0], [10, 0], [10, 10], [0, 10]],
            "fixtures": [{"name": "base", "polygon": [[0, 0], [10, 0], [10, 0.5], [0, 0.5]]}],
        },
    },
    "parts": [
        {
            "name": "block",
            "polygon": [[-1, -0.5], [1, -0.5], [1, 0.5], [-1, 0.5]],
            "grasps": [{"x": 0, "y": 0}],
            "storage": {"x": 3, "y": 1.5, "theta": 0},
        }
    ],
    "observations": [{"part": "block", "frames": [{"x": 2, "y": 1, "theta": 0}]}],
}

#: A starter scene (``apo-sym plan --example``): a peg put into a slot, in millimetres,
#: every pose placed by a rule instead of a number.
EXAMPLE_STARTER_SCENE = """\
# A starter scene: a peg is taken from a shelf and put into a slot.
# Plan it with `apo-sym plan scene.yaml`, check it with `apo-sym validate scene.yaml`.
format: apo-sym-scene
version: 1
units: {length: mm, angle: deg}   # every length below is in mm, angles in degrees

robot: {arm: 1, safe_height: 101.6, grasp_height: 25.4}

tables:
  parts_table:
    origin: [0, 0]                # table frame origin in the robot frame
    outline: {rectangle: {width: 254, height: 203.2, corner: [0, 0]}}
    fixtures:
      - {name: shelf, rectangle: {width: 254, height: 25.4, corner: [0, 0]}}
  work_table:
    origin: [381, 0]
    outline: {rectangle: {width: 254, height: 203.2, corner: [0, 0]}}
    fixtures:
      # a slot 25.4 mm wide and 12.7 mm deep between two blocks, for a 19.05 mm peg
      - {name: left_block, rectangle: {width: 88.9, height: 38.1, corner: [0, 0]}}
      - {name: right_block, rectangle: {width: 139.7, height: 38.1, corner: [114.3, 0]}}
      - {name: slot_floor, rectangle: {width: 25.4, height: 25.4, corner: [88.9, 0]}}

parts:
  - name: peg
    rectangle: {width: 19.05, height: 50.8}  # centred on the part frame's origin
    storage: {x: 50.8, rest_on: shelf, side: bottom}
    # grasps: [{x: 0, y: 0}]    # the default: one grasp at the centroid

observations:
  - part: peg
    frames:
      # above the slot, then down into it, resting on its floor: only x is given
      - {x: 101.6, rest_on: slot_floor, side: bottom, offset: [0, 25.4]}
      - {x: 101.6, rest_on: slot_floor, side: bottom}
"""
