-- golden: check
-- exit: 2
-- message: bad_vio_wander.lua:5: vehicle.vio.latency_s: expected 0..1 s
scenario { name = "golden", duration = 20 }
drone { vehicle = vehicle("prototype_v1", { vio = { latency_s = 2 } }), start = {0, 0, 0} }
mission { takeoff(1), hold(2), land() }
