-- golden: check
-- exit: 2
-- message: person_through_forklift.lua:9: person[1] 'person1': its path's leg from point 1 to 2 passes through the parked forklift 'parked' at (9.40, 0.50, 1.00)
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
forklift { name = "parked", at = {10, 0}, yaw = 90 }
person { path = { {8, 0.5}, {12, 0.5} } }
mission { takeoff(1), land() }
