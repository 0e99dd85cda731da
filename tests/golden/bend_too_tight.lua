-- golden: check
-- exit: 2
-- message: bend_too_tight.lua:5: tunnel.segments[2].radius 1 m is tighter than the tunnel's half width 2 m
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20), bend { radius = 1, angle = 30 } } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
mission { takeoff(1), land() }
