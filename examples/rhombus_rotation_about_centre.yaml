# Rotation about a centre: a rhombus is lowered (in Z) into a pocket, turned
# -20 degrees, and turned back about its centre until its four vertices touch the
# four walls at once (state E: the only motion left is a rotation about that centre).
#
# The final pose is snapped: resting on the pocket floor with its lower vertex and
# slid left until its left vertex touches the left wall.  The pocket is sized to
# the rhombus (3 by 2 inch), so the other two vertices touch too.  The first key
# frame is the final one turned about the part frame's origin, the centre.
format: apo-sym-scene
version: 1

robot: {arm: 1, safe_height: 4, grasp_height: 1}

tables:
  parts_table:
    origin: [0, 0]
    outline: {rectangle: {width: 10, height: 8, corner: [0, 0]}}
    fixtures:
      - {name: shelf, rectangle: {width: 10, height: 1, corner: [0, 0]}}
  work_table:
    origin: [14, 0]
    outline: {rectangle: {width: 10, height: 8, corner: [0, 0]}}
    fixtures:
      # a 3 by 2 inch pocket with its lower-left corner at (3, 1)
      - {name: floor, rectangle: {width: 10, height: 1, corner: [0, 0]}}
      - {name: left_wall, rectangle: {width: 1, height: 3, corner: [2, 1]}}
      - {name: right_wall, rectangle: {width: 1, height: 3, corner: [6, 1]}}
      - {name: lid, rectangle: {width: 5, height: 1, corner: [2, 3]}}

parts:
  - name: rhombus
    polygon: [[0, -1], [1.5, 0], [0, 1], [-1.5, 0]]   # half-diagonals 1.5 and 1
    grasps: [{x: 0, y: 0}]
    # stored resting on its lower-right edge e0 on the shelf
    storage: {x: 5, rest_on: shelf, side: e0}

observations:
  - part: rhombus
    frames:
      - {rest_on: floor, touch: left_wall.right, turn: {angle: -20}}   # in the pocket, in S
      - {rest_on: floor, touch: left_wall.right}                       # wedged: state E
