-- golden: check
-- exit: 2
-- message: unknown_prop.lua:9: mapped_fraction("panel") > 0.5: no prop named 'panel'
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
mission { takeoff(1), land() }
expect { mapped_fraction("panel"):above(0.5) }
