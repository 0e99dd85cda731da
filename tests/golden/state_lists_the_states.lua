-- golden: check
-- exit: 2
-- message: state_lists_the_states.lua:7: expect[1]: state "Hovering": no such state; the states are Init, Forward,
scenario { name = "golden", duration = 20 }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
mission { takeoff(1), land() }
expect { state "Hovering" }
