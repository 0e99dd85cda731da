-- mapped_fraction judges the map adit-onboard wrote (map.bt in the run folder) when the
-- onboard stack runs in its own process: the same verdict as in-process.
scenario { name = "mapped_by_process", duration = 25 }
tunnel { profile = rectangle { width = 4.0, height = 3.0 }, segments = { straight(8) }, dead_end = true }
prop { name = "plywood", at = {2.5, -1.93, 0.3}, size = {3, 0.05, 1.8}, material = "wood" }
drone { vehicle = vehicle "prototype_v1", start = {1, 0, 0} }
mission { takeoff(1.2), go_to { 2.5, 0, 1.2, speed = 0.4, yaw = -90 }, hold(2), land() }
expect { mapped_fraction("plywood"):above(0.9) }
