-- golden: check
-- exit: 2
-- message: not_a_step.lua:8: mission[2]: expected a mission step (takeoff, go_to, hold, yaw, look_around, wait, land, autonomy, sequence, parallel) or a function, got "hold"
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
mission { takeoff(1), "hold", land() }
