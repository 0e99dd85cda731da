-- The reference workload of DESIGN.md section 6 (without the autonomy, which comes later):
-- a 40 m horseshoe tunnel with a dead end, two people walking, a parked forklift and a fan.
-- The drone flies in on the true state, holds, and flies back. Used by bench_render.
scenario { name = "reference_tunnel", duration = 150 }

tunnel   { profile = horseshoe { width = 4.0, height = 4.5 },
           segments = { straight(20), bend { radius = 30, angle = 15 }, straight(12) },
           dead_end = true, material = "shotcrete" }
person   { path = { {6, 1.3}, {18, 1.3} }, speed = 1.1, loop = true }
person   { path = { {24, -1.2}, {16, -1.3} }, speed = 0.9, loop = true, start_delay = 5 }  -- short of the forklift
forklift { at = {14, -1.0}, yaw = 0 }
fan      { at = {10, 1.6, 2.8}, toward = {0, -1, 0}, speed = 2.3, ref_distance = 1.6 }

local v1 = vehicle "prototype_v1"
drone    { vehicle = v1, start = {1, 0, 0} }
sensors  { depth = { rate = 30, width = 320, height = 240 } }

mission  { takeoff(1.2), go_to { 20, 0, 1.2, speed = 0.5 }, hold(5), go_to { 1, 0, 1.2, speed = 0.5 }, land() }

expect   { no_collision(), returned_to_start(0.5) }
