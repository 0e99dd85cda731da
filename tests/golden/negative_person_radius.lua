-- golden: check
-- exit: 2
-- message: negative_person_radius.lua:8: person[1].radius: expected a positive number, got -0.3
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
person { at = {8, 0, 0}, radius = -0.3 }
mission { takeoff(1), land() }
