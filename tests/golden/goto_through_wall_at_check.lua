-- golden: check
-- exit: 2
-- message: goto_through_wall_at_check.lua:9: go_to{5, 4, 1}: the straight line from (5.00, 0.00, 1.00) passes through 'tunnel' at (5.00, 2.00, 1.00) (if flying into it is the point, write go_to{..., through_walls = true})
-- Every point of the mission's opening is fixed, so check follows the vehicle from the
-- start (take-off above it, then each go_to) and finds the wall before any flight.
scenario { name = "golden", duration = 200 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
mission { takeoff(1), go_to { 5, 0, 1 }, hold(60), go_to { 5, 4, 1 }, land() }
