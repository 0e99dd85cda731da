-- golden: check
-- exit: 2
-- message: require_never_met.lua:9: require(..., "walkers faster than 2 m/s") rejected 1000 of 1000 draws of the sampled values; no draw satisfied every require() within the budget (scenario { max_draws = 1000 }): widen the distributions or relax the requirement
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
local s = param("speed", uniform(0.5, 1.5))
require(s > 2, "walkers faster than 2 m/s")
mission { takeoff(1), land() }
