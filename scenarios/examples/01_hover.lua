-- Tutorial 1: the smallest scenario. A vehicle, a mission, one thing that must hold.
-- Run it:  adit run scenarios/examples/01_hover.lua
scenario { name = "tutorial_hover", duration = 30 }

-- The vehicle comes from assets/vehicles/prototype_v1.lua (the 250 mm CMU prototype).
-- Without a tunnel the world is an open floor at z = 0.
drone { vehicle = vehicle "prototype_v1", start = {0, 0, 0} }

-- Cameras cost time; this hover does not need them.
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }

-- Steps run one after the other: climb to 1 m, hold 10 s, land.
mission { takeoff(1.0), hold(10), land() }

-- Judged on ground truth: drift from the hold point, and where it landed.
expect {
  max_drift("xy"):below(0.05),
  returned_to_start(0.1),
}
