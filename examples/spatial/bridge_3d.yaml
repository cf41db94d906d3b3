# A bridge: two pillars are set down on the work table and slid back against a fence,
# then a beam is laid across their tops and pushed back against the fence, which
# stands higher than the pillars.  The beam rests on two bodies at once.
# Check it with `apo-sym validate examples/spatial/bridge_3d.yaml`.
format: apo-sym-scene
version: 1
space: 3d                          # z up, gravity along -z
units: {length: mm, angle: deg}
observation_noise: {position: 0.05, angle: 0.1}

tables:
  parts_table:
    origin: [0, 0, 0]
    solid: {box: {size: [400, 300, 20], corner: [0, 0, -20]}}   # its top is z = 0
  work_table:
    origin: [600, 0, 0]
    solid: {box: {size: [400, 300, 20], corner: [0, 0, -20]}}
    fixtures:
      - name: fence                    # its front face (-y) is the plane y = 200
        box: {size: [300, 20, 120], corner: [50, 200, 0]}

parts:
  - name: left_pillar              # 40 x 40 x 80, its frame at the centre of its base
    box: {size: [40, 40, 80], corner: [-20, -20, 0]}
    storage: {x: 50, y: 50, rest_on: table}
  - name: right_pillar
    box: {size: [40, 40, 80], corner: [-20, -20, 0]}
    storage: {x: 120, y: 50, rest_on: table}
  - name: beam                     # 200 x 40 x 30, its frame at the centre of its base
    box: {size: [200, 40, 30], corner: [-100, -20, 0]}
    storage: {x: 150, y: 200, rest_on: table}

observations:
  - part: left_pillar
    frames:
      - {x: 120, y: 150, z: 60}                                  # above the table
      - {x: 120, y: 150, rest_on: table}                         # down, in front of the fence
      - {x: 120, y: 180, rest_on: table}                         # slid back to the fence
  - part: right_pillar
    frames:
      - {x: 280, y: 150, z: 60}
      - {x: 280, y: 150, rest_on: table}
      - {x: 280, y: 150, rest_on: table, touch: fence.front}     # slid to the fence
  - part: beam
    frames:
      - {x: 200, y: 150, z: 150}                                 # above the pillars
      # across both pillars, 10 mm in front of the fence
      - {x: 200, y: 170, rest_on: left_pillar.top}
      # pushed back against the fence; seen 0.03 mm high (recognition puts it down)
      - {x: 200, y: 180, rest_on: left_pillar.top, offset: [0, 0, 0.03]}
