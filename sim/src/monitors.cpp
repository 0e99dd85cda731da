#include "sim/monitors.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace adit {
namespace {

std::string fmt(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

bool compare(CompareOp op, double v, double threshold) {
  switch (op) {
    case CompareOp::Less: return v < threshold;
    case CompareOp::LessEq: return v <= threshold;
    case CompareOp::Greater: return v > threshold;
    case CompareOp::GreaterEq: return v >= threshold;
  }
  return false;
}

const char* opText(CompareOp op) {
  switch (op) {
    case CompareOp::Less: return "<";
    case CompareOp::LessEq: return "<=";
    case CompareOp::Greater: return ">";
    case CompareOp::GreaterEq: return ">=";
  }
  return "?";
}

double groundDistance(const World& w) { return (w.drone().p_WB - w.def().drone.start_W).head<2>().norm(); }

bool isUpper(CompareOp op) { return op == CompareOp::Less || op == CompareOp::LessEq; }

// How far v is inside the comparison: positive when it holds.
double marginOf(CompareOp op, double v, double threshold) { return isUpper(op) ? threshold - v : v - threshold; }

// Always and never keep the smallest margin, eventually and within the largest.
bool keepsSmallest(Temporal t) { return t == Temporal::Always || t == Temporal::Never; }

std::optional<double> finiteOrNone(double v) {
  if (std::isfinite(v)) return v;
  return std::nullopt;
}

}  // namespace

Monitors::Monitors(const ScenarioDef& def, std::function<ScriptView()> view)
    : view_(std::move(view)),
      def_(def),
      state_(def.expects.size(), 0),
      witness_(def.expects.size(), 0.0),
      when_(def.expects.size(), -1.0),
      actual_(def.expects.size()),
      margin_(def.expects.size(), std::numeric_limits<double>::quiet_NaN()) {
  for (std::size_t i = 0; i < def.expects.size(); ++i) {
    const ExpectDef& e = def.expects[i];
    if (e.kind == ExpectDef::Kind::UserCheck && !view_) throw std::logic_error("Monitors: user checks need a view");
    if (e.kind == ExpectDef::Kind::Predicate && e.temporal == Temporal::Always)
      witness_[i] = isUpper(e.op) ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    clearance_wanted_ = clearance_wanted_ || e.kind == ExpectDef::Kind::NoCollision;
  }
}

void Monitors::track(std::size_t i, double margin) {
  if (std::isnan(margin)) return;
  double& m = margin_[i];
  if (def_.expects[i].temporal == Temporal::Never) margin = -margin;  // never p: how far p is from holding
  m = std::isnan(m) ? margin : keepsSmallest(def_.expects[i].temporal) ? std::min(m, margin) : std::max(m, margin);
}

double Monitors::signal(const ExpectDef& e, const World& w) const {
  if (e.signal == Signal::MappedFraction) {
    const auto it = m_.mapped_fraction.find(e.target);
    return it == m_.mapped_fraction.end() ? 0.0 : it->second;
  }
  return signal(e.signal, w);
}

double Monitors::signal(Signal s, const World& w) const {
  switch (s) {
    case Signal::MaxDriftX: return drift_.x();
    case Signal::MaxDriftY: return drift_.y();
    case Signal::MaxDriftZ: return drift_.z();
    case Signal::MaxDriftXY: return drift_xy_;
    case Signal::Collisions: return w.collisionCount();
    case Signal::SeparationToPeople: return w.separationToPeople();
    case Signal::DistanceFromStart: return groundDistance(w);
    case Signal::BatteryUsedPct: return 100.0 * w.drone().battery.used_mAh / w.def().drone.vehicle.battery.capacity_mAh;
    case Signal::Altitude: return w.drone().p_WB.z() - w.def().drone.start_W.z();
    case Signal::Speed: return w.drone().v_WB.norm();
    case Signal::SimTime: return w.time_s();
    case Signal::FaceCoverage: return m_.face_coverage.value_or(0.0);
    case Signal::IntrinsicDrift: return std::abs(w.drone().p_WB.y() - w.def().drone.start_W.y());
    case Signal::MappedFraction: return 0.0;  // per prop: see signal(ExpectDef)
    case Signal::BatteryLeftPct: return 100.0 * w.drone().battery.soc;
    case Signal::State: return 0.0;  // needs the mission: see evaluate()
  }
  return 0.0;
}

Monitors::Eval Monitors::evaluate(std::size_t i, const World& w, const MissionExecutor& m) {
  const ExpectDef& e = def_.expects[i];
  Eval r;
  if (e.kind == ExpectDef::Kind::UserCheck) {
    const ScenarioScript::Checked c = def_.script->check(e.check, view_());
    r.ok = c.ok;
    r.actual = c.actual;
    if (c.number) r.margin = *c.number;
    return r;
  }
  if (e.signal == Signal::State) {  // in the state now, or passed through it since the last look
    bool in = e.target == m.currentStateName();
    for (const std::string& s : new_states_) in = in || s == e.target;
    r.v = in ? 1.0 : 0.0;
  } else {
    r.v = signal(e, w);
    r.margin = marginOf(e.op, r.v, e.threshold);
  }
  r.ok = compare(e.op, r.v, e.threshold);
  return r;
}

void Monitors::update(const World& w, const MissionExecutor& mission) {
  const DroneState& d = w.drone();
  if (const auto ref = mission.driftReference(d.p_WB)) {
    const Eigen::Vector3d e = (d.p_WB - *ref).cwiseAbs();
    drift_ = drift_.cwiseMax(e);
    drift_xy_ = std::max(drift_xy_, e.head<2>().norm());
    held_ = true;
  }
  if (w.personCount() > 0) {
    const double s = w.separationToPeople();
    m_.min_separation_to_people_m = std::min(m_.min_separation_to_people_m.value_or(s), s);
  }
  m_.max_speed_mps = std::max(m_.max_speed_mps, d.v_WB.norm());
  new_states_.clear();
  for (; states_seen_ < mission.statesEntered().size(); ++states_seen_)
    new_states_.push_back(mission.statesEntered()[states_seen_]);
  const double t = w.time_s();
  const bool checks_due = t >= next_check_s_ - 1e-9;
  if (checks_due) next_check_s_ = t + kScriptPollPeriod_s;
  if (clearance_wanted_) {
    if (reach_m_ == 0.0) reach_m_ = w.droneReach_m(), obstacle_speed_mps_ = w.obstacleSpeedBound_mps();
    travel_m_ += (d.v_WB.norm() + d.w_WB_B.norm() * reach_m_ + obstacle_speed_mps_) * w.dtMicros() * 1e-6;
    if (checks_due && (!m_.min_clearance_m || last_clearance_m_ - travel_m_ < *m_.min_clearance_m)) {
      last_clearance_m_ = w.clearance(kClearanceCap_m);
      travel_m_ = 0.0;
      m_.min_clearance_m = std::min(m_.min_clearance_m.value_or(last_clearance_m_), last_clearance_m_);
    }
  }
  for (std::size_t i = 0; i < def_.expects.size(); ++i) {
    const ExpectDef& e = def_.expects[i];
    const bool user = e.kind == ExpectDef::Kind::UserCheck;
    if ((e.kind != ExpectDef::Kind::Predicate && !user) || e.temporal == Temporal::AtEnd) continue;
    // A decided comparison is still followed for its robustness over the whole run (within:
    // up to its time); a user check runs until it is decided.
    if (state_[i] != 0 &&
        (user || e.signal == Signal::State || (e.temporal == Temporal::Within && t > e.within_s + 1e-9)))
      continue;
    if (user && !checks_due) continue;
    if (e.temporal == Temporal::Within && t > e.within_s + 1e-9) {  // too late
      state_[i] = -1;
      when_[i] = t;
      continue;
    }
    const Eval ev = evaluate(i, w, mission);
    if (user || e.signal != Signal::State) track(i, ev.margin);
    if (state_[i] != 0) continue;
    if (e.temporal == Temporal::Always) {
      if (!user) witness_[i] = isUpper(e.op) ? std::max(witness_[i], ev.v) : std::min(witness_[i], ev.v);
      if (!ev.ok) state_[i] = -1, when_[i] = t, actual_[i] = ev.actual;
    } else if (e.temporal == Temporal::Never) {
      if (ev.ok) state_[i] = -1, when_[i] = t, witness_[i] = ev.v, actual_[i] = ev.actual;
    } else if (ev.ok) {  // eventually, within
      state_[i] = 1;
      witness_[i] = ev.v;
      when_[i] = t;
      actual_[i] = ev.actual;
    }
  }
}

namespace {

// Robustness: the smallest clearance, and at most 0 once anything was touched (the 10 ms
// samples of the clearance may miss the touch itself).
ExpectationResult judgeNoCollision(const World& w, int collisions, const std::optional<double>& clearance_m) {
  ExpectationResult r;
  r.expected = "0 collisions";
  r.passed = collisions == 0;
  if (clearance_m) r.robustness = collisions > 0 ? std::min(*clearance_m, 0.0) : std::max(*clearance_m, 0.0);
  r.actual = std::to_string(collisions) + " collision" + (collisions == 1 ? "" : "s");
  for (const ContactEvent& c : w.contacts())
    if (c.isCollision()) {
      r.actual += std::string(", first: ") + contactKindName(c.kind) + " '" + c.other + "' at t=" + fmt(c.t_start_s) +
                  " s, peak impulse " + fmt(c.peak_impulse_Ns) + " N s";
      break;
    }
  return r;
}

// No contact above the vehicle's crash impulse (a touch of a wall is no crash).
ExpectationResult judgeNoCrash(const World& w, double crash_impulse_Ns) {
  ExpectationResult r;
  int crashes = 0;
  const ContactEvent* first = nullptr;
  double hardest_Ns = 0.0;
  for (const ContactEvent& c : w.contacts()) {
    if (c.crash && ++crashes == 1) first = &c;
    hardest_Ns = std::max(hardest_Ns, c.peak_impulse_Ns);
  }
  r.robustness = crash_impulse_Ns - hardest_Ns;
  r.expected = "no contact above " + fmt(crash_impulse_Ns) + " N s";
  r.passed = crashes == 0;
  r.actual = std::to_string(crashes) + " crash" + (crashes == 1 ? "" : "es");
  if (first != nullptr)
    r.actual += std::string(", first: ") + contactKindName(first->kind) + " '" + first->other +
                "' at t=" + fmt(first->t_start_s) + " s, peak impulse " + fmt(first->peak_impulse_Ns) + " N s";
  return r;
}

ExpectationResult judgeReturned(const ExpectDef& e, const std::optional<double>& distance_m) {
  ExpectationResult r;
  r.expected = "landed within " + fmt(e.tolerance_m) + " m of the start";
  if (distance_m) {
    r.passed = *distance_m <= e.tolerance_m;
    r.actual = "landed " + fmt(*distance_m) + " m from the start";
    r.robustness = e.tolerance_m - *distance_m;
  } else {
    r.actual = "did not land";
  }
  return r;
}

// The states must appear in this order; others may come between them.
ExpectationResult judgeStatesInOrder(const ExpectDef& e, const std::vector<std::string>& entered) {
  ExpectationResult r;
  std::size_t k = 0;
  for (const std::string& s : entered)
    if (k < e.states.size() && s == e.states[k]) ++k;
  for (const std::string& s : e.states) r.expected += (r.expected.empty() ? "" : " -> ") + s;
  r.expected = "entered in order: " + r.expected;
  r.passed = k == e.states.size();
  for (const std::string& s : entered) r.actual += (r.actual.empty() ? "" : " -> ") + s;
  if (!r.passed) r.actual = "missing '" + e.states[k] + "' after the first " + std::to_string(k) + ": " + r.actual;
  return r;
}

}  // namespace

// A predicate or a user check, judged by its temporal operator from what observe() recorded.
ExpectationResult Monitors::judgeTemporal(std::size_t i, const World& w, const MissionExecutor& mission) const {
  const ExpectDef& e = def_.expects[i];
  ExpectationResult r;
  const bool user = e.kind == ExpectDef::Kind::UserCheck;
  const bool is_state = !user && e.signal == Signal::State;
  const std::string cond = user       ? "true"
                           : is_state ? "in state " + e.target
                                      : std::string(opText(e.op)) + " " + fmt(e.threshold);
  auto shown = [&](double v, const std::string& a) {
    return user ? (a.empty() ? std::string("") : " (" + a + ")") : is_state ? "" : " (" + fmt(v) + ")";
  };
  if (e.temporal == Temporal::AtEnd) {
    r.expected = cond + " at the end";
    if (user) {
      const ScenarioScript::Checked c = def_.script->check(e.check, view_());
      r.passed = c.ok;
      r.actual = std::string(c.ok ? "true" : "false") + shown(0, c.actual);
      if (c.number) r.robustness = finiteOrNone(*c.number);
    } else if (is_state) {
      r.passed = e.target == mission.currentStateName();
      r.actual = std::string("in state ") + mission.currentStateName();
    } else {
      const double v = signal(e, w);
      r.passed = compare(e.op, v, e.threshold);
      r.actual = fmt(v);
      r.robustness = finiteOrNone(marginOf(e.op, v, e.threshold));
    }
  } else if (e.temporal == Temporal::Always) {
    r.expected = cond + " at all times";
    r.passed = state_[i] != -1;
    r.actual = r.passed ? (user || is_state ? "held throughout" : "worst " + fmt(witness_[i]))
                        : "violated at t=" + fmt(when_[i]) + " s" + shown(witness_[i], actual_[i]);
  } else if (e.temporal == Temporal::Never) {
    r.expected = "never " + cond;
    r.passed = state_[i] != -1;
    r.actual = r.passed ? "never happened" : "happened at t=" + fmt(when_[i]) + " s" + shown(witness_[i], actual_[i]);
  } else if (e.temporal == Temporal::Within) {
    r.expected = cond + " by t=" + fmt(e.within_s) + " s";
    r.passed = state_[i] == 1;
    r.actual = r.passed ? "at t=" + fmt(when_[i]) + " s" + shown(witness_[i], actual_[i])
                        : "not by t=" + fmt(e.within_s) + " s";
  } else {
    r.expected = cond + " at some time";
    r.passed = state_[i] == 1;
    r.actual = r.passed ? "at t=" + fmt(when_[i]) + " s" + shown(witness_[i], actual_[i]) : "never";
  }
  if (e.temporal != Temporal::AtEnd && !is_state) r.robustness = finiteOrNone(margin_[i]);
  return r;
}

std::vector<ExpectationResult> Monitors::finish(const World& w, const MissionExecutor& mission, bool completed) {
  m_.collisions = w.collisionCount();
  m_.mission_states = mission.statesEntered();
  m_.battery_used_pct = signal(Signal::BatteryUsedPct, w);
  if (mission.landed()) {
    m_.distance_from_start_at_land_m = groundDistance(w);
    m_.intrinsic_drift_m = signal(Signal::IntrinsicDrift, w);
  }
  if (held_) m_.max_drift_m = drift_;

  std::vector<ExpectationResult> out;
  for (std::size_t i = 0; i < def_.expects.size(); ++i) {
    const ExpectDef& e = def_.expects[i];
    ExpectationResult r;
    switch (e.kind) {
      case ExpectDef::Kind::NoCollision: r = judgeNoCollision(w, m_.collisions, m_.min_clearance_m); break;
      case ExpectDef::Kind::NoCrash: r = judgeNoCrash(w, def_.world.drone.vehicle.crash_impulse_Ns); break;
      case ExpectDef::Kind::ReturnedToStart:
        r = judgeReturned(e, mission.landed() ? m_.distance_from_start_at_land_m : std::nullopt);
        break;
      case ExpectDef::Kind::StatesInOrder: r = judgeStatesInOrder(e, m_.mission_states); break;
      case ExpectDef::Kind::MissionCompleted:
        r.expected = "every mission step completed";
        r.passed = completed;
        r.actual = completed ? "completed" : "stopped in " + mission.currentState();
        break;
      case ExpectDef::Kind::Predicate:
      case ExpectDef::Kind::UserCheck: r = judgeTemporal(i, w, mission); break;
    }
    r.name = e.name;
    out.push_back(r);
  }
  return out;
}

}  // namespace adit
