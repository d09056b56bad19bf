# world1: one of the three unstructured worlds (paper section IV), 24 m x 30 m, 0.05 m cells.
# Made with generate_world(seed=13, name="world1", start_center_m=(12.0, 15.0)) and then frozen:
# this file, not the generator, is the world of record. Schema: worlds/README.md.
name: world1
description: robots start in the middle of the world (even assignment)
size_m: [24.0, 30.0]
cell_m: 0.05
boundary_wall: {thickness_m: 0.2}
obstacle_height_m: 0.5
start_area: {center_m: [12.0, 15.0], size_m: [2.0, 2.0]}
# each run draws the start area's centre in this zone (the paper: "random locations in
# close proximity"); the largest zone around the old start that keeps the start area clear
start_zone: {center_m: [13.0, 14.5], size_m: [4.0, 1.5]}
boxes:
  - {center_m: [17.35, 16.6], size_m: [1.05, 1.9], yaw_deg: 43.0}
  - {center_m: [17.95, 22.3], size_m: [0.8, 2.0], yaw_deg: 86.0}
  - {center_m: [15.7, 4.8], size_m: [1.15, 1.8], yaw_deg: 66.0}
  - {center_m: [22.3, 27.25], size_m: [2.9, 0.65], yaw_deg: 71.0}
  - {center_m: [11.05, 9.1], size_m: [2.15, 1.55], yaw_deg: 57.0}
  - {center_m: [19.85, 24.9], size_m: [0.6, 1.4], yaw_deg: 125.0}
  - {center_m: [12.2, 27.5], size_m: [2.5, 1.75], yaw_deg: 76.0}
  - {center_m: [9.0, 22.55], size_m: [1.85, 1.65], yaw_deg: 86.0}
  - {center_m: [18.9, 12.0], size_m: [1.5, 0.95], yaw_deg: 81.0}
  - {center_m: [10.5, 17.5], size_m: [1.35, 2.9], yaw_deg: 114.0}
  - {center_m: [4.3, 22.55], size_m: [1.15, 0.65], yaw_deg: 133.0}
  - {center_m: [6.85, 14.9], size_m: [2.75, 2.45], yaw_deg: 160.0}
  - {center_m: [15.3, 19.55], size_m: [2.85, 0.75], yaw_deg: 58.0}
  - {center_m: [2.8, 9.5], size_m: [3.0, 2.1], yaw_deg: 101.0}
  - {center_m: [19.2, 9.5], size_m: [0.8, 1.2], yaw_deg: 37.0}
  - {center_m: [3.8, 13.2], size_m: [1.45, 1.7], yaw_deg: 47.0}
  - {center_m: [12.95, 11.65], size_m: [0.7, 1.75], yaw_deg: 0.0}
  - {center_m: [4.85, 6.6], size_m: [1.8, 1.6], yaw_deg: 36.0}
  - {center_m: [15.05, 7.75], size_m: [0.8, 2.7], yaw_deg: 137.0}
  - {center_m: [22.25, 12.65], size_m: [1.7, 0.75], yaw_deg: 37.0}
  - {center_m: [2.4, 18.8], size_m: [2.6, 1.35], yaw_deg: 51.0}
  - {center_m: [10.2, 6.65], size_m: [0.9, 1.2], yaw_deg: 48.0}
  - {center_m: [1.8, 26.75], size_m: [1.95, 0.55], yaw_deg: 70.0}
  - {center_m: [20.4, 20.15], size_m: [2.1, 0.85], yaw_deg: 141.0}
  - {center_m: [6.2, 9.9], size_m: [0.7, 2.3], yaw_deg: 160.0}
cylinders:
  - {center_m: [2.8, 24.4], radius_m: 0.55}
  - {center_m: [5.95, 23.3], radius_m: 0.55}
  - {center_m: [12.9, 22.1], radius_m: 0.8}
walls:
  - {from_m: [4.75, 3.4], to_m: [12.05, 3.4], thickness_m: 0.15}
  - {from_m: [0.0, 1.35], to_m: [7.75, 1.35], thickness_m: 0.15}
  - {from_m: [18.7, 0.0], to_m: [18.7, 7.55], thickness_m: 0.15}
  - {from_m: [18.8, 30.0], to_m: [18.8, 26.6], thickness_m: 0.15}
