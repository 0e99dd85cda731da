#pragma once
// Figures drawn with gnuplot (Debian's gnuplot-nox): trajectories as the study's wind-test
// figures show them, one panel per run, take-off and landing marked.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace adit {

// s quoted for /bin/sh when it holds anything but plain path characters.
std::string shellQuote(const std::string& s);
// True when gnuplot is on the PATH; else prints why there will be no plot (once per call).
bool haveGnuplot(const char* who);
// Runs gnuplot on script, its messages into log; false (with a message) when it fails.
bool runGnuplot(const std::string& script, const std::string& log, const char* who);

// For the self-contained HTML reports: base64 of bytes, text escaped for HTML, and a PNG file
// as an <img> with its bytes inline ("" when it cannot be read).
std::string base64(const std::string& bytes);
std::string htmlEscape(const std::string& text);
std::string embeddedPng(const std::string& path, const std::string& alt);

struct PlotPanel {
  std::string title;
  std::vector<Eigen::Vector3d> path_W;  // ground truth, in time order
};

// One PNG with a panel per entry: view "top" (x-y) or "side" (x-z), the same ranges in every
// panel (equal x and y scales unless that would squash them), the
// first point marked take-off and the last landing. work_dir receives the data and script.
// Returns false (with a message) when gnuplot is missing or fails.
bool plotTrajectories(const std::string& png, const std::string& title, const std::string& view,
                      const std::vector<PlotPanel>& panels, const std::string& work_dir, const char* who);

// The ground-truth path of a run's trajectory.csv (every `stride`-th row).
std::vector<Eigen::Vector3d> readTrajectoryCsv(const std::string& file, int stride = 10);

}  // namespace adit
