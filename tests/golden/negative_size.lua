-- golden: check
-- exit: 2
-- message: negative_size.lua:8: prop[1].size: every extent must be positive
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
prop { at = {5, 0, 0}, size = {1, -2, 1} }
mission { takeoff(1), land() }
