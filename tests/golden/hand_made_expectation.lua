-- golden: check
-- exit: 2
-- message: hand_made_expectation.lua:8: expect[2].pred: expected a comparison such as separation_to_people():above(1.0)
scenario { name = "golden", duration = 20 }
drone { vehicle = vehicle "prototype_v1", start = {0, 0, 0} }
mission { takeoff(1), hold(2), land() }
-- A table made by hand instead of by always(...): it has no comparison to watch.
expect { no_collision(), { __kind = "always", name = "always(nothing)" } }
