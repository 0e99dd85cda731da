-- A sweep whose client crashes in some runs (a drawn `crash`): those runs end in error with
-- the client's reason, the others pass, and the sweep goes on to its last run.
scenario { name = "sweep_clients", duration = 30 }
drone { vehicle = vehicle "prototype_v1", start = {0, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
local crash = param("crash", integer(0, 1))
mission {
  autonomy { command = { "python3", "bad_client.py", crash == 1 and "crash" or "ok" }, timeout = 5 },
}
expect { no_collision() }
