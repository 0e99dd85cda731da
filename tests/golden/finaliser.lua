-- golden: check
-- exit: 2
-- message: finaliser.lua:8: finalisers (__gc) are not available in scenarios
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
setmetatable({}, { __gc = function() while true do end end })
mission { takeoff(1), land() }
