-- golden: check
-- exit: 2
-- message: budget_caught.lua:8: instruction budget exceeded
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
local function spin() while true do end end
while true do pcall(spin) end
mission { takeoff(1), land() }
