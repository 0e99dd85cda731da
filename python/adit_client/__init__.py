"""A client for adit's companion-computer protocol (docs/external-autonomy.md).

adit starts your program with the socket's address in $ADIT_COMPANION, sends a hello with
the run's configuration, then one Step per exchange; you answer each with an Action. The
loop helper follows gymnasium's shape:

    from adit_client import Client, position
    with Client(name="my planner", rate_hz=30) as c:
        obs = c.reset()                    # the first step (the hello is in c.config)
        while not c.done:
            obs = c.step(position([0, 0, 1.5], yaw=0.0))

Uses only Debian's python3-protobuf and python3-numpy.
"""
import os
import socket

import numpy as np

from . import companion_pb2 as pb

PROTOCOL_VERSION = 1
__all__ = ["Client", "position", "velocity", "attitude", "pb", "PROTOCOL_VERSION", "depth_image", "rgb_image",
           "label_image"]


def _varint(n):
    out = bytearray()
    while True:
        b = n & 0x7F
        n >>= 7
        out.append(b | (0x80 if n else 0))
        if not n:
            return bytes(out)


def position(p_W, yaw=0.0, v_W=(0, 0, 0), a_W=(0, 0, 0)):
    """A position setpoint (m, world frame) with velocity and acceleration feed-forward."""
    s = pb.Setpoint(form=pb.Setpoint.POSITION, yaw_rad=float(yaw))
    s.p_WB.x, s.p_WB.y, s.p_WB.z = map(float, p_W)
    s.v_WB.x, s.v_WB.y, s.v_WB.z = map(float, v_W)
    s.a_WB.x, s.a_WB.y, s.a_WB.z = map(float, a_W)
    return s


def velocity(v_W, yaw_rate=0.0):
    """A velocity setpoint (m/s, world frame) and a yaw rate (rad/s)."""
    s = pb.Setpoint(form=pb.Setpoint.VELOCITY, yaw_rate_radps=float(yaw_rate))
    s.v_WB.x, s.v_WB.y, s.v_WB.z = map(float, v_W)
    return s


def attitude(q_WB, thrust):
    """An attitude (unit quaternion w, x, y, z) and a collective thrust (0..1 of full)."""
    s = pb.Setpoint(form=pb.Setpoint.ATTITUDE, thrust=float(thrust))
    s.q_WB.w, s.q_WB.x, s.q_WB.y, s.q_WB.z = map(float, q_WB)
    return s


def depth_image(d):
    """A Depth message's pixels as a height x width float32 array (NaN: no return)."""
    return np.frombuffer(d.depth_m, dtype="<f4").reshape(d.height, d.width)


def rgb_image(c):
    """A Color message's pixels as a height x width x 3 uint8 array (red, green, blue)."""
    return np.frombuffer(c.rgb, dtype=np.uint8).reshape(c.height, c.width, 3)


def label_image(c):
    """A Color message's labels (semantic class, material, instance) as height x width x 3, or None."""
    if not c.labels:
        return None
    return np.frombuffer(c.labels, dtype=np.uint8).reshape(c.height, c.width, 3)


class Client:
    """One connection to adit, in lockstep: nothing moves between a step and its answer."""

    def __init__(self, name="python client", rate_hz=30, depth_every_nth=0, rgb_every_nth=0, address=None,
                 depth_pixel_stride=0):
        """depth_pixel_stride k >= 2: only the depth pixels (k//2 + k*i, k//2 + k*j) are made
        (the rest read NaN), which costs adit about 1/k^2 of a whole frame to render."""
        self.name, self.rate_hz, self.depth_every_nth = name, int(rate_hz), int(depth_every_nth)
        self.rgb_every_nth, self.depth_pixel_stride = int(rgb_every_nth), int(depth_pixel_stride)
        self.address = address or os.environ.get("ADIT_COMPANION", "")
        if not self.address:
            raise RuntimeError("ADIT_COMPANION is not set: adit sets it when it starts a client")
        self.config = None  # the Hello
        self.done = False  # adit said goodbye
        self.goodbye = ""
        self._sock = None
        self._buf = bytearray()
        self._states = []
        self._values = {}

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self):
        if self._sock is not None:
            self._sock.close()
            self._sock = None

    def _connect(self):
        kind, _, rest = self.address.partition(":")
        if kind == "unix":
            self._sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
            self._sock.connect(rest)
        elif kind == "tcp":
            host, _, port = rest.rpartition(":")
            self._sock = socket.create_connection((host, int(port)))
            self._sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        else:
            raise RuntimeError("bad address %r: expected unix:PATH or tcp:HOST:PORT" % self.address)

    def _send(self, msg):
        data = msg.SerializeToString()
        self._sock.sendall(_varint(len(data)) + data)

    def _fill(self, n):
        while len(self._buf) < n:
            chunk = self._sock.recv(1 << 20)
            if not chunk:
                raise ConnectionError("adit closed the connection")
            self._buf += chunk

    def _receive(self):
        n, shift, i = 0, 0, 0
        while True:
            self._fill(i + 1)
            b = self._buf[i]
            n |= (b & 0x7F) << shift
            shift += 7
            i += 1
            if not b & 0x80:
                break
        self._fill(i + n)
        msg = pb.ToClient()
        msg.ParseFromString(bytes(self._buf[i:i + n]))
        del self._buf[:i + n]
        return msg

    def _next(self):
        m = self._receive()
        if m.HasField("goodbye"):
            self.done, self.goodbye = True, m.goodbye.reason
            return None
        return m.step

    def reset(self):
        """Connects, exchanges hellos and returns the first Step."""
        self._connect()
        m = self._receive()
        if not m.HasField("hello"):
            raise RuntimeError("adit's first message is not a hello")
        self.config = m.hello
        if self.config.protocol_version != PROTOCOL_VERSION:
            raise RuntimeError("adit speaks protocol %d, this client %d" % (self.config.protocol_version, PROTOCOL_VERSION))
        self._send(pb.ToAdit(hello=pb.ClientHello(protocol_version=PROTOCOL_VERSION, name=self.name,
                                                  rate_hz=self.rate_hz, depth_every_nth=self.depth_every_nth,
                                                  rgb_every_nth=self.rgb_every_nth,
                                                  depth_pixel_stride=self.depth_pixel_stride)))
        return self._next()

    def enter(self, state):
        """Logs a state change: it appears in report.json's mission_states."""
        self._states.append(str(state))

    def record(self, name, number):
        """A named number for report.json (its latest value is kept)."""
        self._values[str(name)] = float(number)

    def step(self, setpoint=None, command=None, finished=False, want_all_depth=False):
        """Answers the current step; returns the next Step, or None once adit said goodbye.

        command: None, "arm", "disarm" or "land"."""
        a = pb.Action(finished=bool(finished), want_all_depth=bool(want_all_depth))
        if setpoint is not None:
            a.setpoint.CopyFrom(setpoint)
        if command is not None:
            a.command = {"arm": pb.Action.ARM, "disarm": pb.Action.DISARM, "land": pb.Action.LAND}[command]
        a.states_entered.extend(self._states)
        for k, v in self._values.items():
            a.values.add(name=k, number=v)
        self._states, self._values = [], {}
        self._send(pb.ToAdit(action=a))
        return self._next()
