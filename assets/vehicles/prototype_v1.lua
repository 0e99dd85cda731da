-- Prototype v1 of the CMU tunnel-inspection study (DESIGN.md section 1).
-- Each value says where it comes from: "published" (the study), "derived" (computed from
-- published values), or "assumption" (not published; our estimate, with the reasoning).
return {
  name = "prototype_v1",
  description = "Readytosky 250 mm frame, 4x iFlight XING-E 2208 2450KV, 6045 tri-blade, 4S 6000 mAh",

  mass_kg = 1.200,                         -- published: all-up mass ~1200 g
  -- assumption: principal inertia estimated from the layout (4 motors + guards at 0.088 m
  -- per axis, a 6000 mAh pack and the Xavier NX near the centre, cameras at the front).
  inertia_kgm2 = { 0.0045, 0.0050, 0.0080 },
  diagonal_m = 0.250,                      -- published: 250 mm motor-to-motor
  rotor_height_m = 0.030,                  -- assumption: rotor plane 3 cm above the CoM
  prop_diameter_m = 6 * 0.0254,            -- published: 6045 props, 6 in diameter
  prop_pitch_m = 4.5 * 0.0254,             -- published: 4.5 in pitch
  motor_kv = 2450,                         -- published: 2208 2450KV
  -- assumption: with a 6045 prop the motor reaches ~80 % of its no-load speed KV * V.
  motor_loaded_speed_fraction = 0.80,
  -- assumption: shaft / electrical power. With km/kf = 0.016 m the hover shaft power is
  -- ~400 W, and with 0.8 efficiency plus 20 W avionics a 6000 mAh pack used to 80 % lasts
  -- ~8 min, matching the published flight time.
  motor_efficiency = 0.80,
  static_thrust_total_kg = 2.500,          -- published: ~2500 g total static thrust
  thrust_reference_voltage_V = 14.8,       -- assumption: the thrust figure is at nominal 4S
  -- derived in code: kf is fitted so 4 rotors at full throttle and 14.8 V give 2500 g.
  km_over_kf_m = 0.016,                    -- DESIGN.md section 5
  motor_tau_up_s = 0.012,                  -- DESIGN.md section 5: ~12 ms spin-up
  motor_tau_down_s = 0.025,                -- DESIGN.md section 5: ~25 ms spin-down
  -- fitted: rotor drag (N per rad/s per m/s), from the hover wind test by
  --   build/bench/calibrate_hover --fit vio.wander_m,rotor_drag_coefficient,fan.turbulence,fan.turbulence_time,fan.turbulence_lateral
  -- (docs/validation.md), then held while the rest was refitted: the table fixes only its
  -- product with the jet's turbulence. 0.31 N per m/s of in-plane air speed at hover
  -- (0.26 m/s^2 per m/s), within the range published for quadrotors of this size; the
  -- earlier guess was 1.0e-5.
  rotor_drag_coefficient = 3.66e-5,
  -- assumption: Cd * A per body axis (frame, guards, cameras). Not fitted: in hover the
  -- controller's integrator cancels the mean drag, and its gust response is what the hover
  -- table constrains, which rotor drag already carries (docs/validation.md).
  drag_area_m2 = { 0.030, 0.030, 0.060 },
  frame_size_m = { 0.16, 0.10, 0.06 },     -- assumption: central stack (FC, NX, battery)
  guard_radius_m = 0.086,                  -- derived: 3 in prop radius + 1 cm guard clearance
  guard_height_m = 0.030,                  -- assumption
  gear_height_m = 0.080,                   -- assumption: CoM 8 cm above the skid bottoms
  gear_span_m = 0.14,                      -- assumption
  crash_impulse_Ns = 0.6,                  -- assumption: ~0.5 m/s impact of 1.2 kg (landing peaks ~0.2)
  -- fitted: the tracking camera's slow error in x and y, rms 0.120 m with a 5 s correlation
  -- time (assumed, not fitted), by calibrate_hover --fit vio.wander_m,fan.turbulence (refitted
  -- after the attitude gain became PX4's 6.5, docs/validation.md). It lumps all that makes the
  -- real vehicle wander in still-air hover (published: 0.19 m in x, 0.29 m in y) on its T265:
  -- far more than the T265's own noise. latency_s: assumption, a few ms; the hover table does
  -- not depend on it (calibrate_hover --sensitivity).
  vio = { wander_m = 0.120, wander_time_s = 5.0, latency_s = 0.005 },
  battery = {
    cells = 4,                             -- published: 4S
    capacity_mAh = 6000,                   -- published: 6000 mAh
    internal_resistance_ohm = 0.020,       -- assumption: ~3 mOhm per cell plus wiring
    avionics_power_W = 20,                 -- assumption: Xavier NX ~15 W, L515 + T265 ~5 W
  },
}
