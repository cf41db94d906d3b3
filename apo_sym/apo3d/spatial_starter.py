"""The commented starter spatial scene that ``apo-sym plan --example --spatial`` prints.

A block, in millimetres, taken from the parts table, put down on a plate and slid
back against a wall, every pose placed by a rule (``rest_on``, ``touch``) rather than
a number; it validates and plans under ``--strict``:

>>> from apo_sym.apo3d import parse_spatial_scene_text, plan_spatial_scene
>>> spec = parse_spatial_scene_text(EXAMPLE_SPATIAL_STARTER, source="scene.yaml")
>>> spec.units[0], [p.name for p in spec.parts]
('mm', ['block'])
>>> plan = plan_spatial_scene(spec, strict=True)
>>> [f.state_name for f in plan.model.tasks[0].frames]
['S', 'A2', 'B3']
"""

from __future__ import annotations

__all__ = ["EXAMPLE_SPATIAL_STARTER"]

#: The starter spatial scene (``apo-sym plan --example --spatial``): YAML text, in mm,
#: commented.
EXAMPLE_SPATIAL_STARTER = """\
# A starter spatial scene: a block is taken from the parts table, put down on a plate
# and slid back against a wall.  Plan it with `apo-sym plan scene.yaml`, check it with
# `apo-sym validate scene.yaml`; `apo-sym plan --schema --spatial` gives the output's
# schema.  docs/scenefile3d.rst describes every field.
format: apo-sym-scene
version: 1
space: 3d                         # z up, gravity along -z
units: {length: mm, angle: deg}   # every length below is in mm, angles in degrees
observation_noise: {position: 0.05, angle: 0.1}   # the worst error of an observed pose

tables:
  parts_table:
    origin: [0, 0, 0]             # table frame origin in the robot frame
    solid: {box: {size: [250, 250, 20], corner: [0, 0, -20]}}   # its top is z = 0
  work_table:
    origin: [500, 0, 0]
    solid: {box: {size: [250, 250, 20], corner: [0, 0, -20]}}
    fixtures:
      - name: plate               # 10 mm thick, its top is z = 10
        box: {size: [150, 150, 10], corner: [0, 0, 0]}
      - name: wall                # its front face (-y) is the plane y = 120
        box: {size: [150, 20, 60], corner: [0, 120, 10]}

parts:
  - name: block                   # 40 x 30 x 20, its frame at its centre
    box: {size: [40, 30, 20]}
    storage: {x: 80, y: 80, rest_on: table}

observations:
  - part: block
    frames:
      - {x: 60, y: 60, z: 80}                              # above the plate
      - {x: 60, y: 60, rest_on: plate.top}                 # down on the plate
      - {x: 60, y: 60, rest_on: plate.top, touch: wall.front}   # slid back to the wall
"""
