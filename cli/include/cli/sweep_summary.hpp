#pragma once
// A sweep's summary from its recorded lines: rates with Clopper-Pearson intervals, the
// closest runs, the failed runs and the rates by sampled parameter; printed, and written as
// summary.json, plots and a self-contained report.html (each file whole or not at all).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/sweep_record.hpp"

namespace adit {

// lines sorted by index. sprt_decision empty when no SPRT ran.
nlohmann::json sweepSummary(const SweepIdentity& id, const std::vector<SweepLine>& lines,
                            const std::string& sprt_decision);
// Writes summary.json, the plots (with plots) and report.html into dir, and prints the summary.
void writeSweepOutputs(const std::string& dir, const SweepIdentity& id, const std::vector<SweepLine>& lines,
                       const std::string& sprt_decision, bool plots);

}  // namespace adit
