-- golden: check
-- exit: 2
-- message: states_in_order_empty_entry.lua:8: states_in_order{...}[1]: expected a state name
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
expect { states_in_order { {} } }
mission { takeoff(1), land() }
