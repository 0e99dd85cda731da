-- Tutorial 3: values drawn from distributions, named parameters and requirements.
--   adit check scenarios/examples/03_randomness.lua --seed 4   shows the values of seed 4
--   adit run   scenarios/examples/03_randomness.lua --set walker_speed=1.4
scenario { name = "tutorial_random", duration = 90, max_draws = 500 }

tunnel { profile = rectangle { width = 5, height = 4 }, segments = { straight(25) }, dead_end = true }

-- param() names a value so --set can override it and the report lists it.
local speed_a = param("walker_speed", uniform(0.8, 1.4))
local speed_b = param("second_walker_speed", truncnormal(1.1, 0.3, 0.6, 1.6))
-- A draw that breaks a requirement is drawn again (whole scenario, up to max_draws times).
require(math.abs(speed_a - speed_b) > 0.1, "the walkers do not walk in lockstep")

person { path = { {6, 1.8}, {20, 1.8} }, speed = speed_a, mode = "back_and_forth" }
person { path = { {20, -1.8}, {6, -1.8} }, speed = speed_b, mode = "back_and_forth" }

-- Any number may be a distribution; a point may be drawn in a box.
drone { vehicle = vehicle "prototype_v1", start = point_in { min = {1, -0.5, 0}, max = {2, 0.5, 0} } }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }

mission {
  takeoff(choice { 1.0, 1.2, 1.4, weights = { 1, 2, 1 } }),
  go_to { 12, 0, 1.2, speed = 0.8 },
  hold(normal(3, 0.5)),
  go_to { 2, 0, 1.2, speed = 0.8 },
  land(),
}

expect { no_collision(), always(separation_to_people():above(0.8)) }
