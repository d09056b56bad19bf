# expect: not valid YAML
start_area:
	center_m: [1, 2]
