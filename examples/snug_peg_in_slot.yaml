# A snug peg pushed straight down into a slot: a translation-only insertion.
#
# What it demonstrates.  The peg is exactly as wide as the slot, so the moment it
# enters it touches both walls at once (S -> C1): the derived transition graph has
# no such edge (its "gradual" rule adds one contact at a time), and no intermediate
# key frame can show one.  The planner plans the observed translation anyway,
# because the simulator confirms it, and marks the step basis "observed" in the
# task model.  The peg then slides down between the walls onto the slot's floor.
# Its grasp point is at its top so the fingers stay clear of the jaws.
#
# Units: inches and degrees (CCW).  Table coordinates are in the table's frame.
format: apo-sym-scene
version: 1
units: inch

robot:
  arm: 1
  safe_height: 4.0
  grasp_height: 1.5
  gripper_radius: 0.2

tables:
  parts_table:
    origin: [2.0, 2.0]
    outline: [[0, 0], [12, 0], [12, 8], [0, 8]]
    fixtures:
      - name: fence            # the peg is stored standing on it (state A1)
        polygon: [[0, 0], [12, 0], [12, 1], [0, 1]]
  work_table:
    origin: [20.0, 2.0]
    outline: [[0, 0], [12, 0], [12, 8], [0, 8]]
    fixtures:
      - name: base
        polygon: [[0, 0], [12, 0], [12, 1], [0, 1]]
      - name: left_jaw         # the slot is 1 inch wide, between x = 5 and x = 6
        polygon: [[4, 1], [5, 1], [5, 3], [4, 3]]
      - name: right_jaw
        polygon: [[6, 1], [7, 1], [7, 3], [6, 3]]

parts:
  - name: peg                  # 1 x 1.5, exactly the slot's width
    polygon: [[-0.5, -0.75], [0.5, -0.75], [0.5, 0.75], [-0.5, 0.75]]
    grasps:
      - {x: 0, y: 0.5}
    storage: {x: 3, y: 1.75, theta: 0}

observations:
  - part: peg
    frames:
      - {x: 5.502, y: 4.5, theta: 0.05}     # above the slot, in S
      - {x: 5.499, y: 3.0, theta: -0.03}    # half way in: both walls touched (C1)
      - {x: 5.501, y: 1.753, theta: 0.02}   # on the slot's floor
