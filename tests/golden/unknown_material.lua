-- golden: check
-- exit: 2
-- message: unknown_material.lua:8: prop[1].material: unknown material "granite"; materials: shotcrete, concrete, rock, steel, foil, membrane, wood, hivis, yellow_paint, carbon
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
prop { at = {5, 0, 0}, material = "granite" }
mission { takeoff(1), land() }
