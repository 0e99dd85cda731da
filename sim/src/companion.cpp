#include "sim/companion.hpp"

#include "engine/errors.hpp"
#include "engine/sensors_def.hpp"
#include "engine/vehicle_def.hpp"
#include "sim/simulation.hpp"

namespace adit {
namespace {

autonomy::CameraInfo cameraInfo(const char* name, bool enabled, int rate_hz, const CameraModel& c,
                                const Eigen::Isometry3d& T_BC) {
  autonomy::CameraInfo i;
  i.name = name;
  i.enabled = enabled;
  i.rate_hz = rate_hz;
  i.width = c.width;
  i.height = c.height;
  i.fx = c.fx();
  i.fy = c.fy();
  i.cx = c.cx();
  i.cy = c.cy();
  i.T_BC = T_BC;
  return i;
}

}  // namespace

autonomy::CompanionConfig companionConfig(const ScenarioDef& def, std::uint64_t seed, bool plan) {
  autonomy::CompanionConfig c;
  c.scenario = def.name;
  c.seed = seed;
  c.physics_rate_hz = static_cast<std::uint32_t>(def.world.physics_rate_hz);
  const VehicleDef& v = def.world.drone.vehicle;
  const autonomy::FlightControllerDef fc;
  c.mass_kg = v.mass_kg;
  c.max_thrust_N = 4.0 * maxThrustPerMotor(v);
  c.max_speed_xy_mps = fc.max_vel_xy_mps;
  c.max_speed_up_mps = fc.max_vel_up_mps;
  c.max_speed_down_mps = fc.max_vel_down_mps;
  c.max_tilt_deg = fc.max_tilt_deg;
  const SensorsDef& s = def.sensors;
  c.imu_rate_hz = s.imu.enabled ? s.imu.rate_hz : 0;
  c.vio_rate_hz = s.vio.enabled ? s.vio.rate_hz : 0;
  c.compass_rate_hz = s.compass.enabled ? s.compass.rate_hz : 0;
  c.battery_rate_hz = s.battery.enabled ? s.battery.rate_hz : 0;
  c.detector_rate_hz = s.detector.enabled ? s.detector.rate_hz : 0;
  c.depth = cameraInfo("depth", s.depth.enabled, s.depth.rate_hz, s.depth.camera,
                       forwardCamera(s.depth.p_BC, s.depth.pitch_deg));
  c.depth.min_range_m = s.depth.min_range_m;
  c.depth.max_range_m = s.depth.max_range_m;
  c.rgb = cameraInfo("rgb", s.rgb.enabled, s.rgb.rate_hz, s.rgb.camera, forwardCamera(s.rgb.p_BC, 0.0));
  c.segmentation = s.rgb.segmentation;
  c.home_W = def.world.drone.start_W;
  c.home_yaw_rad = radians(def.world.drone.start_yaw_deg);
  autonomy::OnboardDef od;
  od.plan = plan;
  od.planner = def.planner;
  od.mapping = def.mapping;
  od.tracker = def.tracker;
  c.parameters = autonomy::onboardParameters(od);
  return c;
}

autonomy::ClientHello InProcessCompanion::hello(const autonomy::CompanionConfig& config) {
  stack_ = std::make_unique<autonomy::OnboardStack>(config);
  return stack_->hello();
}

autonomy::CompanionOutput InProcessCompanion::exchange(const autonomy::CompanionInput& in) {
  return stack_->exchange(in);
}

}  // namespace adit
