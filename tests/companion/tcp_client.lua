-- The waypoint example over TCP on localhost: the same run as over the Unix socket.
scenario { name = "tutorial_python_client", duration = 60 }
drone { vehicle = vehicle "prototype_v1", start = {0, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
mission { autonomy { command = { "python3", "../../python/examples/waypoints.py" }, transport = "tcp" } }
expect { states_in_order { "Climb", "Leg1", "Leg2", "Leg3", "Land" }, returned_to_start(0.3) }
