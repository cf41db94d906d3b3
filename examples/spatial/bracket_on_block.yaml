# A non-convex STL part: an L-bracket (meshes/bracket.stl, written by
# scripts/bracket_stl.py) is lifted from the parts table, set down onto a block
# and slid against a wall until its upright lies flat on it.  The loader splits
# the mesh exactly into two convex pieces (the foot and the upright); check it with
# `apo-sym validate examples/spatial/bracket_on_block.yaml`.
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
      - name: block                # 100 x 80 x 40, its top at z = 40
        box: {size: [100, 80, 40], corner: [100, 100, 0]}
      - name: wall                 # against the block's -x side, 60 mm above its top
        box: {size: [20, 80, 100], corner: [80, 100, 0]}

parts:
  - name: bracket                  # foot 40 x 30 x 5, upright 5 x 30 x 35 at its -x end
    mesh: {file: meshes/bracket.stl}
    storage: {x: 60, y: 60, rest_on: table}

observations:
  - part: bracket
    frames:
      - {x: 160, y: 140, z: 90}                                   # above the block
      - {x: 160, y: 140, rest_on: block.top}                      # set down on it
      - {x: 160, y: 140, rest_on: block.top, touch: wall.right}   # slid against the wall
