# A tile tipped into a pocket: lowered onto one corner, then turned down about it.
#
# What it demonstrates.  The tile is lowered, tilted 20 degrees, until its lower
# left corner touches the pocket's floor (S -> A, translate to touch), and is then
# turned 20 degrees CW about that corner until it lies flat on the floor
# (A -> A1, rotate about the kept contact).  The observed rotation centre is the
# contact point itself, so the planner takes the exact contact point as the centre
# and decides exactly that the final contacts allow the rotation; the task model,
# the program and the execution check all turn about the same point.
#
# Units: inches and degrees (CCW).  Table coordinates are in the table's frame.
format: apo-sym-scene
version: 1
units: inch

robot:
  arm: 1
  safe_height: 4.0
  grasp_height: 1.5
  gripper_radius: 0.15

tables:
  parts_table:
    origin: [2.0, 2.0]
    outline: [[0, 0], [12, 0], [12, 8], [0, 8]]
    fixtures:
      - name: fence
        polygon: [[0, 0], [12, 0], [12, 1], [0, 1]]
  work_table:
    origin: [20.0, 2.0]
    outline: [[0, 0], [12, 0], [12, 8], [0, 8]]
    fixtures:
      - name: left_block       # the pocket is 2 wide and 1 deep: x 5..7, floor at y = 1
        polygon: [[0, 0], [5, 0], [5, 2], [0, 2]]
      - name: floor
        polygon: [[5, 0], [7, 0], [7, 1], [5, 1]]
      - name: right_block
        polygon: [[7, 0], [12, 0], [12, 2], [7, 2]]

parts:
  - name: tile                 # 1.6 x 0.5
    polygon: [[-0.8, -0.25], [0.8, -0.25], [0.8, 0.25], [-0.8, 0.25]]
    grasps:
      - {x: 0, y: 0}
    storage: {x: 3, y: 1.25, theta: 0}

observations:
  - part: tile
    frames:
      # tilted 20 degrees CCW; its lower left corner (-0.8, -0.25) is over (5.25, 1)
      - {x: 5.917, y: 2.309, theta: 20.0}   # above the pocket, in S
      - {x: 5.915, y: 1.510, theta: 20.05}  # the corner on the floor (A)
      - {x: 6.051, y: 1.251, theta: -0.04}  # flat on the floor (A1)
