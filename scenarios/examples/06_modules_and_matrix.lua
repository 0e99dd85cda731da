-- Tutorial 6: shared modules, and a matrix of variants for CI.
--   adit check scenarios/examples/06_modules_and_matrix.lua   lists the axes
--   adit run scenarios/examples/06_modules_and_matrix.lua --set walkers=2 --set wind=1.5
-- Any key the scenario sets can be overridden by its path too: --set person[1].speed=1.4
local site = require "lib.site"

scenario { name = "tutorial_matrix", duration = 90 }
site.tunnel(30)
site.walkers(param("walkers", 1), param("walker_speed", 1.0))
fan { name = "vent", at = {28, 0, 1.5}, toward = {-1, 0, 0}, speed = param("wind", 0.0) }

drone { vehicle = vehicle "prototype_v1", start = {1, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }

mission { takeoff(1.2), go_to { 12, 0, 1.2, speed = 0.6 }, hold(2), go_to { 1, 0, 1.2, speed = 0.6 }, land() }
expect { no_collision(), always(separation_to_people():above(0.6)), returned_to_start(0.3) }

-- adit matrix runs every combination except the excluded ones.
matrix {
  walkers = { 1, 2 },
  wind = { 0, 1.5 },
  exclude = { { walkers = 2, wind = 1.5 } },
}
