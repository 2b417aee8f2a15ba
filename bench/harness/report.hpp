// The validation report: DIR/report.html (one self-contained file: plots drawn by gnuplot and
// inlined as base64 PNG, no network) and DIR/summary.md beside it, both computed from a run
// document. Plot scripts and images are also left in DIR/plots/ so a user can redraw them.
#pragma once

#include <filesystem>
#include <string>

#include "harness/json_util.hpp"

namespace whirlbench::harness {

void write_report(const std::filesystem::path& dir, const json& doc);

// The "paper claims" section's content, computed from the experiments' summaries and records:
// one entry per claim with what the reference and each engine show.
json paper_claims(const json& doc);

// gnuplot on PATH (the report says so instead of failing when it is missing).
bool gnuplot_available();

}  // namespace whirlbench::harness
