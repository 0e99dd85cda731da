-- The study's large-hall runs: an open hall (here 20 m long, 8 m wide, 4 m high, closed
-- at the far end) with people walking through it, across and along the drone's way. The
-- inspection planner flies to the far wall, scans it, and comes back.
-- It passes on seeds 1..10 (docs/validation.md): people are kept beyond 1 m (the rows' ends
-- keep off where the walker was seen heading for the face), and with the rows square to the
-- side walls 91 % of the face or more is seen.
scenario { name = "large_hall", duration = 700,
           description = "20 x 8 x 4 m hall, three people walking through, inspection of the far wall" }

tunnel   { profile = rectangle { width = 8.0, height = 4.0 }, segments = { straight(20) },
           dead_end = true, material = "concrete" }
-- Two cross the hall ahead of the drone, one walks its length and back beside the wall.
person   { name = "crossing1", path = { {8, -3.4}, {8, 3.4} }, speed = 0.8, mode = "once", start_delay = 30 }
person   { name = "crossing2", path = { {14, 3.4}, {14, -3.4} }, speed = 0.6, mode = "once", start_delay = 60 }
person   { name = "walker", path = { {3, 3.2}, {17, 3.2} }, speed = 1.0, mode = "back_and_forth" }

drone    { vehicle = vehicle "prototype_v1", start = {1, 0, 0}, controller_state = "estimator" }

mission  { takeoff(1.0), autonomy "tunnel_inspection", land() }

expect   {
  no_collision(),
  always(separation_to_people():above(1.0)),
  states_in_order { "Init", "PreInspection", "Inspection", "Backward", "Stop" },
  face_coverage():at_least(0.9),
  returned_to_start(0.5),
}
