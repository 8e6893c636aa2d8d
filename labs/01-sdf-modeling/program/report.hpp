// Lab 01 — the --report (report.cpp): exactness and cost per primitive and operator,
// float precision far from the origin, and the stiff cases.
#pragma once

#include "kit/cli.hpp"

namespace lab01 {
/// Writes lab01_report.md, its CSV files and the plot into o.out.
int run_report(const kit::LabOptions& o);
}  // namespace lab01
