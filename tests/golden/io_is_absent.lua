-- golden: check
-- exit: 2
-- message: io_is_absent.lua:8: unknown name 'io': scenarios run sandboxed, without io, os, package, debug, load, dofile, loadfile, rawset and rawget (modules: require "name" from the scenario's folder)
scenario { name = "golden", duration = 20 }
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {2, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
local f = io.open("/etc/passwd")
mission { takeoff(1), land() }
