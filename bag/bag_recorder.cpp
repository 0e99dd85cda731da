#include "bag/bag_recorder.hpp"

#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Path.h>
#include <octomap/OcTree.h>
#include <rosbag/bag.h>
#include <sensor_msgs/Imu.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <vector>

#include "autonomy/mapper.hpp"
#include "autonomy/onboard_stack.hpp"
#include "engine/errors.hpp"
#include "engine/materials.hpp"
#include "engine/mesh.hpp"
#include "engine/tunnel.hpp"
#include "engine/world.hpp"
#include "sensor_messages.hpp"
#include "sim/companion.hpp"

namespace adit {

using namespace ros_bridge;  // the drivers' messages and frame names, shared with adit-ros

namespace {

// Rates of what the run does not have a sensor rate for.
constexpr std::uint64_t kPoseUs = 33333;     // estimate, truth, odom -> base_link: 30 Hz, as MAVROS
constexpr std::uint64_t kActorsUs = 100000;  // people, forklifts, the drone: 10 Hz
constexpr std::uint64_t kMapUs = 5000000;    // the onboard map: every 5 s, and at the end
constexpr std::uint64_t kPathUs = 500000;    // the planner's path: 2 Hz
constexpr int kPointsStride = 4;             // the depth cloud for viewers: every 4th pixel each way

std_msgs::ColorRGBA rgba(const Eigen::Vector3f& c, float a = 1.0f) {
  std_msgs::ColorRGBA m;
  m.r = c.x(), m.g = c.y(), m.b = c.z(), m.a = a;
  return m;
}

visualization_msgs::Marker marker(const std::string& ns, int id, int type, std::uint64_t t_us) {
  visualization_msgs::Marker m;
  m.header.stamp = stamp(t_us);
  m.header.frame_id = frames::kMap;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = m.scale.y = m.scale.z = 1.0;
  return m;
}

// A mesh as a TRIANGLE_LIST in `map`, placed by T_WM.
visualization_msgs::Marker triangles(const std::string& ns, int id, const TriangleMesh& mesh,
                                     const Eigen::Isometry3d& T_WM, const Eigen::Vector3f& colour, float alpha = 1.0f) {
  visualization_msgs::Marker m = marker(ns, id, visualization_msgs::Marker::TRIANGLE_LIST, 0);
  m.color = rgba(colour, alpha);
  m.points.reserve(mesh.triangles.size() * 3);
  for (const auto& t : mesh.triangles)
    for (const int i : t) {
      geometry_msgs::Point p;
      put(p, T_WM * mesh.vertices[static_cast<std::size_t>(i)]);
      m.points.push_back(p);
    }
  return m;
}

Eigen::Isometry3d poseYaw(const Eigen::Vector3d& p, double yaw_rad) {
  return isometry(p, Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ())));
}

Eigen::Vector3f materialColour(const std::string& name) {
  const int i = materialIndex(name);
  return i >= 0 ? materials()[static_cast<std::size_t>(i)].rgb : Eigen::Vector3f(0.6f, 0.6f, 0.6f);
}

}  // namespace

BagRecorder::BagRecorder(const std::string& path, const ScenarioDef& def, std::uint64_t seed)
    : path_(path),
      part_(path + ".part"),
      def_(def),
      config_(companionConfig(def, seed, true)),
      bag_(std::make_unique<rosbag::Bag>()) {
  try {
    bag_->open(part_, rosbag::bagmode::Write);
    bag_->setCompression(rosbag::compression::LZ4);
  } catch (const rosbag::BagException& e) {
    throw IoError("--bag: cannot write " + part_ + ": " + e.what());
  }
  open_ = true;
}

namespace {
// Closes the bag; when even that fails (the disk is full), keeps the object without
// destroying it: rosbag's destructor would close again and throw out of a destructor. Kept
// where the process can still reach it, so a leak check does not count it.
void closeOrLeave(std::unique_ptr<rosbag::Bag>& bag) {
  if (!bag) return;
  try {
    bag->close();
  } catch (const std::exception&) {
    static auto* kept = new std::vector<rosbag::Bag*>();
    kept->push_back(bag.release());
  }
}
}  // namespace

BagRecorder::~BagRecorder() { closeOrLeave(bag_); }

template <class M>
void BagRecorder::write(const std::string& topic, std::uint64_t t_us, const M& m) {
  // A bag's times start after ros::TIME_MIN: the run's first tick is at 1 ns.
  bag_->write(topic, std::max(stamp(t_us), ros::TIME_MIN), m);
  ++messages_;
}

void BagRecorder::observe(const TickView& v) {
  if (!open_) return;
  const std::uint64_t t_us = v.world.tick() * v.world.dtMicros();
  try {
    if (messages_ == 0) writeStatic(v);
    writeSensors(v, t_us);
    if (t_us >= next_pose_us_ || v.last) {
      next_pose_us_ = std::max(next_pose_us_, t_us - t_us % kPoseUs) + kPoseUs;
      const DroneState& d = v.world.drone();
      write("/mavros/local_position/pose", t_us, poseStamped(t_us, v.estimate.p_WB, v.estimate.q_WB));
      write("/adit/ground_truth/pose", t_us, poseStamped(t_us, d.p_WB, d.q_WB));
      tf2_msgs::TFMessage tf;
      tf.transforms.push_back(
          stampedTransform(frames::kOdom, frames::kBase, isometry(v.estimate.p_WB, v.estimate.q_WB), t_us));
      write("/tf", t_us, tf);
    }
    if (t_us >= next_actors_us_ || v.last) {
      next_actors_us_ = t_us + kActorsUs;
      writeActors(v, t_us);
    }
    if (t_us >= next_path_us_ || v.last) {
      next_path_us_ = t_us + kPathUs;
      writePath(v, t_us);
    }
    if (t_us >= next_map_us_ || v.last) {
      next_map_us_ = t_us + kMapUs;
      writeMap(v, t_us);
    }
    if (v.last) {
      bag_->close();
      open_ = false;
      std::error_code ec;
      std::filesystem::rename(part_, path_, ec);
      if (ec) failed_ = "--bag: cannot rename " + part_ + " to " + path_ + ": " + ec.message();
    }
  } catch (const rosbag::BagException& e) {  // a full disk: the run goes on, its report is kept
    open_ = false;
    failed_ = "--bag: writing " + part_ + ": " + e.what() + " (the recording stopped there)";
    closeOrLeave(bag_);
  }
}

void BagRecorder::writeStatic(const TickView& v) {
  tf2_msgs::TFMessage s;
  s.transforms = staticTransforms(config_);
  write("/tf_static", 0, s);
  visualization_msgs::MarkerArray world;
  const WorldDef& w = v.world.def();
  if (w.tunnel) {
    const TunnelMesh tm = buildTunnel(*w.tunnel);
    for (std::size_t i = 0; i < tm.pieces.size(); ++i) {
      // The walls and the ceiling see-through, so a viewer outside sees what is inside.
      const TriangleMesh& piece = tm.pieces[i];
      const bool floor = !piece.surface.empty() && piece.surface.front() == Surface::Floor;
      world.markers.push_back(triangles("tunnel", static_cast<int>(i), piece, Eigen::Isometry3d::Identity(),
                                        materialColour(tm.piece_material[i]), floor ? 1.0f : 0.25f));
    }
  }
  for (std::size_t i = 0; i < w.props.size(); ++i) {
    const PropDef& p = w.props[i];
    TriangleMesh m;
    switch (p.shape) {
      case PropShape::Box: m = boxMesh(p.size_m, Eigen::Vector3d(0, 0, p.size_m.z() / 2)); break;
      case PropShape::Cylinder: m = cylinderMesh(p.radius_m, p.height_m, Eigen::Vector3d::Zero()); break;
      case PropShape::Mesh: m = loadMeshFile(p.mesh_file, p.mesh_frame); break;
    }
    world.markers.push_back(triangles("props", static_cast<int>(i), m, poseYaw(p.p_W, p.yaw_deg * M_PI / 180.0),
                                      materialColour(p.material)));
  }
  write("/adit/world", 0, world);
}

void BagRecorder::writeSensors(const TickView& v, std::uint64_t t_us) {
  const autonomy::SensorFrame& f = v.frame;
  if (f.imu) {
    sensor_msgs::Imu m;
    m.header.stamp = stamp(f.imu->t_us);
    m.header.frame_id = frames::kBase;
    put(m.orientation, v.estimate.q_WB);
    put(m.angular_velocity, f.imu->gyro_B);
    put(m.linear_acceleration, f.imu->accel_B);
    write("/mavros/imu/data", t_us, m);
  }
  if (f.vio) {
    write("/camera/odom/sample", t_us, t265Odometry(*f.vio));
    tf2_msgs::TFMessage tf;
    tf.transforms.push_back(t265Transform(*f.vio));
    write("/tf", t_us, tf);
  }
  // The whole frame the autonomy's grid was cut from, when it reads only a grid.
  if (const autonomy::DepthImage* whole = v.whole_depth != nullptr ? v.whole_depth : f.depth) {
    const autonomy::DepthImage& d = *whole;
    write("/camera/depth/image_rect_raw", t_us, depthImage(d));
    write("/camera/depth/camera_info", t_us,
          cameraInfo(d.t_us, frames::kDepthOptical, d.width, d.height, d.fx, d.fy, d.cx, d.cy));
    write("/camera/depth/color/points", t_us, depthPoints(d, kPointsStride));
  }
  if (f.rgb) {
    const autonomy::ColorImage& c = *f.rgb;
    write("/camera/color/image_raw", t_us, colorImage(c));
    write("/camera/color/camera_info", t_us,
          cameraInfo(c.t_us, frames::kColorOptical, c.width, c.height, c.fx, c.fy, c.cx, c.cy));
  }
  if (f.detections) {
    const bool rgb = config_.rgb.enabled;
    write("/adit/person_detections", t_us,
          personDetections(*f.detections, rgb ? frames::kColorOptical : frames::kDepthOptical,
                           rgb ? config_.rgb.T_BC : config_.depth.T_BC));
  }
}

void BagRecorder::writeActors(const TickView& v, std::uint64_t t_us) {
  visualization_msgs::MarkerArray a;
  const WorldDef& w = v.world.def();
  for (std::size_t i = 0; i < v.world.personCount(); ++i) {
    const PersonDef& p = w.persons[i];
    const ActorPose pose = v.world.personPose(i);
    visualization_msgs::Marker m = marker("people", static_cast<int>(i), visualization_msgs::Marker::CYLINDER, t_us);
    put(m.pose.position, pose.p_W + Eigen::Vector3d(0, 0, p.height_m / 2));
    m.scale.x = m.scale.y = 2 * p.radius_m;
    m.scale.z = p.height_m;
    m.color = rgba(Eigen::Vector3f(1.0f, 0.45f, 0.0f));  // high-visibility orange
    a.markers.push_back(m);
  }
  for (std::size_t i = 0; i < w.forklifts.size(); ++i) {
    const ForkliftDef& f = w.forklifts[i];
    const ActorPose pose = v.world.forkliftPose(i);
    visualization_msgs::Marker m = marker("forklifts", static_cast<int>(i), visualization_msgs::Marker::CUBE, t_us);
    put(m.pose.position, pose.p_W + Eigen::Vector3d(0, 0, f.size_m.z() / 2));
    put(m.pose.orientation, Eigen::Quaterniond(Eigen::AngleAxisd(pose.yaw_rad, Eigen::Vector3d::UnitZ())));
    put(m.scale, f.size_m);
    m.color = rgba(Eigen::Vector3f(0.95f, 0.8f, 0.1f));
    a.markers.push_back(m);
  }
  const DroneState& d = v.world.drone();  // the true vehicle (base_link is where it thinks it is)
  visualization_msgs::Marker m = marker("drone", 0, visualization_msgs::Marker::CUBE, t_us);
  put(m.pose.position, d.p_WB);
  put(m.pose.orientation, d.q_WB);
  const Eigen::Vector3d span = v.world.def().drone.vehicle.frame_size_m;
  put(m.scale, Eigen::Vector3d(std::max(span.x(), 0.3), std::max(span.y(), 0.3), std::max(span.z(), 0.06)));
  m.color = rgba(Eigen::Vector3f(0.1f, 0.4f, 1.0f));
  a.markers.push_back(m);
  write("/adit/actors", t_us, a);
}

void BagRecorder::writeMap(const TickView& v, std::uint64_t t_us) {
  const autonomy::Mapper* mapper = v.stack ? v.stack->mapper() : nullptr;
  if (mapper == nullptr) return;
  // One CUBE_LIST per depth of the tree (leaves merged higher up are bigger), coloured by
  // height, as octomap_server's occupied_cells_vis_array.
  const octomap::OcTree& tree = mapper->tree();
  std::map<unsigned, visualization_msgs::Marker> by_depth;
  double z_lo = 1e9, z_hi = -1e9;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it)
    if (tree.isNodeOccupied(*it)) z_lo = std::min(z_lo, it.getZ()), z_hi = std::max(z_hi, it.getZ());
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    auto [m, fresh] = by_depth.try_emplace(it.getDepth());
    if (fresh) {
      m->second = marker("map", static_cast<int>(it.getDepth()), visualization_msgs::Marker::CUBE_LIST, t_us);
      m->second.scale.x = m->second.scale.y = m->second.scale.z = it.getSize();
    }
    geometry_msgs::Point p;
    p.x = it.getX(), p.y = it.getY(), p.z = it.getZ();
    m->second.points.push_back(p);
    const float h = z_hi > z_lo ? static_cast<float>((it.getZ() - z_lo) / (z_hi - z_lo)) : 0.5f;
    m->second.colors.push_back(rgba(Eigen::Vector3f(h, 0.3f + 0.4f * (1 - h), 1.0f - h)));
  }
  visualization_msgs::MarkerArray a;
  for (auto& [depth, m] : by_depth) a.markers.push_back(std::move(m));
  write("/adit/map", t_us, a);
}

void BagRecorder::writePath(const TickView& v, std::uint64_t t_us) {
  const autonomy::InspectionPlanner* planner = v.stack ? v.stack->planner() : nullptr;
  if (planner == nullptr) return;
  nav_msgs::Path path;
  path.header.stamp = stamp(t_us);
  path.header.frame_id = frames::kMap;
  for (const Eigen::Vector3d& p : planner->remainingPath())
    path.poses.push_back(poseStamped(t_us, p, Eigen::Quaterniond::Identity()));
  write("/adit/planned_path", t_us, path);
}

}  // namespace adit
