# A peg in a slot in millimetres (units: {length: mm}); this is the starter scene
# that `apo-sym plan --example` prints.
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
