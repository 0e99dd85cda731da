-- golden: check
-- exit: 2
-- message: autonomy_without_depth.lua:8: autonomy "tunnel_inspection" maps with the depth camera, which sensors { depth = { enabled = false } } turns off
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
mission { takeoff(1), autonomy "tunnel_inspection" }
