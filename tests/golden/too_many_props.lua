-- golden: check
-- exit: 2
-- message: too_many_props.lua:8: prop[10001]: beyond the limit of 10000 props in a world
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
for i = 1, 20000 do prop { at = {5, 0, 0}, size = {0.1, 0.1, 0.1} } end
mission { takeoff(1), land() }
