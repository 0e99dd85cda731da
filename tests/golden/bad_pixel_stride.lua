-- golden: check
-- exit: 2
-- message: bad_pixel_stride.lua:5: mapping.pixel_stride: expected 1..64 (1: every pixel)
scenario { name = "golden", duration = 20 }
mapping { pixel_stride = 65 }
drone { start = {0, 0, 0} }
mission { takeoff(1), hold(2), land() }
