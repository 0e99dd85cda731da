-- golden: check
-- exit: 2
-- message: mesh_up_unknown.lua:7: mesh[1].up: expected "x", "y", "z", "-x", "-y", "-z" or "file" (what the file says), got "Y_UP"
scenario { name = "golden", duration = 20 }
drone { vehicle = vehicle "prototype_v1", start = {0, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
mesh { file = "meshes/fan.obj", at = {5, 0, 0}, up = "Y_UP" }
mission { takeoff(1), land() }
