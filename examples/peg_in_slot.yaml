# Translation-only insertion: a peg is lowered into a slot until it rests on the
# slot's floor (S -> A1, "translate to touch"); at the parts table it is taken off
# its shelf (A1 -> S, "translate to detach").
#
# Nothing is solved by hand: the slot is built from rectangles placed in a named
# frame, and every pose of the peg is snapped by `rest_on` (the part moves along
# the edge's normal until it rests on it; `side: bottom` lays its bottom edge flat).
format: apo-sym-scene
version: 1
units: {length: inch, angle: deg}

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
    frames:
      slot: {x: 5, y: 0}          # the slot's centre line, on the table's edge
    fixtures:
      # walls 1.5 inch tall on either side of a 1 inch wide slot, 0.5 inch deep
      - {name: left_wall, frame: slot, rectangle: {width: 4, height: 1.5, corner: [-4.5, 0]}}
      - {name: right_wall, frame: slot, rectangle: {width: 4, height: 1.5, corner: [0.5, 0]}}
      - {name: slot_floor, frame: slot, rectangle: {width: 1, height: 1, corner: [-0.5, 0]}}

parts:
  - name: peg
    rectangle: {width: 0.75, height: 2}      # centred on its frame's origin
    storage: {x: 3, rest_on: shelf, side: bottom}

observations:
  - part: peg
    frames:
      - {frame: slot, x: 0, rest_on: slot_floor, side: bottom, offset: [0, 1]}   # above the slot
      - {frame: slot, x: 0, rest_on: slot_floor, side: bottom}                   # on its floor
