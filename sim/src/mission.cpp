#include "sim/mission.hpp"
#include "autonomy/geometry.hpp"
#include "sim/motion_profile.hpp"

#include <mutex>
#include <set>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace adit {
namespace {

constexpr double kAccel_mps2 = 1.0;   // profile acceleration for takeoff, go_to and land
constexpr double kJerk_mps3 = 2.0;    // profile jerk for takeoff and go_to (PX4 MPC_JERK_AUTO: 4)
constexpr double kStopped_mps = 0.1;  // a go_to is done only once this slow at its target
constexpr double kSpoolUp_s = 0.5;    // motors spin up on the ground before the climb

// The look-around of DESIGN.md section 1: 90 deg clockwise, 180 anticlockwise, 90 clockwise.
// Yaw offset from the start heading after t seconds at rate w, and the total duration.
double lookAroundOffset(double t, double w, double* total) {
  const double q = 0.5 * kPi / w;
  *total = 4.0 * q;
  if (t <= q) return -w * t;
  if (t <= 3.0 * q) return -0.5 * kPi + w * (t - q);
  return std::max(0.0, 0.5 * kPi - w * (t - 3.0 * q));
}

class ListSource : public StepSource {
 public:
  explicit ListSource(std::vector<MissionStepDef> steps) : steps_(std::move(steps)) {}
  bool due(double, bool step_done) const override { return step_done || next_ == 0; }
  ScriptTick tick(double, bool) override {
    ScriptTick k;
    if (next_ < static_cast<int>(steps_.size()))
      k.start_step = next_++;
    else
      k.finished = true;
    return k;
  }
  const MissionStepDef& step(int i) const override { return steps_[static_cast<std::size_t>(i)]; }

 private:
  std::vector<MissionStepDef> steps_;
  int next_ = 0;
};

class ScriptSource : public StepSource {
 public:
  ScriptSource(ScenarioScript& s, std::function<ScriptView()> view, std::function<void(const WorldEvent&)> apply)
      : s_(s), view_(std::move(view)), apply_(std::move(apply)) {}
  void begin() override { s_.begin(); }
  bool due(double t_s, bool step_done) const override { return s_.due(t_s, step_done); }
  ScriptTick tick(double, bool step_done) override {
    ScriptTick k = s_.tick(view_(), step_done);
    for (const WorldEvent& e : k.events) apply_(e);
    return k;
  }
  const MissionStepDef& step(int i) const override { return s_.step(i); }

 private:
  ScenarioScript& s_;
  std::function<ScriptView()> view_;
  std::function<void(const WorldEvent&)> apply_;
};

}  // namespace

const char* stepName(StepKind k) {
  switch (k) {
    case StepKind::Takeoff: return "Takeoff";
    case StepKind::GoTo: return "GoTo";
    case StepKind::Hold: return "Hold";
    case StepKind::Land: return "Land";
    case StepKind::Autonomy: return "Autonomy";
    case StepKind::Yaw: return "Yaw";
    case StepKind::LookAround: return "LookAround";
  }
  return "?";
}

MissionExecutor::MissionExecutor(std::vector<MissionStepDef> steps, const Eigen::Vector3d& ground_start_W,
                                 double start_yaw_rad)
    : source_(std::make_unique<ListSource>(std::move(steps))), ground_start_W_(ground_start_W) {
  sp_.armed = false;
  sp_.p_WB = ground_start_W;
  sp_.yaw_rad = start_yaw_rad;
}

MissionExecutor::MissionExecutor(ScenarioScript& script, std::function<ScriptView()> view,
                                 std::function<void(const WorldEvent&)> apply, const Eigen::Vector3d& ground_start_W,
                                 double start_yaw_rad)
    : source_(std::make_unique<ScriptSource>(script, std::move(view), std::move(apply))),
      ground_start_W_(ground_start_W) {
  sp_.armed = false;
  sp_.p_WB = ground_start_W;
  sp_.yaw_rad = start_yaw_rad;
}

std::string MissionExecutor::currentState() const { return currentStateName(); }

const char* MissionExecutor::currentStateName() const {
  if (landed_ && cur_ == nullptr) return "Landed";
  if (done_) return "Done";
  if (cur_ == nullptr) return "Wait";
  if (cur_->kind == StepKind::Autonomy && companion_state_ != nullptr) return companion_state_;
  return stepName(cur_->kind);
}

std::optional<Eigen::Vector3d> MissionExecutor::driftReference(const Eigen::Vector3d& p_W) const {
  if (cur_ == nullptr) return std::nullopt;
  if (cur_->kind == StepKind::Hold && holding_) return sp_.p_WB;
  if (cur_->kind == StepKind::GoTo && cur_->measure_drift) {
    const Eigen::Vector3d d = cur_->target_W - p0_;
    const double l2 = d.squaredNorm();
    const double u = l2 > 0 ? std::clamp((p_W - p0_).dot(d) / l2, 0.0, 1.0) : 0.0;
    return Eigen::Vector3d(p0_ + u * d);
  }
  return std::nullopt;
}

void MissionExecutor::start(const MissionStepDef& s, double t_s, const autonomy::StateEstimate& x) {
  if (check_) check_(s, sp_.p_WB);
  cur_ = &s;
  holding_ = false;
  t0_ = t_s;
  still_since_ = -1.0;
  climbed_at_ = -1.0;
  p0_ = sp_.p_WB;
  // A take-off climbs above where the vehicle stands: the start, or where it last landed (the
  // setpoint holds both). Only the height is the vehicle's own: on the estimated state the
  // estimate may not be initialised yet (it reads the origin until the first VIO fix).
  if (s.kind == StepKind::Takeoff && !sp_.armed) p0_.z() = x.p_WB.z();
  if (s.kind == StepKind::Takeoff) landed_ = false;
  if (!std::isnan(s.yaw_deg) && s.kind != StepKind::Yaw) sp_.yaw_rad = radians(s.yaw_deg);
  yaw0_ = sp_.yaw_rad;
  states_.push_back(stepName(s.kind));
  if (s.kind == StepKind::Autonomy) {
    offboard_sp_.reset();
    command_ = autonomy::VehicleCommand::None;
    companion_landing_ = companion_finished_ = false;
    companion_state_ = nullptr;
    autonomy_t0_ = t_s;
    autonomy_t1_ = -1.0;
  }
}

autonomy::Setpoint MissionExecutor::update(double t_s, const autonomy::StateEstimate& x) {
  if (!begun_) {
    source_->begin();
    begun_ = true;
  }
  bool step_done = unreported_done_ || (cur_ != nullptr && fly(t_s, x));
  unreported_done_ = false;
  // A step that ends at once hands straight on to the next; a bounded number per tick, so a
  // script that loops over instant steps still lets simulated time pass.
  for (int i = 0; i < 64 && !done_ && source_->due(t_s, step_done); ++i) {
    if (step_done) cur_ = nullptr;
    const ScriptTick k = source_->tick(t_s, step_done);
    step_done = false;
    if (k.start_step >= 0) {
      start(source_->step(k.start_step), t_s, x);
      step_done = fly(t_s, x);
    }
    if (k.finished) done_ = true;
  }
  if (step_done) {  // reported to the source on the next tick
    cur_ = nullptr;
    unreported_done_ = true;
  }
  return sp_;
}

// Climbs above the start to the step's height; done once settled: within tolerance and slow
// for a continuous second; in gusts that may never come, so also 5 s after the climb when
// within 0.25 m of the height.
bool MissionExecutor::flyTakeoff(const MissionStepDef& s, double t_s, double dt, const autonomy::StateEstimate& x) {
  sp_.armed = true;
  landed_ = false;
  const double target_z = ground_start_W_.z() + s.height_m;
  const double climb = std::max(0.0, target_z - p0_.z());
  const MotionProfile profile(climb, MotionLimits{s.speed_mps, kAccel_mps2, kJerk_mps3});
  const MotionSample a = profile.at(dt - kSpoolUp_s);
  sp_.p_WB = Eigen::Vector3d(p0_.x(), p0_.y(), p0_.z() + a.s_m);
  sp_.v_ff_WB.z() = a.v_mps;
  sp_.a_ff_WB.z() = a.a_mps2;
  const bool settled = a.s_m >= climb && std::abs(x.p_WB.z() - target_z) < s.tolerance_m && x.v_WB.norm() < 0.1;
  if (settled && still_since_ < 0) still_since_ = t_s;
  if (!settled) still_since_ = -1.0;
  if (a.s_m >= climb && climbed_at_ < 0) climbed_at_ = t_s;
  return (still_since_ >= 0 && t_s - still_since_ >= 1.0) ||
         (climbed_at_ >= 0 && t_s - climbed_at_ >= 5.0 && std::abs(x.p_WB.z() - target_z) < 0.25);
}

// State names live as long as the process: trajectory rows keep them past the run. The
// table is bounded, so a client inventing names cannot grow it without end.
const char* internStateName(const std::string& name) {
  static std::mutex m;
  static std::set<std::string> names;
  const std::lock_guard<std::mutex> lock(m);
  if (names.size() >= 4096 && names.count(name) == 0) return "(state)";
  return names.insert(name).first->c_str();
}

void MissionExecutor::offboard(const autonomy::CompanionOutput& out) {
  for (const std::string& name : out.states_entered) {
    companion_state_ = internStateName(name);
    states_.push_back(name);
  }
  if (!autonomyActive()) return;
  if (out.has_setpoint) offboard_sp_ = out.setpoint;
  if (out.command != autonomy::VehicleCommand::None) command_ = out.command;
  companion_finished_ = out.finished;
}

// Flies the companion's latest setpoint (the one before the step holds until the first) and
// carries out its commands: arm, disarm on the ground, land (PX4's land mode, then disarm).
bool MissionExecutor::flyAutonomy(double t_s, const autonomy::StateEstimate& x) {
  using autonomy::VehicleCommand;
  if (command_ == VehicleCommand::Arm) {
    sp_.armed = true;
    landed_ = false;
    companion_landing_ = false;  // a new flight: its setpoints are flown again
  } else if (command_ == VehicleCommand::Disarm && (landed_ || !sp_.armed)) {
    sp_.armed = false;
  } else if (command_ == VehicleCommand::Land && sp_.armed && !companion_landing_) {
    companion_landing_ = true;
    land_t0_ = t_s;
    sp_.form = autonomy::SetpointForm::Position;
    p0_ = sp_.p_WB = x.p_WB;
    still_since_ = -1.0;
  }
  command_ = VehicleCommand::None;
  if (companion_landing_) {
    static const MissionStepDef kLand = [] {
      MissionStepDef d;
      d.kind = StepKind::Land;
      d.speed_mps = 0.4;  // land()'s default
      return d;
    }();
    if (!landed_) flyLand(kLand, t_s, t_s - land_t0_, x);
  } else if (offboard_sp_) {
    const bool armed = sp_.armed;
    sp_ = *offboard_sp_;
    sp_.armed = armed;
  }
  // PX4's land mode runs to the end whatever the companion says: a client that is finished
  // while its LAND descends has its step end once the vehicle is down and disarmed.
  const bool finished = companion_finished_ && (!companion_landing_ || landed_);
  if (finished && autonomy_t1_ < 0) autonomy_t1_ = t_s;
  if (finished && sp_.form != autonomy::SetpointForm::Position) {  // the next step starts from a hold here
    sp_.form = autonomy::SetpointForm::Position;
    sp_.p_WB = x.p_WB;
    sp_.yaw_rad = yawOf(x.q_WB);
  }
  return finished;
}

// Descends at the step's speed; the land detector: commanded well below the vehicle, which
// no longer moves down, for a second.
bool MissionExecutor::flyLand(const MissionStepDef& s, double t_s, double dt, const autonomy::StateEstimate& x) {
  const double v = std::min(s.speed_mps, kAccel_mps2 * dt);
  sp_.p_WB.z() = p0_.z() - (v < s.speed_mps ? 0.5 * kAccel_mps2 * dt * dt
                                            : s.speed_mps * dt - 0.5 * s.speed_mps * s.speed_mps / kAccel_mps2);
  sp_.v_ff_WB.z() = -v;
  const bool still = std::abs(x.v_WB.z()) < 0.05 && x.p_WB.z() - sp_.p_WB.z() > 0.3;
  if (still && still_since_ < 0) still_since_ = t_s;
  if (!still) still_since_ = -1.0;
  if (still_since_ < 0 || t_s - still_since_ <= 1.0) return false;
  landed_ = true;
  sp_.armed = false;
  sp_.p_WB = x.p_WB;
  sp_.v_ff_WB.setZero();
  states_.push_back("Landed");
  return true;
}

bool MissionExecutor::fly(double t_s, const autonomy::StateEstimate& x) {
  const MissionStepDef& s = *cur_;
  const double dt = t_s - t0_;
  bool finished = false;
  sp_.v_ff_WB.setZero();
  sp_.a_ff_WB.setZero();
  switch (s.kind) {
    case StepKind::Takeoff: finished = flyTakeoff(s, t_s, dt, x); break;
    case StepKind::GoTo: {
      const Eigen::Vector3d d = s.target_W - p0_;
      const double len = d.norm();
      const MotionProfile profile(len, MotionLimits{s.speed_mps, kAccel_mps2, kJerk_mps3});
      const MotionSample a = profile.at(dt);
      const Eigen::Vector3d dir = len > 1e-9 ? Eigen::Vector3d(d / len) : Eigen::Vector3d::Zero();
      sp_.p_WB = p0_ + dir * a.s_m;
      sp_.v_ff_WB = dir * a.v_mps;
      sp_.a_ff_WB = dir * a.a_mps2;
      finished =
          dt >= profile.duration_s() && (x.p_WB - s.target_W).norm() < s.tolerance_m && x.v_WB.norm() < kStopped_mps;
      break;
    }
    case StepKind::Autonomy: finished = flyAutonomy(t_s, x); break;
    case StepKind::Hold:
      holding_ = dt >= s.settle_s;
      finished = dt >= s.settle_s + s.duration_s;
      break;
    case StepKind::Yaw: {
      const double w = radians(s.yaw_rate_degps);
      const double target = radians(s.yaw_deg);
      const double delta = wrapPi(target - yaw0_);
      const double turned = std::min(std::abs(delta), w * dt);
      sp_.yaw_rad = wrapPi(yaw0_ + std::copysign(turned, delta));
      finished = turned >= std::abs(delta) && std::abs(wrapPi(yawOf(x.q_WB) - target)) < radians(5.0);
      break;
    }
    case StepKind::LookAround: {
      double total = 0.0;
      const double off = lookAroundOffset(dt, radians(s.yaw_rate_degps), &total);
      sp_.yaw_rad = wrapPi(yaw0_ + off);
      finished = dt >= total && std::abs(wrapPi(yawOf(x.q_WB) - yaw0_)) < radians(5.0);
      break;
    }
    case StepKind::Land: finished = flyLand(s, t_s, dt, x); break;
  }
  if (finished && s.kind != StepKind::Land) {
    sp_.v_ff_WB.setZero();
    sp_.a_ff_WB.setZero();
  }
  return finished;
}

}  // namespace adit
