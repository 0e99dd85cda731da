-- golden: check
-- exit: 2
-- message: signal_with_operator.lua:9: separation_to_people() compared with an operator
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
mission { takeoff(1), land() }
expect { separation_to_people() > 1.0 }
