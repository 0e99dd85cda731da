-- golden: check
-- exit: 2
-- message: memory_bomb_at_load.lua:8: memory budget exceeded (256 MiB)
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
local t = {} for i = 1, 1e9 do t[i] = string.rep("x", 65536) .. i end
mission { takeoff(1), land() }
