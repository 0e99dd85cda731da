-- Tutorial 7: a tunnel from a mesh file (a survey or a CAD model) instead of a profile.
-- The mesh's faces are walls; it is placed at `at` with `yaw` and `scale`.
scenario { name = "tutorial_mesh_tunnel", duration = 60 }

tunnel { mesh = "meshes/box_tunnel.obj", at = {0, 0, 0}, yaw = 0, materials = { walls = "concrete" } }
drone { vehicle = vehicle "prototype_v1", start = {1.5, 0, 0} }
sensors { rgb = { enabled = false }, detector = { enabled = false } }   -- the depth camera maps it

mission { takeoff(1.2), go_to { 8, 0, 1.2 }, hold(1), go_to { 1.5, 0, 1.2 }, land() }
expect { no_collision(), returned_to_start(0.2) }
