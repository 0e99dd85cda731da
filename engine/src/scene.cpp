#include "engine/scene.hpp"
#include "autonomy/geometry.hpp"

#include "engine/mesh.hpp"

namespace adit {
namespace {

std::uint8_t materialId(const std::string& name) {
  const int i = materialIndex(name);
  return static_cast<std::uint8_t>(i < 0 ? 0 : i);
}

Eigen::Isometry3d poseYaw(const Eigen::Vector3d& p, double yaw_rad) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(p);
  T.rotate(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
  return T;
}

// The appearance mesh of a kind of actor, or the fallback box; neither when there is none of
// that kind in the world.
TriangleMesh meshOr(bool used, const std::string& file, TriangleMesh fallback) {
  if (!used) return {};
  return file.empty() ? fallback : loadMeshFile(file);
}

// Every mesh file the scene will draw, for one import of them all.
std::vector<std::string> meshFiles(const WorldDef& def) {
  std::vector<std::string> files;
  if (def.tunnel) files.push_back(def.tunnel->mesh_file);
  for (const PropDef& p : def.props)
    if (p.shape == PropShape::Mesh) files.push_back(p.mesh_file);
  if (!def.fans.empty()) files.push_back(def.appearance.fan_mesh);
  if (!def.persons.empty()) files.push_back(def.appearance.person_mesh);
  if (!def.forklifts.empty()) files.push_back(def.appearance.forklift_mesh);
  files.push_back(def.appearance.drone_mesh);
  return files;
}

}  // namespace

Scene::Scene(const WorldDef& def) {
  preloadMeshFiles(meshFiles(def));
  if (def.tunnel) {
    const TunnelMesh tm = buildTunnel(*def.tunnel);
    for (std::size_t i = 0; i < tm.pieces.size(); ++i) {
      const TriangleMesh& piece = tm.pieces[i];
      const std::uint8_t mat = materialId(tm.piece_material[i]);
      const Surface s = piece.surface.front();
      const SemanticClass cls = s == Surface::Floor     ? SemanticClass::Floor
                                : s == Surface::Ceiling ? SemanticClass::Ceiling
                                                        : SemanticClass::Wall;
      renderer_.addMesh(piece, materials()[mat].rgb, {cls, mat, 0});
    }
  }
  if (def.ground_plane) {
    const std::uint8_t mat = materialId("concrete");
    renderer_.addMesh(boxMesh(Eigen::Vector3d(200, 200, 0.1), Eigen::Vector3d(0, 0, -0.05)), materials()[mat].rgb,
                      {SemanticClass::Floor, mat, 0});
  }
  for (const PropDef& p : def.props) {
    TriangleMesh m;
    switch (p.shape) {
      case PropShape::Box: m = boxMesh(p.size_m, Eigen::Vector3d(0, 0, p.size_m.z() / 2)); break;
      case PropShape::Cylinder: m = cylinderMesh(p.radius_m, p.height_m, Eigen::Vector3d::Zero()); break;
      case PropShape::Mesh: m = loadMeshFile(p.mesh_file, p.mesh_frame); break;
    }
    const std::uint8_t mat = materialId(p.material);
    const int h = renderer_.addMesh(m, materials()[mat].rgb, {SemanticClass::Prop, mat, 0});
    renderer_.setPose(h, poseYaw(p.p_W, radians(p.yaw_deg)));
  }
  const TriangleMesh fan = meshOr(!def.fans.empty(), def.appearance.fan_mesh,
                                  boxMesh(Eigen::Vector3d(0.5, 0.7, 0.7), Eigen::Vector3d(-0.25, 0, 0)));
  for (const FanDef& f : def.fans) {
    const std::uint8_t mat = materialId("steel");
    const int h = renderer_.addMesh(fan, materials()[mat].rgb, {SemanticClass::Fan, mat, 0});
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translate(f.p_W);
    T.rotate(Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), f.dir_W));
    renderer_.setPose(h, T);
  }
  const TriangleMesh person = meshOr(!def.persons.empty(), def.appearance.person_mesh,
                                     boxMesh(Eigen::Vector3d(0.3, 0.5, 1.75), Eigen::Vector3d(0, 0, 0.875)));
  for (std::size_t i = 0; i < def.persons.size(); ++i) {
    const std::uint8_t mat = materialId("hivis");
    persons_.push_back(renderer_.addMesh(person, materials()[mat].rgb,
                                         {SemanticClass::Person, mat, static_cast<std::uint8_t>(i + 1)}));
  }
  // The forklift asset is 2.5 x 1.2 x 2.1 m with its ground centre at the origin.
  const TriangleMesh fork = meshOr(!def.forklifts.empty(), def.appearance.forklift_mesh,
                                   boxMesh(Eigen::Vector3d(2.5, 1.2, 2.1), Eigen::Vector3d(0, 0, 1.05)));
  for (std::size_t i = 0; i < def.forklifts.size(); ++i) {
    TriangleMesh m = fork;
    const Eigen::Vector3d s = def.forklifts[i].size_m.cwiseQuotient(Eigen::Vector3d(2.5, 1.2, 2.1));
    for (auto& v : m.vertices) v = v.cwiseProduct(s);
    const std::uint8_t mat = materialId("yellow_paint");
    forklifts_.push_back(
        renderer_.addMesh(m, materials()[mat].rgb, {SemanticClass::Forklift, mat, static_cast<std::uint8_t>(i + 1)}));
  }
  const TriangleMesh drone =
      meshOr(true, def.appearance.drone_mesh, boxMesh(Eigen::Vector3d(0.35, 0.35, 0.08), Eigen::Vector3d::Zero()));
  const std::uint8_t mat = materialId("carbon");
  drone_ = renderer_.addMesh(drone, Eigen::Vector3f(0.85f, 0.15f, 0.1f), {SemanticClass::Drone, mat, 0});
}

void Scene::update(const World& w) {
  for (std::size_t i = 0; i < persons_.size(); ++i) {
    const ActorPose a = w.personPose(i);
    renderer_.setPose(persons_[i], poseYaw(a.p_W, a.yaw_rad));
  }
  for (std::size_t i = 0; i < forklifts_.size(); ++i) {
    const ActorPose a = w.forkliftPose(i);
    renderer_.setPose(forklifts_[i], poseYaw(a.p_W, a.yaw_rad));
  }
  renderer_.setPose(drone_, w.drone().T_WB());
}

void Scene::setDroneVisible(bool visible) { renderer_.setVisible(drone_, visible); }

}  // namespace adit
