# A keyed shaft into a keyed bore: an octagonal shaft with a key on its side and a
# collar is lowered into a hub whose bore has a keyway.  Set down with the key turned
# a quarter away from the keyway, the key lands on the hub's top face and the shaft
# goes no further; lifted off the face and turned about its axis until the key is
# over the keyway, it goes in, the key against one wall of the keyway, until the
# collar rests on the hub.
# Check it with `apo-sym validate examples/spatial/keyed_shaft_3d.yaml`.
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
      # a hub centred at (150, 150): an octagon 36 mm across the flats, 30 high, with an
      # octagonal bore (1.5 mm clearance around the shaft) and a 6 mm keyway towards
      # +x; as convex pieces: a trapezoid along each side of the bore, the +x one cut
      # by the keyway into two and a block beyond its end
      - name: hub
        pose: {x: 150, y: 150}
        union:
          - {prism: {height: 30, polygon: [[11.5, 3], [18, 3], [18, 7.2], [11.5, 4.6]]}}
          - {prism: {height: 30, polygon: [[11.5, -4.6], [18, -7.2], [18, -3], [11.5, -3]]}}
          - {box: {size: [2, 6, 30], corner: [16, -3, 0]}}
          - {prism: {height: 30, polygon: [[18, 7.2], [7.2, 18], [4.6, 11.5], [11.5, 4.6]]}}
          - {prism: {height: 30, polygon: [[7.2, 18], [-7.2, 18], [-4.6, 11.5], [4.6, 11.5]]}}
          - {prism: {height: 30, polygon: [[-7.2, 18], [-18, 7.2], [-11.5, 4.6], [-4.6, 11.5]]}}
          - {prism: {height: 30, polygon: [[-18, 7.2], [-18, -7.2], [-11.5, -4.6], [-11.5, 4.6]]}}
          - {prism: {height: 30, polygon: [[-18, -7.2], [-7.2, -18], [-4.6, -11.5], [-11.5, -4.6]]}}
          - {prism: {height: 30, polygon: [[-7.2, -18], [7.2, -18], [4.6, -11.5], [-4.6, -11.5]]}}
          - {prism: {height: 30, polygon: [[7.2, -18], [18, -7.2], [11.5, -4.6], [4.6, -11.5]]}}

parts:
  # its frame at the centre of the shaft's lower end; the key runs along +x
  - name: shaft
    union:
      - prism:                     # the shaft: an octagon 20 mm across the flats, 60 long
          height: 60
          polygon: [[10, -4], [10, 4], [4, 10], [-4, 10], [-10, 4], [-10, -4], [-4, -10],
                    [4, -10]]
      - prism:                     # the collar: twice as wide, 6 thick, 25 mm up
          base: 25
          height: 6
          polygon: [[20, -8], [20, 8], [8, 20], [-8, 20], [-20, 8], [-20, -8], [-8, -20],
                    [8, -20]]
      - {box: {size: [5, 5, 15], corner: [9, -2.5, 10]}}   # the key: 5 x 5, 15 long
    storage: {x: 100, y: 100, rest_on: table}

observations:
  - part: shaft
    frames:
      - {x: 150, y: 150, z: 80, rpy: [0, 0, 90]}                 # above the bore, key turned
      # lowered: the shaft's end is in the bore, the key stands on the hub's top face
      - {x: 150, y: 150, z: 20, rpy: [0, 0, 90]}
      # lifted 1 mm and turned a quarter back: the key is over the keyway
      - {x: 150, y: 150, z: 21}
      # partly in, the key against the keyway's -y wall
      - {x: 150, y: 149.5, z: 12}
      # down: the collar on the hub, the key still against that wall
      - {x: 150, y: 149.5, z: 5}
