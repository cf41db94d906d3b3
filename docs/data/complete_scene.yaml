# A scene that uses every field of the format: units, a workspace obstacle, named
# frames, fixtures given as shapes in a frame, the three shape primitives, grasps
# with a jaw angle, poses placed by rules (rest_on, side, offset), and friction.
format: apo-sym-scene
version: 1
units: {length: inch, angle: deg}
friction: 0.3                      # Coulomb coefficient of every body and the tables

robot:
  arm: 1
  safe_height: 5
  grasp_height: 1
  gripper_radius: 0.2
  max_penetration: 0.01            # the deepest penetration the check accepts

workspace:
  obstacles:                       # robot frame
    - {name: column, rectangle: {width: 2, height: 6, corner: [15, 1]}}

tables:
  parts_table:
    origin: [1, 1]
    outline: {rectangle: {width: 12, height: 8, corner: [0, 0]}}
    fixtures:
      - {name: shelf, rectangle: {width: 12, height: 1, corner: [0, 0]}}
  work_table:
    origin: [19, 1]
    outline: [[0, 0], [10, 0], [10, 8], [0, 8]]
    frames:
      plate_corner: {x: 1, y: 0}   # where the base plate starts
    fixtures:
      - {name: base, frame: plate_corner, rectangle: {width: 8, height: 1, corner: [0, 0]}}

parts:
  - name: bracket                  # an L: foot 3 x 0.5, upright 0.5 thick, 2 tall
    l_shape: {width: 3, height: 2, thickness: 0.5}
    grasps: [{x: 2, y: 0.25, angle: 90}]
    storage: {x: 1, rest_on: shelf, side: bottom}
  - name: nut                      # a hexagon, 0.6 inch to its corners
    regular_polygon: {sides: 6, radius: 0.6}
    storage: {x: 6, rest_on: shelf, side: bottom}
  - name: bar
    rectangle: {width: 2, height: 0.4}
    storage: {x: 9.5, rest_on: shelf, side: bottom}
    friction: 0.5                  # its own: a contact takes the larger of its two

observations:
  - part: bracket
    frames:
      - {frame: plate_corner, x: 1, rest_on: base, side: bottom, offset: [0, 1]}
      - {frame: plate_corner, x: 1, rest_on: base, side: bottom}
  - part: nut
    frames:
      - {x: 7, rest_on: base, side: bottom, offset: [0, 1]}
      - {x: 7, rest_on: base, side: bottom}
  - part: bar                      # laid on the nut's top edge
    frames:
      - {x: 7, rest_on: nut.top, side: bottom, offset: [0, 1]}
      - {x: 7, rest_on: nut.top, side: bottom}
