-- golden: check
-- exit: 2
-- message: start_in_rock.lua:7: drone.start (2.00, 3.00, 0.00) is not inside the tunnel (it would start in the rock or outside the portal); the tunnel's floor centre starts at (0.00, 0.00, 0.00)
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
drone { vehicle = vehicle "prototype_v1", start = {2, 3, 0} }
mission { takeoff(1), land() }
