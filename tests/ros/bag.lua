-- A short inspection recorded with adit run --bag: a tunnel, a prop, a forklift and a walking
-- worker, the RGB camera and the person detector on, adit's own stack flying. The bag is
-- what is judged (tests/ros/check_bag.py), not the inspection: 30 s do not finish it.
scenario { name = "ros_bag", duration = 30 }
tunnel { profile = horseshoe { width = 4.0, height = 4.5 }, segments = { straight(14) }, dead_end = true }
prop { name = "crate", at = {8, 1.4, 0}, size = {0.8, 0.8, 0.8}, material = "wood" }
forklift { at = {11, -1.3}, yaw = 0 }
person { name = "worker", path = { {5, 1.2}, {10, 1.2} }, speed = 0.8, mode = "back_and_forth" }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { rgb = { enabled = true } }
mission { autonomy "tunnel_inspection" }
expect { no_collision() }
