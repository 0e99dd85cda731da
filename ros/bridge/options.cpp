#include "options.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace adit::ros_bridge {

namespace {

double number(const char* name, const char* s, double lo, double hi) {
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (end == s || *end != '\0' || !std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream m;
    m << name << "='" << s << "': expected a number " << lo << ".." << hi;
    throw BadOption(m.str());
  }
  return v;
}

}  // namespace

BridgeOptions readOptions(const std::function<const char*(const char*)>& env) {
  BridgeOptions o;
  const auto get = [&env](const char* name) -> const char* {
    const char* s = env(name);
    return s != nullptr && *s != '\0' ? s : nullptr;
  };
  if (const char* s = get("ADIT_ROS_TIME")) {
    const std::string t = s;
    if (t == "realtime")
      o.time = TimeMode::RealTime;
    else if (t == "fast")
      o.time = TimeMode::Fast;
    else if (t == "lockstep")
      o.time = TimeMode::Lockstep;
    else
      throw BadOption("ADIT_ROS_TIME='" + t + "': expected realtime, fast or lockstep");
  }
  if (const char* s = get("ADIT_ROS_RTF")) {
    if (o.time == TimeMode::Fast) throw BadOption("ADIT_ROS_RTF is not for ADIT_ROS_TIME=fast (it has no factor)");
    o.rtf = number("ADIT_ROS_RTF", s, 0.001, 1000);
  }
  if (const char* s = get("ADIT_ROS_SETPOINT_HZ")) o.setpoint_hz = number("ADIT_ROS_SETPOINT_HZ", s, 1, 1000);
  if (const char* s = get("ADIT_ROS_LOCKSTEP_WAIT_S"))
    o.lockstep_wait_s = number("ADIT_ROS_LOCKSTEP_WAIT_S", s, 0.001, 3600);
  if (const char* s = get("ADIT_ROS_POINTS")) {
    const std::string p = s;
    if (p != "0" && p != "1") throw BadOption("ADIT_ROS_POINTS='" + p + "': expected 0 or 1");
    o.points = p == "1";
  }
  if (const char* s = get("ADIT_ROS_LAUNCH")) o.launch = s;
  return o;
}

std::string describe(const BridgeOptions& o) {
  std::ostringstream s;
  switch (o.time) {
    case TimeMode::RealTime: s << "real time x" << o.rtf; break;
    case TimeMode::Fast: s << "as fast as possible"; break;
    case TimeMode::Lockstep: s << "lockstep " << o.setpoint_hz << " Hz, else real time x" << o.rtf; break;
  }
  return s.str();
}

}  // namespace adit::ros_bridge
