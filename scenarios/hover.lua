-- Hover in still air on an open floor, flying on the true state: isolates physics and control.
scenario { name = "hover", duration = 40,
           description = "take off to 1 m, hold 30 s, land; the reference for drift in still air" }

local v1 = vehicle "prototype_v1"
drone    { vehicle = v1, start = {0, 0, 0} }

mission  { takeoff(1.0), hold(30), land() }

expect   { no_collision(),
           max_drift("xy"):below(0.05),
           max_drift("z"):below(0.05),
           returned_to_start(0.2) }
