-- scenarios/rare/walker_offset.lua cut short for the end-to-end tests of the sampling
-- methods (the sanitizer build runs each mission several times slower): the worker starts
-- 3 m away, not 12, and the drone lands sooner. The event `separation < 0.5` is the same,
-- |offset| < 0.75, P = 8.89e-4: the worker passes once the drone hovers at 1 m.
scenario { name = "rare_fast", duration = 15 }

local offset = param("offset", normal(2.0, 0.4))
drone  { vehicle = vehicle "prototype_v1", start = {0, 0, 0} }
person { name = "worker", path = { {3, offset}, {-3, offset} }, mode = "once", start_delay = 2,
         speed = param("walker_speed", uniform(1.2, 1.6)) }

mission { takeoff(1.0), hold(2), land() }

expect {
  always(separation_to_people():above(0.5)),
  no_collision(),
}
