#!/usr/bin/python3
"""Reads a bag from `adit run --bag` back with rosbag's own Python API and checks it against
the run's report.json: every topic there with its type, the sensor counts the report gives
(IMU, T265, depth and RGB frames rendered, detector samples), the rates of the streams with a
fixed rate from their header stamps (within 5 %), the world's markers (the tunnel's triangles,
the prop), the actors (the worker, the forklift, the drone), the onboard map's voxels, the
tf tree, and a depth image in the driver's encoding.
    check_bag.py RUN.bag report.json"""
import json, sys
import rosbag

bag_path, report_path = sys.argv[1:3]
report = json.load(open(report_path))
sensors = report["sensors"]
failures = []

def want(ok, what):
    if not ok:
        failures.append(what)

TYPES = {
    "/tf_static": "tf2_msgs/TFMessage", "/tf": "tf2_msgs/TFMessage",
    "/mavros/imu/data": "sensor_msgs/Imu", "/mavros/local_position/pose": "geometry_msgs/PoseStamped",
    "/adit/ground_truth/pose": "geometry_msgs/PoseStamped", "/camera/odom/sample": "nav_msgs/Odometry",
    "/camera/depth/image_rect_raw": "sensor_msgs/Image", "/camera/depth/camera_info": "sensor_msgs/CameraInfo",
    "/camera/depth/color/points": "sensor_msgs/PointCloud2", "/camera/color/image_raw": "sensor_msgs/Image",
    "/camera/color/camera_info": "sensor_msgs/CameraInfo", "/adit/person_detections": "adit_msgs/PersonDetections",
    "/adit/world": "visualization_msgs/MarkerArray", "/adit/actors": "visualization_msgs/MarkerArray",
    "/adit/map": "visualization_msgs/MarkerArray", "/adit/planned_path": "nav_msgs/Path",
}
with rosbag.Bag(bag_path) as bag:
    info = bag.get_type_and_topic_info().topics
    for topic, typ in TYPES.items():
        want(topic in info and info[topic].msg_type == typ,
             "%s: %s, want %s" % (topic, info[topic].msg_type if topic in info else "missing", typ))
    count = lambda t: info[t].message_count if t in info else 0
    for topic, key in [("/mavros/imu/data", "imu_samples"), ("/camera/odom/sample", "vio_samples"),
                       ("/camera/depth/image_rect_raw", "depth_frames_rendered"),
                       ("/adit/person_detections", "detection_samples")]:
        want(count(topic) == sensors[key], "%s: %d messages, the report's %s is %d" % (topic, count(topic), key, sensors[key]))
    want(count("/camera/depth/camera_info") == count("/camera/depth/image_rect_raw"), "a camera_info per depth image")
    want(count("/camera/color/image_raw") > 0, "no RGB frames")
    stamps, last = {}, {}
    frames = {}
    for topic, m, t in bag.read_messages():
        if hasattr(m, "header") and topic not in ("/tf", "/tf_static"):
            stamps.setdefault(topic, []).append(m.header.stamp.to_sec())
        if topic in ("/tf", "/tf_static"):
            for tr in m.transforms:
                frames[tr.child_frame_id] = tr.header.frame_id
        last[topic] = m
        if topic == "/camera/depth/image_rect_raw" and "depth" not in last:
            last["depth"] = m
    duration = report["sim_time_s"]
    for topic, hz in [("/mavros/imu/data", 500), ("/camera/odom/sample", 200), ("/mavros/local_position/pose", 30),
                      ("/adit/ground_truth/pose", 30), ("/camera/color/image_raw", 10)]:
        s = stamps.get(topic, [])
        rate = (len(s) - 1) / (s[-1] - s[0]) if len(s) > 1 and s[-1] > s[0] else 0
        print("%-32s %5d messages, %7.2f Hz from their stamps (want %d)" % (topic, len(s), rate, hz))
        want(abs(rate - hz) <= 0.05 * hz, "%s: %.2f Hz, want %d within 5 %%" % (topic, rate, hz))
    world = last.get("/adit/world")
    ns = {}
    for mk in world.markers if world else []:
        ns[mk.ns] = ns.get(mk.ns, 0) + len(mk.points)
    print("world markers: %s points by namespace" % ns)
    want(ns.get("tunnel", 0) > 300 and ns.get("tunnel", 0) % 3 == 0, "the tunnel's triangles: %s" % ns.get("tunnel"))
    want(ns.get("props", 0) == 36, "the crate as 12 triangles: %s points" % ns.get("props"))
    actors = sorted(mk.ns for mk in last["/adit/actors"].markers) if "/adit/actors" in last else []
    want(actors == ["drone", "forklifts", "people"], "actors: %s" % actors)
    voxels = sum(len(mk.points) for mk in last["/adit/map"].markers) if "/adit/map" in last else 0
    print("map: %d occupied voxels in the last map message" % voxels)
    want(voxels > 1000, "the onboard map has %d voxels" % voxels)
    def chain(f):
        seen = [f]
        while f in frames and len(seen) < 20:
            f = frames[f]
            seen.append(f)
        return seen
    for f in ["base_link", "camera_depth_optical_frame", "camera_color_optical_frame", "camera_pose_frame"]:
        want(chain(f)[-1] == "map", "tf: %s does not lead to map: %s" % (f, " -> ".join(chain(f))))
    d = last.get("depth")
    want(d is not None and d.encoding == "16UC1" and d.header.frame_id == "camera_depth_optical_frame",
         "the depth image's encoding and frame")
for f in failures:
    print("FAIL", f)
print("the bag is the run's" if not failures else "%d failures" % len(failures))
sys.exit(1 if failures else 0)
