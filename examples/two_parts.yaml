# Two blocks: one pushed into a corner, one set down, lifted off and stacked on it.
#
# What it demonstrates.
#   * block_a is stored in a corner of the parts tray (state B1): the transition
#     graph leaves B1 only through A1, but one diagonal translation along the mean
#     contact normal detaches both contacts, so the planner takes it out that way.
#   * block_a is lowered onto the base (S -> A1) and pushed along it into the
#     corner against the post (A1 -> B1, a push the graph does not have: planned
#     from the observations, confirmed by the simulator).
#   * block_b is set down on the base (A1), lifted off again (A1 -> S, the graph's
#     S -> A1 edge taken backwards) and stacked on block_a (S -> A1): key frames
#     that repeat a state are real steps.
#
# Units: inches and degrees (CCW).  Table coordinates are in the table's frame.
format: apo-sym-scene
version: 1
units: inch

robot:
  arm: 1
  safe_height: 5.0
  grasp_height: 1.5
  gripper_radius: 0.2

observation_noise:
  position: 0.005
  angle: 0.1

tables:
  parts_table:
    origin: [2.0, 2.0]
    outline: [[0, 0], [12, 0], [12, 8], [0, 8]]
    fixtures:
      - name: tray_floor
        polygon: [[0, 0], [12, 0], [12, 1], [0, 1]]
      - name: tray_wall        # with the floor it makes the corner at (1, 1)
        polygon: [[0, 1], [1, 1], [1, 5], [0, 5]]
  work_table:
    origin: [20.0, 2.0]
    outline: [[0, 0], [12, 0], [12, 8], [0, 8]]
    fixtures:
      - name: base
        polygon: [[0, 0], [12, 0], [12, 1], [0, 1]]
      - name: post             # block_a is pushed against its left side (x = 8)
        polygon: [[8, 1], [9, 1], [9, 4], [8, 4]]

parts:
  - name: block_a              # 2 x 1
    polygon: [[-1, -0.5], [1, -0.5], [1, 0.5], [-1, 0.5]]
    grasps:
      - {x: 0, y: 0}
    storage: {x: 2.002, y: 1.501, theta: 0.03}   # in the tray's corner (B1)
  - name: block_b              # 1 x 1
    polygon: [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]]
    grasps:
      - {x: 0, y: 0}
    storage: {x: 5, y: 1.5, theta: 0}

observations:
  - part: block_a
    frames:
      - {x: 5.0, y: 2.5, theta: 0.0}        # above the base (S)
      - {x: 5.003, y: 1.502, theta: 0.04}   # on the base (A1)
      - {x: 6.998, y: 1.499, theta: -0.05}  # pushed against the post (B1)
  - part: block_b
    frames:
      - {x: 3.0, y: 3.0, theta: 0.0}        # above the base (S)
      - {x: 3.001, y: 1.503, theta: 0.02}   # set down on the base (A1)
      - {x: 3.002, y: 2.3, theta: 0.0}      # lifted off again (S)
      - {x: 7.0, y: 3.3, theta: 0.0}        # above block_a (S)
      - {x: 6.997, y: 2.502, theta: -0.03}  # stacked on block_a (A1)
