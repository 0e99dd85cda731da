-- golden: check
-- exit: 2
-- message: matrix_unknown_axis.lua:9: matrix.wind: the scenario has no parameter or key 'wind' for this axis (declare it with param("wind", default))
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
mission { takeoff(1), land() }
matrix { wind = { 0, 2.3 } }
