// Lab 04 — the lab's own options (--balls, --field, --iso, --cells) and the --report
// (report.cpp): error against grid size and run time per method, and the stiff cases.
#pragma once

#include "kit/cli.hpp"

#include <string>
#include <vector>

namespace lab04 {

/// The options the kit's parser does not know.
struct LabExtra {
    std::string balls = "trio", field;
    double iso = 1.0;
    int cells = 16;
};
/// Takes --balls, --field, --iso and --cells out of argv (the rest is for
/// kit::parse_lab_options); a bad value prints what was expected and exits 2.
std::vector<char*> take_lab_options(int argc, char** argv, LabExtra& extra, const std::string& program);
/// Writes lab04_report.md, its CSV files and the plot into o.out.
int run_report(const kit::LabOptions& o, const LabExtra& extra);

}  // namespace lab04
