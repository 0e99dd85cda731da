-- golden: check
-- exit: 2
-- message: depth_range_reversed.lua:7: sensors.depth.max_range: must exceed min_range
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { min_range = 3, max_range = 2 } }
mission { takeoff(1), land() }
