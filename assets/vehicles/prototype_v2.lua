-- Prototype v2 of the CMU tunnel-inspection study (DESIGN.md section 1): same drive train as
-- v1, DJI Manifold 2-C, CUAV Nora, components packed closer to the centre, stronger gear and
-- guards. Sources as in prototype_v1.lua.
return {
  name = "prototype_v2",
  description = "v1 drive train, Manifold 2-C, CUAV Nora, compact layout, stronger gear and guards",

  -- assumption: the mass is not published. DESIGN.md suggests ~1300 g, but with the
  -- published ~2500 g static thrust that breaks the study's own Formula 9 (thrust >= 2 x
  -- weight: 2500 < 2600), and adit refuses such a vehicle. We take 1250 g, the heaviest
  -- mass the rule allows: heavier than v1 (stronger gear and guards, Manifold 2-C).
  mass_kg = 1.250,
  -- assumption: published "smaller inertia" (components closer to the centre): ~15 % below v1.
  inertia_kgm2 = { 0.0038, 0.0043, 0.0070 },
  diagonal_m = 0.250,                      -- published: same frame size as v1
  rotor_height_m = 0.030,                  -- assumption
  prop_diameter_m = 6 * 0.0254,            -- published: same drive train
  prop_pitch_m = 4.5 * 0.0254,             -- published
  motor_kv = 2450,                         -- published
  motor_loaded_speed_fraction = 0.80,      -- assumption, as v1
  motor_efficiency = 0.80,                 -- assumption, as v1
  static_thrust_total_kg = 2.500,          -- published: same drive train
  thrust_reference_voltage_V = 14.8,       -- assumption, as v1
  km_over_kf_m = 0.016,                    -- DESIGN.md section 5
  motor_tau_up_s = 0.012,                  -- DESIGN.md section 5
  motor_tau_down_s = 0.025,                -- DESIGN.md section 5
  rotor_drag_coefficient = 3.66e-5,        -- v1's fitted value (same drive train); v2 was not wind-tested
  drag_area_m2 = { 0.032, 0.032, 0.062 },  -- assumption: slightly larger guards than v1
  frame_size_m = { 0.14, 0.10, 0.07 },     -- assumption: tighter stack
  guard_radius_m = 0.088,                  -- assumption: stronger, slightly larger guards
  guard_height_m = 0.035,                  -- assumption
  gear_height_m = 0.090,                   -- assumption: stronger, taller landing gear
  gear_span_m = 0.16,                      -- assumption
  crash_impulse_Ns = 0.7,                  -- assumption: stronger gear and guards than v1
  -- v1's fitted tracking-camera wander (same T265, docs/validation.md); v2 was not wind-tested.
  vio = { wander_m = 0.120, wander_time_s = 5.0, latency_s = 0.005 },
  battery = {
    cells = 4,                             -- published: same 4S 6000 mAh pack
    capacity_mAh = 6000,
    internal_resistance_ohm = 0.020,       -- assumption
    avionics_power_W = 25,                 -- assumption: Manifold 2-C draws a little more
  },
}
