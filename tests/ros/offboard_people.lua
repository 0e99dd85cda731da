-- offboard.lua with the RGB camera and the person detector on and a worker standing ahead,
-- so adit-ros publishes the colour image, its camera_info and the detector's output too.
scenario { name = "ros_offboard_people", duration = 60 }
tunnel { profile = horseshoe { width = 4.0, height = 4.5 }, segments = { straight(20) }, dead_end = true }
person { name = "worker", path = { {14, 1.2}, {14.5, 1.2} }, speed = 0.2, mode = "back_and_forth" }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { rgb = { enabled = true } }
mission { autonomy "tunnel_inspection" }
expect {
  no_collision(),
  returned_to_start(0.5),
}
