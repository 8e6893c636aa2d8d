// Measuring: repeat a run and keep its median and minimum time; the sweep writer that every
// lab's "error against run time" report uses (CSV with a header, a Markdown table, a log-log plot).
#pragma once

#include "kit/plot.hpp"

#include <functional>
#include <string>
#include <vector>

namespace kit {

struct Timing {
    double median_s = 0, min_s = 0;
    int repeats = 0;
};

/// Runs `run` at least `min_repeats` times and until `budget_s` seconds are used (at most
/// `max_repeats`), after one untimed warm-up run; returns the median and the minimum.
Timing time_runs(const std::function<void()>& run, int min_repeats = 3, int max_repeats = 25,
                 double budget_s = 0.5);

/// One row of a sweep: a method at one parameter value, its error and its cost.
struct SweepRow {
    std::string method;     ///< e.g. "sphere tracing"
    std::string parameter;  ///< the parameter's name, e.g. "epsilon"
    double value = 0;       ///< the parameter's value
    double error = 0;       ///< the error measure (unit in Sweep::error_unit)
    double error_mean = 0;  ///< a second error figure (mean), or NaN when not defined
    Timing time;
    double work = 0;   ///< work done: SDF evaluations, steps, cells, segments, triangles
    std::string note;  ///< free text for the table (e.g. "3 pixels misclassified")
};

struct Sweep {
    std::string title;       ///< "Sphere tracing vs fixed steps on the classic scene"
    std::string error_name;  ///< "max |t - t_true|"
    std::string error_unit;  ///< "scene units"
    std::string work_name;   ///< "SDF evaluations"
    std::vector<SweepRow> rows;
};

/// Writes `stem`.csv (header row; one row per method and parameter), `stem`.md (a Markdown
/// table) and `stem`.png/.svg (log-log error against median time, one curve per method).
void write_sweep(const std::string& stem, const Sweep& sweep);
/// The Markdown table alone (also what write_sweep puts in the .md file).
std::string sweep_markdown(const Sweep& sweep);

/// A number printed with a printf format, for report tables: fmt(0.000123) is "0.000123".
std::string fmt(double v, const char* format = "%.3g");
/// "1 segment", "3 segments": a count and its noun, plural when it is not 1.
inline std::string count_of(long n, const std::string& noun) {
    return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

}  // namespace kit
