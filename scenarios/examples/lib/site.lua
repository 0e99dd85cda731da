-- A shared module for the tutorial: scenarios load it with require "lib.site". Modules come
-- from the scenario's folder or assets/ only, and run in the same sandbox.
local site = {}

function site.tunnel(length)
  tunnel { profile = horseshoe { width = 4.5, height = 4.5 }, segments = { straight(length) }, dead_end = true }
end

function site.walkers(n, speed)
  for i = 1, n do
    local y = (i % 2 == 0) and 1.6 or -1.6
    person { name = "walker" .. i, path = { {4 + 3 * i, y}, {16 + 3 * i, y} }, speed = speed, mode = "back_and_forth" }
  end
end

return site
