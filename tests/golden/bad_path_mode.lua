-- golden: check
-- exit: 2
-- message: bad_path_mode.lua:8: person[1].mode: expected "loop", "back_and_forth" or "once", got "pingpong"
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
person { path = { {5, 1}, {10, 1} }, mode = "pingpong" }
mission { takeoff(1), land() }
