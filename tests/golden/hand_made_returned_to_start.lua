-- golden: check
-- exit: 2
-- message: hand_made_returned_to_start.lua:8: expect[1].tolerance: missing (a number is required)
scenario { name = "golden", duration = 20 }
drone { vehicle = vehicle "prototype_v1", start = {0, 0, 0} }
mission { takeoff(1), hold(2), land() }
-- Tables made by hand instead of by returned_to_start(0.5) and states_in_order {...} (this crashed the loader).
expect { { __kind = "returned_to_start" }, { __kind = "states_in_order", states = { 3 } } }
