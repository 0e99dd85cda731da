-- golden: check
-- exit: 2
-- message: endless_loop_at_load.lua:8: instruction budget exceeded (200000000 instructions; an endless loop?)
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
while true do end
mission { takeoff(1), land() }
