-- golden: check
-- exit: 2
-- message: mesh_is_a_folder.lua:8: mesh[1].file: "meshes" is not a regular file
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
mesh { file = "meshes", at = {5, 0, 0} }
mission { takeoff(1), land() }
