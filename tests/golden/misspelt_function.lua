-- golden: check
-- exit: 2
-- message: misspelt_function.lua:8: unknown name 'persn' (did you mean 'person'?)
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
persn { at = {5, 1} }
mission { takeoff(1), land() }
