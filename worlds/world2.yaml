# world2: one of the three unstructured worlds (paper section IV), 24 m x 30 m, 0.05 m cells.
# Made with generate_world(seed=22, name="world2", start_center_m=(12.0, 1.5)) and then frozen:
# this file, not the generator, is the world of record. Schema: worlds/README.md.
name: world2
description: robots start next to the south boundary wall (uneven assignment, the design-card world)
size_m: [24.0, 30.0]
cell_m: 0.05
boundary_wall: {thickness_m: 0.2}
obstacle_height_m: 0.5
start_area: {center_m: [12.0, 1.5], size_m: [2.0, 2.0]}
# each run draws the start area's centre in this zone (the paper: "random locations in
# close proximity"); the largest zone around the old start that keeps the start area clear
start_zone: {center_m: [12.0, 2.5], size_m: [2.0, 3.0]}
boxes:
  - {center_m: [13.55, 17.7], size_m: [1.8, 2.5], yaw_deg: 164.0}
  - {center_m: [16.9, 25.75], size_m: [1.55, 0.75], yaw_deg: 73.0}
  - {center_m: [4.45, 16.55], size_m: [1.55, 0.7], yaw_deg: 130.0}
  - {center_m: [10.0, 18.2], size_m: [2.65, 2.9], yaw_deg: 88.0}
  - {center_m: [11.25, 6.65], size_m: [2.0, 1.7], yaw_deg: 1.0}
  - {center_m: [18.0, 21.95], size_m: [1.25, 2.5], yaw_deg: 57.0}
  - {center_m: [3.45, 9.8], size_m: [0.8, 1.25], yaw_deg: 164.0}
  - {center_m: [18.25, 17.95], size_m: [2.45, 0.85], yaw_deg: 24.0}
  - {center_m: [5.85, 15.0], size_m: [2.6, 0.6], yaw_deg: 59.0}
  - {center_m: [2.5, 22.65], size_m: [1.65, 1.0], yaw_deg: 119.0}
  - {center_m: [8.15, 12.95], size_m: [0.75, 2.3], yaw_deg: 64.0}
  - {center_m: [5.3, 18.95], size_m: [0.6, 1.5], yaw_deg: 71.0}
  - {center_m: [4.1, 27.7], size_m: [2.2, 0.7], yaw_deg: 81.0}
  - {center_m: [6.2, 6.4], size_m: [1.4, 0.6], yaw_deg: 11.0}
  - {center_m: [2.65, 16.25], size_m: [2.5, 0.7], yaw_deg: 127.0}
  - {center_m: [20.45, 9.95], size_m: [1.85, 2.5], yaw_deg: 153.0}
  - {center_m: [15.7, 4.55], size_m: [1.8, 2.25], yaw_deg: 63.0}
  - {center_m: [11.65, 9.2], size_m: [1.05, 0.6], yaw_deg: 100.0}
  - {center_m: [1.85, 3.6], size_m: [0.55, 1.35], yaw_deg: 162.0}
  - {center_m: [13.9, 22.3], size_m: [1.35, 2.15], yaw_deg: 89.0}
  - {center_m: [20.85, 22.6], size_m: [2.45, 0.8], yaw_deg: 139.0}
  - {center_m: [11.65, 25.7], size_m: [1.55, 1.35], yaw_deg: 31.0}
  - {center_m: [12.2, 13.05], size_m: [2.0, 1.7], yaw_deg: 1.0}
  - {center_m: [7.45, 23.2], size_m: [1.25, 1.6], yaw_deg: 57.0}
  - {center_m: [19.45, 16.3], size_m: [2.3, 0.9], yaw_deg: 15.0}
cylinders:
  - {center_m: [4.5, 2.0], radius_m: 0.5}
  - {center_m: [16.0, 12.4], radius_m: 0.55}
walls:
  - {from_m: [15.3, 30.0], to_m: [15.3, 26.0], thickness_m: 0.15}
  - {from_m: [19.2, 30.0], to_m: [19.2, 24.7], thickness_m: 0.15}
  - {from_m: [24.0, 7.25], to_m: [18.6, 7.25], thickness_m: 0.15}
  - {from_m: [9.2, 3.0], to_m: [9.2, 10.0], thickness_m: 0.15}
