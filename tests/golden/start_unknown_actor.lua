-- golden: run
-- exit: 2
-- message: scenario error: start_unknown_actor.lua:9: start(name): no person or forklift named "wroker" (did you mean 'worker'?); there are: worker
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
person { name = "worker", at = {10, 1} }
mission { takeoff(1), function() start("wroker") end, land() }
