#!/usr/bin/env python3
"""Reads the flight controller's landed flag through a flight: armed on the ground it says
landed, in the air it does not, after LAND it does again. The counts go to report.json."""
import os, sys
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
from adit_client import Client, position

with Client(name="landed client", rate_hz=50) as c:
    obs = c.reset()
    ground = [c.config.home_W.x, c.config.home_W.y, c.config.home_W.z]
    air = [ground[0], ground[1], ground[2] + 1.2]
    armed_on_ground = landed_on_ground = in_air = landed_in_air = 0
    landing_since, t0 = None, None
    while obs is not None:
        st = obs.status
        if not st.offboard:  # not in control yet (or any more): just answer
            obs = c.step()
            continue
        command = None
        if t0 is None:
            t0, command = obs.t_us * 1e-6, "arm"
        t = obs.t_us * 1e-6 - t0  # since the client got control
        target = ground
        if 1.5 <= t < 3.0 and st.armed:  # armed, idle on the ground
            armed_on_ground += 1
            landed_on_ground += st.landed
        if 3.0 <= t < 9.0:
            target = air
            if t >= 6.0:  # up and hovering
                in_air += 1
                landed_in_air += st.landed
        if t >= 9.0 and landing_since is None:
            landing_since, command = t, "land"
        c.record("armed_on_ground", armed_on_ground)
        c.record("landed_on_ground", landed_on_ground)
        c.record("in_air", in_air)
        c.record("landed_in_air", landed_in_air)
        c.record("landed_at_end", 1 if st.landed else 0)
        done = landing_since is not None and st.landed and not st.armed
        obs = c.step(position(target, yaw=0.0), command=command, finished=done)
