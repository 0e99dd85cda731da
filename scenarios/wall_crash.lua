-- Fly into a tunnel wall at 2 m/s while expecting no collision: this run must FAIL
-- (exit 1, metrics.collisions >= 1). It checks that crashes are detected and reported.
scenario { name = "wall_crash", duration = 20 }

tunnel {
  profile  = rectangle { width = 4.0, height = 3.0 },
  segments = { straight(12) },
  dead_end = true,
}
local v1 = vehicle "prototype_v1"
drone    { vehicle = v1, start = {1, 0, 0} }

mission  { takeoff(1.0), go_to { 20, 0, 1.0, speed = 2.0, through_walls = true }, land() }

expect   { no_collision() }
