-- golden: check
-- exit: 2
-- message: speed_is_a_word.lua:8: person[1].speed: expected a number or a distribution, got "fast"
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
person { at = {5, 1}, speed = "fast" }
mission { takeoff(1), land() }
