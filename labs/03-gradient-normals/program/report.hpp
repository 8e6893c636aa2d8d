// Lab 03 — the --report (report.cpp): error against h in float and double per method, error
// against run time at the best h, and the stiff cases (tiny and huge h, kinks, far away, blobs).
#pragma once

#include "kit/cli.hpp"

namespace lab03 {
/// Writes lab03_report.md, its CSV files and the plots into o.out.
int run_report(const kit::LabOptions& o);
}  // namespace lab03
