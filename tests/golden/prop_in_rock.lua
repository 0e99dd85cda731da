-- golden: check
-- exit: 2
-- message: prop_in_rock.lua:8: prop[1] 'crate' reaches 0.30 m into the tunnel's lining at (9.61, 2.00, 0.72): move it into the open or make it smaller (props stand in the tunnel, not in the rock)
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
prop { name = "crate", at = {10, 1.8, 0}, size = {1, 1, 1} }
mission { takeoff(1), land() }
