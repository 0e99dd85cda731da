#!/usr/bin/env python3
"""Take off, fly three waypoints, land: the smallest planner for adit's companion protocol."""
import sys, os
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import numpy as np
from adit_client import Client, position

with Client(name="waypoints example", rate_hz=30) as c:
    obs = c.reset()
    home = np.array([c.config.home_W.x, c.config.home_W.y, c.config.home_W.z])
    route = [home + d for d in ([0, 0, 1.5], [4, 0, 1.5], [4, 0.5, 2.0], [0, 0, 1.5])]
    leg, command, state = 0, None, None
    while obs is not None:
        p = np.array([obs.x.p_WB.x, obs.x.p_WB.y, obs.x.p_WB.z])
        if not obs.status.offboard:          # not in control yet (or any more): just answer
            obs = c.step()
            continue
        if state is None:
            state, command = "Climb", "arm"
            c.enter(state)
        elif leg < len(route) and np.linalg.norm(p - route[leg]) < 0.15:
            leg += 1
            c.record("legs_flown", leg)
            if leg == len(route):
                state, command = "Land", "land"
                c.enter(state)
            else:
                c.enter("Leg%d" % leg)
        target = route[min(leg, len(route) - 1)]
        obs = c.step(position(target, yaw=0.0), command=command, finished=obs.status.landed and leg == len(route))
        command = None
