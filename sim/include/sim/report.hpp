#pragma once
// The owner of the run's report format (DESIGN.md section 3): report.json as a typed
// RunReport with to_json/from_json, the metric paths a matrix table may name, and the run's
// files (report.json, trajectory.csv, mocap.csv). Every reader of a report (sweep, matrix,
// merge, the tests) goes through readReport(), so a renamed key fails loudly there instead
// of reading as zero.
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sim/simulation.hpp"
#include "sim/verdict.hpp"

namespace adit {

// A parameter as report.json records it: a number when the text is one, else the text.
using ParameterValue = nlohmann::json;

// How the run's parameters were drawn: each value with its densities, and the log of the
// likelihood ratio of the whole draw, the sum of log_p - log_q (0 when drawn from the
// scenario's own distributions). An importance-sampling estimate weights the run by its exp.
struct RunSampling {
  double log_weight = 0.0;
  bool conditioned = false;          // a require() was evaluated: the ratio is not exact
  std::optional<Proposal> proposal;  // what the draws came from, if not their own
  std::vector<DrawRecord> draws;
};

struct RunReport {
  std::string scenario, file;
  std::uint64_t seed = 0;
  Verdict verdict = Verdict::Error;
  std::string end_reason;
  double sim_time_s = 0.0, wall_time_s = 0.0, real_time_factor = 0.0;
  std::uint64_t state_hash = 0;
  int draws = 1;             // samplings it took to satisfy the scenario's require()s
  double near_miss_m = 1.0;  // what a sweep counts as a near miss
  std::map<std::string, ParameterValue> parameters;
  std::vector<ExpectationResult> expectations;
  RunMetrics metrics;
  std::vector<ContactEvent> contacts;  // on disk inside metrics
  RunSampling sampling;
  // What the report carries for people to read and nothing reads back: sensors, estimator,
  // map, planner and video sections, kept as they are through a round trip.
  nlohmann::json diagnostics = nlohmann::json::object();
};

RunReport makeReport(const ScenarioDef& def, std::uint64_t seed, const RunResult& r);
void to_json(nlohmann::json& j, const RunReport& r);
// Throws ReportError naming the key that is missing or of the wrong type.
void from_json(const nlohmann::json& j, RunReport& r);

struct ReportError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// Reads and checks a report.json; throws ReportError naming the file and the key.
RunReport readReport(const std::string& path);

// The names of the failed expectations, joined by "; ".
std::string failedExpectations(const RunReport& r);

// The metrics a matrix { table = {...} } may name, by path ("max_drift_m.x").
const std::vector<std::string>& tableMetrics();
// A table metric of a report as text ("-" when the run has none): integers as integers,
// others with three decimals.
std::string tableMetricText(const RunReport& r, const std::string& path);
// Throws InputError at the matrix's line for a table metric the report does not have.
void checkTableMetrics(const ScenarioDef& def);

std::string reportJson(const ScenarioDef& def, std::uint64_t seed, const RunResult& r);
// Writes trajectory.csv, mocap.csv (when logged) and, last, report.json into dir, each whole
// or not at all (IoError, exit 4, when the OS refuses).
void writeRunFiles(const std::string& dir, const ScenarioDef& def, std::uint64_t seed, const RunResult& r);
// The files a run writes into its folder; clearRunFiles removes those of an earlier run, so a
// folder never shows another run's report.
const std::vector<std::string>& runFileNames();
void clearRunFiles(const std::string& dir);

}  // namespace adit
