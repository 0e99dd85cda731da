-- golden: check
-- exit: 2
-- message: client_and_builtin_autonomy.lua:7: autonomy "tunnel_inspection": the mission also runs a client (client_and_builtin_autonomy.lua:7); a run has one companion computer
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) }, dead_end = true }
drone { vehicle = vehicle "prototype_v1", start = {1, 0, 0} }
mission { autonomy "tunnel_inspection", autonomy { command = { "python3", "x.py" } } }
