-- golden: check
-- exit: 2
-- message: unknown_vehicle.lua:8: vehicle "prototype_v9": no file
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
local v = vehicle "prototype_v9"
mission { takeoff(1), land() }
