-- The study's wind-test set-up (DESIGN.md section 1): a fan with three power levels, and
-- the drone's air speed at the hover point as the level. Shared by wind_hover.lua and
-- wind_straight.lua, so both tests blow the same air.
--
-- The jet's turbulence was fitted to the published hover table by
--   build/bench/calibrate_hover --fit vio.wander_m,fan.turbulence,fan.turbulence_lateral
-- (procedure and result: docs/validation.md); the vehicle's half of the fit is in
-- assets/vehicles/prototype_v1.lua (vio, rotor_drag_coefficient).
local study = {}

study.fan = {
  radius = 0.3,                -- assumption: a 0.6 m floor fan
  spread = 0.094,              -- round-jet half-velocity spread (literature), not fitted
  turbulence = 0.429,          -- fitted: rms fluctuation / local mean speed
  turbulence_time = 1.0,       -- assumption: the jet meanders at about 1 Hz (s)
  -- fitted, then held: rms across the jet / rms along it. The fit runs it towards 0 (the
  -- table's y does not grow with the wind); 0.2 costs little misfit (docs/validation.md).
  turbulence_lateral = 0.20,
}

-- A fan at `at` blowing `toward`, giving `level` m/s on its axis `distance` m downwind.
function study.fan_at(at, toward, level, distance)
  fan { name = "study_fan", at = at, toward = toward, speed = level, ref_distance = distance,
        radius = study.fan.radius, spread = study.fan.spread, turbulence = study.fan.turbulence,
        turbulence_time = study.fan.turbulence_time, turbulence_lateral = study.fan.turbulence_lateral }
end

return study
