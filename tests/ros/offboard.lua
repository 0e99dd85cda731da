-- A ROS node written for PX4 + MAVROS flies the tunnel through adit-ros: up, 3 m in and
-- back, down where it started.
scenario { name = "ros_offboard", duration = 60 }
tunnel { profile = horseshoe { width = 4.0, height = 4.5 }, segments = { straight(20) }, dead_end = true }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { detector = { enabled = false } }
mission { autonomy "tunnel_inspection" }
expect {
  no_collision(),
  returned_to_start(0.5),
}
