// adit-ros: the twin as PX4 + MAVROS to any ROS 1 node. A companion client (the protocol of
// docs/external-autonomy.md) that publishes what MAVROS publishes for a PX4 vehicle, under
// the same names, types, frames (ENU `map`, FLU `base_link`) and units, stamped in simulated
// time on /clock, and turns the node's setpoints and service calls into the companion's
// actions through PX4's mode rules (px4_modes.hpp). `adit run --ros` starts it; it needs a
// ROS master ($ROS_MASTER_URI). docs/ros.md.
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <mavros_msgs/CommandBool.h>
#include <mavros_msgs/CommandTOL.h>
#include <mavros_msgs/ExtendedState.h>
#include <mavros_msgs/SetMode.h>
#include <mavros_msgs/State.h>
#include <nav_msgs/Odometry.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/BatteryState.h>
#include <sensor_msgs/Imu.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <thread>

#include "autonomy/geometry.hpp"
#include "protocol/codec.hpp"
#include "px4_modes.hpp"

using namespace adit;

namespace {

ros::Time stamp(std::uint64_t t_us) {
  return ros::Time(static_cast<std::uint32_t>(t_us / 1000000), static_cast<std::uint32_t>(t_us % 1000000) * 1000);
}

void put(geometry_msgs::Point& p, const Eigen::Vector3d& v) { p.x = v.x(), p.y = v.y(), p.z = v.z(); }
void put(geometry_msgs::Vector3& p, const Eigen::Vector3d& v) { p.x = v.x(), p.y = v.y(), p.z = v.z(); }
void put(geometry_msgs::Quaternion& q, const Eigen::Quaterniond& e) {
  q.w = e.w(), q.x = e.x(), q.y = e.y(), q.z = e.z();
}

// Every topic the bridge publishes, as MAVROS names it.
struct Topics {
  ros::Publisher clock, state, extended, pose, velocity, odom, imu, battery;
  explicit Topics(ros::NodeHandle& nh)
      : clock(nh.advertise<rosgraph_msgs::Clock>("/clock", 10)),
        state(nh.advertise<mavros_msgs::State>("/mavros/state", 10, true)),
        extended(nh.advertise<mavros_msgs::ExtendedState>("/mavros/extended_state", 10, true)),
        pose(nh.advertise<geometry_msgs::PoseStamped>("/mavros/local_position/pose", 10)),
        velocity(nh.advertise<geometry_msgs::TwistStamped>("/mavros/local_position/velocity_local", 10)),
        odom(nh.advertise<nav_msgs::Odometry>("/mavros/local_position/odom", 10)),
        imu(nh.advertise<sensor_msgs::Imu>("/mavros/imu/data", 50)),
        battery(nh.advertise<sensor_msgs::BatteryState>("/mavros/battery", 10)) {}
};

// MAVROS's rates for what the flight controller streams (PX4's default MAVLink streams on a
// companion link): local position 30 Hz, heartbeat (state) 1 Hz and on a change.
constexpr std::uint64_t kLocalPositionPeriodUs = 33333, kStatePeriodUs = 1000000;

void publishStep(const autonomy::CompanionInput& in, const ros_bridge::Px4Modes& modes, Topics& t,
                 std::uint64_t& next_pos_us, std::uint64_t& next_state_us, std::string& last_state) {
  const ros::Time now = stamp(in.t_us);
  rosgraph_msgs::Clock c;
  c.clock = now;
  t.clock.publish(c);
  for (const autonomy::ImuSample& s : in.imu) {
    sensor_msgs::Imu m;
    m.header.stamp = stamp(s.t_us);
    m.header.frame_id = "base_link";
    put(m.orientation, in.x.q_WB);
    put(m.angular_velocity, s.gyro_B);
    put(m.linear_acceleration, s.accel_B);
    t.imu.publish(m);
  }
  for (const autonomy::BatterySample& s : in.battery) {
    sensor_msgs::BatteryState m;
    m.header.stamp = stamp(s.t_us);
    m.voltage = static_cast<float>(s.voltage_V);
    m.current = static_cast<float>(-s.current_A);  // ROS: negative while discharging
    m.percentage = static_cast<float>(in.status.battery_remaining);
    m.present = true;
    t.battery.publish(m);
  }
  if (in.t_us >= next_pos_us) {
    next_pos_us = in.t_us + kLocalPositionPeriodUs;
    geometry_msgs::PoseStamped p;
    p.header.stamp = now;
    p.header.frame_id = "map";
    put(p.pose.position, in.x.p_WB);
    put(p.pose.orientation, in.x.q_WB);
    t.pose.publish(p);
    geometry_msgs::TwistStamped v;
    v.header = p.header;
    put(v.twist.linear, in.x.v_WB);
    put(v.twist.angular, in.x.q_WB * in.x.w_WB_B);
    t.velocity.publish(v);
    nav_msgs::Odometry o;
    o.header = p.header;
    o.child_frame_id = "base_link";
    o.pose.pose = p.pose;
    put(o.twist.twist.linear, in.x.q_WB.conjugate() * in.x.v_WB);  // in the child frame, as MAVROS
    put(o.twist.twist.angular, in.x.w_WB_B);
    t.odom.publish(o);
  }
  const std::string state_key = modes.mode() + (in.status.armed ? "/armed" : "/disarmed");
  if (in.t_us >= next_state_us || state_key != last_state) {
    next_state_us = in.t_us + kStatePeriodUs;
    last_state = state_key;
    mavros_msgs::State s;
    s.header.stamp = now;
    s.connected = true;
    s.armed = in.status.armed;
    s.guided = true;
    s.mode = modes.mode();
    s.system_status = in.status.armed ? 4 : 3;  // MAV_STATE_ACTIVE, MAV_STATE_STANDBY
    t.state.publish(s);
    mavros_msgs::ExtendedState e;
    e.header.stamp = now;
    e.vtol_state = mavros_msgs::ExtendedState::VTOL_STATE_MC;
    e.landed_state = in.status.landed ? mavros_msgs::ExtendedState::LANDED_STATE_ON_GROUND
                                      : mavros_msgs::ExtendedState::LANDED_STATE_IN_AIR;
    t.extended.publish(e);
  }
}

// What a node asks of the vehicle, as MAVROS takes it: position setpoints and the arming,
// mode and land services, each handed to PX4's rules at the simulated time of the step.
struct Requests {
  ros::Subscriber setpoints;
  ros::ServiceServer arming, set_mode, land;
  Requests(ros::NodeHandle& nh, ros_bridge::Px4Modes& modes, const std::uint64_t& t_us) {
    setpoints = nh.subscribe<geometry_msgs::PoseStamped>(
        "/mavros/setpoint_position/local", 10, [&modes, &t_us](const geometry_msgs::PoseStamped::ConstPtr& m) {
          autonomy::Setpoint sp;
          sp.form = autonomy::SetpointForm::Position;
          sp.p_WB = {m->pose.position.x, m->pose.position.y, m->pose.position.z};
          const Eigen::Quaterniond q(m->pose.orientation.w, m->pose.orientation.x, m->pose.orientation.y,
                                     m->pose.orientation.z);
          sp.yaw_rad = q.norm() > 0.5 ? yawOf(q.normalized()) : 0.0;
          if (sp.p_WB.allFinite() && std::isfinite(sp.yaw_rad)) modes.setpoint(t_us, sp);
        });
    arming = nh.advertiseService<mavros_msgs::CommandBool::Request, mavros_msgs::CommandBool::Response>(
        "/mavros/cmd/arming", [&modes](mavros_msgs::CommandBool::Request& q, mavros_msgs::CommandBool::Response& r) {
          modes.arm(q.value);
          r.success = true;
          r.result = 0;  // MAV_RESULT_ACCEPTED
          return true;
        });
    set_mode = nh.advertiseService<mavros_msgs::SetMode::Request, mavros_msgs::SetMode::Response>(
        "/mavros/set_mode", [&modes, &t_us](mavros_msgs::SetMode::Request& q, mavros_msgs::SetMode::Response& r) {
          r.mode_sent = modes.setMode(q.custom_mode, t_us);
          return true;
        });
    land = nh.advertiseService<mavros_msgs::CommandTOL::Request, mavros_msgs::CommandTOL::Response>(
        "/mavros/cmd/land", [&modes](mavros_msgs::CommandTOL::Request&, mavros_msgs::CommandTOL::Response& r) {
          modes.land();
          r.success = true;
          r.result = 0;
          return true;
        });
  }
};

double realTimeFactor() {
  const char* s = std::getenv("ADIT_ROS_RTF");
  if (s == nullptr || *s == '\0') return 1.0;
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (*end != '\0' || !(v >= 0.0) || v > 1000.0)
    throw protocol::ProtocolError(std::string("ADIT_ROS_RTF='") + s +
                                  "': expected a number 0..1000 (0: as fast as possible)");
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  const char* address = std::getenv("ADIT_COMPANION");
  if (address == nullptr || *address == '\0') {
    std::fprintf(stderr, "usage: ADIT_COMPANION=unix:PATH adit-ros (adit run --ros starts it; see docs/ros.md)\n");
    return 2;
  }
  try {
    const double rtf = realTimeFactor();
    ros::init(argc, argv, "adit_bridge", ros::init_options::NoSigintHandler);
    for (int i = 0; !ros::master::check(); ++i) {
      if (i == 100) throw protocol::ProtocolError("no ROS master at " + ros::master::getURI() + " (start roscore)");
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ros::param::set("/use_sim_time", true);
    ros::NodeHandle nh;
    ros::CallbackQueue queue;
    nh.setCallbackQueue(&queue);
    Topics topics(nh);

    protocol::Channel ch(protocol::connectTo(address));
    ch.setSpin(protocol::kLockstepSpinUs);
    companion::ToClient in;
    companion::ToAdit out;
    protocol::receiveHello(ch, in, "adit-ros");  // the configuration is not needed yet
    autonomy::ClientHello hello;
    hello.name = "adit-ros (PX4 + MAVROS)";
    hello.rate_hz = 100;  // PX4's position loop
    protocol::encodeClientHello(hello, out);
    ch.send(out);

    ros_bridge::Px4Modes modes;
    std::uint64_t t_us = 0;
    const Requests requests(nh, modes, t_us);
    autonomy::CompanionInput step;
    std::uint64_t next_pos_us = 0, next_state_us = 0;
    std::string last_state;
    const auto wall0 = std::chrono::steady_clock::now();
    for (;;) {
      ch.receive(in, -1, protocol::kMaxAditMessageBytes);
      if (in.has_goodbye()) break;
      if (!in.has_step()) throw protocol::ProtocolError("expected a step or a goodbye");
      protocol::decodeStep(in.step(), step);
      t_us = step.t_us;
      publishStep(step, modes, topics, next_pos_us, next_state_us, last_state);
      if (rtf > 0.0)  // simulated time at the real-time factor: an unknown stack assumes real time
        std::this_thread::sleep_until(wall0 + std::chrono::microseconds(static_cast<std::int64_t>(t_us / rtf)));
      queue.callAvailable();
      protocol::encodeAction(modes.step(step), out);
      ch.send(out);
    }
    // The last state (landed, disarmed) is on its way: give roscpp a moment to deliver it.
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    ros::shutdown();
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "adit-ros: %s\n", e.what());
    return 1;
  }
}
