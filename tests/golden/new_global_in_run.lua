-- golden: run
-- exit: 2
-- message: scenario error: new_global_in_run.lua:8: assignment to unknown global 'counter' while the mission runs (globals are fixed once the scenario has loaded; use a local, or give the global a value at the top of the file)
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
mission { takeoff(1), function() counter = 1 end, land() }
