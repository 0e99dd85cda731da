#include "cli/plot.hpp"

#include <cstdint>
#include <cstdio>
#include <optional>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "sim/durable.hpp"

namespace adit {

std::string shellQuote(const std::string& s) {
  if (!s.empty() &&
      s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=,:") == std::string::npos)
    return s;
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

bool haveGnuplot(const char* who) {
  if (std::system("command -v gnuplot > /dev/null 2>&1") == 0) return true;
  std::fprintf(stderr, "%s: gnuplot not found (Debian: gnuplot-nox): no plots\n", who);
  return false;
}

bool runGnuplot(const std::string& script, const std::string& log, const char* who) {
  if (std::system(("gnuplot " + shellQuote(script) + " 2> " + shellQuote(log)).c_str()) == 0) return true;
  std::fprintf(stderr, "%s: gnuplot failed; see %s\n", who, log.c_str());
  return false;
}

namespace {
// gnuplot's single-quoted strings: a quote is doubled.
std::string gpString(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("''") : std::string(1, c);
  return o + "'";
}
}  // namespace

bool plotTrajectories(const std::string& png, const std::string& title, const std::string& view,
                      const std::vector<PlotPanel>& panels, const std::string& work_dir, const char* who) {
  if (panels.empty() || !haveGnuplot(who)) return false;
  const bool side = view == "side";
  const int b = side ? 2 : 1;  // the vertical axis: z or y
  // One scale for all panels, so they compare at a glance (the study's figures do).
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  for (const PlotPanel& p : panels)
    for (const Eigen::Vector3d& q : p.path_W) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  if (lo.x() > hi.x()) lo.setZero(), hi.setZero();
  const double pad = 0.1 + 0.05 * std::max(hi.x() - lo.x(), hi[b] - lo[b]);
  // Equal scales unless that would squash the panels (a 5 m line drifting 0.2 m).
  const double aspect = (hi[b] - lo[b] + 2 * pad) / (hi.x() - lo.x() + 2 * pad);
  const bool equal = aspect > 0.25 && aspect < 4.0;
  const int cols = panels.size() <= 3 ? static_cast<int>(panels.size()) : 2;
  const int rows =
      static_cast<int>((panels.size() + static_cast<std::size_t>(cols) - 1) / static_cast<std::size_t>(cols));
  std::ofstream g(work_dir + "/trajectories.gp");
  g << "set terminal png size " << 480 * cols << "," << 420 * rows + 40 << " noenhanced\n"
    << "set output " << gpString(png) << "\nset grid\n"
    << (equal ? "set size ratio -1\n" : "") << "set key top left box opaque\n"
    << "set multiplot layout " << rows << "," << cols << " title " << gpString(title) << "\n"
    << "set xlabel 'x (m)'\nset ylabel '" << (side ? "z" : "y") << " (m)'\n"
    << "set xrange [" << lo.x() - pad << ":" << hi.x() + pad << "]\nset yrange [" << lo[b] - pad << ":" << hi[b] + pad
    << "]\n";
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const PlotPanel& p = panels[i];
    const std::string dat = work_dir + "/panel" + std::to_string(i) + ".dat";
    std::ofstream d(dat);
    for (const Eigen::Vector3d& q : p.path_W) d << q.x() << " " << q[b] << "\n";
    d << "\n\n";  // index 1: take-off, index 2: landing
    if (!p.path_W.empty())
      d << p.path_W.front().x() << " " << p.path_W.front()[b] << "\n\n\n"
        << p.path_W.back().x() << " " << p.path_W.back()[b] << "\n";
    g << "set title " << gpString(p.title) << "\n";
    if (p.path_W.empty()) {
      g << "set label 1 'no trajectory' at graph 0.5, 0.5 center\nplot NaN notitle\nunset label 1\n";
      continue;
    }
    g << "plot " << gpString(dat) << " index 0 with lines lw 2 lc rgb '#3070b0' title 'flown (truth)', "
      << gpString(dat) << " index 1 with points pt 9 ps 2 lc rgb '#208020' title 'take-off', " << gpString(dat)
      << " index 2 with points pt 7 ps 2 lc rgb '#c03020' title 'landing'\n";
  }
  g << "unset multiplot\n";
  g.close();
  return runGnuplot(work_dir + "/trajectories.gp", work_dir + "/trajectories.log", who);
}

std::vector<Eigen::Vector3d> readTrajectoryCsv(const std::string& file, int stride) {
  std::vector<Eigen::Vector3d> out;
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // header
  for (long n = 0; std::getline(in, line); ++n) {
    if (n % stride != 0) continue;
    std::istringstream s(line);
    double v[4];
    char comma = 0;
    if (s >> v[0] >> comma >> v[1] >> comma >> v[2] >> comma >> v[3]) out.emplace_back(v[1], v[2], v[3]);
  }
  return out;
}

std::string base64(const std::string& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {  // three bytes -> four characters
    const std::uint32_t v = (static_cast<std::uint32_t>(static_cast<unsigned char>(in[i])) << 16) |
                            (static_cast<std::uint32_t>(static_cast<unsigned char>(in[i + 1])) << 8) |
                            static_cast<unsigned char>(in[i + 2]);
    for (int k = 18; k >= 0; k -= 6) out.push_back(t[(v >> k) & 0x3F]);
  }
  if (i < in.size()) {  // one or two bytes left: pad
    std::uint32_t v = static_cast<std::uint32_t>(static_cast<unsigned char>(in[i])) << 16;
    if (i + 1 < in.size()) v |= static_cast<std::uint32_t>(static_cast<unsigned char>(in[i + 1])) << 8;
    out.push_back(t[(v >> 18) & 0x3F]);
    out.push_back(t[(v >> 12) & 0x3F]);
    out.push_back(i + 1 < in.size() ? t[(v >> 6) & 0x3F] : '=');
    out.push_back('=');
  }
  return out;
}

std::string htmlEscape(const std::string& x) {
  std::string o;
  for (char c : x) o += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return o;
}

std::string embeddedPng(const std::string& path, const std::string& alt) {
  const std::optional<std::string> png = readWholeFile(path);
  if (!png) return "";
  return "<img alt='" + htmlEscape(alt) + "' src='data:image/png;base64," + base64(*png) + "'>";
}

}  // namespace adit
