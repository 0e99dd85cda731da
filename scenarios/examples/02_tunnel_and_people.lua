-- Tutorial 2: a tunnel, a worker walking, waypoints, and the distance kept to the worker.
scenario { name = "tutorial_tunnel", duration = 90 }

-- A horseshoe profile swept along straight and bent segments, closed at the far end.
-- Each surface may have its own material (the depth camera sees steel differently).
tunnel {
  profile  = horseshoe { width = 4.0, height = 4.5 },
  segments = { straight(12), bend { radius = 30, angle = 10 }, straight(8) },
  dead_end = true,
  material = "shotcrete",
  materials = { floor = "concrete" },
}

-- A worker walking back and forth along the left wall (points are {x, y} on the floor).
person { name = "worker", path = { {4, 1.3}, {14, 1.3} }, speed = 1.0, mode = "back_and_forth" }

drone { vehicle = vehicle "prototype_v1", start = {1, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }

-- go_to flies a straight line at a trapezoidal speed profile; yaw = 0 faces +x.
mission {
  takeoff(1.2),
  go_to { 10, -1.0, 1.2, speed = 0.6 },
  hold(3),
  go_to { 1, 0, 1.2, speed = 0.6 },
  land(),
}

expect {
  no_collision(),
  always(separation_to_people():above(1.0)),
  returned_to_start(0.2),
}
