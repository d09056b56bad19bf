# world3: one of the three unstructured worlds (paper section IV), 24 m x 30 m, 0.05 m cells.
# Made with generate_world(seed=32, name="world3", start_center_m=(5.0, 24.0)) and then frozen:
# this file, not the generator, is the world of record. Schema: worlds/README.md.
name: world3
description: robots start in the north-west quarter, off-centre
size_m: [24.0, 30.0]
cell_m: 0.05
boundary_wall: {thickness_m: 0.2}
obstacle_height_m: 0.5
start_area: {center_m: [5.0, 24.0], size_m: [2.0, 2.0]}
# each run draws the start area's centre in this zone (the paper: "random locations in
# close proximity"); the largest zone around the old start that keeps the start area clear
start_zone: {center_m: [5.0, 23.5], size_m: [3.0, 4.0]}
boxes:
  - {center_m: [20.75, 3.55], size_m: [2.5, 2.3], yaw_deg: 75.0}
  - {center_m: [19.55, 8.55], size_m: [1.75, 1.45], yaw_deg: 167.0}
  - {center_m: [8.95, 22.65], size_m: [2.5, 1.2], yaw_deg: 83.0}
  - {center_m: [4.5, 3.4], size_m: [2.4, 0.9], yaw_deg: 68.0}
  - {center_m: [19.15, 27.3], size_m: [2.65, 2.55], yaw_deg: 9.0}
  - {center_m: [12.0, 19.5], size_m: [2.1, 1.35], yaw_deg: 97.0}
  - {center_m: [20.95, 17.1], size_m: [1.9, 2.65], yaw_deg: 101.0}
  - {center_m: [18.85, 23.35], size_m: [1.3, 1.3], yaw_deg: 144.0}
  - {center_m: [14.35, 21.15], size_m: [0.7, 1.25], yaw_deg: 29.0}
  - {center_m: [6.05, 10.1], size_m: [0.55, 1.0], yaw_deg: 73.0}
  - {center_m: [9.7, 12.6], size_m: [1.7, 0.85], yaw_deg: 90.0}
  - {center_m: [12.15, 2.8], size_m: [1.8, 1.05], yaw_deg: 7.0}
  - {center_m: [11.5, 8.8], size_m: [1.9, 0.85], yaw_deg: 44.0}
  - {center_m: [4.0, 13.25], size_m: [2.1, 0.65], yaw_deg: 55.0}
  - {center_m: [4.6, 27.65], size_m: [1.05, 1.2], yaw_deg: 55.0}
  - {center_m: [8.75, 8.6], size_m: [0.85, 1.15], yaw_deg: 2.0}
  - {center_m: [16.75, 17.25], size_m: [1.05, 0.55], yaw_deg: 90.0}
  - {center_m: [3.75, 16.65], size_m: [2.0, 2.1], yaw_deg: 179.0}
  - {center_m: [17.75, 3.65], size_m: [0.95, 1.6], yaw_deg: 33.0}
  - {center_m: [1.65, 10.8], size_m: [0.6, 1.1], yaw_deg: 67.0}
  - {center_m: [11.7, 13.6], size_m: [0.7, 1.5], yaw_deg: 167.0}
  - {center_m: [14.75, 3.9], size_m: [1.4, 1.6], yaw_deg: 38.0}
  - {center_m: [18.65, 15.7], size_m: [0.65, 0.95], yaw_deg: 6.0}
  - {center_m: [15.45, 27.65], size_m: [1.65, 1.95], yaw_deg: 51.0}
  - {center_m: [6.8, 7.6], size_m: [1.15, 1.35], yaw_deg: 87.0}
cylinders:
  - {center_m: [1.6, 4.5], radius_m: 0.4}
  - {center_m: [8.75, 17.75], radius_m: 0.45}
  - {center_m: [22.2, 19.9], radius_m: 0.3}
walls:
  - {from_m: [16.0, 8.1], to_m: [16.0, 13.95], thickness_m: 0.15}
  - {from_m: [5.65, 16.15], to_m: [12.8, 16.15], thickness_m: 0.15}
  - {from_m: [13.1, 30.0], to_m: [13.1, 24.0], thickness_m: 0.15}
  - {from_m: [2.15, 30.0], to_m: [2.15, 24.95], thickness_m: 0.15}
