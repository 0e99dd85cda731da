-- golden: run
-- exit: 2
-- message: scenario error: goto_through_wall.lua:8: go_to{5, 4, 1}: the straight line from (2.00, 0.00, 1.00) passes through 'tunnel' at (3.50, 2.00, 1.00) (if flying into it is the point, write go_to{..., through_walls = true})
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
mission { takeoff(1), function() run(go_to { 5, 4, 1 }) end, land() }
