// Drawing a scenario's values from a proposal: the densities are exact (they integrate to
// one and the draws follow them), a scenario's own draws have a likelihood ratio of 1, and
// the importance weights recover the scenario's own probabilities.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>

#include "../support/temp_file.hpp"
#include "engine/errors.hpp"
#include "scripting/proposal.hpp"
#include "scripting/budget.hpp"
#include "scripting/scenario_def.hpp"

using namespace adit;

namespace {

const char* kScenario = R"(
scenario { name = "draws" }
drone { vehicle = vehicle "prototype_v1", start = {0, 0, 0} }
person { path = { {2, -1}, {2, 1} }, speed = param("speed", uniform(0.2, 1.2)) }
param("gain", normal(2.0, 0.5))
param("height", truncnormal(1.0, 0.4, 0.5, 1.2))
param("fan", choice { 0, 1.5, 3.0, weights = { 2, 1, 1 } })
param("count", integer(1, 4))
mission { takeoff(1.0), land() }
)";

const DrawRecord& record(const ScenarioDef& d, const std::string& path) {
  for (const DrawRecord& r : d.draw_records)
    if (r.path == path) return r;
  throw std::runtime_error("not drawn: " + path);
}

std::shared_ptr<const Proposal> proposal(const std::string& text) {
  return std::make_shared<const Proposal>(proposalFromJson(nlohmann::json::parse(text), "test"));
}

}  // namespace

TEST(Proposal, DensitiesIntegrateToOne) {
  for (auto [a, b] : {std::pair{1.0, 1.0}, {5.0, 1.0}, {0.7, 2.5}, {3.0, 8.0}}) {
    double sum = 0.0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) sum += std::exp(logBetaPdf((i + 0.5) / n, a, b)) / n;
    EXPECT_NEAR(sum, 1.0, a < 1 ? 3e-3 : 1e-6) << a << ", " << b;
  }
  // The truncated normal: its density over [lo, hi] divided by the mass there.
  const double lo = -0.4, hi = 2.5, mass = std::exp(logNormalMass(lo, hi));
  double sum = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) sum += std::exp(logNormalPdf(lo + (hi - lo) * (i + 0.5) / n)) * (hi - lo) / n;
  EXPECT_NEAR(sum, mass, 1e-9);
  EXPECT_NEAR(std::exp(logNormalMass(3.0, INFINITY)), 1.0 - normalCdf(3.0), 1e-15);
}

TEST(Proposal, BetaDrawsHaveTheBetaMoments) {
  Rng r(7);
  for (auto [a, b] : {std::pair{5.0, 1.0}, {0.6, 0.9}, {2.0, 3.0}}) {
    double s = 0.0, s2 = 0.0;
    const int n = 40000;
    for (int i = 0; i < n; ++i) {
      const double u = sampleBeta(r, a, b);
      ASSERT_GE(u, 0.0);
      ASSERT_LE(u, 1.0);
      s += u, s2 += u * u;
    }
    const double mean = a / (a + b), var = a * b / ((a + b) * (a + b) * (a + b + 1));
    EXPECT_NEAR(s / n, mean, 4 * std::sqrt(var / n)) << a << ", " << b;
    EXPECT_NEAR(s2 / n - (s / n) * (s / n), var, 0.05 * var) << a << ", " << b;
  }
}

TEST(Proposal, TheScenariosOwnDrawsHaveRatioOneAndTheirCoordinates) {
  const ScenarioDef d = loadScenario(adit::test::tempFile("draws.lua", kScenario), {}, 5);
  ASSERT_EQ(d.draw_records.size(), 5u);
  for (const DrawRecord& r : d.draw_records) EXPECT_EQ(r.log_p, r.log_q) << r.path;
  EXPECT_FALSE(d.conditioned);
  const double speed = std::stod(d.parameters[0].second);
  EXPECT_NEAR(record(d, "speed").coord, (speed - 0.2) / 1.0, 1e-9);
  EXPECT_DOUBLE_EQ(record(d, "count").log_p, -std::log(4.0));
  const double fan_index = record(d, "fan").coord;
  EXPECT_DOUBLE_EQ(record(d, "fan").log_p, std::log((fan_index == 0 ? 2.0 : 1.0) / 4.0));
}

TEST(Proposal, ImportanceWeightsRecoverTheScenariosProbabilities) {
  // P(speed > 1.1) = 0.1 and P(fan = 3.0) = 0.25 under the scenario; drawn from proposals
  // that favour them, the weighted frequencies must come back to those.
  const std::string file = adit::test::tempFile("draws.lua", kScenario);
  const auto q = proposal(R"({"draws": {"speed": {"dist": "uniform", "alpha": 4, "beta": 1},
                                        "fan": {"dist": "choice", "p": [0.3, 0.2, 0.5]},
                                        "gain": {"dist": "normal", "mean": 0.8, "sd": 1.0},
                                        "height": {"dist": "truncnormal", "mean": 0.2, "sd": 0.9},
                                        "count": {"dist": "integer", "p": [0.2, 0.2, 0.2, 0.4]}}})");
  // Each draw is independent of the others here, so its own ratio weights it.
  const int n = 2000;
  double fast = 0, fan3 = 0, gain_hi = 0, height_hi = 0, count4 = 0, fast_plain = 0, w_sum = 0;
  for (int seed = 1; seed <= n; ++seed) {
    const ScenarioDef d = loadScenario(file, {}, seed, LuaBudget{}, q);
    auto weighted = [&](const std::string& path, auto event) {
      const DrawRecord& r = record(d, path);
      return std::exp(r.log_p - r.log_q) * (event(r.coord) ? 1.0 : 0.0);
    };
    auto always = [](double) { return true; };
    w_sum += weighted("speed", always) * weighted("fan", always) * weighted("gain", always) *
             weighted("height", always) * weighted("count", always);
    fast += weighted("speed", [](double u) { return u > 0.9; });
    fast_plain += record(d, "speed").coord > 0.9;
    fan3 += weighted("fan", [](double i) { return i == 2; });
    gain_hi += weighted("gain", [](double z) { return z > 1.0; });       // P = 0.1587
    height_hi += weighted("height", [](double z) { return z > 0.25; });  // of the truncated normal
    count4 += weighted("count", [](double k) { return k == 3; });        // P = 0.25
  }
  const double trunc = (normalCdf(0.5) - normalCdf(0.25)) / (normalCdf(0.5) - normalCdf(-1.25));
  EXPECT_NEAR(w_sum / n, 1.0, 0.1);
  EXPECT_GT(fast_plain / n, 0.3);  // the proposal did steer: 1 - 0.9^4 = 0.34
  EXPECT_NEAR(fast / n, 0.1, 0.02);
  EXPECT_NEAR(fan3 / n, 0.25, 0.02);
  EXPECT_NEAR(gain_hi / n, 1 - normalCdf(1.0), 0.02);
  EXPECT_NEAR(height_hi / n, trunc, 0.02);
  EXPECT_NEAR(count4 / n, 0.25, 0.02);
}

TEST(Proposal, ABadProposalIsAClearInputError) {
  const std::string file = adit::test::tempFile("draws.lua", kScenario);
  auto refused = [&](const std::string& text, const std::string& says) {
    try {
      loadScenario(file, {}, 1, LuaBudget{}, proposal(text));
      ADD_FAILURE() << "accepted " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  refused(R"({"draws": {"fan": {"dist": "choice", "p": [0.5, 0, 0.5]}}})", "must keep exactly the choices");
  refused(R"({"draws": {"count": {"dist": "integer", "p": [0.5, 0, 0.5, 0]}}})", "must keep every value");
  refused(R"({"draws": {"speed": {"dist": "normal", "mean": 0, "sd": 1}}})", "the scenario draws uniform");
  EXPECT_THROW(proposalFromJson(nlohmann::json::parse(R"({"draws": {"x": {"dist": "uniform", "alpha": 0}}})"), "t"),
               InputError);
  EXPECT_THROW(proposalFromJson(nlohmann::json::parse(R"({"draws": {"x": {"dist": "gamma"}}})"), "t"), InputError);
  // Parameters whose densities would not be numbers.
  for (const char* bad : {R"({"draws": {"x": {"dist": "normal", "mean": 1e9, "sd": 1}}})",
                          R"({"draws": {"x": {"dist": "normal", "mean": 0, "sd": 1e-300}}})",
                          R"({"draws": {"x": {"dist": "uniform", "alpha": 1e308, "beta": 1}}})",
                          R"({"draws": {"x": {"dist": "choice", "p": [1e308, 1e308]}}})",
                          R"({"draws": {"x": {"dist": "choice", "p": [0, 0]}}})",
                          R"({"draws": {"x": {"dist": "normal", "mean": "0", "sd": 1}}})",
                          R"({"draws": {"x": {"dist": "normal", "mean": 0, "sd": 1, "defensive": 1}}})"})
    EXPECT_THROW(proposalFromJson(nlohmann::json::parse(bad), "t"), InputError) << bad;
  EXPECT_THROW(proposalFromJson(nlohmann::json::parse(R"([1, 2])"), "t"), InputError);
}

TEST(Proposal, RequireMarksTheDrawConditioned) {
  const ScenarioDef d = loadScenario(adit::test::tempFile("cond.lua", R"(
scenario { name = "cond" }
drone { vehicle = vehicle "prototype_v1", start = {0, 0, 0} }
local s = param("speed", uniform(0, 1))
require(s >= 0, "always true")
mission { takeoff(1.0), land() }
)"));
  EXPECT_TRUE(d.conditioned);
}
