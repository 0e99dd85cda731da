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

-- The held and the landed position are the estimate's, which wanders from the truth as the
-- T265 does: the real vehicle hovering in still air drifted 0.19 m in x and 0.29 m in y (the
-- hover wind test the vehicle file is fitted to). Over 200 seeds the hold drifts 0.20 m
-- (median; 99 % below 0.42) and it lands 0.17 m from the start (99 % below 0.41), so the
-- bounds are the 0.5 m the long scenarios come home within (docs/validation.md).
expect   {
  no_collision(),
  always(speed():below(1.0)),
  max_drift("xy"):below(0.5),   -- the true position against the held one: VIO drift shows
  returned_to_start(0.5),
}
