// Lab 02 — the --report (report.cpp): error against run time for fixed steps and sphere
// tracing on the classic scene, against exact intersections, and the stiff cases.
#pragma once

#include "kit/cli.hpp"

namespace lab02 {
/// Writes lab02_report.md, its CSV files, the plot and the stiff-case figures into o.out.
int run_report(const kit::LabOptions& o);
}  // namespace lab02
