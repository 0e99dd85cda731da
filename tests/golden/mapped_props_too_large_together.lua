-- golden: check
-- exit: 2
-- message: mapped_props_too_large_together.lua:10: mapped_fraction("b") > 0.5: the judged props' largest faces come to 3200 m2, and mapped_fraction judges at most 2500 m2 in all (a 50 x 50 m wall): judge smaller props
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
prop { name = "a", at = {10, 0, 0}, size = {40, 0.05, 40} }
prop { name = "b", at = {10, 0, 0}, size = {40, 0.05, 40} }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
mission { takeoff(1), land() }
expect { mapped_fraction("a"):above(0.5), mapped_fraction("a"):below(0.9),
         mapped_fraction("b"):above(0.5) }
