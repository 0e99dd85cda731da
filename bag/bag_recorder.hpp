#pragma once
// adit run --bag FILE.bag: the run recorded as it happens, as a ROS 1 bag (librosbag), so any
// run (a sweep's worst one replayed too) opens in rviz, rqt_bag or Foxglove. The sensor
// topics under the real drivers' names and types (as adit-ros publishes them: docs/ros.md),
// the estimate and the truth, /tf and /tf_static, the tunnel and props as
// visualization_msgs markers, people, forklifts and the drone as markers that move, the
// onboard map as a voxel marker array, and the planner's path. Written to FILE.bag.part and
// renamed when the run ends, so a killed run leaves no half bag under the final name.
// World side: it reads the run through TickView (observing changes nothing of the run).
#include <cstdint>
#include <memory>
#include <string>

#include "autonomy/companion.hpp"
#include "scripting/scenario_def.hpp"
#include "sim/simulation.hpp"

namespace rosbag {
class Bag;  // its header needs Debian's pluginlib include folders: only bag_recorder.cpp sees it
}

namespace adit {

class BagRecorder {
 public:
  // Throws IoError naming the file when it cannot be written.
  BagRecorder(const std::string& path, const ScenarioDef& def, std::uint64_t seed);
  ~BagRecorder();  // a bag not closed by the last observe() is left as FILE.bag.part
  // RunOptions::observer; the last call closes the bag. A write that fails (a full disk) stops
  // the recording, never the run: failed() then says what happened.
  void observe(const TickView& v);
  std::uint64_t messages() const { return messages_; }
  const std::string& failed() const { return failed_; }

 private:
  template <class M>
  void write(const std::string& topic, std::uint64_t t_us, const M& m);
  void writeStatic(const TickView& v);
  void writeSensors(const TickView& v, std::uint64_t t_us);
  void writeActors(const TickView& v, std::uint64_t t_us);
  void writeMap(const TickView& v, std::uint64_t t_us);
  void writePath(const TickView& v, std::uint64_t t_us);

  std::string path_, part_;
  const ScenarioDef& def_;
  autonomy::CompanionConfig config_;  // the cameras and rates, as a companion is told them
  std::unique_ptr<rosbag::Bag> bag_;
  bool open_ = false;
  std::uint64_t messages_ = 0;
  std::string failed_;
  std::uint64_t next_pose_us_ = 0, next_actors_us_ = 0, next_map_us_ = 0, next_path_us_ = 0;
};

}  // namespace adit
