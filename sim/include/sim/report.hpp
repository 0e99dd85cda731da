#pragma once
// The run's files: report.json and trajectory.csv (DESIGN.md section 3).
#include <string>

#include "sim/simulation.hpp"

namespace adit {

std::string reportJson(const ScenarioDef& def, std::uint64_t seed, const RunResult& r);
void writeRunFiles(const std::string& dir, const ScenarioDef& def, std::uint64_t seed, const RunResult& r);

}  // namespace adit
