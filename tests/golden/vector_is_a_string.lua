-- golden: check
-- exit: 2
-- message: vector_is_a_string.lua:8: go_to#2.at: expected a vector {x, y, z}, got "the face"
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
mission { takeoff(1), go_to { at = "the face" }, land() }
