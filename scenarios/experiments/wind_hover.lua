-- The study's hover wind test (DESIGN.md section 1): the drone hovers at 1 m with a fan
-- blowing along x, at no wind and at the fan's three levels (2.30, 2.71, 3.24 m/s at the
-- drone). OptiTrack logged the ground truth; here mocap.csv does, at 120 Hz. The report's
-- max_drift_m gives the max drift in x and y from the hover point, and the matrix prints
-- the table the study published:
--   adit matrix scenarios/experiments/wind_hover.lua --plot
-- The drone flies on its own estimate (EKF over VIO, IMU, compass), as the real one did.
scenario { name = "wind_hover", duration = 60,
           description = "hover 30 s at 1 m, fan 2 m upwind blowing along +x; the calibration test" }

local study = require "lib.study"
local wind = param("wind", 2.30)       -- m/s at the drone: 0, 2.30, 2.71 or 3.24 in the study

drone    { vehicle = vehicle "prototype_v1", start = {0, 0, 0}, controller_state = "estimator" }
study.fan_at({-2.0, 0, 1.0}, {1, 0, 0}, wind, 2.0)
-- A lab floor with nothing to map: the cameras are off (the tracking camera is the VIO).
sensors  { depth = { enabled = false }, detector = { enabled = false } }
mocap    { rate = 120 }
plot     { view = "side" }

-- Take off, let the hover settle 5 s (not measured), hold 30 s (measured), land.
mission  { takeoff(1.0), hold { duration = 30, settle = 5 }, land() }

-- Each run: no contact, and within twice the published drift (the 30 % agreement over
-- several seeds is the calibration test, bench/calibrate_hover --check).
local published = { [0] = { 0.189, 0.288 }, [2.30] = { 0.381, 0.294 }, [2.71] = { 0.471, 0.283 },
                    [3.24] = { 0.535, 0.213 } }
local row = published[wind] or { 0.6, 0.3 }
expect   { no_collision(), max_drift("x"):below(2 * row[1]), max_drift("y"):below(2 * row[2]),
           returned_to_start(1.0) }
matrix   { wind = { 0, 2.30, 2.71, 3.24 }, table = { "max_drift_m.x", "max_drift_m.y" } }
