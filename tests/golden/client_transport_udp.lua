-- golden: check
-- exit: 2
-- message: client_transport_udp.lua:7: autonomy#1.transport: expected "unix" or "tcp", got "udp" (did you mean 'tcp'?)
scenario { name = "golden", duration = 20 }
drone { vehicle = vehicle "prototype_v1", start = {0, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
mission { autonomy { command = { "python3", "x.py" }, transport = "udp" } }
