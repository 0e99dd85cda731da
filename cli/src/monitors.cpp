#include "cli/monitors.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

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

double groundDistance(const World& w) {
  return (w.drone().p_WB - w.def().drone.start_W).head<2>().norm();
}

}  // namespace

Monitors::Monitors(const ScenarioDef& def)
    : def_(def), state_(def.expects.size(), 0), witness_(def.expects.size(), 0.0), when_(def.expects.size(), -1.0) {
  for (std::size_t i = 0; i < def.expects.size(); ++i) {
    const ExpectDef& e = def.expects[i];
    if (e.kind == ExpectDef::Kind::Predicate && e.temporal == Temporal::Always) {
      const bool upper = e.op == CompareOp::Less || e.op == CompareOp::LessEq;
      witness_[i] = upper ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    }
  }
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
    case Signal::BatteryUsedPct:
      return 100.0 * w.drone().battery.used_mAh / w.def().drone.vehicle.battery.capacity_mAh;
    case Signal::Altitude: return w.drone().p_WB.z() - w.def().drone.start_W.z();
    case Signal::Speed: return w.drone().v_WB.norm();
    case Signal::SimTime: return w.time_s();
    case Signal::FaceCoverage: return m_.face_coverage.value_or(0.0);
    case Signal::MappedFraction: return 0.0;  // per prop: see signal(ExpectDef)
  }
  return 0.0;
}

void Monitors::update(const World& w, const MissionExecutor& mission) {
  const DroneState& d = w.drone();
  if (mission.holding()) {
    const Eigen::Vector3d e = (d.p_WB - mission.holdPoint()).cwiseAbs();
    drift_ = drift_.cwiseMax(e);
    drift_xy_ = std::max(drift_xy_, e.head<2>().norm());
    held_ = true;
  }
  if (w.personCount() > 0) {
    const double s = w.separationToPeople();
    m_.min_separation_to_people_m = std::min(m_.min_separation_to_people_m.value_or(s), s);
  }
  m_.max_speed_mps = std::max(m_.max_speed_mps, d.v_WB.norm());
  for (std::size_t i = 0; i < def_.expects.size(); ++i) {
    const ExpectDef& e = def_.expects[i];
    if (e.kind != ExpectDef::Kind::Predicate || e.temporal == Temporal::AtEnd || state_[i] != 0) continue;
    const double v = signal(e, w);
    const bool ok = compare(e.op, v, e.threshold);
    if (e.temporal == Temporal::Always) {
      const bool upper = e.op == CompareOp::Less || e.op == CompareOp::LessEq;
      witness_[i] = upper ? std::max(witness_[i], v) : std::min(witness_[i], v);
      if (!ok) {
        state_[i] = -1;
        when_[i] = w.time_s();
      }
    } else if (ok) {
      state_[i] = 1;
      witness_[i] = v;
      when_[i] = w.time_s();
    }
  }
}

std::vector<ExpectationResult> Monitors::finish(const World& w, const MissionExecutor& mission, bool completed) {
  m_.collisions = w.collisionCount();
  m_.mission_states = mission.statesEntered();
  m_.battery_used_pct = signal(Signal::BatteryUsedPct, w);
  if (mission.landed()) m_.distance_from_start_at_land_m = groundDistance(w);
  if (held_) m_.max_drift_m = drift_;

  std::vector<ExpectationResult> out;
  for (std::size_t i = 0; i < def_.expects.size(); ++i) {
    const ExpectDef& e = def_.expects[i];
    ExpectationResult r;
    r.name = e.name;
    switch (e.kind) {
      case ExpectDef::Kind::NoCollision: {
        r.expected = "0 collisions";
        r.passed = m_.collisions == 0;
        r.actual = std::to_string(m_.collisions) + " collision" + (m_.collisions == 1 ? "" : "s");
        for (const ContactEvent& c : w.contacts())
          if (c.isCollision()) {
            r.actual += std::string(", first: ") + contactKindName(c.kind) + " '" + c.other + "' at t=" +
                        fmt(c.t_start_s) + " s, peak impulse " + fmt(c.peak_impulse_Ns) + " N s";
            break;
          }
        break;
      }
      case ExpectDef::Kind::ReturnedToStart:
        r.expected = "landed within " + fmt(e.tolerance_m) + " m of the start";
        if (mission.landed()) {
          r.passed = *m_.distance_from_start_at_land_m <= e.tolerance_m;
          r.actual = "landed " + fmt(*m_.distance_from_start_at_land_m) + " m from the start";
        } else {
          r.actual = "did not land";
        }
        break;
      case ExpectDef::Kind::StatesInOrder: {
        // The states must appear in this order; others may come between them.
        std::size_t k = 0;
        for (const std::string& s : m_.mission_states)
          if (k < e.states.size() && s == e.states[k]) ++k;
        for (const std::string& s : e.states) r.expected += (r.expected.empty() ? "" : " -> ") + s;
        r.expected = "entered in order: " + r.expected;
        r.passed = k == e.states.size();
        for (const std::string& s : m_.mission_states) r.actual += (r.actual.empty() ? "" : " -> ") + s;
        if (!r.passed) r.actual = "missing '" + e.states[k] + "' after the first " + std::to_string(k) + ": " + r.actual;
        break;
      }
      case ExpectDef::Kind::MissionCompleted:
        r.expected = "every mission step completed";
        r.passed = completed;
        r.actual = completed ? "completed" : "stopped in " + mission.currentState();
        break;
      case ExpectDef::Kind::Predicate: {
        const std::string cond = std::string(opText(e.op)) + " " + fmt(e.threshold);
        if (e.temporal == Temporal::AtEnd) {
          const double v = signal(e, w);
          r.expected = cond + " at the end";
          r.passed = compare(e.op, v, e.threshold);
          r.actual = fmt(v);
        } else if (e.temporal == Temporal::Always) {
          r.expected = cond + " at all times";
          r.passed = state_[i] != -1;
          r.actual = r.passed ? "worst " + fmt(witness_[i]) : "violated at t=" + fmt(when_[i]) + " s";
          if (!r.passed) {
            const double v = witness_[i];
            r.actual += " (" + fmt(v) + ")";
          }
        } else {
          r.expected = cond + " at some time";
          r.passed = state_[i] == 1;
          r.actual = r.passed ? fmt(witness_[i]) + " at t=" + fmt(when_[i]) + " s" : "never";
        }
        break;
      }
    }
    out.push_back(r);
  }
  return out;
}

}  // namespace adit
