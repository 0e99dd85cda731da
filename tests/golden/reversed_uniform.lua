-- golden: check
-- exit: 2
-- message: reversed_uniform.lua:8: uniform(a, b): needs a <= b, got 2, 1
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
person { at = {5, 1}, speed = uniform(2, 1) }
mission { takeoff(1), land() }
