-- golden: check
-- exit: 2
-- message: tunnel_too_long.lua:5: tunnel.segments[2].length: 20010 is beyond the limit of 20000 m
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(10), straight(20000) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
mission { takeoff(1), land() }
