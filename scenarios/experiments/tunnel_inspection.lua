-- The Gazebo experiment of the study: a 40 m tunnel with a dead end and two people walking
-- predefined straight lines. The drone takes off at the entrance, flies the inspection
-- planner (forward while free, look around, RRT to the face, zigzag over it, back, land)
-- on its own estimate, map and person tracks.
scenario { name = "tunnel_inspection", duration = 600 }

tunnel   { profile = horseshoe { width = 4.0, height = 4.5 },
           segments = { straight(20), bend { radius = 30, angle = 15 }, straight(12) },
           dead_end = true, material = "shotcrete" }
-- One worker walks out along the left wall (0.6 m from it, round the start of the bend),
-- towards and past the drone; one crosses the tunnel once, ahead of it. (The cameras look
-- forward only: a worker overtaking the drone from behind is not seen. How often that
-- comes too close is what scenarios/tunnel_inspection_sweep.lua measures.)
person   { path = { {24, 1.68}, {22, 1.47}, {20, 1.4}, {4, 1.4} }, speed = 0.5, mode = "once" }
person   { path = { {17, -1.7}, {17, 1.7} }, speed = 0.4, mode = "once", start_delay = 50 }

local v1 = vehicle "prototype_v1"
drone    { vehicle = v1, start = {1, 0, 0}, controller_state = "estimator" }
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
