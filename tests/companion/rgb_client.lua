-- A client asks for the RGB camera with segmentation in a tunnel with a worker ahead.
scenario { name = "rgb_client", duration = 20 }
tunnel { profile = horseshoe { width = 4.0, height = 4.5 }, segments = { straight(20) }, dead_end = true }
person { name = "worker", path = { {5, 0.5}, {5.5, 0.5} }, speed = 0.2, mode = "back_and_forth" }
drone { vehicle = vehicle "prototype_v1", start = {1, 0, 0} }
sensors { depth = { enabled = false }, detector = { enabled = false },
          rgb = { enabled = true, segmentation = true } }
mission { autonomy { command = { "python3", "rgb_client.py" } } }
expect { no_collision() }
