#include "sim/report.hpp"

#include <cstring>

#include <sstream>

#include "sim/durable.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>

#include "engine/errors.hpp"
#include "engine/state_hash.hpp"
#include "scripting/table_reader.hpp"

namespace adit {

const char* verdictName(Verdict v) {
  switch (v) {
    case Verdict::Pass: return "pass";
    case Verdict::Fail: return "fail";
    case Verdict::Error: return "error";
  }
  return "error";
}

std::optional<Verdict> verdictFromName(std::string_view name) {
  for (Verdict v : {Verdict::Pass, Verdict::Fail, Verdict::Error})
    if (name == verdictName(v)) return v;
  return std::nullopt;
}

namespace {
using nlohmann::json;

json optional(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }
json xyz(const Eigen::Vector3d& v) { return {{"x", v.x()}, {"y", v.y()}, {"z", v.z()}}; }

// Reading: every key a reader needs is checked, and a missing or mistyped one is named.
const json& at(const json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw ReportError(where + ": no key '" + key + "'");
  return j.at(key);
}
template <class T>
T get(const json& j, const char* key, const std::string& where) {
  const json& v = at(j, key, where);
  try {
    return v.get<T>();
  } catch (const json::exception&) {
    throw ReportError(where + "." + key + ": unexpected " + std::string(v.type_name()));
  }
}
std::optional<double> getOptional(const json& j, const char* key, const std::string& where) {
  const json& v = at(j, key, where);
  if (v.is_null()) return std::nullopt;
  if (!v.is_number()) throw ReportError(where + "." + key + ": expected a number or null");
  return v.get<double>();
}
std::optional<Eigen::Vector3d> getXyz(const json& j, const char* key, const std::string& where) {
  const json& v = at(j, key, where);
  if (v.is_null()) return std::nullopt;
  const std::string w = where + "." + key;
  return Eigen::Vector3d(get<double>(v, "x", w), get<double>(v, "y", w), get<double>(v, "z", w));
}

ContactKind contactKindFrom(const std::string& name, const std::string& where) {
  for (ContactKind k : {ContactKind::Wall, ContactKind::Floor, ContactKind::Ceiling, ContactKind::Prop,
                        ContactKind::Person, ContactKind::Forklift})
    if (name == contactKindName(k)) return k;
  throw ReportError(where + ": no contact kind '" + name + "'");
}

json diagnosticsOf(const ScenarioDef& def, const RunResult& r) {
  json j = json::object();
  const SensorStats& st = r.sensors;
  j["sensors"] = {{"depth_frames", st.depth_frames},
                  {"depth_frames_rendered", st.depth_frames_rendered},
                  {"depth_frames_whole", st.depth_frames_whole},
                  {"depth_valid_fraction", st.depth_valid_fraction},
                  {"detection_samples", st.detection_samples},
                  {"detections", st.detections},
                  {"vio_samples", st.vio_samples},
                  {"vio_samples_lost", st.vio_lost},
                  {"imu_samples", st.imu_samples},
                  {"vio_error_at_end_m", st.vio_error_m},
                  {"distance_flown_m", st.distance_flown_m},
                  {"render_wall_s", st.render_s}};
  if (def.controller_state == ControllerState::Estimator)
    j["estimator"] = {{"max_position_error_m", st.estimate_error_max_m}, {"vio_rejected", st.vio_rejected}};
  j["map"] = {{"frames_inserted", r.map_frames}, {"wall_s", r.map_s}};
  if (r.planner.ran) {
    const PlannerReport& pr = r.planner;
    const autonomy::PlannerStats& p = pr.stats;
    j["planner"] = {
        {"final_state", pr.final_state},
        {"stop_reason", p.stop_reason},
        {"mission_time_s", pr.mission_time_s},
        {"path_length_m", pr.path_length_m},
        {"ticks", p.ticks},
        {"tick_median_ms", 1e3 * pr.tickMedian_s()},
        {"tick_max_ms", 1e3 * pr.tickMax_s()},
        {"rrt_calls", p.rrt_calls},
        {"rrt_failures", p.rrt_failures},
        {"rrt_median_ms", 1e3 * pr.rrtMedian_s()},
        {"rrt_max_ms", 1e3 * pr.rrtMax_s()},
        {"rrt_raw_length_m", p.rrt_raw_length_m},
        {"rrt_cleaned_length_m", p.rrt_cleaned_length_m},
        {"replans", p.replans},
        {"replans_after_hold", p.replans_after_hold},
        {"person_holds", p.person_holds},
        {"person_retreats", p.person_retreats},
        {"zigzag_waypoints", p.zigzag_waypoints},
        {"zigzag_skipped", p.zigzag_skipped},
        {"zigzag_walkway_clip_m", p.zigzag_walkway_clip_m},
        {"zigzag_looks", p.zigzag_looks},
        {"look_behinds", p.look_behinds},
        {"zigzag_rows", p.zigzag_rows},
        {"relocalisation_m", p.relocalised ? xyz(p.relocalisation_m) : json(nullptr)},
        {"relocalisation_fit",
         {{"fixes", p.relocalisation_fixes},
          {"points", p.relocalisation_points},
          {"rms_before_m", p.relocalisation_rms_before_m},
          {"rms_after_m", p.relocalisation_rms_after_m},
          {"portal_along_m", std::isnan(p.relocalisation_portal_m) ? json(nullptr) : json(p.relocalisation_portal_m)}}},
        {"face",
         {{"distance_m", p.face_distance_m},
          {"width_m", p.face_width_m},
          {"bottom_m", p.face_bottom_m},
          {"top_m", p.face_top_m}}},
        {"people_tracks", pr.people_tracks},
        {"person_points_masked", pr.person_points_masked},
        {"wall_s", r.planner_s}};
  }
  if (r.video_frames > 0) j["video"] = {{"frames", r.video_frames}, {"wall_s", r.video_s}};
  if (r.companion.present) {
    const CompanionReport& c = r.companion;
    json values = json::object();
    for (const auto& [name, v] : c.values) values[name] = v;
    j["companion"] = {{"external", c.external}, {"name", c.name},           {"command", c.command},
                      {"rate_hz", c.rate_hz},   {"exchanges", c.exchanges}, {"ground_truth", c.ground_truth},
                      {"exit", c.exit},         {"values", values}};
    if (c.external) j["companion"]["images"] = c.images;
  }
  return j;
}

// The table metrics: a path, whether it is an integer, and how to read it off a report.
struct TableMetric {
  const char* path;
  bool integer;
  std::function<std::optional<double>(const RunMetrics&)> value;
};
const std::vector<TableMetric>& tableMetricList() {
  auto drift = [](int axis) {
    return [axis](const RunMetrics& m) -> std::optional<double> {
      if (!m.max_drift_m) return std::nullopt;
      return (*m.max_drift_m)[axis];
    };
  };
  static const std::vector<TableMetric> k = {
      {"max_drift_m.x", false, drift(0)},
      {"max_drift_m.y", false, drift(1)},
      {"max_drift_m.z", false, drift(2)},
      {"intrinsic_drift_m", false, [](const RunMetrics& m) { return m.intrinsic_drift_m; }},
      {"min_separation_to_people_m", false, [](const RunMetrics& m) { return m.min_separation_to_people_m; }},
      {"distance_from_start_at_land_m", false, [](const RunMetrics& m) { return m.distance_from_start_at_land_m; }},
      {"battery_used_pct", false, [](const RunMetrics& m) { return std::optional<double>(m.battery_used_pct); }},
      {"collisions", true, [](const RunMetrics& m) { return std::optional<double>(m.collisions); }},
      {"max_speed_mps", false, [](const RunMetrics& m) { return std::optional<double>(m.max_speed_mps); }},
      {"face_coverage", false, [](const RunMetrics& m) { return m.face_coverage; }},
  };
  return k;
}

}  // namespace

RunReport makeReport(const ScenarioDef& def, std::uint64_t seed, const RunResult& r) {
  RunReport p;
  p.scenario = def.name;
  p.file = def.file;
  p.seed = seed;
  p.verdict = r.verdict;
  p.end_reason = r.end_reason;
  p.sim_time_s = r.sim_time_s;
  p.wall_time_s = r.wall_time_s;
  p.real_time_factor = r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0;
  p.state_hash = r.state_hash;
  p.draws = def.draws;
  p.near_miss_m = def.near_miss_m;
  for (const auto& [k, v] : def.parameters) {
    char* end = nullptr;
    const double d = std::strtod(v.c_str(), &end);
    p.parameters[k] = (!v.empty() && *end == '\0') ? json(d) : json(v);
  }
  p.expectations = r.expectations;
  p.sampling.conditioned = def.conditioned;
  if (def.proposal) p.sampling.proposal = *def.proposal;
  p.sampling.draws = def.draw_records;
  for (const DrawRecord& d : def.draw_records) p.sampling.log_weight += d.log_p - d.log_q;
  p.metrics = r.metrics;
  p.contacts = r.contacts;
  p.diagnostics = diagnosticsOf(def, r);
  return p;
}

void to_json(json& j, const RunReport& r) {
  j = json::object();
  j["scenario"] = r.scenario;
  j["file"] = r.file;
  j["seed"] = r.seed;
  j["verdict"] = verdictName(r.verdict);
  j["end_reason"] = r.end_reason;
  j["sim_time_s"] = r.sim_time_s;
  j["wall_time_s"] = r.wall_time_s;
  j["real_time_factor"] = r.real_time_factor;
  j["state_hash"] = hashHex(r.state_hash);
  j["draws"] = r.draws;
  j["near_miss_m"] = r.near_miss_m;
  j["parameters"] = json::object();
  for (const auto& [k, v] : r.parameters) j["parameters"][k] = v;
  j["expectations"] = json::array();
  for (const auto& e : r.expectations)
    j["expectations"].push_back({{"name", e.name},
                                 {"status", e.passed ? "pass" : "fail"},
                                 {"expected", e.expected},
                                 {"actual", e.actual},
                                 {"robustness", optional(e.robustness)}});
  const RunMetrics& m = r.metrics;
  json metrics;
  metrics["collisions"] = m.collisions;
  metrics["min_separation_to_people_m"] = optional(m.min_separation_to_people_m);
  if (m.min_clearance_m) metrics["min_clearance_m"] = *m.min_clearance_m;
  metrics["mission_states"] = m.mission_states;
  metrics["battery_used_pct"] = m.battery_used_pct;
  metrics["distance_from_start_at_land_m"] = optional(m.distance_from_start_at_land_m);
  metrics["max_drift_m"] = m.max_drift_m ? xyz(*m.max_drift_m) : json(nullptr);
  if (m.intrinsic_drift_m) metrics["intrinsic_drift_m"] = *m.intrinsic_drift_m;
  metrics["max_speed_mps"] = m.max_speed_mps;
  if (m.face_coverage) metrics["face_coverage"] = *m.face_coverage;
  if (!m.mapped_fraction.empty()) metrics["mapped_fraction"] = m.mapped_fraction;
  metrics["contacts"] = json::array();
  for (const ContactEvent& c : r.contacts)
    metrics["contacts"].push_back({{"other", c.other},
                                   {"kind", contactKindName(c.kind)},
                                   {"t_start_s", c.t_start_s},
                                   {"t_end_s", c.t_end_s < 0 ? json(nullptr) : json(c.t_end_s)},
                                   {"peak_impulse_Ns", c.peak_impulse_Ns},
                                   {"crash", c.crash},
                                   {"collision", c.isCollision()}});
  j["metrics"] = metrics;
  json sampling = {{"log_weight", r.sampling.log_weight},
                   {"conditioned", r.sampling.conditioned},
                   {"proposal", r.sampling.proposal ? proposalToJson(*r.sampling.proposal) : json(nullptr)},
                   {"draws", json::array()}};
  for (const DrawRecord& d : r.sampling.draws) sampling["draws"].push_back(drawRecordToJson(d));
  j["sampling"] = sampling;
  for (auto it = r.diagnostics.begin(); it != r.diagnostics.end(); ++it) j[it.key()] = it.value();
}

// report.json's sampling section; ReportError naming the key.
RunSampling samplingFrom(const json& sj, const std::string& ws) {
  RunSampling out;
  out.log_weight = get<double>(sj, "log_weight", ws);
  out.conditioned = get<bool>(sj, "conditioned", ws);
  try {
    if (!at(sj, "proposal", ws).is_null()) out.proposal = proposalFromJson(sj.at("proposal"), ws + ".proposal");
    for (const json& d : at(sj, "draws", ws))
      out.draws.push_back(drawRecordFromJson(d, ws + ".draws[" + std::to_string(out.draws.size()) + "]"));
  } catch (const InputError& e) {
    throw ReportError(e.what());
  }
  return out;
}

void from_json(const json& j, RunReport& r) {
  const std::string w = "report";
  r.scenario = get<std::string>(j, "scenario", w);
  r.file = get<std::string>(j, "file", w);
  r.seed = get<std::uint64_t>(j, "seed", w);
  const std::string verdict = get<std::string>(j, "verdict", w);
  const auto v = verdictFromName(verdict);
  if (!v) throw ReportError(w + ".verdict: no verdict '" + verdict + "'");
  r.verdict = *v;
  r.end_reason = get<std::string>(j, "end_reason", w);
  r.sim_time_s = get<double>(j, "sim_time_s", w);
  r.wall_time_s = get<double>(j, "wall_time_s", w);
  r.real_time_factor = get<double>(j, "real_time_factor", w);
  const std::string hash = get<std::string>(j, "state_hash", w);
  try {
    std::size_t used = 0;
    r.state_hash = std::stoull(hash, &used, 16);
    if (used != hash.size()) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    throw ReportError(w + ".state_hash: '" + hash + "' is not a hexadecimal hash");
  }
  r.draws = get<int>(j, "draws", w);
  r.near_miss_m = get<double>(j, "near_miss_m", w);
  r.parameters.clear();
  for (auto it = at(j, "parameters", w).begin(); it != at(j, "parameters", w).end(); ++it)
    r.parameters[it.key()] = it.value();
  r.expectations.clear();
  for (const json& e : at(j, "expectations", w)) {
    const std::string we = w + ".expectations[" + std::to_string(r.expectations.size()) + "]";
    r.expectations.push_back({get<std::string>(e, "name", we), get<std::string>(e, "status", we) == "pass",
                              get<std::string>(e, "expected", we), get<std::string>(e, "actual", we),
                              getOptional(e, "robustness", we)});
  }
  const json& mj = at(j, "metrics", w);
  const std::string wm = w + ".metrics";
  RunMetrics& m = r.metrics;
  m = RunMetrics{};
  m.collisions = get<int>(mj, "collisions", wm);
  m.min_separation_to_people_m = getOptional(mj, "min_separation_to_people_m", wm);
  if (mj.contains("min_clearance_m")) m.min_clearance_m = get<double>(mj, "min_clearance_m", wm);
  m.mission_states = get<std::vector<std::string>>(mj, "mission_states", wm);
  m.battery_used_pct = get<double>(mj, "battery_used_pct", wm);
  m.distance_from_start_at_land_m = getOptional(mj, "distance_from_start_at_land_m", wm);
  m.max_drift_m = getXyz(mj, "max_drift_m", wm);
  if (mj.contains("intrinsic_drift_m")) m.intrinsic_drift_m = get<double>(mj, "intrinsic_drift_m", wm);
  m.max_speed_mps = get<double>(mj, "max_speed_mps", wm);
  if (mj.contains("face_coverage")) m.face_coverage = get<double>(mj, "face_coverage", wm);
  if (mj.contains("mapped_fraction")) m.mapped_fraction = get<std::map<std::string, double>>(mj, "mapped_fraction", wm);
  r.contacts.clear();
  for (const json& c : at(mj, "contacts", wm)) {
    const std::string wc = wm + ".contacts[" + std::to_string(r.contacts.size()) + "]";
    ContactEvent e;
    e.other = get<std::string>(c, "other", wc);
    e.kind = contactKindFrom(get<std::string>(c, "kind", wc), wc);
    e.t_start_s = get<double>(c, "t_start_s", wc);
    e.t_end_s = getOptional(c, "t_end_s", wc).value_or(-1.0);
    e.peak_impulse_Ns = get<double>(c, "peak_impulse_Ns", wc);
    e.crash = get<bool>(c, "crash", wc);
    r.contacts.push_back(e);
  }
  r.sampling = samplingFrom(at(j, "sampling", w), w + ".sampling");
  r.diagnostics = json::object();
  for (const char* k : {"sensors", "estimator", "map", "planner", "video", "companion"})
    if (j.contains(k)) r.diagnostics[k] = j.at(k);
}

RunReport readReport(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ReportError(path + ": cannot read");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    throw ReportError(path + ": not JSON (" + e.what() + ")");
  }
  try {
    return j.get<RunReport>();
  } catch (const ReportError& e) {
    throw ReportError(path + ": " + e.what());
  }
}

std::string failedExpectations(const RunReport& r) {
  std::string failed;
  for (const ExpectationResult& e : r.expectations)
    if (!e.passed) failed += (failed.empty() ? "" : "; ") + e.name;
  return failed;
}

const std::vector<std::string>& tableMetrics() {
  static const std::vector<std::string> k = [] {
    std::vector<std::string> names;
    for (const TableMetric& t : tableMetricList()) names.push_back(t.path);
    return names;
  }();
  return k;
}

// A client's named value: companion.values.NAME.
constexpr const char* kClientValue = "companion.values.";

std::string tableMetricText(const RunReport& r, const std::string& path) {
  if (path.rfind(kClientValue, 0) == 0) {
    const std::string name = path.substr(std::strlen(kClientValue));
    const auto c = r.diagnostics.find("companion");
    if (c == r.diagnostics.end() || !c->contains("values") || !c->at("values").contains(name)) return "-";
    const json& v = c->at("values").at(name);
    if (!v.is_number()) return "-";
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v.get<double>());
    return b;
  }
  for (const TableMetric& t : tableMetricList()) {
    if (path != t.path) continue;
    const std::optional<double> v = t.value(r.metrics);
    if (!v) return "-";
    char b[32];
    if (t.integer)
      std::snprintf(b, sizeof b, "%lld", static_cast<long long>(*v));
    else
      std::snprintf(b, sizeof b, "%.3f", *v);
    return b;
  }
  return "-";
}

void checkTableMetrics(const ScenarioDef& def) {
  const std::vector<std::string>& known = tableMetrics();
  for (std::size_t i = 0; i < def.matrix_table.size(); ++i) {
    const std::string& m = def.matrix_table[i];
    if (std::find(known.begin(), known.end(), m) != known.end()) continue;
    if (m.rfind(kClientValue, 0) == 0 && m.size() > std::strlen(kClientValue)) continue;  // the client's to name
    throw InputError(withLocation(def, "matrix.table[" + std::to_string(i + 1) + "]: no metric '" + m + "'" +
                                           didYouMean(m, known) + "; there are " + joinNames(known)));
  }
}

std::string reportJson(const ScenarioDef& def, std::uint64_t seed, const RunResult& r) {
  return json(makeReport(def, seed, r)).dump(2) + "\n";
}

namespace {

std::string trajectoryCsv(const RunResult& r) {
  std::ostringstream f;
  f << "t_s,x_true,y_true,z_true,qw_true,qx_true,qy_true,qz_true,"
       "x_est,y_est,z_est,qw_est,qx_est,qy_est,qz_est,x_sp,y_sp,z_sp,yaw_sp,state\n";
  f.precision(9);
  for (const TrajectoryRow& t : r.trajectory) {
    f << t.t_s << ',' << t.p_WB_true.x() << ',' << t.p_WB_true.y() << ',' << t.p_WB_true.z() << ',' << t.q_WB_true.w()
      << ',' << t.q_WB_true.x() << ',' << t.q_WB_true.y() << ',' << t.q_WB_true.z() << ',' << t.p_WB_est.x() << ','
      << t.p_WB_est.y() << ',' << t.p_WB_est.z() << ',' << t.q_WB_est.w() << ',' << t.q_WB_est.x() << ','
      << t.q_WB_est.y() << ',' << t.q_WB_est.z() << ',' << t.p_WB_sp.x() << ',' << t.p_WB_sp.y() << ',' << t.p_WB_sp.z()
      << ',' << t.yaw_sp_rad << ',' << t.state << '\n';
  }
  return f.str();
}

std::string mocapCsv(const RunResult& r) {
  std::ostringstream m;
  m << "t_s,x,y,z,qw,qx,qy,qz\n";
  m.precision(9);
  for (const MocapRow& s : r.mocap)
    m << s.t_s << ',' << s.p_W.x() << ',' << s.p_W.y() << ',' << s.p_W.z() << ',' << s.q_WB.w() << ',' << s.q_WB.x()
      << ',' << s.q_WB.y() << ',' << s.q_WB.z() << '\n';
  return m.str();
}

}  // namespace

const std::vector<std::string>& runFileNames() {
  static const std::vector<std::string> names = {"report.json", "trajectory.csv", "mocap.csv", "map.bt",
                                                 "trajectory.png"};
  return names;
}

void clearRunFiles(const std::string& dir) {
  for (const std::string& f : runFileNames()) removeIfThere(dir + "/" + f);  // report.json first
}

void writeRunFiles(const std::string& dir, const ScenarioDef& def, std::uint64_t seed, const RunResult& r) {
  makeFolder(dir, "--out");
  writeFileAtomic(dir + "/trajectory.csv", trajectoryCsv(r));
  if (def.mocap.rate_hz > 0) writeFileAtomic(dir + "/mocap.csv", mocapCsv(r));
  writeFileAtomic(dir + "/report.json", reportJson(def, seed, r));  // last: a report means a whole run
}

}  // namespace adit
