// Lab 05 — the --report (report.cpp): error against grid size and run time, watertightness and
// Euler checks, and the stiff cases (corners at iso, empty and NaN grids, far fields, ambiguity).
#pragma once

#include "kit/cli.hpp"

namespace lab05 {
/// Writes lab05_report.md, its CSV files and plots into o.out.
int run_report(const kit::LabOptions& o);
}  // namespace lab05
