#!/usr/bin/env python3
"""A client that misbehaves in the way argv[1] names, after answering `after` steps well."""
import os, socket, struct, sys, time
if sys.argv[1] == "no_connect":  # before the imports: ends at once
    sys.exit(5)
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
from adit_client import Client, pb, position, _varint

mode = sys.argv[1]
after = 20
c = Client(name="bad client: " + mode, rate_hz=50)
if mode == "version":
    c._connect()
    c._receive()
    c._send(pb.ToAdit(hello=pb.ClientHello(protocol_version=99, name="old", rate_hz=50)))
    time.sleep(30)
if mode == "rate":
    c.rate_hz = 5000
if mode == "stride":
    c.depth_every_nth, c.depth_pixel_stride = 6, 65
obs = c.reset()
n = 0
while obs is not None:
    n += 1
    if n > after:
        print("misbehaving:", mode, file=sys.stderr, flush=True)
        if mode == "hang":
            time.sleep(600)
        elif mode == "crash":
            raise RuntimeError("the planner fell over")
        elif mode == "close":
            c.close()
            time.sleep(600)
        elif mode == "garbage":
            c._sock.sendall(b"\x05\xff\xff\xff\xff\xff")
            time.sleep(600)
        elif mode == "huge":
            c._sock.sendall(_varint(1 << 40))
            time.sleep(600)
        elif mode == "nan":
            obs = c.step(position([0, 0, float("nan")]))
            continue
        elif mode == "hello_again":
            c._send(pb.ToAdit(hello=pb.ClientHello(protocol_version=1, rate_hz=50)))
            time.sleep(600)
        elif mode == "bad_form":
            a = pb.Action()
            a.setpoint.form = 7
            c._send(pb.ToAdit(action=a))
            time.sleep(600)
        elif mode == "long_state":
            c.enter("x" * 1000)
    obs = c.step(position([0, 0, 1.0]), command="arm" if n == 1 else None, finished=mode == "ok" and n > 100)
