# expect: boxes[0]: must be a mapping of keys to values, got a list of 2 items
size_m: [24.0, 30.0]
cell_m: 0.05
start_area: {center_m: [12.0, 15.0], size_m: [2.0, 2.0]}
boxes:
  - [5.0, 5.0]
cylinders:
  - {center_m: [18.0, 20.0], radius_m: 0.6}
walls:
  - {from_m: [2.0, 25.0], to_m: [8.0, 25.0], thickness_m: 0.15}
