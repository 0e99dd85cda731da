-- Tutorial 8: your own autonomy stack as a separate process (docs/external-autonomy.md).
-- adit starts the command in this file's folder, passes it the socket in $ADIT_COMPANION and
-- flies its setpoints during the autonomy step, in lockstep: the run waits for each answer.
-- Run it:  adit run scenarios/examples/08_python_client.lua
-- (python/examples/waypoints.py: take off, three waypoints, land, in about 30 lines.)
scenario { name = "tutorial_python_client", duration = 60 }

drone { vehicle = vehicle "prototype_v1", start = {0, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }

mission {
  autonomy {
    command = { "python3", "../../python/examples/waypoints.py" },
    timeout = 10,  -- seconds of wall time the client may take to answer one step
  },
}

expect {
  no_collision(),
  states_in_order { "Climb", "Leg1", "Leg2", "Leg3", "Land" },
  returned_to_start(0.3),
}
