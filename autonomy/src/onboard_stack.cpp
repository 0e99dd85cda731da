#include "autonomy/onboard_stack.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "autonomy/def_check.hpp"
#include "autonomy/seed_tree.hpp"

namespace adit::autonomy {
namespace {

// One row per setting: its name and how to read and write it as a double.
struct Param {
  const char* name;
  std::function<double(const OnboardDef&)> get;
  std::function<void(OnboardDef&, double)> set;
};

template <class Def>
Param real(const char* name, Def OnboardDef::*def, double Def::*field) {
  return {name, [=](const OnboardDef& d) { return d.*def.*field; },
          [=](OnboardDef& d, double v) { d.*def.*field = v; }};
}
template <class Def>
Param whole(const char* name, Def OnboardDef::*def, int Def::*field) {
  return {name, [=](const OnboardDef& d) { return static_cast<double>(d.*def.*field); },
          [=](OnboardDef& d, double v) {
            if (!(std::abs(v) < 1e9) || v != std::floor(v))
              throw InputError(std::string(name) + ": expected a whole number");
            d.*def.*field = static_cast<int>(v);
          }};
}
template <class Def>
Param flag(const char* name, Def OnboardDef::*def, bool Def::*field) {
  return {name, [=](const OnboardDef& d) { return d.*def.*field ? 1.0 : 0.0; },
          [=](OnboardDef& d, double v) { d.*def.*field = v != 0.0; }};
}
Param boxSide(const char* name, int axis) {
  return {name, [=](const OnboardDef& d) { return d.planner.collision_box_m[axis]; },
          [=](OnboardDef& d, double v) { d.planner.collision_box_m[axis] = v; }};
}

const std::vector<Param>& params() {
  using P = PlannerDef;
  using M = MapperDef;
  using T = TrackerDef;
  constexpr auto pl = &OnboardDef::planner;
  constexpr auto ma = &OnboardDef::mapping;
  constexpr auto tr = &OnboardDef::tracker;
  static const std::vector<Param> table = {
      {"onboard.plan", [](const OnboardDef& d) { return d.plan ? 1.0 : 0.0; },
       [](OnboardDef& d, double v) { d.plan = v != 0.0; }},
      {"onboard.rate_hz", [](const OnboardDef& d) { return static_cast<double>(d.rate_hz); },
       [](OnboardDef& d, double v) {
         if (!(v >= 1 && v <= 1e6) || v != std::floor(v)) throw InputError("onboard.rate_hz: expected 1..1000000");
         d.rate_hz = static_cast<int>(v);
       }},
      real("planner.tick_hz", pl, &P::tick_hz),
      real("planner.takeoff_height_m", pl, &P::takeoff_height_m),
      boxSide("planner.collision_box_x_m", 0),
      boxSide("planner.collision_box_y_m", 1),
      boxSide("planner.collision_box_z_m", 2),
      real("planner.front_safe_m", pl, &P::front_safe_m),
      real("planner.side_safe_m", pl, &P::side_safe_m),
      real("planner.cruise_speed_mps", pl, &P::cruise_speed_mps),
      real("planner.yaw_rate_radps", pl, &P::yaw_rate_radps),
      real("planner.start_box_m", pl, &P::start_box_m),
      real("planner.new_path_m", pl, &P::new_path_m),
      real("planner.forward_search_deg", pl, &P::forward_search_deg),
      real("planner.gather_search_deg", pl, &P::gather_search_deg),
      real("planner.gather_sidestep_m", pl, &P::gather_sidestep_m),
      real("planner.unknown_cell_m", pl, &P::unknown_cell_m),
      whole("planner.rrt_iterations", pl, &P::rrt_iterations),
      real("planner.rrt_range_m", pl, &P::rrt_range_m),
      real("planner.rrt_goal_bias", pl, &P::rrt_goal_bias),
      whole("planner.reduce_vertices_steps", pl, &P::reduce_vertices_steps),
      real("planner.motion_check_m", pl, &P::motion_check_m),
      real("planner.standoff_m", pl, &P::standoff_m),
      real("planner.camera_hfov_deg", pl, &P::camera_hfov_deg),
      real("planner.camera_vfov_deg", pl, &P::camera_vfov_deg),
      real("planner.row_overlap", pl, &P::row_overlap),
      real("planner.min_height_m", pl, &P::min_height_m),
      real("planner.ceiling_margin_m", pl, &P::ceiling_margin_m),
      real("planner.backward_max_m", pl, &P::backward_max_m),
      real("planner.home_tolerance_m", pl, &P::home_tolerance_m),
      real("planner.stop_hover_s", pl, &P::stop_hover_s),
      real("planner.person_keepout_m", pl, &P::person_keepout_m),
      real("planner.person_retreat_m", pl, &P::person_retreat_m),
      real("planner.person_pass_m", pl, &P::person_pass_m),
      real("planner.walkway_pass_m", pl, &P::walkway_pass_m),
      real("planner.row_walkway_clear_m", pl, &P::row_walkway_clear_m),
      real("planner.person_memory_s", pl, &P::person_memory_s),
      real("planner.look_behind_s", pl, &P::look_behind_s),
      real("planner.person_lookahead_s", pl, &P::person_lookahead_s),
      real("planner.person_clear_s", pl, &P::person_clear_s),
      real("planner.person_radius_m", pl, &P::person_radius_m),
      flag("mapping.enabled", ma, &M::enabled),
      real("mapping.resolution_m", ma, &M::resolution_m),
      whole("mapping.every_nth_frame", ma, &M::every_nth_frame),
      whole("mapping.pixel_stride", ma, &M::pixel_stride),
      real("mapping.max_range_m", ma, &M::max_range_m),
      real("mapping.free_range_m", ma, &M::free_range_m),
      flag("mapping.discretize", ma, &M::discretize),
      real("tracker.gate_m", tr, &T::gate_m),
      whole("tracker.confirm_hits", tr, &T::confirm_hits),
      real("tracker.forget_s", tr, &T::forget_s),
      real("tracker.alpha", tr, &T::alpha),
      real("tracker.velocity_window_s", tr, &T::velocity_window_s),
      real("tracker.body_depth_m", tr, &T::body_depth_m),
  };
  return table;
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::vector<std::pair<std::string, double>> onboardParameters(const OnboardDef& d) {
  std::vector<std::pair<std::string, double>> out;
  for (const Param& p : params()) out.emplace_back(p.name, p.get(d));
  return out;
}

OnboardDef onboardDefFrom(const std::vector<std::pair<std::string, double>>& parameters) {
  OnboardDef d;
  for (const auto& [name, value] : parameters) {
    const auto& t = params();
    const auto it = std::find_if(t.begin(), t.end(), [&](const Param& p) { return name == p.name; });
    if (it == t.end()) throw InputError("parameter '" + name + "': not a setting of the onboard stack");
    if (!std::isfinite(value)) throw InputError("parameter '" + name + "': expected a finite number");
    it->set(d, value);
  }
  validatePlanner(d.planner);
  validateMapper(d.mapping);
  return d;
}

OnboardStack::OnboardStack(const CompanionConfig& config)
    : def_(onboardDefFrom(config.parameters)),
      home_W_(config.home_W),
      body_half_(0.5 * def_.planner.collision_box_m),
      mapper_(std::make_unique<Mapper>(def_.mapping)),
      tracker_(def_.tracker) {
  if (def_.plan)
    planner_ = std::make_unique<InspectionPlanner>(def_.planner, mapper_->sharedTree(),
                                                   streamSeed(config.seed, Stream::Planner));
}

OnboardStack::~OnboardStack() = default;

ClientHello OnboardStack::hello() const {
  ClientHello h;
  h.name = def_.plan ? "adit onboard: tunnel_inspection" : "adit onboard: mapping";
  h.rate_hz = def_.rate_hz;
  h.depth_every_nth = std::max(1, def_.mapping.every_nth_frame);
  h.depth_pixel_stride = std::max(1, def_.mapping.pixel_stride);  // the mapper reads its grid only
  return h;
}

// The map is built at the pose the onboard system believed at the frame's arrival, without
// the people the tracker follows.
void OnboardStack::depth(const StampedDepth& d, bool armed) {
  const auto m0 = std::chrono::steady_clock::now();
  people_W_.clear();
  if (planner_ && mapper_->takesFrame(d.image.seq))  // the tracks only matter to frames it inserts
    for (const PersonTrack& p : tracker_.people(d.image.t_us)) people_W_.push_back(p.p_W);
  if (mapper_->insert(d.image, d.x, people_W_, def_.planner.person_radius_m) && planner_ && armed &&
      d.x.p_WB.z() - home_W_.z() > 0.3)
    mapper_->markFree(d.x.p_WB, body_half_);  // where the vehicle is, nothing else can be
  times_.map_s += secondsSince(m0);
  if (planner_) planner_->observeDepth(d.image, d.x);
}

CompanionOutput OnboardStack::exchange(const CompanionInput& in) {
  // Detections and depth frames in the order they arrived (detections first within a tick,
  // as the sensors deliver them).
  std::size_t i = 0, j = 0;
  while (i < in.detections.size() || j < in.depth.size()) {
    const bool det =
        j == in.depth.size() || (i < in.detections.size() && in.detections[i].x.t_us <= in.depth[j].x.t_us);
    if (det) {
      const StampedDetections& s = in.detections[i++];
      if (!s.pose_valid) continue;
      const auto p0 = std::chrono::steady_clock::now();
      if (planner_) tracker_.recordPose(s.x);
      tracker_.update(s.sample, s.x);
      times_.planner_s += secondsSince(p0);
    } else {
      const StampedDepth& d = in.depth[j++];
      if (!d.pose_valid) continue;
      if (planner_) tracker_.recordPose(d.x);
      depth(d, in.status.armed);
    }
  }
  CompanionOutput out;
  if (!planner_ || !in.status.estimate_valid) return out;
  tracker_.recordPose(in.x);
  if (in.status.offboard && !planner_->finished()) {
    if (!begun_) {
      begun_ = true;
      planner_->begin(in.t_us, in.x, home_W_);
      out.command = VehicleCommand::Arm;
    }
    const auto p0 = std::chrono::steady_clock::now();
    const Setpoint sp = planner_->update(in.t_us, in.x, tracker_, mapper_->framesInserted());
    times_.planner_s += secondsSince(p0);
    out.has_setpoint = true;
    out.setpoint = sp;
  }
  for (const auto& states = planner_->statesEntered(); states_sent_ < states.size(); ++states_sent_)
    out.states_entered.emplace_back(plannerStateName(states[states_sent_]));
  out.finished = planner_->finished();
  out.want_all_depth = planner_->wantsDepth();
  return out;
}

}  // namespace adit::autonomy
