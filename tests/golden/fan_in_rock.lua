-- golden: check
-- exit: 2
-- message: fan_in_rock.lua:8: fan[1] 'blower' at (10.00, 3.00, 1.00) is not inside the tunnel (its outlet would be in the rock); fans stand in the tunnel or in front of its portal
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
fan { name = "blower", at = {10, 3, 1}, toward = {10, 0, 1}, speed = 2 }
mission { takeoff(1), land() }
