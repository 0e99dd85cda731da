-- golden: run
-- exit: 2
-- message: scenario error: error_in_mission_function.lua:8: attempt to index a nil value (local 'speeds')
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
mission { takeoff(1), function() local speeds = nil; run(go_to { 5, 0, speeds.cruise }) end, land() }
