-- Hover 30 s in the jet of a fan blowing along x (the study's hover wind test).
-- The fan level is the wind speed at the drone: adit run scenarios/wind_hover.lua --set wind=2.71
scenario { name = "wind_hover", duration = 50,
           description = "hover at 1 m with a fan 2 m upwind blowing along +x" }

local wind = param("wind", 2.30)       -- m/s at the drone: 2.30, 2.71 or 3.24 in the study

local v1 = vehicle "prototype_v1"
drone    { vehicle = v1, start = {0, 0, 0} }
fan      { at = {-2.0, 0, 1.0}, toward = {1, 0, 0}, speed = wind, ref_distance = 2.0 }

mission  { takeoff(1.0), hold(30), land() }

expect   { no_collision(), max_drift("xy"):below(1.0) }
matrix   { wind = {0, 2.30, 2.71, 3.24} }
