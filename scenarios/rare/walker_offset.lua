-- A rare near miss whose probability is known, for the importance-sampling sweeps
-- (docs/validation.md): a worker walks along the tunnel past the hovering drone at a drawn
-- distance to the side. Only an offset within about 0.75 m of the drone's line brings them
-- within 0.5 m; with the offset drawn from normal(2.0, 0.4) that is about one run in a
-- thousand. The flight is on the true state without wind, so the separation is a function of
-- the drawn values alone, and the window of offsets is measured with the twin.
--   adit sweep scenarios/rare/walker_offset.lua --method ce --event "separation < 0.5" --runs 100
scenario { name = "walker_offset", duration = 30 }

local offset = param("offset", normal(2.0, 0.4))
drone  { vehicle = vehicle "prototype_v1", start = {0, 0, 0} }
person { name = "worker", path = { {12, offset}, {-6, offset} }, mode = "once", start_delay = 2,
         speed = param("walker_speed", uniform(1.2, 1.6)) }

mission { takeoff(1.0), hold(14), land() }

expect {
  always(separation_to_people():above(0.5)),
  no_collision(),
}
