// Lab 06 — the --report: node evaluations and run time of the slice with and without pruning
// against the quadtree depth, and the stiff cases (zero under sqrt and division, NaN, loose
// bounds).
#pragma once

#include "kit/cli.hpp"

namespace lab06 {
/// Writes labNN_report.md, its CSVs, the sweep and its plot into o.out.
int run_report(const kit::LabOptions& o);
}  // namespace lab06
