-- golden: run
-- exit: 2
-- message: scenario error: two_branches_fly.lua:8: go_to wants the vehicle while go_to (two_branches_fly.lua:8) is still flying: parallel branches may not both fly the vehicle
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
mission { takeoff(1), parallel { go_to { 5, 0, 1 }, go_to { 3, 1, 1 } }, land() }
