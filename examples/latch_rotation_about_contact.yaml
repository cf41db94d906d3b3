# Rotation about a contact: a latch bar is set down on its hinge corner, tilted
# 15 degrees, then swung down about that corner until it lies on its seat
# (S -> one vertex contact by a translation, then a rotation about the contact
# into A1).  The rotation's centre is the contact: the planner reads it from the
# two observations.
#
# The tilted key frame is the final pose turned about the bar's vertex v0 (its
# lower-left corner): `turn: {angle: 15, about: v0}`.  No angle or position is
# solved by hand.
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
      - {name: seat, rectangle: {width: 10, height: 1, corner: [0, 0]}}

parts:
  - name: latch
    rectangle: {width: 4, height: 0.5}       # v0 is the lower-left corner
    storage: {x: 4, rest_on: shelf, side: bottom}

observations:
  - part: latch
    frames:
      # lowered onto the hinge corner, tilted
      - {x: 4, rest_on: seat, side: bottom, turn: {angle: 15, about: v0}}
      # swung down about the corner onto the seat
      - {x: 4, rest_on: seat, side: bottom}
