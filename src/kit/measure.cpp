// Timing by repeated runs (median and minimum after a warm-up) and the sweep writer: CSV for
// numbers, a Markdown table for reading, a log-log plot of error against median time.
#include "kit/measure.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace kit {

namespace {

/// Shortest text that reads back as the same double; NaN is empty (a missing CSV value).
std::string csv_number(double v) {
    if (std::isnan(v)) return "";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    char buf[32];
    return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

std::string csv_field(const std::string& s) {
    if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

/// Three significant digits, no trailing zeros: 0.00123, 12.3, 1230, 1.23e-7; integers below
/// 10^6 in full (grid sizes, counts).
std::string readable(double v) {
    if (std::isnan(v)) return "–";
    if (std::isinf(v)) return v > 0 ? "∞" : "-∞";
    if (v == 0) return "0";
    const double a = std::abs(v);
    char buf[48];
    if (v == std::round(v) && a < 1e6) {
        std::snprintf(buf, sizeof buf, "%.0f", v);
        return buf;
    }
    if (a >= 1e-3 && a < 1e5) {
        const double unit = std::pow(10.0, std::floor(std::log10(a)) - 2);  // of the 3rd digit
        const double r = std::round(v / unit) * unit;  // 1234.5 -> 1230, 9.996 -> 10
        const int decimals = std::max(0, 2 - int(std::floor(std::log10(std::abs(r)))));
        std::snprintf(buf, sizeof buf, "%.*f", decimals, r);
        std::string s = buf;
        if (s.find('.') != std::string::npos) {
            s.erase(s.find_last_not_of('0') + 1);
            if (s.back() == '.') s.pop_back();
        }
        return s;
    }
    std::snprintf(buf, sizeof buf, "%.2e", v);  // "1.20e-07" -> "1.2e-7"
    std::string s = buf;
    const size_t e = s.find('e');
    std::string mantissa = s.substr(0, e);
    mantissa.erase(mantissa.find_last_not_of('0') + 1);
    if (mantissa.back() == '.') mantissa.pop_back();
    return mantissa + "e" + std::to_string(std::stoi(s.substr(e + 1)));
}

/// Seconds as "12.3 ms" below one second, "1.23 s" above.
std::string readable_time(double s) {
    if (std::isnan(s)) return "–";
    return s < 1 ? readable(s * 1e3) + " ms" : readable(s) + " s";
}

/// A Markdown table cell: `|` would end the cell and a newline the row.
std::string md_cell(const std::string& s) {
    std::string out;
    for (char c : s)
        out += c == '|' ? std::string("\\|") : c == '\n' ? std::string(" ") : std::string(1, c);
    return out;
}

}  // namespace

Timing time_runs(const std::function<void()>& run, int min_repeats, int max_repeats,
                 double budget_s) {
    if (min_repeats < 1) throw std::invalid_argument("time_runs: min_repeats must be >= 1");
    if (max_repeats < min_repeats)
        throw std::invalid_argument("time_runs: max_repeats must be >= min_repeats");
    using clock = std::chrono::steady_clock;
    run();  // warm-up: caches, page faults, lazy initialisation
    std::vector<double> times;
    double used = 0;
    while (int(times.size()) < min_repeats ||
           (int(times.size()) < max_repeats && used < budget_s)) {
        const auto start = clock::now();
        run();
        times.push_back(std::chrono::duration<double>(clock::now() - start).count());
        used += times.back();
    }
    std::sort(times.begin(), times.end());
    const size_t n = times.size();
    return {n % 2 ? times[n / 2] : 0.5 * (times[n / 2 - 1] + times[n / 2]), times.front(), int(n)};
}

std::string sweep_markdown(const Sweep& sweep) {
    const std::string unit = sweep.error_unit.empty() ? "" : " (" + sweep.error_unit + ")";
    std::string md = "| method | parameter | value | " + md_cell(sweep.error_name + unit) +
                     " | mean error | time (median) | time (min) | repeats | " +
                     md_cell(sweep.work_name.empty() ? "work" : sweep.work_name) + " | note |\n";
    md += "|---|---|--:|--:|--:|--:|--:|--:|--:|---|\n";
    for (const SweepRow& r : sweep.rows)
        md += "| " + md_cell(r.method) + " | " + md_cell(r.parameter) + " | " + readable(r.value) +
              " | " + readable(r.error) + " | " + readable(r.error_mean) + " | " +
              readable_time(r.time.median_s) + " | " + readable_time(r.time.min_s) + " | " +
              std::to_string(r.time.repeats) + " | " + readable(r.work) + " | " + md_cell(r.note) +
              " |\n";
    return md;
}

void write_sweep(const std::string& stem, const Sweep& sweep) {
    const std::filesystem::path folder = std::filesystem::path(stem).parent_path();
    if (!folder.empty()) std::filesystem::create_directories(folder);

    const std::string csv_path = stem + ".csv", md_path = stem + ".md";
    std::ofstream csv(csv_path);
    csv << "method,parameter,value,error,error_mean,error_unit,time_median_s,time_min_s,repeats,"
           "work,work_name,note\n";
    for (const SweepRow& r : sweep.rows)
        csv << csv_field(r.method) << ',' << csv_field(r.parameter) << ',' << csv_number(r.value)
            << ',' << csv_number(r.error) << ',' << csv_number(r.error_mean) << ','
            << csv_field(sweep.error_unit) << ',' << csv_number(r.time.median_s) << ','
            << csv_number(r.time.min_s) << ',' << r.time.repeats << ',' << csv_number(r.work) << ','
            << csv_field(sweep.work_name) << ',' << csv_field(r.note) << '\n';
    csv.close();
    if (!csv) throw std::runtime_error("cannot write '" + csv_path + "'");

    const std::string plot_name = std::filesystem::path(stem).filename().string();
    std::ofstream md(md_path);
    if (!sweep.title.empty()) md << "# " << sweep.title << "\n\n";
    md << sweep_markdown(sweep) << "\n![" << sweep.error_name << " against median time]("
       << plot_name << ".png)\n";
    md.close();
    if (!md) throw std::runtime_error("cannot write '" + md_path + "'");

    PlotSpec plot;
    plot.title = sweep.title;
    plot.x_label = "median time (s)";
    plot.y_label =
        sweep.error_name + (sweep.error_unit.empty() ? "" : " (" + sweep.error_unit + ")");
    for (const SweepRow& r : sweep.rows) {  // one curve per method, in the order rows name them
        auto s = std::find_if(plot.series.begin(), plot.series.end(),
                              [&](const Series& x) { return x.name == r.method; });
        if (s == plot.series.end()) {
            s = plot.series.insert(plot.series.end(), Series());
            s->name = r.method;
        }
        s->x.push_back(r.time.median_s);
        s->y.push_back(r.error);
    }
    write_plot(stem, plot);
}

std::string fmt(double v, const char* format) {
    char buf[64];
    std::snprintf(buf, sizeof buf, format, v);
    return buf;
}

}  // namespace kit
