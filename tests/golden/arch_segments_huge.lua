-- golden: check
-- exit: 2
-- message: arch_segments_huge.lua:5: profile.arc_segments: 1e+09 is beyond the limit of 256 segments
scenario { name = "golden", duration = 20 }
tunnel { profile = horseshoe { width = 4, height = 4, arc_segments = 1e9 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
mission { takeoff(1), land() }
