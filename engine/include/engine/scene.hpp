#pragma once
// The world as cameras see it: the renderer filled from a WorldDef (tunnel, props, fans)
// and kept in step with the World's moving bodies (drone, people, forklifts).
#include <vector>

#include "engine/renderer.hpp"
#include "engine/world.hpp"

namespace adit {

class Scene {
 public:
  explicit Scene(const WorldDef& def);
  void update(const World& w);  // poses of everything that moves
  void setDroneVisible(bool visible);
  Renderer& renderer() { return renderer_; }

 private:
  Renderer renderer_;
  int drone_ = -1;
  std::vector<int> persons_, forklifts_;
  Eigen::Vector3d forklift_scale_ = Eigen::Vector3d::Ones();
  Eigen::Vector3d forklift_offset_ = Eigen::Vector3d::Zero();
};

}  // namespace adit
