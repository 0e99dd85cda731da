// What a sweep, a matrix or a run has computed is never lost or misreported: full disks
// (a file size limit, `ulimit -f`, makes every write past it fail as ENOSPC would), kills,
// edited scenarios, stray lines, a second process in the folder. Each test reproduces one
// class of fault from issue 15 and failed before its fix.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "../support/cli_shell.hpp"
#include "../support/temp_file.hpp"

namespace {

using adit::test::fileText;
using adit::test::jsonLines;
using adit::test::Result;
using adit::test::runAdit;
using adit::test::shell;
namespace fs = std::filesystem;

const std::string kSweep = std::string(ADIT_SOURCE_DIR) + "/tests/e2e/sweep_demo.lua";
const std::string kSlow = std::string(ADIT_SOURCE_DIR) + "/tests/e2e/slow_run.lua";
const std::string kBin = ADIT_BINARY;

// `adit ARGS` with every file it writes limited to about `kib` KiB (sh's ulimit counts
// 512-byte blocks).
Result aditLimited(int kib, const std::string& args) {
  return shell("ulimit -f " + std::to_string(2 * kib) + "; " + kBin + " " + args);
}

bool has(const Result& r, const std::string& text) { return r.out.find(text) != std::string::npos; }

void writeText(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

std::string sweepOf(int runs, int seed, const std::string& dir, const std::string& more = "") {
  return "sweep " + kSweep + " --runs " + std::to_string(runs) + " --seed " + std::to_string(seed) +
         " --jobs 2 --no-plots --out " + dir + (more.empty() ? "" : " " + more);
}

// True once `pgrep -f pattern` finds no process, within seconds.
bool goneWithin(const std::string& pattern, double seconds) {
  // "[/]tmp/...": the regex still matches the path, but not this shell's own command line.
  const std::string re = "[" + pattern.substr(0, 1) + "]" + pattern.substr(1);
  const Result r = shell("for i in $(seq " + std::to_string(static_cast<int>(seconds * 10)) + "); do pgrep -f '" + re +
                         "' > /dev/null || { echo GONE; exit 0; }; sleep 0.1; done; echo ALIVE");
  return has(r, "GONE");
}

// Starts `command` in the background, waits until `ready_file` exists, returns the shell
// snippet's pid of the command.
std::string startInBackground(const std::string& command, const std::string& log, const std::string& ready_file) {
  const Result r = shell(command + " > " + log + " 2>&1 & echo PID=$!; for i in $(seq 600); do [ -e " + ready_file +
                         " ] && break; sleep 0.05; done");
  const auto at = r.out.find("PID=");
  return at == std::string::npos ? "" : r.out.substr(at + 4, r.out.find('\n', at) - at - 4);
}

}  // namespace

// 1. A resume that must rewrite runs.jsonl (a line was cut short) on a full disk keeps it.
TEST(Hardening, ResumeOnAFullDiskKeepsRunsJsonl) {
  const std::string dir = adit::test::tempDir("full_resume");
  ASSERT_EQ(runAdit(sweepOf(6, 5, dir)).code, 0);
  writeText(dir + "/runs.jsonl", fileText(dir + "/runs.jsonl") + "{\"index\": 5, \"se");
  const std::string before = fileText(dir + "/runs.jsonl");
  const Result r = aditLimited(1, sweepOf(6, 5, dir));
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_TRUE(has(r, "runs.jsonl: File too large")) << r.out;
  EXPECT_EQ(fileText(dir + "/runs.jsonl"), before);  // not emptied, not cut
  const Result again = runAdit(sweepOf(6, 5, dir));
  EXPECT_EQ(again.code, 0) << again.out;
  EXPECT_TRUE(has(again, "cut short; that run is redone")) << again.out;
  EXPECT_EQ(jsonLines(dir + "/runs.jsonl").size(), 6u);
}

// 2. Runs that fail because they cannot write are not outcomes: redone on resume.
TEST(Hardening, RunsThatCouldNotWriteAreRedoneNotCounted) {
  const std::string dir = adit::test::tempDir("env_fail");
  const Result r = aditLimited(20, sweepOf(4, 8, dir));
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_TRUE(has(r, "not recorded (could not write its files")) << r.out;
  EXPECT_TRUE(jsonLines(dir + "/runs.jsonl").empty());
  const Result again = runAdit(sweepOf(4, 8, dir));
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_TRUE(has(again, "4 to do (0 recorded)")) << again.out;
  const auto lines = jsonLines(dir + "/runs.jsonl");
  ASSERT_EQ(lines.size(), 4u);
  for (const auto& l : lines) EXPECT_TRUE(l["status"] == "pass" || l["status"] == "fail") << l.dump();
}

// 3. Outputs are whole or absent, with exit 4 and the OS's reason: summary, merge, video.
TEST(Hardening, TruncatedOutputsAreNeverASuccess) {
  const std::string dir = adit::test::tempDir("trunc_sweep");
  ASSERT_EQ(runAdit(sweepOf(6, 2, dir)).code, 0);
  const std::string summary = fileText(dir + "/summary.json");
  const Result r = aditLimited(1, sweepOf(6, 2, dir));  // nothing to run: only the outputs
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_TRUE(has(r, "adit: I/O error: cannot write")) << r.out;
  EXPECT_EQ(fileText(dir + "/summary.json"), summary);  // the whole old one, not a cut new one

  const std::string merged = adit::test::tempDir("trunc_merge");
  const Result m = aditLimited(1, "merge " + dir + " --no-plots --out " + merged);
  EXPECT_EQ(m.code, 4) << m.out;
  EXPECT_FALSE(fs::exists(merged + "/summary.json"));
  EXPECT_FALSE(fs::exists(merged + "/runs.jsonl"));

  const std::string run = adit::test::tempDir("trunc_video");
  const Result v =
      aditLimited(64, "run " + std::string(ADIT_SOURCE_DIR) + "/scenarios/examples/01_hover.lua --quiet --out " + run +
                          " --video " + run + ".mp4");
  EXPECT_EQ(v.code, 4) << v.out;
  EXPECT_TRUE(has(v, "cannot write the video")) << v.out;
  EXPECT_FALSE(fs::exists(run + ".mp4"));
  EXPECT_FALSE(fs::exists(run + ".mp4.part"));
  EXPECT_FALSE(fs::exists(run + "/report.json"));
}

// 4. Every line is checked against its sweep: index, seed, duplicates; garbage is reported.
TEST(Hardening, LinesAreCheckedNotCounted) {
  const std::string dir = adit::test::tempDir("lines");
  ASSERT_EQ(runAdit(sweepOf(4, 3, dir)).code, 0);
  const std::string good = fileText(dir + "/runs.jsonl");
  const auto lines = jsonLines(dir + "/runs.jsonl");
  auto withLine = [&](nlohmann::json l) {
    writeText(dir + "/runs.jsonl", good + l.dump() + "\n");
    return runAdit(sweepOf(4, 3, dir));
  };
  nlohmann::json far = lines[0];
  far["index"] = 42;
  Result r = withLine(far);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r, "runs.jsonl:5: index 42 is not a run of this sweep (4 runs)")) << r.out;
  nlohmann::json wrong_seed = lines[1];
  wrong_seed["seed"] = 7;
  r = withLine(wrong_seed);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r, "seed 7 is not the seed of run " + std::to_string(lines[1]["index"].get<int>()))) << r.out;
  nlohmann::json other = lines[2];
  other["wall_s"] = 99.0;
  r = withLine(other);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r, "is recorded twice, differently")) << r.out;
  EXPECT_TRUE(has(r, "\"wall_s\":99.0")) << r.out;  // both lines are shown
  r = withLine(lines[3]);                           // the same line again: harmless, said
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(has(r, "runs.jsonl:5: the same as an earlier line")) << r.out;
  EXPECT_EQ(jsonLines(dir + "/runs.jsonl").size(), 4u);
  // A shard holding a line of another shard's index cannot be merged.
  const std::string a = adit::test::tempDir("lines_s0"), b = adit::test::tempDir("lines_s1");
  ASSERT_EQ(runAdit(sweepOf(4, 3, a, "--shard 0/2")).code, 0);
  ASSERT_EQ(runAdit(sweepOf(4, 3, b, "--shard 1/2")).code, 0);
  const nlohmann::json foreign = jsonLines(a + "/runs.jsonl")[0];  // an even index: shard 0's
  writeText(b + "/runs.jsonl", fileText(b + "/runs.jsonl") + foreign.dump() + "\n");
  r = runAdit("merge " + a + " " + b + " --no-plots --out " + adit::test::tempDir("lines_m"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r, "index " + std::to_string(foreign["index"].get<int>()) +
                         " is not a run of this sweep (4 runs, shard 1/2)"))
      << r.out;
}

// 5. An edited module is another experiment; another spelling of the same file is not.
TEST(Hardening, AnEditedScenarioIsNoticedAnotherSpellingIsNot) {
  const std::string src = adit::test::tempDir("edited");
  fs::create_directories(src);
  writeText(src + "/walker.lua", "return { lo = 0.6, hi = 1.6 }\n");
  std::string scenario = fileText(kSweep);
  const std::string from = "uniform(0.6, 1.6)";
  scenario.replace(scenario.find(from), from.size(), "uniform(require(\"walker\").lo, require(\"walker\").hi)");
  writeText(src + "/edited.lua", scenario);
  const std::string dir = src + "/out";
  auto sweep = [&](const std::string& file) {
    return runAdit("sweep " + file + " --runs 3 --seed 1 --jobs 2 --no-plots --out " + dir);
  };
  ASSERT_EQ(sweep(src + "/edited.lua").code, 0);
  const Result same = sweep(src + "/../" + fs::path(src).filename().string() + "/edited.lua");
  EXPECT_EQ(same.code, 0) << same.out;
  EXPECT_TRUE(has(same, "0 to do (3 recorded)")) << same.out;
  for (const auto& l : jsonLines(dir + "/runs.jsonl"))
    EXPECT_EQ(l["replay"].get<std::string>().rfind("adit run " + src + "/edited.lua --seed", 0), 0u) << l.dump();
  writeText(src + "/walker.lua", "return { lo = 0.6, hi = 2.6 }\n");
  const Result edited = sweep(src + "/edited.lua");
  EXPECT_EQ(edited.code, 2) << edited.out;
  EXPECT_TRUE(has(edited, src + "/walker.lua changed since the sweep started")) << edited.out;
  const Result merged = runAdit("merge " + dir + " --no-plots --out " + src + "/merged");
  EXPECT_EQ(merged.code, 0) << merged.out;  // what was recorded can still be summarised
}

// 6 and 7. One process per folder; merge never overwrites a shard or another sweep.
TEST(Hardening, ASecondProcessInTheFolderIsRefusedAndMergeKeepsItsInputs) {
  const std::string dir = adit::test::tempDir("locked");
  fs::create_directories(dir);
  const std::string pid =
      startInBackground(kBin + " " + sweepOf(400, 1, dir, "--jobs 1"), dir + "/../locked.log", dir + "/runs.jsonl");
  ASSERT_FALSE(pid.empty());
  const Result second = runAdit(sweepOf(400, 1, dir, "--jobs 1"));
  EXPECT_EQ(second.code, 2) << second.out;
  EXPECT_TRUE(has(second, "is in use by another adit process (pid ")) << second.out;
  shell("kill -INT " + pid + "; while kill -0 " + pid + " 2>/dev/null; do sleep 0.05; done");

  const std::string a = adit::test::tempDir("keep_s0"), b = adit::test::tempDir("keep_s1");
  ASSERT_EQ(runAdit(sweepOf(4, 6, a, "--shard 0/2")).code, 0);
  ASSERT_EQ(runAdit(sweepOf(4, 6, b, "--shard 1/2")).code, 0);
  const std::string shard_lines = fileText(a + "/runs.jsonl");
  Result r = runAdit("merge " + a + " " + b + " --no-plots --out " + a);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r, "is one of the shards given")) << r.out;
  EXPECT_EQ(fileText(a + "/runs.jsonl"), shard_lines);
  r = runAdit("merge " + a + " " + b + " --no-plots --out " + dir);  // holds another sweep
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r, "holds another sweep")) << r.out;
}

// 8. Workers die with the sweep, never outlive their time limit, and SIGHUP is a Ctrl-C.
TEST(Hardening, WorkersNeverOutliveTheSweepOrTheirTimeout) {
  const std::string dir = adit::test::tempDir("orphans");
  fs::create_directories(dir);
  std::string pid = startInBackground(kBin + " sweep " + kSlow + " --runs 2 --jobs 1 --no-plots --out " + dir,
                                      dir + "/../orphans.log", dir + "/runs/0/adit.log");
  ASSERT_FALSE(pid.empty());
  ASSERT_FALSE(goneWithin(dir + "/runs/0", 0.5));  // the worker runs
  shell("kill -9 " + pid);
  EXPECT_TRUE(goneWithin(dir + "/runs/0", 5.0));

  // A sweep that is stopped (SIGSTOP) cannot kill a worker past --timeout; its alarm does.
  const std::string slow = adit::test::tempDir("stopped");
  fs::create_directories(slow);
  pid = startInBackground(kBin + " sweep " + kSlow + " --runs 1 --timeout 1 --no-plots --out " + slow,
                          slow + "/../stopped.log", slow + "/runs/0/adit.log");
  ASSERT_FALSE(pid.empty());
  shell("kill -STOP " + pid);
  EXPECT_TRUE(goneWithin(slow + "/runs/0", 15.0));
  shell("kill -9 " + pid);

  // SIGHUP stops a sweep as Ctrl-C does: exit 130, and the same command resumes it.
  const std::string hup = adit::test::tempDir("hup");
  fs::create_directories(hup);
  const Result r =
      shell(kBin + " " + sweepOf(200, 4, hup, "--jobs 1") + " > " + hup +
            "/../hup.log 2>&1 & pid=$!; for i in $(seq 1200); do [ -f " + hup + "/runs.jsonl ] && [ $(wc -l < " + hup +
            "/runs.jsonl) -ge 2 ] && break; sleep 0.05; done; kill -HUP $pid; wait $pid; echo EXIT=$?");
  EXPECT_TRUE(has(r, "EXIT=130")) << r.out << fileText(hup + "/../hup.log");

  // --junit into a folder that does not exist is refused before anything runs.
  const std::string m = adit::test::tempDir("junit_missing");
  const Result j = runAdit("matrix " + std::string(ADIT_SOURCE_DIR) + "/tests/e2e/matrix_demo.lua --out " + m +
                           " --junit /nonexistent/dir/j.xml");
  EXPECT_EQ(j.code, 2) << j.out;
  EXPECT_TRUE(has(j, "--junit /nonexistent/dir/j.xml: no folder /nonexistent/dir")) << j.out;
  EXPECT_FALSE(fs::exists(m));
}

// 9. A run folder never shows the report of an earlier run.
TEST(Hardening, AKilledRunLeavesNoEarlierReport) {
  const std::string dir = adit::test::tempDir("stale");
  ASSERT_EQ(
      runAdit("run " + std::string(ADIT_SOURCE_DIR) + "/scenarios/examples/01_hover.lua --quiet --out " + dir).code, 0);
  ASSERT_TRUE(fs::exists(dir + "/report.json"));
  const Result r = shell("timeout -s KILL 2 " + kBin + " run " + kSlow + " --quiet --out " + dir);
  EXPECT_EQ(r.code, 137) << r.out;
  EXPECT_FALSE(fs::exists(dir + "/report.json"));
  EXPECT_FALSE(fs::exists(dir + "/trajectory.csv"));
}

// 10. A library call Lua cannot interrupt (a backtracking pattern) still ends within the
// budget and a grace: exit 2 with the scenario named, never a hang.
TEST(Hardening, ALibraryCallThatNeverReturnsEndsTheCheck) {
  const std::string file = adit::test::tempFile(
      "backtrack.lua",
      "scenario { name = 'bt', duration = 10 }\ndrone { vehicle = vehicle 'prototype_v1', start = {0, 0, 0} }\n"
      "mission { takeoff(1), land() }\nlocal s = string.rep('a', 30000)\nlocal x = string.find(s, '.-.-.-.-.-.-b')\n");
  const Result r = shell("timeout 60 " + kBin + " check " + file);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r, "backtrack.lua: time budget exceeded inside a library call")) << r.out;
}
