-- The Unreal/AirSim experiment of the study: a tunnel with a parked forklift and workers on
-- the move. The drone runs the inspection planner past the forklift (mapped like the walls)
-- and the people (tracked, kept out of the map, avoided). Add --video run.mp4 to see the
-- chase view beside the RGB, depth and segmentation images, as the study showed them.
scenario { name = "forklift_tunnel", duration = 540 }

tunnel   { profile = horseshoe { width = 4.5, height = 4.5 }, segments = { straight(30) },
           dead_end = true, material = "shotcrete" }
forklift { at = {12, -1.35}, yaw = 0 }
-- A worker walks out toward the entrance past the drone; another crosses ahead of it. (The
-- drone's cameras look forward only: a walker overtaking it from behind is not seen.)
person   { path = { {26, 1.5}, {3, 1.5} }, speed = 0.5, mode = "once" }
person   { path = { {22, 1.9}, {22, -1.5} }, speed = 0.4, mode = "once", start_delay = 60 }

drone    { vehicle = vehicle "prototype_v2", start = {1, 0, 0}, controller_state = "estimator" }
sensors  { depth = { rate = 30, width = 320, height = 240 } }

mission  { takeoff(1.0), autonomy "tunnel_inspection", land() }

expect   {
  no_collision(),
  always(separation_to_people():above(1.0)),
  states_in_order { "Init", "Forward", "AfterInfoGatherForward", "PreInspection", "Inspection",
                    "Backward", "Stop" },
  face_coverage():at_least(0.9),
  -- The drone lands where its estimate says the start is. VIO drifts ~1 % of the ~90 m flown;
  -- back home the planner fixes its position against the map it built at the start: across
  -- and in height from the walls and the floor, along the tunnel from where the walls begin
  -- at the portal.
  returned_to_start(0.5),
}
