# The three-part assembly of Paul & Ikeuchi (1994), section 4 (Figures 24-29),
# rebuilt as an equivalent scene for `apo-sym plan`.
#
# What is reconstructed.  The paper's figures are lost in the extracted text and
# the numbers in Figure 26 are partly gone, so the shapes, sizes and positions
# below are this project's.  What the paper fixes, and this scene reproduces:
#   * three polygonal parts move from a parts table to a work table, one at a time;
#   * part1 is L-shaped; parts 1 and 2 are stored in state A1 (resting on an edge)
#     and end in state A1 at the work table: A1 -> S (translate to detach),
#     S -> S (global move), S -> A1 (translate to touch);
#   * part3 is stored in A1 and is inserted with a rotation, S -> E, whose angle
#     comes from the last two observations (the paper's Figure 24 (4) and (5));
#   * RobotWorld: Cartesian X, Y, Z and a rotation about Z, 0.01 inch steppers.
# The parts lie flat on the tables; contacts are in the XY plane, and the
# robot lifts and lowers parts along Z.  At the work table part1 rests on the
# base plate beside two posts; part2 is a bridge laid across the posts; part3,
# a rhombus, is lowered (in Z) into the pocket under the bridge between the
# posts, then turned 20 degrees CCW about its centre until its four vertices
# touch the four walls of the pocket at once: two opposite pairs of contacts
# whose normal lines meet at the centre, so the only motion left is a rotation
# about that centre, both ways (state E).  The pocket's walls come from the
# fixtures and the bridge's underside, so where parts 1 and 2 slide along their
# resting edges (their free direction in A1) does not change it.
# The observed key frames carry small errors (a few thousandths of an inch and
# a tenth of a degree) that fine localisation removes.
#
# Units: inches and degrees (CCW).  Table coordinates are in the table's frame;
# table origins, like the workspace obstacle, are in the robot frame.
format: apo-sym-scene
version: 1
units: inch

robot:
  arm: 1
  safe_height: 4.0       # free motion, above every part and fixture
  grasp_height: 1.08     # gripper height while it holds a part on a table
  gripper_radius: 0.25   # the fingers' footprint around the grasp point

workspace:
  obstacles:
    # A column between the tables that the global path must go around.
    - name: column
      polygon: [[19.5, 0.0], [22.5, 0.0], [22.5, 7.0], [19.5, 7.0]]

tables:
  parts_table:
    origin: [2.0, 2.0]
    outline: [[0, 0], [16, 0], [16, 8], [0, 8]]
    fixtures:
      - name: shelf          # parts 1 and 2 rest on its top edge (y = 1)
        polygon: [[0, 0], [9.5, 0], [9.5, 1], [0, 1]]
      - name: wedge          # part3 rests on its slanted edge
        polygon: [[9.75, 1], [12.75, 1], [12.75, 1.5], [9.75, 3.5]]
  work_table:
    origin: [24.0, 2.0]
    outline: [[0, 0], [12, 0], [12, 8], [0, 8]]
    fixtures:
      - name: base           # the base plate the assembly is built on
        polygon: [[0, 0], [12, 0], [12, 1], [0, 1]]
      - name: left_post
        polygon: [[4, 1], [4.5, 1], [4.5, 3], [4, 3]]
      - name: right_post
        polygon: [[7.5, 1], [8, 1], [8, 3], [7.5, 3]]

parts:
  - name: part1              # L-shaped: a foot with an upright at its left end
    polygon: [[-1.5, -0.375], [1.5, -0.375], [1.5, 0.375], [-0.5, 0.375], [-0.5, 2.125],
              [-1.5, 2.125]]
    grasps:
      - {x: 0, y: -0.3}      # the fingers would hit the shelf: not usable
      - {x: 0.5, y: 0}       # the grasp the planner picks
    storage: {x: 2.5, y: 1.375, theta: 0}
  - name: part2              # the bridge: a plate laid across the two posts
    polygon: [[-2.25, -0.375], [2.25, -0.375], [2.25, 0.375], [-2.25, 0.375]]
    grasps:
      - {x: 0, y: 0}
    storage: {x: 7, y: 3.25, theta: 90}     # stored standing on its short side
  - name: part3              # a rhombus with half-diagonals 1.5 and 1
    polygon: [[0, -1], [1.5, 0], [0, 1], [-1.5, 0]]
    grasps:
      - {x: 0, y: 0}
    storage: {x: 12, y: 3, theta: 0}        # its lower-left edge on the wedge

observations:                # assembly order; key frames at the work table
  - part: part1
    frames:
      - {x: 1.99, y: 2.40, theta: 0.0}      # Figure 24 (1): above the base, in S
      - {x: 2.003, y: 1.379, theta: 0.1}    # Figure 24 (2): resting on the base (A1)
  - part: part2
    frames:
      - {x: 6.01, y: 4.20, theta: 0.0}      # in S, above the posts
      - {x: 5.996, y: 3.372, theta: -0.08}  # Figure 24 (3): across the posts (A1)
  - part: part3
    frames:
      - {x: 6.004, y: 1.998, theta: -20.0}  # Figure 24 (4): in the pocket, in S
      - {x: 6.002, y: 2.001, theta: 0.05}   # Figure 24 (5): wedged in the pocket (E)
