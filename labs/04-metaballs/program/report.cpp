// Lab 04 — the --report: blocky, midpoint and interpolated contours of
// the peers' 8 balls over grid sizes (distance to the true iso-line, length, time), and the
// stiff cases, each run through the engine and, where it applies, your functions.
#include "report.hpp"

#include "views.hpp"

#include "kit/measure.hpp"
#include "kit/task.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

namespace lab04 {

namespace {

using kit::fmt;

struct Measured {
    kit::IsoError points, mids;
    double length = 0;
    long segments = 0;
    kit::Timing time;
};

std::vector<kit::dvec2> ends(const std::vector<Segment>& segs, bool mid) {
    std::vector<kit::dvec2> p;
    for (const Segment& s : segs) {
        if (mid) p.push_back(0.5 * (kit::dvec2(s.a) + kit::dvec2(s.b)));
        else p.push_back(kit::dvec2(s.a)), p.push_back(kit::dvec2(s.b));
    }
    return p;
}

Measured measure(const Setup& s, const std::vector<Segment>& segs, kit::Timing t) {
    Measured m;
    m.points = kit::iso_distance(s.balls, ends(segs, false), s.iso, s.h());
    m.mids = kit::iso_distance(s.balls, ends(segs, true), s.iso, s.h());
    for (const Segment& sg : segs) m.length += glm::length(kit::dvec2(sg.b) - kit::dvec2(sg.a));
    m.segments = long(segs.size());
    m.time = t;
    return m;
}

std::string sweep_section(const kit::LabOptions& o, kit::Sweep& sweep) {
    std::ostringstream md;
    Setup s = make_setup("peers", "", 1.0, 8);
    // The true length: the engine's interpolated contour at 4096 cells, whose length error is
    // O(h^2) ~ 1e-7 relative (the sweep below shows that order).
    Setup fine = s;
    fine.cells = o.quick ? 2048 : 4096;
    kit::progress(1, 3, "the true length (" + std::to_string(fine.cells) + " cells)");
    double true_length = kit::contour_length(
        kit::contour_grid(fine.corners(engine_parts()),
                          {1.0, s.lo, kit::dvec2(fine.h()), kit::ContourMethod::interpolated, 0}));
    std::vector<int> sizes = o.quick ? std::vector<int>{8, 16, 32, 64, 128}
                                     : std::vector<int>{8, 16, 32, 64, 128, 256, 512, 1024};
    std::ofstream csv(o.out + "/lab04_convergence.csv");
    csv << "method,cells,h,err_max,err_mean,err_mid_max,err_mid_mean,length,length_error,segments,"
           "cells_total,seconds_median,seconds_min,repeats\n";
    md << "## Error against grid size and run time\n\nThe peers' 8 balls (iso 1) on [0, 1]^2, "
       << "corners at x = i/cells. Distances to the true iso-line by Newton projection along the "
          "gradient (domain units); true length "
       << fmt(true_length, "%.6f") << " (engine, " << fine.cells
       << " cells). Times: median of repeats of your code, one core.\n\n"
       << "| method | cells | h | max dist (points) | mean dist | max dist (midpoints) | length "
          "error | segments | time (ms) | order |\n"
       << "|---|---|---|---|---|---|---|---|---|---|\n";
    kit::progress(2, 3, "the sweep");
    std::ostringstream orders;
    orders << "## Orders of convergence\n\nThe slope of log(error) against log(h) between the two "
              "finest grids, and the length error there.\n\n"
           << "| method | max dist, coarsest | max dist, finest | order (points) | order "
              "(midpoints) | length error, finest |\n"
           << "|---|---|---|---|---|---|\n";
    for (Method m : {Method::blocky, Method::midpoint, Method::interpolated}) {
        std::string missing = unfinished(m);
        if (!missing.empty()) {
            md << "| " << method_name(m) << " | " << missing
               << " is not implemented yet | | | | | | | | |\n";
            continue;
        }
        double prev = 0, prev_mid = 0, first = 0, order = NAN, order_mid = NAN;
        Measured last;
        for (int n : sizes) {
            s.cells = n;
            kit::Grid2 g = s.corners(your_parts());
            std::vector<Segment> segs;
            kit::Timing t = kit::time_runs([&] { segs = run_contour(s, g, m, your_parts()); }, 3,
                                           15, o.quick ? 0.05 : 0.3);
            Measured r = measure(s, segs, t);
            order = prev > 0 ? std::log2(prev / r.points.max) : NAN;
            order_mid = prev_mid > 0 ? std::log2(prev_mid / r.mids.max) : NAN;
            if (first == 0) first = r.points.max;
            prev = r.points.max, prev_mid = r.mids.max, last = r;
            md << "| " << method_name(m) << " | " << n << " | " << fmt(s.h()) << " | "
               << fmt(r.points.max) << " | " << fmt(r.points.mean) << " | " << fmt(r.mids.max)
               << " | " << fmt(r.length - true_length) << " | " << r.segments << " | "
               << fmt(t.median_s * 1e3) << " | " << (std::isnan(order) ? "" : fmt(order, "%.2f"))
               << " |\n";
            csv << method_name(m) << ',' << n << ',' << s.h() << ',' << r.points.max << ','
                << r.points.mean << ',' << r.mids.max << ',' << r.mids.mean << ',' << r.length
                << ',' << r.length - true_length << ',' << r.segments << ',' << long(n) * n << ','
                << t.median_s << ',' << t.min_s << ',' << t.repeats << "\n";
            kit::SweepRow row;
            row.method = method_name(m), row.parameter = "cells per side", row.value = n;
            row.error = r.points.max, row.error_mean = r.points.mean, row.time = t,
            row.work = double(n) * n;
            row.note = std::to_string(r.segments) + " segments, length error " +
                       fmt(r.length - true_length);
            sweep.rows.push_back(row);
        }
        orders << "| " << method_name(m) << " | " << fmt(first) << " | " << fmt(prev) << " | "
               << fmt(order, "%.2f") << " | " << fmt(order_mid, "%.2f") << " | "
               << fmt(last.length - true_length) << " |\n";
    }
    // The engine on the same grids, all cores, for scale.
    for (int n : sizes) {
        s.cells = n;
        kit::Grid2 g = s.corners(engine_parts());
        kit::Contour c;
        kit::Timing t = kit::time_runs(
            [&] {
                c = kit::contour_grid(
                    g, {1.0, s.lo, kit::dvec2(s.h()), kit::ContourMethod::interpolated, 0});
            },
            3, 25, o.quick ? 0.05 : 0.3);
        kit::IsoError e = kit::iso_distance(s.balls, c.points, 1.0, s.h());
        kit::SweepRow row;
        row.method = "engine (interpolated, all cores)", row.parameter = "cells per side",
        row.value = n;
        row.error = e.max, row.error_mean = e.mean, row.time = t, row.work = double(n) * n;
        row.note = std::to_string(c.segments.size()) + " segments";
        sweep.rows.push_back(row);
    }
    md << "\n`order` is log2 of the error ratio between successive sizes: about 1 for blocky and "
          "midpoint (points up to half a cell off), about 2 for interpolated (the linear "
          "interpolant's error). Blocky's length does not converge at all: a staircase is always "
          "about 4/pi times too long, whatever the cell size.\n\n"
          "![distance to the true iso-line against run time](lab04_sweep.png)\n\n"
       << orders.str() << "\n";
    return md.str();
}

// A stiff grid: its contour by the engine, and how it came out.
std::string contour_row(const char* name, const kit::Grid2& g, double iso, const char* expected,
                        kit::dvec2 origin = kit::dvec2(0.0), kit::dvec2 spacing = kit::dvec2(1.0)) {
    std::string result;
    try {
        kit::Contour c =
            kit::contour_grid(g, {iso, origin, spacing, kit::ContourMethod::interpolated, 0});
        auto lines = kit::join_segments(c);
        int closed = 0, zero = 0;
        for (auto& l : lines) closed += l.closed;
        for (auto s : c.segments) zero += c.points[s[0]] == c.points[s[1]];
        result = std::to_string(c.segments.size()) + " segments, " + std::to_string(lines.size()) +
                 " polylines (" + std::to_string(closed) + " closed), " + std::to_string(zero) +
                 " zero-length, " + std::to_string(c.dropped_segments) +
                 " dropped by the policy, " + std::to_string(c.skipped_cells) + " cells skipped";
    } catch (const std::exception& e) { result = std::string("error: ") + e.what(); }
    return std::string("| ") + name + " | " + result + " | " + expected + " |\n";
}

std::string stiff_section() {
    std::ostringstream md;
    md << "## Stiff and extreme cases\n\nThe engine's contour of each case (the same policy as the "
          "reference solution: a corner exactly at iso is inside and is its own crossing point; "
          "zero-length and ridge segments are dropped; cells with NaN or Inf corners are "
          "skipped).\n\n"
          "| case | engine's result | expected |\n|---|---|---|\n";
    auto grid = [](int n, auto f) {
        kit::Grid2 g;
        g.nx = g.ny = n;
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) g.values.push_back(f(x, y));
        return g;
    };
    kit::Grid2 on_sample = kit::sample_metaballs({{{0.5, 0.5}, 0.2}}, 17);
    md << contour_row("ball centre exactly on a sample point (f there = r^2 / 1e-12)", on_sample,
                      1.0, "finite, one closed loop");
    md << contour_row("two coincident centres, r = 0.2 (a circle of radius 0.283)",
                      kit::sample_metaballs({{{0.5, 0.5}, 0.2}, {{0.5, 0.5}, 0.2}}, 33), 1.0,
                      "one closed loop");
    md << contour_row(
        "diamond through 16 corners exactly at iso",
        grid(17, [](int x, int y) { return 1.0 + 0.25 * (4 - std::abs(x - 8) - std::abs(y - 8)); }),
        1.0, "one closed loop, no zero-length or duplicate segment");
    md << contour_row("a ridge exactly at iso along a row, below elsewhere",
                      grid(9, [](int, int y) { return y == 4 ? 1.0 : 0.5; }), 1.0,
                      "nothing (zero width)");
    md << contour_row("saddle, centre mean above iso",
                      grid(2, [](int x, int y) { return (x + y) % 2 ? 0.8 : 1.5; }), 1.0,
                      "2 segments, inside joined");
    md << contour_row("saddle, centre mean below iso",
                      grid(2, [](int x, int y) { return (x + y) % 2 ? 0.2 : 1.5; }), 1.0,
                      "2 segments, inside separated");
    md << contour_row("all inside", grid(9, [](int, int) { return 5.0; }), 1.0, "nothing");
    md << contour_row("all outside", grid(9, [](int, int) { return 0.0; }), 1.0, "nothing");
    kit::Grid2 nan = kit::sample_metaballs({{{0.5, 0.5}, 0.3}}, 17);
    nan.at(13, 8) = std::numeric_limits<double>::quiet_NaN();
    nan.at(8, 3) = std::numeric_limits<double>::infinity();
    md << contour_row("a NaN and an Inf corner on a circle's path", nan, 1.0,
                      "8 cells skipped, the loop left open there (2 open polylines)");
    md << contour_row("huge radius 1e3 (all inside)", kit::sample_metaballs({{{0.5, 0.5}, 1e3}}, 9),
                      1.0, "nothing");
    md << contour_row("radius 1e160: r^2 overflows to Inf",
                      kit::sample_metaballs({{{0.5, 0.5}, 1e160}}, 9), 1.0,
                      "every cell skipped, said so");
    md << contour_row("an empty grid (0 x 0)", kit::Grid2{}, 1.0, "error naming the size");
    // Odd sizes, far, tiny, degenerate parameters: the circle of radius 0.3 (f = 1 on it) sampled
    // on grids that are not square, placed far from the origin or made tiny.
    auto circle = [](int nx, int ny) {
        kit::Grid2 g;
        g.nx = nx, g.ny = ny;
        for (int y = 0; y < ny; ++y)
            for (int x = 0; x < nx; ++x) {
                kit::dvec2 p(double(x) / (nx - 1), double(y) / (ny - 1));
                g.values.push_back(0.09 / std::max(dot(p - 0.5, p - 0.5), 1e-12));
            }
        return g;
    };
    md << contour_row("odd sizes: a 3 x 17 grid (not square, 2 cells wide)", circle(3, 17), 1.0,
                      "one closed loop");
    md << contour_row("odd sizes: a 1000 x 2 grid (one row of cells)", circle(1000, 2), 1.0,
                      "nothing: the circle lies between the two rows of corners, none inside");
    md << contour_row(
        "far from the origin: corner (0, 0) at (1e6, 1e6), spacing 1/16", circle(17, 17), 1.0,
        "one closed loop (points in double: spacing 1/16 is far above double's 1e-10 at 1e6)",
        kit::dvec2(1e6), kit::dvec2(1.0 / 16));
    md << contour_row("tiny: spacing 1e-300", circle(17, 17), 1.0, "one closed loop",
                      kit::dvec2(0.0), kit::dvec2(1e-300));
    md << contour_row("degenerate: iso NaN", circle(9, 9), std::numeric_limits<double>::quiet_NaN(),
                      "error naming the iso");
    md << contour_row("degenerate: spacing 0", circle(9, 9), 1.0, "error naming the spacing",
                      kit::dvec2(0.0), kit::dvec2(0.0));
    std::string neg;
    try {
        kit::sample_metaballs({{{0.5, 0.5}, -0.1}}, 9);
    } catch (const std::exception& e) { neg = e.what(); }
    md << "| a negative radius (engine) | error: " << neg << " | error naming the ball |\n";
    std::string yours;
    std::string missing = kit::unfinished_task([&] {
        try {
            metaball({0, 0}, {{{0, 0}, -1.0f}});
            yours = "**no error**";
        } catch (const std::invalid_argument& e) { yours = std::string("error: ") + e.what(); }
    });
    md << "| a negative radius (your lab04.t1) | "
       << (missing.empty() ? yours : missing + " not implemented yet")
       << " | error naming the ball |\n";
    // Balls smaller than a cell: which components does a coarse grid lose?
    Setup tiny = make_setup("tiny", "", 1.0, 16);
    kit::Grid2 g = tiny.corners(engine_parts());
    std::string lost;
    for (size_t i = 0; i < tiny.balls.size(); ++i) {
        bool caught = false;  // any inside corner within the ball's own radius of its centre?
        for (int iy = 0; iy <= tiny.cells; ++iy)
            for (int ix = 0; ix <= tiny.cells; ++ix)
                caught |= g.at(ix, iy) >= 1.0 &&
                          glm::length(kit::dvec2(tiny.corner(ix, iy)) - tiny.balls[i].c) <=
                              tiny.balls[i].r * 1.5;
        if (!caught)
            lost += (lost.empty() ? "" : ", ") + std::to_string(i) + " (r " + fmt(tiny.balls[i].r) +
                    ")";
    }
    kit::Contour c = kit::contour_grid(
        g, {1.0, tiny.lo, kit::dvec2(tiny.h()), kit::ContourMethod::interpolated, 0});
    md << "| balls smaller than a cell (set 'tiny', 16 cells, h = " << fmt(tiny.h()) << ") | "
       << kit::join_segments(c).size() << " components found; lost: balls "
       << (lost.empty() ? "none" : lost) << " | the lost ones reported, not silent |\n\n"
       << "A component is lost when no grid corner falls inside it: marching squares only sees "
          "the corners. Refining until h is below the smallest radius brings them back.\n\n";
    return md.str();
}

}  // namespace

int run_report(const kit::LabOptions& o) {
    std::filesystem::create_directories(o.out);
    kit::Sweep sweep{"Lab 04: marching squares on the peers' 8 balls",
                     "max distance to the true iso-line",
                     "domain units",
                     "cells",
                     {}};
    std::string md =
        "# Lab 04 — 2D metaballs and marching squares: report\n\n" + sweep_section(o, sweep);
    kit::progress(3, 3, "the stiff cases");
    md += stiff_section();
    kit::write_sweep(o.out + "/lab04_sweep", sweep);
    md += "Data: [lab04_convergence.csv](lab04_convergence.csv), "
          "[lab04_sweep.csv](lab04_sweep.csv).\n";
    std::ofstream(o.out + "/lab04_report.md") << md;
    std::cout << "lab04: report written to " << o.out << "/lab04_report.md\n";
    return 0;
}

}  // namespace lab04
