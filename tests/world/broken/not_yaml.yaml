# expect: not valid YAML
size_m: [24.0, 30.0
cell_m: 0.05
