-- For the hardening tests: a run that takes seconds of wall time (a long hover, no cameras),
-- so a test can kill, stop or time out the processes around it while it runs.
scenario { name = "slow_run", duration = 4000 }
drone { vehicle = vehicle "prototype_v1", start = {0, 0, 0} }
mission { takeoff(1.0), hold(3900), land() }
expect { no_collision() }
