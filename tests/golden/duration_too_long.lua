-- golden: check
-- exit: 2
-- message: duration_too_long.lua:4: scenario.duration: 10000000 s is beyond the limit of 7200 s
scenario { name = "golden", duration = 1e7 }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
mission { takeoff(1), land() }
