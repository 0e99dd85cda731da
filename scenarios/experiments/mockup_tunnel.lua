-- The study's mock-up tunnel (Fukushima): a short, narrow concrete tunnel with a dead end,
-- a refuge niche near the entrance, and a worker walking from the face into the niche. The
-- whole inspection mission: in, look around, RRT to the face, zigzag over it, back, land.
scenario { name = "mockup_tunnel", duration = 400,
           description = "12 m x 3.4 m x 3.2 m concrete dead end with a niche, one worker walking out" }

tunnel   { profile = rectangle { width = 3.4, height = 3.2 }, segments = { straight(12) },
           dead_end = true, material = "concrete",
           galleries = { gallery { at = 3.5, side = "right", length = 4, width = 2, height = 2.4 } } }
-- The worker leaves the face, walks towards the drone along the wall and steps into the
-- refuge niche near the entrance, where they stay.
person   { path = { {10.5, -1.25}, {3.5, -1.25}, {3.5, -4.5} }, speed = 0.5, mode = "once", start_delay = 20 }

drone    { vehicle = vehicle "prototype_v1", start = {1, 0, 0}, controller_state = "estimator" }

mission  { takeoff(1.0), autonomy "tunnel_inspection", land() }

expect   {
  no_collision(),
  always(separation_to_people():above(1.0)),
  states_in_order { "Init", "PreInspection", "Inspection", "Backward", "Stop" },
  face_coverage():at_least(0.9),
  returned_to_start(0.5),
}
