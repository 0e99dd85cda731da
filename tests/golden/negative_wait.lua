-- golden: check
-- exit: 2
-- message: negative_wait.lua:8: wait(seconds): expected a duration in seconds >= 0, got -1
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
mission { takeoff(1), wait(-1), land() }
