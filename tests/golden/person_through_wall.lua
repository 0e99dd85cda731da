-- golden: check
-- exit: 2
-- message: person_through_wall.lua:9: person[1] 'person1': its path's leg from point 1 to 2 passes through 'pillar' at (9.75, 0.00, 1.00)
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
prop { name = "pillar", at = {10, 0, 0}, size = {0.5, 3.9, 3} }
person { path = { {8, 0}, {12, 0} } }
mission { takeoff(1), land() }
