// Lab 04 — the lab's own options (--balls, --field, --iso, --cells) and the --report
// (report.cpp): error against grid size and run time per method, and the stiff cases.
#pragma once

#include "kit/cli.hpp"

#include <string>
#include <vector>

namespace lab04 {

/// The options the kit's parser does not know.
/// Writes lab04_report.md, its CSV files and the plot into o.out.
int run_report(const kit::LabOptions& o);

}  // namespace lab04
