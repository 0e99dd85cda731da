-- A client that misbehaves (tests/companion/bad_client.py MODE): the run must end with
-- verdict error and a reason, within the timeout, never hang.
scenario { name = "bad_client", duration = 30 }
drone { vehicle = vehicle "prototype_v1", start = {0, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
mission {
  autonomy { command = { "python3", "bad_client.py", param("mode", "hang") }, timeout = 2 },
}
expect { no_collision() }
