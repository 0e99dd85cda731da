#!/usr/bin/python3
"""Listens to adit-ros while a node flies, as `rostopic hz` and tf2 would, and checks:
- every sensor topic the bridge declares (/adit/rates/TOPIC) arrives at its rate within 5 %,
  measured the way `rostopic hz` measures it (rostopic.ROSTopicHz, in simulated time);
- the tf tree is complete: map -> odom -> base_link -> the camera optical frames, and the
  T265's camera_pose_frame, all reachable from `map`;
- the depth image is what the RealSense driver sends: 16UC1 millimetres, 0 for no return,
  with a camera_info that matches it;
- with the detector on, some of its messages hold a person (the scenario puts one ahead).
Stops when the vehicle has flown and is disarmed (or on SIGINT); exits 0 if all held."""
import sys, time
import rospy, rostopic, tf2_ros
from mavros_msgs.msg import State
from sensor_msgs.msg import Image, CameraInfo
from adit_msgs.msg import PersonDetections

FRAMES = ["odom", "base_link", "camera_link", "camera_depth_optical_frame", "camera_pose_frame"]
flew, done = False, False
depth, info, people = None, None, None
seen = 0  # detector messages with someone in them

def on_state(m):
    global flew, done
    flew = flew or m.armed
    done = flew and not m.armed

def flatten(d, prefix=""):
    for k, v in d.items():
        if isinstance(v, dict):
            yield from flatten(v, prefix + "/" + k)
        else:
            yield prefix + "/" + k, float(v)

rospy.init_node("check_topics")
hz = rostopic.ROSTopicHz(100000)
rates = {}
while not rospy.is_shutdown() and not rates:  # the bridge declares them when it starts
    rates = dict(flatten(rospy.get_param("/adit/rates", {})))
    time.sleep(0.1)  # wall time: simulated time stops with the run
def keep(name):  # rospy subscribes to a topic once, with the first class: typed ones count rates too
    def on(m, topic):
        globals()[name] = m
        hz.callback_hz(m, topic)
    return on
def on_people(m, topic):
    global seen
    seen += 1 if m.detections else 0
    keep("people")(m, topic)
typed = {"/camera/depth/image_rect_raw": (Image, keep("depth")), "/camera/depth/camera_info": (CameraInfo, keep("info")),
         "/adit/person_detections": (PersonDetections, on_people)}
for topic in rates:
    cls, on = typed.get(topic, (rospy.AnyMsg, hz.callback_hz))
    rospy.Subscriber(topic, cls, on, callback_args=topic)
rospy.Subscriber("/mavros/state", State, on_state)
tf = tf2_ros.Buffer(rospy.Duration(600))
tf2_ros.TransformListener(tf)
while not rospy.is_shutdown() and not done:
    time.sleep(0.05)

failures = []
for topic, want in sorted(rates.items()):
    got = hz.get_hz(topic)
    if got is None:
        failures.append("%s: no messages (want %.1f Hz)" % (topic, want))
        continue
    rate, n = got[0], got[4]
    ok = abs(rate - want) <= 0.05 * want
    print("%-40s %8.2f Hz  want %6.1f  (%d messages)%s" % (topic, rate, want, n, "" if ok else "  <-- off"))
    if not ok:
        failures.append("%s: %.2f Hz, want %.1f within 5 %%" % (topic, rate, want))
if "/camera/color/image_raw" in rates:
    FRAMES.append("camera_color_optical_frame")
if "/adit/person_detections" in rates:
    print("person detections: %d messages with someone in them" % seen)
    if seen == 0:
        failures.append("the detector never reported the worker ahead")
for f in FRAMES:
    if not tf.can_transform("map", f, rospy.Time(0)):
        failures.append("tf: no transform map -> %s (%s)" % (f, tf.all_frames_as_string().replace("\n", "; ")))
if depth is None or info is None:
    failures.append("no depth image or camera_info")
else:
    px = [depth.data[i] | depth.data[i + 1] << 8 for i in range(0, len(depth.data), 2)]
    valid = [p for p in px if p > 0]
    if depth.encoding != "16UC1" or depth.step != 2 * depth.width or len(px) != depth.width * depth.height:
        failures.append("depth: encoding %s step %d for width %d" % (depth.encoding, depth.step, depth.width))
    elif not valid or not 100 <= sorted(valid)[len(valid) // 2] <= 20000:
        failures.append("depth: median return %s mm, not a tunnel's" % (sorted(valid)[len(valid) // 2] if valid else None))
    if (info.width, info.height) != (depth.width, depth.height) or info.header.frame_id != depth.header.frame_id:
        failures.append("camera_info %dx%d in %s for a %dx%d image in %s" % (
            info.width, info.height, info.header.frame_id, depth.width, depth.height, depth.header.frame_id))
    print("depth %dx%d %s in %s, %d of %d pixels with a return" % (
        depth.width, depth.height, depth.encoding, depth.header.frame_id, len(valid), len(px)))
for f in failures:
    print("FAIL", f)
sys.exit(1 if failures or not done else 0)
