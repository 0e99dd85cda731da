-- The mapping warm-up of the study: the L515 fails on reflective material. A short
-- rectangular tunnel with a steel sheet on the left wall and plywood on the right; the drone
-- flies down the middle looking at the steel, and back looking at the plywood, while the
-- onboard map is built. The plywood must be in the map; the steel sheet, as on the real
-- sensor, mostly is not.
scenario { name = "reflective_mapping", duration = 120 }

tunnel   { profile = rectangle { width = 4.0, height = 3.0 }, segments = { straight(14) },
           dead_end = true, material = "shotcrete" }
prop     { name = "steel_sheet", at = {7, 1.93, 0.3}, size = {6, 0.05, 1.8}, material = "steel" }
prop     { name = "plywood", at = {7, -1.93, 0.3}, size = {6, 0.05, 1.8}, material = "wood" }

drone    { vehicle = vehicle "prototype_v1", start = {1, 0, 0}, controller_state = "estimator" }
sensors  { depth = { rate = 30, width = 320, height = 240 } }
mapping  { every_nth_frame = 3 }

mission  {
  takeoff(1.2),
  go_to { 3.5, 0, 1.2, speed = 0.3, yaw = 90 },   -- face the steel sheet
  go_to { 10.5, 0, 1.2, speed = 0.3 },
  go_to { 10.5, 0, 1.2, yaw = -90 },              -- turn to the plywood
  hold(3),
  go_to { 3.5, 0, 1.2, speed = 0.3 },
  go_to { 1, 0, 1.2, speed = 0.3, yaw = 0 },
  land(),
}

expect   {
  no_collision(),
  mapped_fraction("plywood"):above(0.9),
  mapped_fraction("steel_sheet"):below(0.6),
  returned_to_start(0.5),
}
