# Two parts stacked: a base block rests on the work table's plate, and a cap
# rests on the base block's top edge (`rest_on: base_block.top`, the block as it
# was assembled).  Each part goes S -> A1 by a translation.
format: apo-sym-scene
version: 1

robot: {arm: 1, safe_height: 5, grasp_height: 1}

tables:
  parts_table:
    origin: [0, 0]
    outline: {rectangle: {width: 12, height: 8, corner: [0, 0]}}
    fixtures:
      - {name: shelf, rectangle: {width: 12, height: 1, corner: [0, 0]}}
  work_table:
    origin: [16, 0]
    outline: {rectangle: {width: 10, height: 8, corner: [0, 0]}}
    fixtures:
      - {name: plate, rectangle: {width: 10, height: 1, corner: [0, 0]}}

parts:
  - name: base_block
    rectangle: {width: 3, height: 1}
    storage: {x: 3, rest_on: shelf, side: bottom}
  - name: cap
    rectangle: {width: 2, height: 0.5}
    storage: {x: 8, rest_on: shelf, side: bottom}

observations:
  - part: base_block
    frames:
      - {x: 5, rest_on: plate, side: bottom, offset: [0, 1]}
      - {x: 5, rest_on: plate, side: bottom}
  - part: cap
    frames:
      - {x: 5, rest_on: base_block.top, side: bottom, offset: [0, 1]}
      - {x: 5, rest_on: base_block.top, side: bottom}
