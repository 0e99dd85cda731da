-- The reference mission with what varies on site drawn at random, for `adit sweep`: the two
-- workers' speeds, a ventilation fan blowing across the tunnel at one of the study's levels
-- (or off), and the depth camera's and VIO's noise.
--   adit sweep scenarios/tunnel_inspection_sweep.lua --runs 200 --jobs 2
scenario { name = "tunnel_inspection_sweep", duration = 600, near_miss = 1.0 }

tunnel   { profile = horseshoe { width = 4.0, height = 4.5 },
           segments = { straight(20), bend { radius = 30, angle = 15 }, straight(12) },
           dead_end = true, material = "shotcrete" }
person   { path = { {24, 1.68}, {22, 1.47}, {20, 1.4}, {4, 1.4} }, speed = param("walker_speed", uniform(0.3, 0.8)), mode = "back_and_forth" }
person   { path = { {17, -1.7}, {17, 1.7} }, speed = param("crosser_speed", uniform(0.2, 0.6)), mode = "once",
           start_delay = param("crosser_delay", uniform(20, 80)) }
fan      { name = "vent", at = {10, -1.9, 1.2}, toward = {0, 1, 0},
           speed = param("fan_speed", choice { 0, 1.86, 2.36, 2.71 }), ref_distance = 1.9 }

drone    { vehicle = vehicle "prototype_v1", start = {1, 0, 0}, controller_state = "estimator" }
sensors  { depth = { rate = 30, width = 320, height = 240, noise = param("depth_noise", uniform(0.001, 0.004)) },
           vio = { position_noise = param("vio_noise", uniform(0.002, 0.006)) } }

-- The walker comes back, and overtakes from behind where the cameras do not look: new paths
-- keep 2 m from where people were seen walking, where the walls allow (the default since
-- 2026-12-24, set here as the sweeps before it had it; docs/validation.md has the sweeps
-- with and without).
planner  { walkway_pass = 2.0 }

mission  { takeoff(1.0), autonomy "tunnel_inspection", land() }

expect   {
  no_collision(),
  always(separation_to_people():above(1.0)),
  face_coverage():at_least(0.9),
  returned_to_start(0.5),
}
