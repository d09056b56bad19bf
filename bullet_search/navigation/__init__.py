"""Planning and driving on a robot's map: grids, planners, the follower, zigzag, Distance Bug."""
