-- golden: check
-- exit: 2
-- message: planner_standoff_too_far.lua:7: planner.standoff: at most 3 m (the depth camera's accurate range)
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
planner { standoff = 4 }
mission { takeoff(1), land() }
