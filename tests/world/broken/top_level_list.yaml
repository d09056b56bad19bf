# expect: must be a mapping of keys to values, got a list of 2 items
- size_m
- cell_m
