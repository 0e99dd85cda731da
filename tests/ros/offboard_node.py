#!/usr/bin/python3
"""What a PX4 offboard node does through MAVROS (as in PX4's own MAVROS offboard example):
stream setpoints, switch to OFFBOARD, arm, take off, fly two waypoints, land. Written for
the real drone's topics and services; it knows nothing of adit. Exits 0 once it has landed
and disarmed, 1 on a timeout. OFFBOARD_SETPOINTS=raw: the setpoints go to
/mavros/setpoint_raw/local (PositionTarget, position and yaw) instead of
/mavros/setpoint_position/local (PoseStamped)."""
import math, os, sys
import rospy
from geometry_msgs.msg import PoseStamped
from mavros_msgs.msg import State, ExtendedState, PositionTarget
from mavros_msgs.srv import CommandBool, SetMode, CommandTOL

state, extended, pose = State(), ExtendedState(), None
landing = landed = False

def check_landed():
    # Judged as the messages come: once the run ends, simulated time stops and so does rate.sleep().
    global landed
    if landing and not state.armed and extended.landed_state == ExtendedState.LANDED_STATE_ON_GROUND:
        landed = True
        rospy.signal_shutdown("landed and disarmed")

def on_state(m):
    global state
    state = m
    check_landed()

def on_extended(m):
    global extended
    extended = m
    check_landed()

def on_pose(m):
    global pose
    pose = m

rospy.init_node("offboard_node")
rospy.Subscriber("/mavros/state", State, on_state)
rospy.Subscriber("/mavros/extended_state", ExtendedState, on_extended)
rospy.Subscriber("/mavros/local_position/pose", PoseStamped, on_pose)
RAW = os.environ.get("OFFBOARD_SETPOINTS") == "raw"
if RAW:
    setpoints = rospy.Publisher("/mavros/setpoint_raw/local", PositionTarget, queue_size=10)
else:
    setpoints = rospy.Publisher("/mavros/setpoint_position/local", PoseStamped, queue_size=10)
rospy.wait_for_service("/mavros/cmd/arming", timeout=60)
arming = rospy.ServiceProxy("/mavros/cmd/arming", CommandBool)
set_mode = rospy.ServiceProxy("/mavros/set_mode", SetMode)
land = rospy.ServiceProxy("/mavros/cmd/land", CommandTOL)

rate = rospy.Rate(20)  # simulated time: use_sim_time follows /clock
while not rospy.is_shutdown() and (not state.connected or pose is None):
    rate.sleep()
home = pose.pose.position
route = [(home.x, home.y, home.z + 1.5), (home.x + 3.0, home.y, home.z + 1.5), (home.x, home.y, home.z + 1.5)]

def target(p):
    if RAW:  # position and yaw; velocity, acceleration and yaw rate ignored
        m = PositionTarget()
        m.header.stamp = rospy.Time.now()
        m.coordinate_frame = PositionTarget.FRAME_LOCAL_NED  # MAVROS: ENU in ROS, NED to PX4
        m.type_mask = (PositionTarget.IGNORE_VX | PositionTarget.IGNORE_VY | PositionTarget.IGNORE_VZ |
                       PositionTarget.IGNORE_AFX | PositionTarget.IGNORE_AFY | PositionTarget.IGNORE_AFZ |
                       PositionTarget.IGNORE_YAW_RATE)
        m.position.x, m.position.y, m.position.z = p
        m.yaw = 0.0
        return m
    m = PoseStamped()
    m.header.stamp = rospy.Time.now()
    m.header.frame_id = "map"
    m.pose.position.x, m.pose.position.y, m.pose.position.z = p
    m.pose.orientation.w = 1.0
    return m

if set_mode(custom_mode="OFFBOARD").mode_sent:  # no setpoints yet: PX4 refuses
    rospy.logerr("OFFBOARD accepted before any setpoint streamed")
    sys.exit(1)
for _ in range(20):  # a second of setpoints first, as PX4 asks
    setpoints.publish(target(route[0]))
    rate.sleep()
leg, started, last_request = 0, rospy.Time.now(), rospy.Time(0)
try:
    while not rospy.is_shutdown() and not landing:
        if (rospy.Time.now() - started).to_sec() > 60:
            rospy.logerr("timed out at leg %d (mode %s)", leg, state.mode)
            sys.exit(1)
        p = pose.pose.position
        goal = route[leg]
        setpoints.publish(target(goal))
        # As PX4's MAVROS example: ask for OFFBOARD, then arm, again after a second if need be
        # (the first setpoints may go out before the bridge has subscribed).
        now = rospy.Time.now()
        if (now - last_request).to_sec() > 1.0:
            if state.mode != "OFFBOARD":
                set_mode(custom_mode="OFFBOARD")
            elif not state.armed:
                arming(True)
            last_request = now
        if math.dist((p.x, p.y, p.z), goal) < 0.2:
            leg += 1
            if leg == len(route):
                land()
                landing = True
        rate.sleep()
    rospy.spin()  # until check_landed() sees it down
except rospy.ROSInterruptException:
    pass
print("landed and disarmed" if landed else "stopped before landing")
sys.exit(0 if landed else 1)
