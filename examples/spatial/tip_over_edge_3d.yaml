# A part tipped over an edge: a block lying on its broad face is brought to the work
# table, set down, then turned about one of its bottom edges (the edge stays on the
# table, a rotation about the contact edge) until it stands on its end face.  The
# block's frame is on that edge, so the tipping is a rotation about the frame's
# y axis: the tipped frame is the exact rotation of the quaternion [3, 0, 1, 0]
# (2 atan(1/3) ≈ 36.87 degrees, cosine 4/5 and sine 3/5), the last a quarter turn.
# Check it with `apo-sym validate examples/spatial/tip_over_edge_3d.yaml`.
format: apo-sym-scene
version: 1
space: 3d                          # z up, gravity along -z
units: {length: mm, angle: deg}
observation_noise: {position: 0.05, angle: 0.1}

tables:
  parts_table:
    origin: [0, 0, 0]
    solid: {box: {size: [300, 300, 20], corner: [0, 0, -20]}}   # its top is z = 0
  work_table:
    origin: [500, 0, 0]
    solid: {box: {size: [300, 300, 20], corner: [0, 0, -20]}}

parts:
  - name: block                    # 60 x 40 x 30; its frame on the bottom edge at x = +30
    box: {size: [60, 40, 30], corner: [-60, -20, 0]}
    storage: {x: 100, y: 100, rest_on: table}

observations:
  - part: block
    frames:
      - {x: 150, y: 150, z: 50}                                  # above the table
      - {x: 150, y: 150, rest_on: table}                         # down on its broad face
      # tipped about the edge: only that edge is on the table
      - {x: 150, y: 150, rest_on: table, quaternion: [3, 0, 1, 0]}
      # a quarter turn about the edge: down on its end face, standing 60 mm tall
      - {x: 150, y: 150, rest_on: table, rpy: [0, 90, 0]}
