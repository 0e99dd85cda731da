-- golden: check
-- exit: 2
-- message: unknown_state.lua:9: expect[1].states[2]: unknown state 'Landing'
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
mission { takeoff(1), land() }
expect { states_in_order { "Takeoff", "Landing" } }
