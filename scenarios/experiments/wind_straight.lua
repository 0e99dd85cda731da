-- The study's straight-flight wind test (DESIGN.md section 1): fly 5 m straight along x at
-- the cruise speed through a fan blowing from the side (+y), at no wind and at 1.86, 2.36
-- and 2.71 m/s at the drone (on the jet's axis, halfway along the line), then land. The
-- report gives the intrinsic drift (take-off to landing offset in y,
-- metrics.intrinsic_drift_m) and the max drift in y from the straight line
-- (metrics.max_drift_m.y). The twin is calibrated on the hover test only: what it gives
-- here is a prediction (docs/validation.md).
--   adit matrix scenarios/experiments/wind_straight.lua --plot
scenario { name = "wind_straight", duration = 90,
           description = "5 m straight at 0.3 m/s across a fan jet blowing along +y" }

local study = require "lib.study"
local wind = param("wind", 2.36)       -- m/s at the drone: 0, 1.86, 2.36 or 2.71 in the study
local cruise = 0.3                     -- m/s, the planner's cruise speed (DESIGN.md section 1)

drone    { vehicle = vehicle "prototype_v1", start = {0, 0, 0}, controller_state = "estimator" }
study.fan_at({2.5, -2.0, 1.0}, {0, 1, 0}, wind, 2.0)
sensors  { depth = { enabled = false }, detector = { enabled = false } }
mocap    { rate = 120 }
plot     { view = "top" }

mission  { takeoff(1.0), hold(3),
           go_to { at = {5, 0, 1}, speed = cruise, measure_drift = true },
           hold(2), land() }

expect   { no_collision(), max_drift("y"):below(1.0), intrinsic_drift():below(1.0) }
matrix   { wind = { 0, 1.86, 2.36, 2.71 }, table = { "intrinsic_drift_m", "max_drift_m.y" } }
