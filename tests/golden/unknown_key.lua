-- golden: check
-- exit: 2
-- message: unknown_key.lua:8: fan[1]: unknown key 'sped' (did you mean 'speed'?)
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
fan { at = {5, 0, 1}, toward = {1, 0, 0}, speed = 2, sped = 3 }
mission { takeoff(1), land() }
