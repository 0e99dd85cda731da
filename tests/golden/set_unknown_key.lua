-- golden: check
-- exit: 2
-- message: set_unknown_key.lua: --set tunnel.profile.widht=5: the scenario has no parameter or key 'tunnel.profile.widht' (did you mean 'tunnel.profile.width'?); it declares no param() (any key it sets can be overridden by its path, e.g. tunnel.profile.width)
-- args: --set tunnel.profile.widht=5
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
mission { takeoff(1), land() }
