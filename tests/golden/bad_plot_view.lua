-- golden: check
-- exit: 2
-- message: bad_plot_view.lua:7: plot.view: expected "top" (x-y) or "side" (x-z), got "front"
scenario { name = "golden", duration = 20 }
drone { vehicle = vehicle "prototype_v1", start = {0, 0, 0} }
mission { takeoff(1), hold(2), land() }
plot { view = "front" }
