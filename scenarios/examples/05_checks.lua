-- Tutorial 5: what must hold, over the whole run. Every check appears in report.json with
-- its name, status, what was expected and what happened.
scenario { name = "tutorial_checks", duration = 60 }

tunnel { profile = rectangle { width = 4, height = 3.5 }, segments = { straight(20) }, dead_end = true }
drone { vehicle = vehicle "prototype_v1", start = {1, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }

mission { takeoff(1.2), go_to { 8, 0, 1.2 }, look_around(), go_to { 1, 0, 1.2 }, land() }

expect {
  no_collision(),
  -- signals compare with :below, :at_most, :above, :at_least
  altitude():below(1.6),                      -- at the end of the run
  always(speed():below(1.0)),                 -- at every step of the run
  eventually(distance_from_start():above(6)), -- at some moment
  within(40, state "LookAround"),             -- by t = 40 s
  never(state "Hold"),
  battery_left():above(80),
  -- user checks: a function of the ground truth (s.x, s.y, s.z, s.speed, s.yaw, s.state,
  -- s.battery_left, s.separation, s.collisions, s.landed, s.time, ...); it may return a
  -- number, shown as the actual value and recorded as the robustness: how far from failing,
  -- positive when the check holds
  always(function(s) return s.z < 3.0, 3.0 - s.z end, "clear of the crown"),
  check("landed near the start", function(s) return s.landed and s.distance_from_start < 0.3,
                                                    0.3 - s.distance_from_start end),
}
