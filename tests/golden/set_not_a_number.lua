-- golden: check
-- exit: 2
-- message: set_not_a_number.lua:6: --set tunnel.profile.width=wide: expected a number
-- args: --set tunnel.profile.width=wide
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
mission { takeoff(1), land() }
