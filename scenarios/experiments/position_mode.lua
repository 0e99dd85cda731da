-- The position-mode warm-up of the study: fly through a list of target points in an open
-- hall on the onboard estimate (EKF on VIO, IMU and compass), as the operator would in
-- PX4's position mode, and come back to land where it took off.
scenario { name = "position_mode", duration = 150 }

drone    { vehicle = vehicle "prototype_v1", start = {0, 0, 0}, controller_state = "estimator" }

mission  {
  takeoff(1.5),
  go_to { 3, 0, 1.5, speed = 0.5 },
  go_to { 3, 3, 2.0, speed = 0.5 },
  go_to { 0, 3, 2.0, speed = 0.5, yaw = 180 },
  go_to { 0, 0, 1.5, speed = 0.5, yaw = 0 },
  hold(3),
  land(),
}

expect   {
  no_collision(),
  always(speed():below(1.0)),
  max_drift("xy"):below(0.3),   -- the true position against the held one: VIO drift shows
  returned_to_start(0.3),
}
