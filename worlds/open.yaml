# open: the calibration world, 24 m x 30 m with the boundary walls only and the start area in
# the centre. Nothing is in the way, so each strategy's coverage here is its ceiling: what the
# strategy loses to itself (overlap, travel, meetings, the world's edge), never to obstacles.
# Schema: worlds/README.md.
name: open
description: calibration world, boundary walls only, robots start in the centre
size_m: [24.0, 30.0]
cell_m: 0.05
boundary_wall: {thickness_m: 0.2}
obstacle_height_m: 0.5
start_area: {center_m: [12.0, 15.0], size_m: [2.0, 2.0]}
boxes: []
cylinders: []
walls: []
