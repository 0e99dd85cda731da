-- golden: check
-- exit: 2
-- message: broken_mesh.lua:8: mesh file broken_mesh.obj could not be read: OBJ: vertex index out of range
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
mesh { file = "broken_mesh.obj", at = {5, 0, 0} }
mission { takeoff(1), land() }
