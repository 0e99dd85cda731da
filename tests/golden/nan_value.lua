-- golden: check
-- exit: 2
-- message: nan_value.lua:8: person[1].speed: expected a finite number, got NaN
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
person { at = {5, 1}, speed = 0/0 }
mission { takeoff(1), land() }
