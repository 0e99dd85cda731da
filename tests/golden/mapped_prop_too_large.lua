-- golden: check
-- exit: 2
-- message: mapped_prop_too_large.lua:9: mapped_fraction("wall") > 0.5: the judged props' largest faces come to 1000000000000 m2, and mapped_fraction judges at most 2500 m2 in all (a 50 x 50 m wall): judge smaller props
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
prop { name = "wall", at = {10, 0, 0}, size = {1e6, 0.05, 1e6} }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
mission { takeoff(1), land() }
expect { mapped_fraction("wall"):above(0.5) }
