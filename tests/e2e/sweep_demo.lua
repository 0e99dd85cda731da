-- For the sweep tests: a worker crosses the drone's path at a random speed and offset; some
-- runs come closer than the near-miss distance. No cameras, so a run takes well under a second.
scenario { name = "sweep_demo", duration = 40, near_miss = 1.0 }
tunnel { profile = rectangle { width = 5, height = 4 }, segments = { straight(20) } }
local speed = param("walker_speed", uniform(0.6, 1.6))
local lane = param("walker_lane", uniform(0.4, 2.0))
person { name = "worker", path = { {14, lane}, {3, lane} }, speed = speed, mode = "once" }
drone { vehicle = vehicle "prototype_v1", start = {1, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
mission { takeoff(1.0), go_to { 10, 0, 1.0, speed = 0.8 }, hold(1), land() }
expect { no_collision() }
