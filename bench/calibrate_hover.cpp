// Calibrates the twin against the study's hover wind test (DESIGN.md section 1; the
// procedure is docs/validation.md). Runs scenarios/experiments/wind_hover.lua at the four
// wind levels for fixed seeds, averages each level's max drift in x and y from the hover
// point over the seeds, and compares the table with the published one.
//
//   calibrate_hover --check                 the twin as the files define it: exit 0 when every
//                                           cell is within 30 %, x rises with the wind level
//                                           and y stays flat (max / min <= 1.5)
//   calibrate_hover --sensitivity           how each candidate parameter moves the table
//                                           (each halved and doubled, one at a time)
//   calibrate_hover --predict-straight      the straight-flight test (wind_straight.lua) with
//                                           the same seeds: the twin's prediction
//   calibrate_hover --fit a,b,...           Nelder-Mead over the named parameters (log scale,
//                                           within bounds) from the files' values; prints
//                                           the fitted values to write into the files
//   options: --seeds N (default 4: seeds 1..N), --jobs N, --iterations N (fit, default 60),
//            --scenario FILE, --set name=value (start a fit or check from another value)
#include <algorithm>
#include <optional>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "sim/simulation.hpp"
#include "engine/errors.hpp"
#include "scripting/scenario_def.hpp"

namespace {
using adit::ScenarioDef;

constexpr int kLevels = 4;
const char* const kLevelNames[kLevels] = {"0", "2.30", "2.71", "3.24"};
// Published max drift from the hover point (m), per wind level at the drone.
constexpr double kPublishedX[kLevels] = {0.189, 0.381, 0.471, 0.535};
constexpr double kPublishedY[kLevels] = {0.288, 0.294, 0.283, 0.213};
constexpr double kTolerance = 0.30;  // relative, per cell
constexpr double kFlatRatio = 1.5;   // y: max / min over the levels (published: 1.38)

struct Param {
  const char* name;
  const char* where;  // the file that holds it
  double lo, hi;
  std::function<double(const ScenarioDef&)> get;
  std::function<void(ScenarioDef&, double)> set;
};

std::vector<Param> candidates() {
  using V = adit::VehicleDef;
  auto veh = [](double V::*m) {
    return std::pair<std::function<double(const ScenarioDef&)>, std::function<void(ScenarioDef&, double)>>{
        [m](const ScenarioDef& d) { return d.world.drone.vehicle.*m; },
        [m](ScenarioDef& d, double v) { d.world.drone.vehicle.*m = v; }};
  };
  auto fan = [](double adit::FanDef::*m) {
    return std::pair<std::function<double(const ScenarioDef&)>, std::function<void(ScenarioDef&, double)>>{
        [m](const ScenarioDef& d) { return d.world.fans.empty() ? 0.0 : d.world.fans[0].*m; },
        [m](ScenarioDef& d, double v) {
          for (auto& f : d.world.fans) f.*m = v;
        }};
  };
  std::vector<Param> p;
  auto add = [&](const char* name, const char* where, double lo, double hi, auto gs) {
    p.push_back({name, where, lo, hi, gs.first, gs.second});
  };
  add("vio.wander_m", "vehicle", 0.005, 0.5, veh(&V::vio_wander_m));
  add("vio.wander_time_s", "vehicle", 0.5, 60.0, veh(&V::vio_wander_time_s));
  add("vio.latency_s", "vehicle", 0.001, 0.2, veh(&V::vio_latency_s));
  add("rotor_drag_coefficient", "vehicle", 1e-7, 1e-4, veh(&V::rotor_drag_coefficient));
  add("drag_area_xy_m2", "vehicle", 0.005, 0.3,
      std::pair<std::function<double(const ScenarioDef&)>, std::function<void(ScenarioDef&, double)>>{
          [](const ScenarioDef& d) { return d.world.drone.vehicle.drag_area_m2.x(); },
          [](ScenarioDef& d, double v) {
            d.world.drone.vehicle.drag_area_m2.x() = d.world.drone.vehicle.drag_area_m2.y() = v;
          }});
  add("fan.turbulence", "fan", 0.01, 0.6, fan(&adit::FanDef::turbulence_intensity));
  add("fan.turbulence_time", "fan", 0.05, 10.0, fan(&adit::FanDef::turbulence_time_s));
  add("fan.turbulence_lateral", "fan", 0.05, 1.5, fan(&adit::FanDef::turbulence_lateral));
  add("fan.spread", "fan", 0.03, 0.3, fan(&adit::FanDef::spread_rate));
  return p;
}

struct Table {
  double x[kLevels] = {}, y[kLevels] = {};
  bool ok = true;  // every run flew to its end
};

struct Setup {
  std::string file;
  int seeds = 4;
  int jobs = 1;
};

// The two numbers a run contributes to its level's row.
using Extract = std::function<bool(const adit::RunResult&, double&, double&)>;

bool hoverDrift(const adit::RunResult& r, double& x, double& y) {
  if (r.verdict == adit::Verdict::Error || !r.metrics.max_drift_m) return false;
  x = r.metrics.max_drift_m->x();
  y = r.metrics.max_drift_m->y();
  return true;
}

// Every (level, seed) run of `file` with the parameters overridden; each level's numbers
// averaged over the seeds.
Table evaluate(const Setup& s, const std::vector<const Param*>& params, const std::vector<double>& values,
               const std::string& file, const char* const* levels, const Extract& extract) {
  const int n = kLevels * s.seeds;
  std::vector<double> dx(n, 0.0), dy(n, 0.0);
  std::vector<char> good(n, 0);
  std::atomic<int> next{0};
  std::mutex error_mutex;
  std::string error;  // the first failure of any worker, rethrown once all have stopped
  auto worker = [&] {
    for (int i = next++; i < n; i = next++) {
      try {
        const int level = i / s.seeds, seed = 1 + i % s.seeds;
        ScenarioDef def = adit::loadScenario(file, {{"wind", levels[level]}}, static_cast<std::uint64_t>(seed));
        for (std::size_t k = 0; k < params.size(); ++k) params[k]->set(def, values[k]);
        adit::RunOptions opt;
        opt.seed = static_cast<std::uint64_t>(seed);
        good[i] = extract(adit::runScenario(def, opt), dx[i], dy[i]) ? 1 : 0;
      } catch (const std::exception& e) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (error.empty()) error = e.what();
        next = n;  // stop handing out runs
      }
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < std::max(1, s.jobs); ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (!error.empty()) throw adit::InputError(error);
  Table t;
  for (int level = 0; level < kLevels; ++level) {  // the mean of the runs that held
    int k = 0;
    for (int j = level * s.seeds; j < (level + 1) * s.seeds; ++j)
      if (good[j]) t.x[level] += dx[j], t.y[level] += dy[j], ++k;
    t.x[level] = k > 0 ? t.x[level] / k : std::nan("");
    t.y[level] = k > 0 ? t.y[level] / k : std::nan("");
    t.ok = t.ok && k == s.seeds;
  }
  return t;
}

Table evaluate(const Setup& s, const std::vector<const Param*>& params, const std::vector<double>& values) {
  return evaluate(s, params, values, s.file, kLevelNames, hoverDrift);
}

// The straight-flight test (not fitted): intrinsic drift and max drift in y from the line.
const char* const kStraightLevels[kLevels] = {"0", "1.86", "2.36", "2.71"};

void predictStraight(const Setup& s, const std::vector<const Param*>& params, const std::vector<double>& values) {
  const std::string file = std::string(ADIT_SOURCE_DIR) + "/scenarios/experiments/wind_straight.lua";
  const Table t =
      evaluate(s, params, values, file, kStraightLevels, [](const adit::RunResult& r, double& a, double& b) {
        if (r.verdict == adit::Verdict::Error || !r.metrics.max_drift_m || !r.metrics.intrinsic_drift_m) return false;
        a = *r.metrics.intrinsic_drift_m;
        b = r.metrics.max_drift_m->y();
        return true;
      });
  std::printf(
      "%s (prediction)\nwind at the drone | intrinsic drift y | max drift y from the line   (mean of seeds 1..%d)\n",
      file.c_str(), s.seeds);
  for (int i = 0; i < kLevels; ++i)
    std::printf("%-17s | %.3f m           | %.3f m\n",
                i == 0 ? "none" : (std::string(kStraightLevels[i]) + " m/s").c_str(), t.x[i], t.y[i]);
  if (!t.ok) std::printf("(a run ended in error or did not land)\n");
}

// Sum of squared log ratios twin / published over the eight cells.
double misfit(const Table& t) {
  if (!t.ok) return 1e9;
  double e = 0.0;
  for (int i = 0; i < kLevels; ++i) {
    const double a = std::log(std::max(t.x[i], 1e-6) / kPublishedX[i]);
    const double b = std::log(std::max(t.y[i], 1e-6) / kPublishedY[i]);
    e += a * a + b * b;
  }
  return e;
}

// The acceptance criteria the test asserts; prints why a criterion fails.
bool accept(const Table& t, bool verbose) {
  bool ok = t.ok;
  if (!t.ok && verbose) std::printf("  a run ended in error or never held\n");
  for (int i = 0; i < kLevels; ++i) {
    const double ex = t.x[i] / kPublishedX[i] - 1.0, ey = t.y[i] / kPublishedY[i] - 1.0;
    if (std::abs(ex) > kTolerance) {
      ok = false;
      if (verbose)
        std::printf("  wind %s: max drift x %.3f m is %+.0f %% off the published %.3f m\n", kLevelNames[i], t.x[i],
                    100 * ex, kPublishedX[i]);
    }
    if (std::abs(ey) > kTolerance) {
      ok = false;
      if (verbose)
        std::printf("  wind %s: max drift y %.3f m is %+.0f %% off the published %.3f m\n", kLevelNames[i], t.y[i],
                    100 * ey, kPublishedY[i]);
    }
    if (i > 0 && !(t.x[i] > t.x[i - 1])) {
      ok = false;
      if (verbose) std::printf("  max drift x does not rise from wind %s to %s\n", kLevelNames[i - 1], kLevelNames[i]);
    }
  }
  const double ymax = *std::max_element(t.y, t.y + kLevels), ymin = *std::min_element(t.y, t.y + kLevels);
  if (!(ymax <= kFlatRatio * ymin)) {
    ok = false;
    if (verbose) std::printf("  max drift y is not flat: max / min = %.2f > %.1f\n", ymax / ymin, kFlatRatio);
  }
  return ok;
}

void printTable(const Table& t, int seeds) {
  std::printf("wind at the drone | twin x  | published x | twin y  | published y   (mean of seeds 1..%d)\n", seeds);
  for (int i = 0; i < kLevels; ++i)
    std::printf("%-17s | %.3f m | %.3f m     | %.3f m | %.3f m\n",
                i == 0 ? "none" : (std::string(kLevelNames[i]) + " m/s").c_str(), t.x[i], kPublishedX[i], t.y[i],
                kPublishedY[i]);
  std::printf("misfit (sum of squared log ratios) %.4f\n", misfit(t));
  if (!t.ok) std::printf("(some runs did not finish their hold: the means are of those that did)\n");
}

const Param* findParam(const std::vector<Param>& all, const std::string& name) {
  for (const Param& p : all)
    if (name == p.name) return &p;
  std::string list;
  for (const Param& p : all) list += std::string(list.empty() ? "" : ", ") + p.name;
  throw adit::InputError("unknown parameter '" + name + "'; there are " + list);
}

std::vector<double> currentValues(const Setup& s, const std::vector<const Param*>& params) {
  const ScenarioDef def = adit::loadScenario(s.file, {{"wind", "2.30"}}, 1);
  std::vector<double> v;
  for (const Param* p : params) v.push_back(p->get(def));
  return v;
}

// Nelder-Mead on log(value), clamped to the bounds; returns the best point.
std::vector<double> fit(const Setup& s, const std::vector<const Param*>& params, std::vector<double> start,
                        int iterations) {
  const std::size_t n = params.size();
  auto toValues = [&](const std::vector<double>& z) {
    std::vector<double> v(n);
    for (std::size_t k = 0; k < n; ++k) v[k] = std::clamp(std::exp(z[k]), params[k]->lo, params[k]->hi);
    return v;
  };
  auto cost = [&](const std::vector<double>& z) {
    const Table t = evaluate(s, params, toValues(z));
    return misfit(t) + (accept(t, false) ? 0.0 : 0.05);  // prefer points that pass the criteria
  };
  std::vector<std::vector<double>> simplex(n + 1, std::vector<double>(n));
  for (std::size_t k = 0; k < n; ++k) simplex[0][k] = std::log(std::clamp(start[k], params[k]->lo, params[k]->hi));
  for (std::size_t i = 1; i <= n; ++i) {
    simplex[i] = simplex[0];
    simplex[i][i - 1] += 0.5;  // a factor of 1.65 on one parameter
  }
  std::vector<double> f(n + 1);
  for (std::size_t i = 0; i <= n; ++i) f[i] = cost(simplex[i]);
  for (int it = 0; it < iterations; ++it) {
    std::vector<std::size_t> order(n + 1);
    for (std::size_t i = 0; i <= n; ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return f[a] < f[b]; });
    std::vector<std::vector<double>> s2;
    std::vector<double> f2;
    for (std::size_t i : order) s2.push_back(simplex[i]), f2.push_back(f[i]);
    simplex = s2, f = f2;
    std::printf("iteration %d: best misfit %.4f at", it + 1, f[0]);
    const std::vector<double> best = toValues(simplex[0]);
    for (std::size_t k = 0; k < n; ++k) std::printf(" %s=%.4g", params[k]->name, best[k]);
    std::printf("\n");
    std::fflush(stdout);
    std::vector<double> c(n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = 0; k < n; ++k) c[k] += simplex[i][k] / n;
    auto along = [&](double a) {
      std::vector<double> z(n);
      for (std::size_t k = 0; k < n; ++k) z[k] = c[k] + a * (simplex[n][k] - c[k]);
      return z;
    };
    const std::vector<double> r = along(-1.0);
    const double fr = cost(r);
    if (fr < f[0]) {
      const std::vector<double> e = along(-2.0);
      const double fe = cost(e);
      if (fe < fr)
        simplex[n] = e, f[n] = fe;
      else
        simplex[n] = r, f[n] = fr;
    } else if (fr < f[n - 1]) {
      simplex[n] = r, f[n] = fr;
    } else {
      const std::vector<double> k = along(fr < f[n] ? -0.5 : 0.5);
      const double fk = cost(k);
      if (fk < std::min(fr, f[n])) {
        simplex[n] = k, f[n] = fk;
      } else {  // shrink towards the best
        for (std::size_t i = 1; i <= n; ++i) {
          for (std::size_t j = 0; j < n; ++j) simplex[i][j] = simplex[0][j] + 0.5 * (simplex[i][j] - simplex[0][j]);
          f[i] = cost(simplex[i]);
        }
      }
    }
  }
  const auto best = std::min_element(f.begin(), f.end()) - f.begin();
  return toValues(simplex[static_cast<std::size_t>(best)]);
}

int usage() {
  std::fprintf(stderr,
               "usage: calibrate_hover (--check | --sensitivity | --predict-straight | --fit name,name,...)\n"
               "                       [--seeds N] [--jobs N]\n"
               "                       [--iterations N] [--scenario FILE.lua] [--set name=value]...\n");
  return 2;
}

// What the command line asked for.
struct Args {
  Setup setup;
  std::string mode, fit_names;
  int iterations = 60;
  std::vector<std::pair<std::string, double>> sets;
};

// Fills a from the command line; returns an exit code when it cannot (bad flags: 2).
std::optional<int> parseArgs(int argc, char** argv, Args& r) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(a + ": missing value");
      return argv[++i];
    };
    try {
      if (a == "--check" || a == "--sensitivity" || a == "--predict-straight")
        r.mode = a;
      else if (a == "--fit")
        r.mode = a, r.fit_names = value();
      else if (a == "--seeds")
        r.setup.seeds = std::max(1, std::stoi(value()));
      else if (a == "--jobs")
        r.setup.jobs = std::max(1, std::stoi(value()));
      else if (a == "--iterations")
        r.iterations = std::max(0, std::stoi(value()));
      else if (a == "--scenario")
        r.setup.file = value();
      else if (a == "--set") {
        const std::string kv = value();
        const auto eq = kv.find('=');
        if (eq == std::string::npos) throw std::runtime_error("--set " + kv + ": expected name=value");
        r.sets.emplace_back(kv.substr(0, eq), std::stod(kv.substr(eq + 1)));
      } else
        return usage();
    } catch (const std::invalid_argument&) {
      std::fprintf(stderr, "calibrate_hover: %s: expected a number\n", a.c_str());
      return 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "calibrate_hover: %s: %s\n", a.c_str(), e.what());
      return 2;
    }
  }
  if (r.mode.empty()) return usage();
  return std::nullopt;
}

// Each parameter halved and doubled, the change in the hover table printed.
void sensitivity(const Setup& s, const std::vector<Param>& all, const std::vector<const Param*>& fixed,
                 const std::vector<double>& fixed_values) {
  const Table base = evaluate(s, fixed, fixed_values);
  printTable(base, s.seeds);
  std::printf("\nparameter (x0.5 / x2)          | x none  | x 3.24  | y none  | y 3.24  (change in m)\n");
  for (const Param& p : all) {
    auto ps = fixed;
    auto vs = fixed_values;
    const bool already = std::find(ps.begin(), ps.end(), &p) != ps.end();
    if (!already) ps.push_back(&p), vs.push_back(currentValues(s, {&p})[0]);
    const std::size_t k = static_cast<std::size_t>(std::find(ps.begin(), ps.end(), &p) - ps.begin());
    const double v0 = vs[k];
    for (double f : {0.5, 2.0}) {
      vs[k] = std::clamp(v0 * f, p.lo, p.hi);
      if (v0 == 0.0) vs[k] = f == 0.5 ? p.lo : p.hi;
      const Table t = evaluate(s, ps, vs);
      std::printf("%-24s %-5s | %+.3f  | %+.3f  | %+.3f  | %+.3f  (%s = %.4g)%s\n", p.name, f < 1 ? "x0.5" : "x2",
                  t.x[0] - base.x[0], t.x[3] - base.x[3], t.y[0] - base.y[0], t.y[3] - base.y[3], p.name, vs[k],
                  t.ok ? "" : "  some runs failed");
      std::fflush(stdout);
    }
  }
}

// Fits the named parameters and the --set ones (their values are the start; every other
// parameter is held at the files' value) and prints where to write them.
void fitNamed(const Setup& s, const Args& a, const std::vector<Param>& all, std::vector<const Param*> params,
              std::vector<double> start) {
  std::size_t from = 0;
  while (from <= a.fit_names.size()) {
    const std::size_t comma = std::min(a.fit_names.find(',', from), a.fit_names.size());
    const Param* p = findParam(all, a.fit_names.substr(from, comma - from));
    if (std::find(params.begin(), params.end(), p) == params.end()) {
      params.push_back(p);
      start.push_back(currentValues(s, {p})[0]);
    }
    from = comma + 1;
  }
  const std::vector<double> best = fit(s, params, start, a.iterations);
  const Table t = evaluate(s, params, best);
  std::printf("\nfitted:\n");
  printTable(t, s.seeds);
  std::printf("%s\n", accept(t, true) ? "PASS" : "FAIL");
  std::printf("write into the files (vehicle: assets/vehicles/*.lua; fan: scenarios/experiments/lib/study.lua):\n");
  for (std::size_t k = 0; k < params.size(); ++k)
    std::printf("  %-24s %-8s %.4g\n", params[k]->name, params[k]->where, best[k]);
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  a.setup.file = std::string(ADIT_SOURCE_DIR) + "/scenarios/experiments/wind_hover.lua";
  a.setup.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (const std::optional<int> rc = parseArgs(argc, argv, a)) return *rc;
  const Setup& s = a.setup;
  try {
    const std::vector<Param> all = candidates();
    std::vector<const Param*> fixed;
    std::vector<double> fixed_values;
    for (const auto& [name, v] : a.sets) {
      fixed.push_back(findParam(all, name));
      fixed_values.push_back(v);
    }
    if (a.mode != "--predict-straight") std::printf("%s, %d seeds, %d jobs\n", s.file.c_str(), s.seeds, s.jobs);
    if (a.mode == "--check") {
      const Table t = evaluate(s, fixed, fixed_values);
      printTable(t, s.seeds);
      const bool ok = accept(t, true);
      std::printf("%s: within %.0f %% of the published hover table, x rising, y flat\n", ok ? "PASS" : "FAIL",
                  100 * kTolerance);
      return ok ? 0 : 1;
    }
    if (a.mode == "--predict-straight")
      predictStraight(s, fixed, fixed_values);
    else if (a.mode == "--sensitivity")
      sensitivity(s, all, fixed, fixed_values);
    else
      fitNamed(s, a, all, fixed, fixed_values);
    return 0;
  } catch (const adit::InputError& e) {
    std::fprintf(stderr, "calibrate_hover: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "calibrate_hover: internal error: %s\n", e.what());
    return 3;
  }
}
