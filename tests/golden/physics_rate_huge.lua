-- golden: check
-- exit: 2
-- message: physics_rate_huge.lua:4: scenario.physics_rate: 1e+09 Hz is outside 100..20000 Hz
scenario { name = "golden", duration = 20, physics_rate = 1e9 }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
mission { takeoff(1), land() }
