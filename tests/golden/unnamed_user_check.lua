-- golden: check
-- exit: 2
-- message: unnamed_user_check.lua:9: always(function, name): a user check needs a name for the report, e.g. always(function(s) return s.z < 3 end, "below the crown")
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
mission { takeoff(1), land() }
expect { always(function(s) return s.z < 3 end) }
