-- golden: check
-- exit: 2
-- message: mesh_dotdot.lua:8: mesh[1].file: "../../../../etc/no_such_file" leads outside the scenario's folder and assets/
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
mesh { file = "../../../../etc/no_such_file", at = {5, 0, 0} }
mission { takeoff(1), land() }
