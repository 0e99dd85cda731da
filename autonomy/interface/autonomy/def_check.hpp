#pragma once
// What every Def's validate() throws and the checks it is made of. Each message starts with
// the key's path ("sensors.depth.max_range: ..."), so the scenario loader can put the
// scenario's file:line in front of it; C++ callers get the same words without a line.
#include <Eigen/Core>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace adit {

// Bad input from the user (scenario, vehicle, asset, flag): exit code 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The checks of one Def at one path. Every check also refuses NaN and infinities.
class DefCheck {
 public:
  explicit DefCheck(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const char* key, const std::string& what) const {
    throw InputError(path_ + "." + key + ": " + what);
  }
  void finite(const char* key, double v) const {
    if (!std::isfinite(v)) fail(key, "expected a finite number, got " + text(v));
  }
  void finite(const char* key, const Eigen::Vector3d& v) const {
    if (!v.allFinite()) fail(key, "must be finite");
  }
  void positive(const char* key, double v) const {
    if (!(v > 0.0) || !std::isfinite(v)) fail(key, "expected a positive number, got " + text(v));
  }
  void atLeastZero(const char* key, double v, const std::string& what = "must be >= 0") const {
    if (!(v >= 0.0) || !std::isfinite(v)) fail(key, what);
  }
  // lo <= v <= hi, with `what` saying so in the user's words ("expected 0..5 s").
  void within(const char* key, double v, double lo, double hi, const std::string& what) const {
    if (!(v >= lo && v <= hi)) fail(key, what);
  }
  void fraction(const char* key, double v) const { within(key, v, 0.0, 1.0, "expected a fraction in [0, 1]"); }
  void extents(const char* key, const Eigen::Vector3d& v) const {
    if (!v.allFinite() || !(v.minCoeff() > 0)) fail(key, "every extent must be positive");
  }
  const std::string& path() const { return path_; }

 private:
  static std::string text(double v) {
    if (std::isnan(v)) return "NaN";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    std::ostringstream s;
    s << v;
    return s.str();
  }
  std::string path_;
};

// For a constructor's initialiser list: runs validate(d, path), then hands d on, so no member
// is built from a Def that would be refused.
template <class Def>
const Def& validated(const Def& d, const char* path, void (*validate)(const Def&, const std::string&)) {
  validate(d, path);
  return d;
}

}  // namespace adit
