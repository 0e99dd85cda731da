-- The study's wind-test set-up (DESIGN.md section 1): a fan with three power levels, and
-- the drone's air speed at the hover point as the level. Shared by wind_hover.lua and
-- wind_straight.lua, so both tests blow the same air.
--
-- The jet's turbulence was fitted to the published hover table by
--   build/bench/calibrate_hover --fit vio.wander_m,rotor_drag_coefficient,fan.turbulence,fan.turbulence_time,fan.turbulence_lateral
-- (procedure and result: docs/validation.md); the vehicle's half of the fit is in
-- assets/vehicles/prototype_v1.lua (vio).
local study = {}

study.fan = {
  radius = 0.3,                -- assumption: a 0.6 m floor fan
  spread = 0.094,              -- round-jet half-velocity spread (literature), not fitted
  turbulence = 0.343,          -- fitted: rms fluctuation / local mean speed
  turbulence_time = 1.31,      -- fitted: correlation time (s)
  turbulence_lateral = 0.457,  -- fitted: rms across the jet / rms along it
}

-- A fan at `at` blowing `toward`, giving `level` m/s on its axis `distance` m downwind.
function study.fan_at(at, toward, level, distance)
  fan { name = "study_fan", at = at, toward = toward, speed = level, ref_distance = distance,
        radius = study.fan.radius, spread = study.fan.spread, turbulence = study.fan.turbulence,
        turbulence_time = study.fan.turbulence_time, turbulence_lateral = study.fan.turbulence_lateral }
end

return study
