-- golden: check
-- exit: 2
-- message: land_without_parentheses.lua:8: mission[2]: land without its parentheses is the step's constructor, not a step; write land()
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
mission { takeoff(1), land }
