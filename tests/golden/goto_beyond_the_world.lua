-- golden: check
-- exit: 2
-- message: goto_beyond_the_world.lua:6: go_to{1e+09, 0, 1}: the target is 1e+09 m from the origin, past the world's edge at 2000 m
scenario { name = "golden", duration = 60 }
drone { vehicle = vehicle "prototype_v1", start = {0, 0, 0} }
mission { takeoff(1), go_to { 1e9, 0, 1 }, land() }
