// Lab 02 — the --report (report.cpp): error against run time for fixed steps and sphere
// tracing on the classic scene, against exact intersections, and the stiff cases.
#pragma once

#include "kit/cli.hpp"
#include "kit/canvas.hpp"

namespace lab02 {
/// Writes lab02_report.md, its CSV files, the plot and the stiff-case figures into o.out.
int run_report(const kit::LabOptions& o);
/// The Lipschitz factor at work (--headless, lab02_lipschitz.png): your sphere tracing of the
/// "stretched" field (|grad f| <= 1/0.6) with lipschitz = 1/0.6, and the pixels whose hit or
/// miss differs from the exact intersection: none when each step is d / lipschitz; holes when
/// the factor is ignored and the steps overshoot.
kit::Canvas lipschitz_figure();
}  // namespace lab02
