-- golden: check
-- exit: 2
-- message: goto_keyword.lua:8: unexpected symbol near 'goto' (goto is a Lua keyword: the mission step is go_to { ... })
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
mission { takeoff(1), goto { 3, 0, 1 }, land() }
