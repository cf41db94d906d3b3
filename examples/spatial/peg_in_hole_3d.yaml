# A spatial starter scene: a square peg is put into a square hole, then a lid
# (a mesh file) is laid on the block, against the side of the peg.  Check it with
# `apo-sym validate examples/spatial/peg_in_hole_3d.yaml`.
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
    fixtures:
      # an 80 x 80 x 30 block with a 20 x 20 hole through it, as four convex pieces
      - name: block
        union:
          - {box: {size: [30, 80, 30], corner: [100, 100, 0]}}
          - {box: {size: [30, 80, 30], corner: [150, 100, 0]}}
          - {box: {size: [20, 30, 30], corner: [130, 100, 0]}}
          - {box: {size: [20, 30, 30], corner: [130, 150, 0]}}

parts:
  - name: peg                      # 19 x 19 x 50, its frame at its centre
    box: {size: [19, 19, 50]}
    storage: {x: 50, y: 50, rest_on: table}
  - name: lid                      # a convex OBJ mesh, its frame at its bottom face
    mesh: {file: meshes/lid.obj}
    storage: {x: 50, y: 150, rest_on: table, rpy: [0, 0, 90]}

observations:
  - part: peg
    frames:
      - {x: 140, y: 140, z: 80}                                  # above the hole
      - {x: 140, y: 140, rest_on: table, offset: [0, 0, 10]}     # in the hole, 10 mm up
      - {x: 140, y: 140, rest_on: table, touch: block.f5}        # down, against a wall
  - part: lid
    frames:
      - {x: 115, y: 140, z: 60}
      # on the block, against the peg's side; seen 0.02 mm high (recognition puts it down)
      - {x: 115, y: 140, rest_on: block.top, offset: [0, 0, 0.02]}
