#include "sim/report.hpp"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "engine/errors.hpp"
#include "engine/state_hash.hpp"

namespace adit {
namespace {

nlohmann::json optional(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

}  // namespace

std::string reportJson(const ScenarioDef& def, std::uint64_t seed, const RunResult& r) {
  using nlohmann::json;
  json j;
  j["scenario"] = def.name;
  j["file"] = def.file;
  j["seed"] = seed;
  j["verdict"] = r.verdict;
  j["end_reason"] = r.end_reason;
  j["sim_time_s"] = r.sim_time_s;
  j["wall_time_s"] = r.wall_time_s;
  j["real_time_factor"] = r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0;
  j["state_hash"] = hashHex(r.state_hash);
  j["draws"] = def.draws;
  j["near_miss_m"] = def.near_miss_m;  // what a sweep counts as a near miss  // samplings it took to satisfy the scenario's require()s
  j["parameters"] = json::object();
  for (const auto& [k, v] : def.parameters) {
    char* end = nullptr;
    const double d = std::strtod(v.c_str(), &end);
    j["parameters"][k] = (!v.empty() && *end == '\0') ? json(d) : json(v);
  }
  j["expectations"] = json::array();
  for (const auto& e : r.expectations)
    j["expectations"].push_back(
        {{"name", e.name}, {"status", e.passed ? "pass" : "fail"}, {"expected", e.expected}, {"actual", e.actual}});
  const RunMetrics& m = r.metrics;
  json metrics;
  metrics["collisions"] = m.collisions;
  metrics["min_separation_to_people_m"] = optional(m.min_separation_to_people_m);
  metrics["mission_states"] = m.mission_states;
  metrics["battery_used_pct"] = m.battery_used_pct;
  metrics["distance_from_start_at_land_m"] = optional(m.distance_from_start_at_land_m);
  metrics["max_drift_m"] = m.max_drift_m ? json{{"x", m.max_drift_m->x()}, {"y", m.max_drift_m->y()},
                                                {"z", m.max_drift_m->z()}}
                                         : json(nullptr);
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
  const SensorStats& st = r.sensors;
  j["sensors"] = {{"depth_frames", st.depth_frames},
                  {"depth_frames_rendered", st.depth_frames_rendered},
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
    j["planner"] = {{"final_state", pr.final_state}, {"stop_reason", p.stop_reason},
                    {"mission_time_s", pr.mission_time_s}, {"path_length_m", pr.path_length_m},
                    {"ticks", p.ticks}, {"tick_median_ms", 1e3 * pr.tickMedian_s()}, {"tick_max_ms", 1e3 * pr.tickMax_s()},
                    {"rrt_calls", p.rrt_calls}, {"rrt_failures", p.rrt_failures},
                    {"rrt_median_ms", 1e3 * pr.rrtMedian_s()}, {"rrt_max_ms", 1e3 * pr.rrtMax_s()},
                    {"rrt_raw_length_m", p.rrt_raw_length_m}, {"rrt_cleaned_length_m", p.rrt_cleaned_length_m},
                    {"replans", p.replans}, {"person_holds", p.person_holds}, {"person_retreats", p.person_retreats},
                    {"zigzag_waypoints", p.zigzag_waypoints}, {"zigzag_skipped", p.zigzag_skipped},
                    {"zigzag_rows", p.zigzag_rows},
                    {"relocalisation_m", p.relocalised ? json{{"x", p.relocalisation_m.x()}, {"y", p.relocalisation_m.y()}, {"z", p.relocalisation_m.z()}}
                                                       : json(nullptr)},
                    {"face", {{"distance_m", p.face_distance_m}, {"width_m", p.face_width_m},
                              {"bottom_m", p.face_bottom_m}, {"top_m", p.face_top_m}}},
                    {"people_tracks", pr.people_tracks}, {"person_points_masked", pr.person_points_masked},
                    {"wall_s", r.planner_s}};
  }
  if (r.video_frames > 0) j["video"] = {{"frames", r.video_frames}, {"wall_s", r.video_s}};
  return j.dump(2) + "\n";
}

void writeRunFiles(const std::string& dir, const ScenarioDef& def, std::uint64_t seed, const RunResult& r) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError("--out " + dir + ": cannot create the directory: " + ec.message());
  {
    std::ofstream f(dir + "/report.json");
    f << reportJson(def, seed, r);
    if (!f) throw InputError("cannot write " + dir + "/report.json");
  }
  std::ofstream f(dir + "/trajectory.csv");
  f << "t_s,x_true,y_true,z_true,qw_true,qx_true,qy_true,qz_true,"
       "x_est,y_est,z_est,qw_est,qx_est,qy_est,qz_est,x_sp,y_sp,z_sp,yaw_sp,state\n";
  f.precision(9);
  for (const TrajectoryRow& t : r.trajectory) {
    f << t.t_s << ',' << t.p_true.x() << ',' << t.p_true.y() << ',' << t.p_true.z() << ',' << t.q_true.w() << ','
      << t.q_true.x() << ',' << t.q_true.y() << ',' << t.q_true.z() << ',' << t.p_est.x() << ',' << t.p_est.y() << ','
      << t.p_est.z() << ',' << t.q_est.w() << ',' << t.q_est.x() << ',' << t.q_est.y() << ',' << t.q_est.z() << ','
      << t.p_sp.x() << ',' << t.p_sp.y() << ',' << t.p_sp.z() << ',' << t.yaw_sp << ',' << t.state << '\n';
  }
  if (!f) throw InputError("cannot write " + dir + "/trajectory.csv");
  if (def.mocap.rate_hz > 0) {
    std::ofstream m(dir + "/mocap.csv");
    m << "t_s,x,y,z,qw,qx,qy,qz\n";
    m.precision(9);
    for (const MocapRow& s : r.mocap)
      m << s.t_s << ',' << s.p_W.x() << ',' << s.p_W.y() << ',' << s.p_W.z() << ',' << s.q_WB.w() << ',' << s.q_WB.x()
        << ',' << s.q_WB.y() << ',' << s.q_WB.z() << '\n';
    if (!m) throw InputError("cannot write " + dir + "/mocap.csv");
  }
}

}  // namespace adit
