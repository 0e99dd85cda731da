// report.json has one owner: what makeReport writes, from_json reads back unchanged, and a
// key a reader needs that is missing or mistyped is named, never read as zero.
#include "sim/report.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "../support/temp_file.hpp"
#include "engine/errors.hpp"

using namespace adit;
using nlohmann::json;

namespace {

// A run with contacts (a crash into the wall), expectations and a drift hold point.
const RunReport& crashReport() {
  static const RunReport rep = [] {
    const ScenarioDef def = loadScenario(std::string(ADIT_SOURCE_DIR) + "/scenarios/wall_crash.lua", {}, 1);
    RunOptions opt;
    return makeReport(def, 1, runScenario(def, opt));
  }();
  return rep;
}

}  // namespace

TEST(Report, RoundTripsThroughJsonUnchanged) {
  const json written = crashReport();
  const RunReport back = written.get<RunReport>();
  EXPECT_EQ(json(back), written);
  EXPECT_EQ(back.verdict, Verdict::Fail);
  EXPECT_EQ(back.state_hash, crashReport().state_hash);
  ASSERT_FALSE(back.contacts.empty());
  EXPECT_EQ(back.contacts.front().kind, crashReport().contacts.front().kind);
  EXPECT_EQ(back.metrics.collisions, crashReport().metrics.collisions);
  EXPECT_TRUE(written.contains("sensors"));  // the diagnostics survive too
}

TEST(Report, AMissingOrMistypedKeyIsNamedNotReadAsZero) {
  json j = crashReport();
  j["metrics"].erase("collisions");
  try {
    (void)j.get<RunReport>();
    FAIL() << "a report without metrics.collisions was read";
  } catch (const ReportError& e) {
    EXPECT_NE(std::string(e.what()).find("report.metrics: no key 'collisions'"), std::string::npos) << e.what();
  }
  j = crashReport();
  j["metrics"]["collisions"] = "many";
  EXPECT_THROW((void)j.get<RunReport>(), ReportError);
  j = crashReport();
  j["verdict"] = "passed";
  EXPECT_THROW((void)j.get<RunReport>(), ReportError);
}

TEST(Report, ReadReportNamesTheFile) {
  const std::string f = test::tempFile("report.json", "{\"scenario\": \"x\"}");
  try {
    (void)readReport(f);
    FAIL() << "an incomplete report was read";
  } catch (const ReportError& e) {
    EXPECT_NE(std::string(e.what()).find(f + ": report: no key 'file'"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)readReport(f + ".absent"), ReportError);
}

TEST(Report, VerdictsHaveOneSpellingEachWay) {
  for (Verdict v : {Verdict::Pass, Verdict::Fail, Verdict::Error}) EXPECT_EQ(verdictFromName(verdictName(v)), v);
  EXPECT_FALSE(verdictFromName("PASS").has_value());
}

TEST(Report, TableMetricsReadTheTypedMetrics) {
  RunReport r = crashReport();
  r.metrics.max_drift_m = Eigen::Vector3d(0.1234, 0.5, 2);
  r.metrics.collisions = 3;
  EXPECT_EQ(tableMetricText(r, "max_drift_m.x"), "0.123");
  EXPECT_EQ(tableMetricText(r, "collisions"), "3");
  r.metrics.face_coverage.reset();
  EXPECT_EQ(tableMetricText(r, "face_coverage"), "-");
  for (const std::string& m : tableMetrics()) EXPECT_NO_THROW((void)tableMetricText(r, m)) << m;
}

TEST(Report, ATableMetricTheReportDoesNotHaveIsAnErrorAtTheMatrixLine) {
  ScenarioDef def;
  def.file = "s.lua";
  def.where_of["matrix"] = "s.lua:8";
  def.matrix_table = {"max_drift_m.x", "max_drift_m.w"};
  try {
    checkTableMetrics(def);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "s.lua:8: matrix.table[2]: no metric 'max_drift_m.w' (did you mean 'max_drift_m.x'?)"),
              std::string::npos)
        << e.what();
  }
}
