# Noisy observations: the key frames a vision system reports are a few
# thousandths of an inch and a tenth of a degree off.  Written here as the ideal
# pose plus the error (`offset`, then a small `turn`), they are recognised as the
# exact states anyway: fine localisation finds the smallest correction that makes
# the nearly-touching contacts exact (its size is in the plan's JSON and pictures).
format: apo-sym-scene
version: 1

robot: {arm: 1, safe_height: 4, grasp_height: 1}

tables:
  parts_table:
    origin: [0, 0]
    outline: {rectangle: {width: 10, height: 8, corner: [0, 0]}}
    fixtures:
      - {name: shelf, rectangle: {width: 10, height: 1, corner: [0, 0]}}
  work_table:
    origin: [14, 0]
    outline: {rectangle: {width: 10, height: 8, corner: [0, 0]}}
    fixtures:
      - {name: base, rectangle: {width: 10, height: 1, corner: [0, 0]}}

parts:
  - name: block
    rectangle: {width: 2, height: 1}
    # stored on the shelf, observed 0.006 inch high and turned 0.08 degree
    storage: {x: 3, rest_on: shelf, side: bottom, offset: [0.003, 0.006], turn: {angle: 0.08}}

observations:
  - part: block
    frames:
      - {x: 4.01, y: 2.6, theta: 0.2}                      # above the base, in S
      # resting on the base, seen 0.004 inch high and turned -0.1 degree
      - {x: 4, rest_on: base, side: bottom, offset: [-0.002, 0.004], turn: {angle: -0.1}}
