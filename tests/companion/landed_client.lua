-- A client flies up and lands while it watches the flight controller's landed flag.
scenario { name = "landed_client", duration = 25 }
tunnel { profile = horseshoe { width = 4.0, height = 4.5 }, segments = { straight(20) }, dead_end = true }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, detector = { enabled = false } }
mission { autonomy { command = { "python3", "landed_client.py" } } }
expect { no_collision() }
