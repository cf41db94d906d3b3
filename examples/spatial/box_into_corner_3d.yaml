# A box is put down on the work table, slid against a wall and along it into the
# corner the wall makes with a second one; a second box is then slid along the same
# wall until it meets the first.  Every motion after the box is put down is a
# translation that keeps its face contacts: the table, then the table and a wall,
# then the table and two walls (or a wall and the first box).
# Check it with `apo-sym validate examples/spatial/box_into_corner_3d.yaml`.
format: apo-sym-scene
version: 1
space: 3d                          # z up, gravity along -z
units: {length: inch, angle: deg}
observation_noise: {position: 0.002, angle: 0.05}

tables:
  parts_table:
    origin: [0, 0, 0]
    solid: {box: {size: [12, 12, 1], corner: [0, 0, -1]}}   # its top is z = 0
  work_table:
    origin: [20, 0, 0]
    solid: {box: {size: [12, 12, 1], corner: [0, 0, -1]}}
    fixtures:
      # two walls meeting in a corner at (2, 10): one along x, one along y
      - name: back_wall                # its front face (-y) is the plane y = 10
        box: {size: [9, 1, 3], corner: [1, 10, 0]}
      - name: side_wall                # its right face (+x) is the plane x = 2
        box: {size: [1, 8, 3], corner: [1, 2, 0]}

parts:
  - name: box                      # 4 x 3 x 2, its frame at its centre
    box: {size: [4, 3, 2]}
    storage: {x: 3, y: 3, rest_on: table}
  - name: second_box               # 2 x 3 x 2, its frame at its centre
    box: {size: [2, 3, 2]}
    storage: {x: 3, y: 8, rest_on: table}

observations:
  - part: box
    frames:
      - {x: 7, y: 5, z: 4}                                       # above the table
      - {x: 7, y: 5, rest_on: table}                             # down, in the open
      - {x: 7, rest_on: table, y: 5, touch: back_wall.front}     # slid back to the wall
      # along it into the corner; seen 0.001 inch off in x, y and z (recognition snaps it)
      - {x: 4, y: 8.5, rest_on: table, offset: [0.001, -0.001, 0.001]}
  - part: second_box
    frames:
      - {x: 9, y: 6, z: 4}
      - {x: 9, y: 6, rest_on: table}                             # down, in the open
      - {x: 9, y: 8.5, rest_on: table}                           # slid back to the wall
      - {x: 7, y: 8.5, rest_on: table}                           # along it, against the box
