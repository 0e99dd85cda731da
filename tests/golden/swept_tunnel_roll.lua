-- golden: check
-- exit: 2
-- message: swept_tunnel_roll.lua:5: tunnel.roll: only a mesh tunnel (tunnel { mesh = "file" }) takes roll
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) }, roll = 5 }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
mission { takeoff(1), land() }
