# expect: boxes[0].yaw_deg: must be a number, got a boolean (True)
size_m: [24.0, 30.0]
cell_m: 0.05
start_area: {center_m: [12.0, 15.0], size_m: [2.0, 2.0]}
boxes:
  - {center_m: [5.0, 5.0], size_m: [1.0, 2.0], yaw_deg: true}
cylinders:
  - {center_m: [18.0, 20.0], radius_m: 0.6}
walls:
  - {from_m: [2.0, 25.0], to_m: [8.0, 25.0], thickness_m: 0.15}
