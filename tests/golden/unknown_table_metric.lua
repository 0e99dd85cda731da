-- golden: check
-- exit: 2
-- message: unknown_table_metric.lua:8: matrix.table[2]: no metric 'max_drift_m.w' (did you mean 'max_drift_m.x'?)
scenario { name = "golden", duration = 20 }
local wind = param("wind", 0)
drone { vehicle = vehicle "prototype_v1", start = {0, 0, 0} }
mission { takeoff(1), hold(2), land() }
matrix { wind = { 0, 2.3 }, table = { "max_drift_m.x", "max_drift_m.w" } }
