-- A short dead end for tests: the whole inspection mission in about two minutes.
scenario { name = "short_dead_end", duration = 240 }
tunnel   { profile = rectangle { width = 4.0, height = 3.5 }, segments = { straight(8) }, dead_end = true }
person   { path = { {7, 1.6}, {4, -1.6} }, speed = 0.3, mode = "once", start_delay = 30 }
drone    { vehicle = vehicle "prototype_v1", start = {1, 0, 0}, controller_state = "estimator" }
mission  { takeoff(1.0), autonomy "tunnel_inspection", land() }
expect   { no_collision(), states_in_order { "Init", "PreInspection", "Inspection", "Backward", "Stop" },
           face_coverage():at_least(0.9), returned_to_start(0.5) }
