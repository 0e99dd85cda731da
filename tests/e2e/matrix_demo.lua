-- For the matrix tests: one combination passes, one fails an expectation, one hits a
-- scenario error mid-run, and one is excluded.
scenario { name = "matrix_demo", duration = 20 }
drone { vehicle = vehicle "prototype_v1", start = {0, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
local height = param("height", 1.0)
local mode = param("mode", "fine")
mission {
  takeoff(height),
  function() if mode == "broken" then local t = nil; return t.x end end,
  hold(1),
  land(),
}
expect { max_drift("z"):below(0.05), check("stayed low", function(s) return true end) }
expect { always(altitude():below(1.5)) }
matrix { height = { 1.0, 2.0 }, mode = { "fine", "broken" }, exclude = { { height = 2.0, mode = "broken" } },
         table = { "max_drift_m.z" } }
