-- golden: check
-- exit: 2
-- message: takeoff_into_the_roof.lua:7: takeoff(5): the climb above (3.00, 0.00) meets 'tunnel' at z = 3.50; the vehicle needs 0.10 m above its centre, so take off to at most 3.40 m (or write takeoff{ height = 5, through_walls = true })
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 3.5 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {3, 0, 0} }
mission { takeoff(5), land() }
