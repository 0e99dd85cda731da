-- The offboard flight of offboard.lua from two starts, for adit matrix --ros: each run gets
-- its own roscore and its own offboard node (ADIT_ROS_LAUNCH).
scenario { name = "ros_offboard_matrix", duration = 60 }
tunnel { profile = horseshoe { width = 4.0, height = 4.5 }, segments = { straight(20) }, dead_end = true }
drone { vehicle = vehicle "prototype_v1", start = {param("start_x", 2), 0, 0} }
sensors { detector = { enabled = false } }
mission { autonomy "tunnel_inspection" }
expect {
  no_collision(),
  returned_to_start(0.5),
}
matrix { start_x = { 2, 4 } }
