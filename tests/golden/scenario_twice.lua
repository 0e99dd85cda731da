-- golden: check
-- exit: 2
-- message: scenario_twice.lua:8: scenario { } given twice
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
scenario { name = "again" }
mission { takeoff(1), land() }
