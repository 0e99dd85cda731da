-- An autonomy step no ROS node takes: the run goes on to its duration and fails.
scenario { name = "ros_no_node", duration = 3 }
tunnel { profile = horseshoe { width = 4.0, height = 4.5 }, segments = { straight(10) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { detector = { enabled = false } }
mission { autonomy "tunnel_inspection" }
expect { no_collision() }
