-- golden: check
-- exit: 2
-- message: the importer (assimp) crashed reading it (signal 11): the file is damaged or cut short
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
mesh { file = "cut_mesh.ply", at = {5, 0, 0} }
mission { takeoff(1), land() }
