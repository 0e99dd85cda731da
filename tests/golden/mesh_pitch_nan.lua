-- golden: check
-- exit: 2
-- message: mesh_pitch_nan.lua:6: mesh[1].pitch: expected a finite number, got NaN
scenario { name = "golden", duration = 20 }
drone { vehicle = vehicle "prototype_v1", start = {0, 0, 0} }
mesh { file = "meshes/fan.obj", at = {5, 0, 0}, pitch = 0 / 0 }
mission { takeoff(1), land() }
