// Lab 03 — the --report: the angular error of your normals against h in float (and of the same
// formulas in double), where the best h lies and how it compares with machine epsilon; error
// against run time at the best h; and the stiff cases the guards and the step choice are for.
//
// Sections: sample points · error against h · error against run time · stiff cases
#include "report.hpp"

#include "views.hpp"

#include "kit/trace_health.hpp"
#include "kit/exactness.hpp"
#include "kit/measure.hpp"
#include "kit/scenes.hpp"
#include "kit/sdf.hpp"
#include "kit/task.hpp"
#include "kit/trace.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

namespace lab03 {

namespace {

using kit::fmt;

using namespace kit;

constexpr double kNoDirectionDeg = 90;  // "no direction" counts as a random direction: 90 deg off
const double kEpsF = std::numeric_limits<float>::epsilon(),
             kEpsD = std::numeric_limits<double>::epsilon();

std::string unfinished_of(FdMethod m) {
    return unfinished_task([&] {
        student_normal(
            m, [](vec3 p) { return kit::sdf::sdSphere(p, 1.0f); }, vec3(1, 0, 0), 1e-3f);
    });
}

double percentile(std::vector<double> v, double q) {
    if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
    size_t k = std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5));
    std::nth_element(v.begin(), v.begin() + long(k), v.end());
    return v[k];
}
double mean(const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? 0 : s / double(v.size());
}

// --- sample points: where the engine's rays hit the classic scene
// ---------------------------------

struct Sample {
    vec3 p;
    dvec3 exact;  // the exact normal at p, in double
};

std::vector<Sample> scene_samples(const Program& prog, Camera cam, int w, int h,
                                  kit::TraceHealth* counted = nullptr) {
    cam.width = w, cam.height = h;
    TraceSettings ts;
    ts.shade = false, ts.epsilon = kit::scene_epsilon(cam);  // relative to the scene's size
    TraceImages t = render(prog, cam, ts);
    const kit::TraceHealth health =
        kit::trace_health(t, ts, cam);  // say it when the picture is wrong
    std::cout << "lab03: traced frame " << w << "x" << h << ": " << health.summary() << "\n"
              << (health.ok() ? "" : "lab03: " + health.hint() + "\n");
    if (counted) *counted = health;
    std::vector<Sample> out;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (t.reason.at(x, y) != float(int(StopReason::hit))) continue;
            vec3 p = cam.ray(float(x) + 0.5f, float(y) + 0.5f).at(t.depth.at(x, y));
            std::optional<dvec3> n = unit_or_none(gradient(prog, dvec3(p)).d);
            if (n) out.push_back({p, *n});
        }
    return out;
}

struct Curve {
    std::string name;
    FdMethod method;
    bool dbl;
    std::vector<double> h, median, mean_err, p90, none_fraction;
    size_t best = 0;
};

template <class F>
void measure_point(Curve& c, double h, const std::vector<Sample>& samples, const F& normal_at) {
    std::vector<double> err;
    long none = 0;
    for (const Sample& s : samples) {
        std::optional<dvec3> n = normal_at(s, h);
        if (!n) ++none;
        err.push_back(n ? angle_deg(*n, s.exact) : kNoDirectionDeg);
    }
    c.h.push_back(h);
    c.median.push_back(percentile(err, 0.5));
    c.p90.push_back(percentile(err, 0.9));
    c.mean_err.push_back(mean(err));
    c.none_fraction.push_back(double(none) / double(samples.size()));
    if (c.median.back() < c.median[c.best]) c.best = c.median.size() - 1;
}

// --- error against h
// -------------------------------------------------------------------------------

std::string h_section(const std::string& out, const Program& prog,
                      const std::vector<Sample>& samples, bool quick, std::vector<Curve>& curves,
                      double scale) {
    std::ostringstream md;
    md << "## Error against h\n\n"
       << samples.size()
       << " points where the engine's rays hit the classic scene (sphere, box, torus), "
          "each normal estimated with step h and compared with the exact normal (dual numbers, in "
          "double). "
          "Error: the median angle over the points, in degrees (a \"no direction\" answer counts "
          "as "
       << kNoDirectionDeg
       << "). Float: your functions; double: the same formulas in double "
          "(kit::fd_normal on the scene evaluated in double).\n\n";
    const int per_decade = quick ? 2 : 4;
    for (FdMethod m : kMethods)
        for (bool dbl : {false, true}) {
            std::string unfinished = dbl ? "" : unfinished_of(m);
            if (!unfinished.empty()) {
                md << "- " << fd_method_name(m) << " (float): " << unfinished
                   << " is not implemented yet\n";
                continue;
            }
            Curve c{std::string(fd_method_name(m)) + (dbl ? " (double)" : " (float)"),
                    m,
                    dbl,
                    {},
                    {},
                    {},
                    {},
                    {},
                    0};
            Sdf f = prog;
            DoubleProgram fd{&prog};
            for (int e = 0; e <= 13 * per_decade; ++e) {
                double h = std::pow(10.0, -double(e) / per_decade);
                if (dbl)
                    measure_point(c, h, samples, [&](const Sample& s, double hh) {
                        return fd_normal(m, fd, dvec3(s.p), hh);
                    });
                else if (h >= 1e-10)
                    measure_point(c, h, samples,
                                  [&](const Sample& s, double hh) -> std::optional<dvec3> {
                                      Normal n = student_normal(m, f, s.p, float(hh));
                                      return n ? std::optional<dvec3>(dvec3(*n)) : std::nullopt;
                                  });
            }
            curves.push_back(c);
        }
    md << "\n![median angular error against h, log-log](lab03_error_h.png)\n\n";
    PlotSpec plot{"Normal error against the step h",
                  "h (scene units)",
                  "median angular error (degrees)",
                  true,
                  true,
                  {}};
    Series best{"best h of each curve"};
    best.line = false;
    for (const Curve& c : curves) {
        Series s{c.name};
        s.x = c.h, s.y = c.median;
        for (double& y : s.y) y = std::max(y, 1e-12);
        plot.series.push_back(s);
        best.x.push_back(c.h[c.best]), best.y.push_back(std::max(c.median[c.best], 1e-12));
    }
    plot.series.push_back(best);
    write_plot(out + "/lab03_error_h", plot);
    std::ofstream csv(out + "/lab03_error_h.csv");
    csv << "method,precision,h,median_deg,mean_deg,p90_deg,no_direction_fraction\n";
    for (const Curve& c : curves)
        for (size_t i = 0; i < c.h.size(); ++i)
            csv << fd_method_name(c.method) << ',' << (c.dbl ? "double" : "float") << ',' << c.h[i]
                << ',' << c.median[i] << ',' << c.mean_err[i] << ',' << c.p90[i] << ','
                << c.none_fraction[i] << "\n";
    md << "The right-hand side falls with h (truncation: slope 2 for central, 1 for forward and "
          "the "
          "tetrahedron, whose four corners all have k.x k.y k.z = 1 and so keep an O(h) term); the "
          "left-hand side rises as h shrinks (rounding: p + h e_i is rounded to a float and f is "
          "computed to about eps |p|, so the difference carries an error ~ eps |p| / h). The best "
          "h "
          "balances the two. The estimate from machine epsilon: h ~ eps^(1/3) s for central "
          "(error ~ h^2 + eps s / h), h ~ eps^(1/2) s for forward and tetrahedron (error ~ h + eps "
          "s / h), with the scale s = "
       << fmt(scale, "%.2f") << " (the RMS |p| of the points).\n\n"
       << "| method | precision | best h (measured) | median error there (deg) | p90 there (deg) | "
          "estimate from eps | measured / estimate |\n"
          "|---|---|---|---|---|---|---|\n";
    for (const Curve& c : curves) {
        double eps = c.dbl ? kEpsD : kEpsF;
        double est = (c.method == FdMethod::central ? std::cbrt(eps) : std::sqrt(eps)) * scale;
        md << "| " << fd_method_name(c.method) << " | " << (c.dbl ? "double" : "float") << " | "
           << fmt(c.h[c.best]) << " | " << fmt(c.median[c.best]) << " | " << fmt(c.p90[c.best])
           << " | " << fmt(est) << " | " << fmt(c.h[c.best] / est, "%.2g") << " |\n";
    }
    md << "\nThe measured best h sits within a factor of about 3 below the estimate (the constants "
          "of the error terms, the curvature against the rounding of |p|, are not 1); the grid of "
          "h is "
       << (quick ? "half" : "quarter")
       << " decades. At the best h the box faces (flat: no truncation "
          "at all) are already at the rounding floor, so the median is set by the sphere and the "
          "torus. "
          "Data: [lab03_error_h.csv](lab03_error_h.csv).\n\n";
    return md.str();
}

// --- error against run time at the best h
// -------------------------------------------------------------

std::string time_section(const std::string& out, const Program& prog,
                         const std::vector<Sample>& samples, const std::vector<Curve>& curves) {
    Sweep sweep{"Lab 03: normal error against time per normal",
                "median angle to the exact normal",
                "degrees",
                "SDF evaluations per normal",
                {}};
    std::ostringstream md;
    md << "## Error against run time\n\nEach method at its best float h: the time of one normal "
          "(median of repeated runs over all "
       << samples.size()
       << " points) and the SDF evaluations it "
          "made (counted). Your functions are called through `std::function` (as a student's would "
          "be); "
          "the engine's `fd_normal` and the exact normal by dual numbers call the compiled scene "
          "directly.\n\n";
    std::vector<vec3> ps;
    for (const Sample& s : samples) ps.push_back(s.p);
    auto add = [&](const std::string& name, double h, double err, double err_mean,
                   const std::function<void(const Sdf&)>& run) {
        long calls = 0;
        Sdf counting = [&](vec3 p) { return ++calls, prog.eval(p); };
        run(counting);
        Sdf plain = prog;
        Timing t = time_runs([&] { run(plain); }, 3, 15, 0.3);
        SweepRow r;
        r.method = name, r.parameter = "h", r.value = h, r.error = err, r.error_mean = err_mean;
        r.time = {t.median_s / double(ps.size()), t.min_s / double(ps.size()), t.repeats};
        r.work = double(calls) / double(ps.size());
        r.note = "per normal";
        sweep.rows.push_back(r);
    };
    for (FdMethod m : kMethods) {
        // The best float h of your curve; without it (task unfinished) the estimate's h, scaled
        // by the 0.3 the engine's curves show.
        const Curve* mine = nullptr;
        for (const Curve& c : curves)
            if (!c.dbl && c.method == m) mine = &c;
        double eps = std::numeric_limits<float>::epsilon(), scale = 2.0;
        float h =
            mine ? float(mine->h[mine->best])
                 : float(0.3 * scale * (m == FdMethod::central ? std::cbrt(eps) : std::sqrt(eps)));
        if (mine)
            add(std::string("your ") + fd_method_name(m), h, mine->median[mine->best],
                mine->mean_err[mine->best], [&](const Sdf& f) {
                    for (vec3 p : ps) (void)student_normal(m, f, p, h);
                });
        // The engine's version, the scene called without std::function.
        std::vector<double> err;
        for (const Sample& s : samples) {
            std::optional<vec3> n = fd_normal(m, prog, s.p, h);
            err.push_back(n ? angle_deg(dvec3(*n), s.exact) : kNoDirectionDeg);
        }
        Timing t = time_runs(
            [&] {
                for (vec3 p : ps) (void)fd_normal(m, prog, p, h);
            },
            3, 15, 0.3);
        SweepRow r;
        r.method = std::string("engine ") + fd_method_name(m), r.parameter = "h", r.value = h;
        r.error = percentile(err, 0.5), r.error_mean = mean(err);
        r.time = {t.median_s / double(ps.size()), t.min_s / double(ps.size()), t.repeats};
        r.work = fd_evaluations(m),
        r.note = mine ? "per normal" : "per normal (h from the estimate)";
        sweep.rows.push_back(r);
    }
    {
        std::vector<double> err;
        for (const Sample& s : samples) {
            std::optional<vec3> n = exact_normal(prog, s.p);
            err.push_back(n ? angle_deg(dvec3(*n), s.exact) : kNoDirectionDeg);
        }
        Timing t = time_runs(
            [&] {
                for (vec3 p : ps) (void)exact_normal(prog, p);
            },
            3, 15, 0.3);
        SweepRow r;
        r.method = "exact (dual numbers, float)", r.parameter = "h", r.value = 0;
        r.error = std::max(percentile(err, 0.5), 1e-9), r.error_mean = mean(err);
        r.time = {t.median_s / double(ps.size()), t.min_s / double(ps.size()), t.repeats};
        r.work = 1, r.note = "one evaluation with duals (4 numbers per value)";
        sweep.rows.push_back(r);
    }
    write_sweep(out + "/lab03_sweep", sweep);
    md << sweep_markdown(sweep)
       << "\n![error against time per normal](lab03_sweep.png)\n\nThe exact normal by dual numbers "
          "costs one evaluation carrying 4 numbers per value (about 3 to 4 plain evaluations) and "
          "has "
          "only float rounding error (~1e-5 deg): it is what every error here is measured against. "
          "Data: [lab03_sweep.csv](lab03_sweep.csv).\n\n";
    return md.str();
}

// --- stiff cases
// -----------------------------------------------------------------------------------

std::string result_text(const Normal& n, dvec3 exact) {
    if (!n) return "no direction";
    return fmt(angle_deg(dvec3(*n), exact), "%.3g") + " deg";
}

std::string stiff_section(const std::string& out) {
    std::ostringstream md;
    md << "## Stiff and extreme cases\n\n";
    std::string unfinished[3];
    for (int i = 0; i < 3; ++i) unfinished[i] = unfinished_of(kMethods[i]);
    auto cell = [&](int i, const std::function<std::string()>& f) {
        return unfinished[i].empty() ? f() : unfinished[i] + " not implemented";
    };
    Sdf sphere = [](vec3 p) { return sdf::sdSphere(p - vec3(-2, 0, 0), 1.0f); };

    // 1. h at and below float resolution; h far too large.
    vec3 p = vec3(-2, 0, 0) + normalize(vec3(0.6f, 0.8f, 0.3f));
    dvec3 exact = glm::normalize(dvec3(p) - dvec3(-2, 0, 0));
    md << "### h at and below float resolution, and far too large\n\nA point on the unit sphere "
          "centred (-2, 0, 0) (|p| ~ 1.6, float spacing there 1.2e-7 to 2.4e-7). Below half the "
          "spacing "
          "p + h e_i rounds back to p: every difference is 0 and the answer must be \"no "
          "direction\"; "
          "near the spacing the differences are a few ulps: garbage directions. At h comparable to "
          "the "
          "radius the samples no longer see the sphere near p.\n\n"
       << "| h | central | forward | tetrahedron |\n|---|---|---|---|\n";
    for (double h : {1e-9, 3e-8, 1e-7, 3e-7, 1e-6, 1e-3, 0.1, 0.5, 1.0, 3.0}) {
        md << "| " << fmt(h, "%g");
        for (int i = 0; i < 3; ++i)
            md << " | " << cell(i, [&] {
                return result_text(student_normal(kMethods[i], sphere, p, float(h)), exact);
            });
        md << " |\n";
    }
    md << "\nNone of these is a NaN: a zero or non-finite gradient is reported as no "
          "direction.\n\n";

    // 2. Kinks: the width of the band of wrong normals around a box edge and a union seam.
    auto box = [](vec3 q) { return sdf::sdBox(q, vec3(0.75f)); };
    auto seam = [](vec3 q) {
        return sdf::opUnion(sdf::sdSphere(q - vec3(-0.6f, 0, 0), 1.0f),
                            sdf::sdSphere(q - vec3(0.6f, 0, 0), 1.0f));
    };
    const float theta0 = std::acos(0.6f);  // where the two spheres meet
    // Surface points at signed arc length s from the kink, and the exact normal there.
    auto box_point = [](float s) {
        return s < 0 ? vec3(0.75f + s, 0.75f, 0.2f) : vec3(0.75f, 0.75f - s, 0.2f);
    };
    auto box_normal = [](float s) { return s < 0 ? dvec3(0, 1, 0) : dvec3(1, 0, 0); };
    auto seam_point = [=](float s) {
        float t = theta0 + std::abs(s);
        return s < 0 ? vec3(-0.6f + std::cos(t), std::sin(t), 0)
                     : vec3(0.6f - std::cos(t), std::sin(t), 0);
    };
    auto seam_normal = [=](float s) {
        double t = theta0 + std::abs(s);
        return s < 0 ? dvec3(std::cos(t), std::sin(t), 0) : dvec3(-std::cos(t), std::sin(t), 0);
    };
    md << "### Edges, corners and seams: how wide is the band of wrong normals?\n\nWalking along "
          "the "
          "surface across a kink (the edge of the box 0.75^3, the seam where two unit spheres 1.2 "
          "apart "
          "meet; s = signed distance along the surface from it), a normal is wrong "
          "(> 5 deg) wherever a sample point reaches across the kink. The band's width, measured "
          "in "
          "steps of h/100 out to 4 h on each side:\n\n"
       << "| h | edge, central | edge, forward | edge, tetrahedron | seam, central | seam, forward "
          "| seam, tetrahedron |\n"
          "|---|---|---|---|---|---|---|\n";
    std::ofstream csv(out + "/lab03_kink_band.csv");
    csv << "kink,method,h,band_width\n";
    for (double h : {1e-1, 1e-2, 1e-3, 1e-4}) {
        md << "| " << fmt(h, "%g");
        for (int kink = 0; kink < 2; ++kink)
            for (int i = 0; i < 3; ++i)
                md << " | " << cell(i, [&] {
                    Sdf f = kink == 0 ? Sdf(box) : Sdf(seam);
                    double width = 0;
                    for (int k = -400; k <= 400; ++k) {
                        float s = float(k) * float(h) / 100.0f;
                        vec3 q = kink == 0 ? box_point(s) : seam_point(s);
                        dvec3 want = kink == 0 ? box_normal(s) : seam_normal(s);
                        Normal n = student_normal(kMethods[i], f, q, float(h));
                        if (!n || angle_deg(dvec3(*n), want) > 5.0) width += h / 100.0;
                    }
                    csv << (kink == 0 ? "box edge" : "union seam") << ','
                        << fd_method_name(kMethods[i]) << ',' << h << ',' << width << "\n";
                    return fmt(width, "%.2g") + " (" + fmt(width / h, "%.2g") + " h)";
                });
        md << " |\n";
    }
    md << "\nThe band shrinks in proportion to h: a kink is seen at the scale of the step, which "
          "is "
          "why a large h rounds edges away (see the h = 0.1 error figure) and why a small h is no "
          "cure for rounding elsewhere. On the kink itself central differences give the bisector "
          "of "
          "the two faces, a unit vector, never a NaN. Data: "
          "[lab03_kink_band.csv](lab03_kink_band.csv).\n\n";

    // 3. The centre of a sphere.
    md << "### The centre of a sphere (zero gradient)\n\n| sphere | method | answer at the centre, "
          "h = 1e-3 | \\|g\\| / 2h (central) |\n|---|---|---|---|\n";
    for (vec3 c : {vec3(0.0f), vec3(-2, 0, 0)}) {
        Sdf f = [c](vec3 q) { return sdf::sdSphere(q - c, 1.0f); };
        vec3 g(0.0f);
        for (int a = 0; a < 3; ++a) {
            vec3 e(0.0f);
            e[a] = 1e-3f;
            g[a] = f(c + e) - f(c - e);
        }
        for (int i = 0; i < 3; ++i)
            md << "| centred (" << fmt(c.x, "%g") << ", 0, 0) | " << fd_method_name(kMethods[i])
               << " | "
               << cell(i,
                       [&] {
                           Normal n = student_normal(kMethods[i], f, c, 1e-3f);
                           return n ? "(" + fmt(n->x, "%.4f") + ", " + fmt(n->y, "%.4f") + ", " +
                                          fmt(n->z, "%.4f") + ")"
                                    : std::string("no direction");
                       })
               << " | " << (i == 0 ? fmt(length(g) / 2e-3f) : std::string()) << " |\n";
    }
    md << "\nThe exact gradient of length(p - c) - r at its centre has no direction. At the origin "
          "central differences and the tetrahedron see the same value on every side and say so; "
          "forward "
          "differences step only towards +x, +y, +z and answer (1, 1, 1)/sqrt 3, a confident wrong "
          "normal: their axis bias. Centred at (-2, 0, 0), p - c is rounded differently on the two "
          "sides "
          "(-2 + h and -2 - h are not equally far from floats), so even central differences find a "
          "\"direction\" in rounding noise: |g| / 2h, about 1 for a distance, is tiny there. "
          "Checking "
          "|g| / 2h against 1 would catch it for a distance, but not for a field that is no "
          "distance.\n\n";

    // 4. Far from the origin.
    md << "### A torus far from the origin: h must grow with |p|\n\nA point on the tube of a torus "
          "(R = 1, r = 0.35) centred (D, 0, 0), 60 degrees around the tube, central differences. A "
          "fixed "
          "h (5e-3, the best near the origin) falls below the float spacing at |p| = 1e4; h "
          "proportional "
          "to |p| is far too large for a tube of radius 0.35. `kit::step_for_point(m, p, r)` "
          "balances "
          "rounding ~ eps |p| / h against truncation ~ h^2 / r^2: h = (eps |p| r^2)^(1/3), with r "
          "= 1 "
          "(a scene of unit-size features) and with r = 0.35 (the tube's radius of curvature).\n\n"
       << "| D | float spacing at D | fixed h = 5e-3 | h = 5e-3 \\|p\\| | balanced, r = 1 | "
          "balanced, r = 0.35 | best h found (quarter decades) |\n|---|---|---|---|---|---|---|\n";
    for (double D : {1.0, 1e2, 1e4}) {
        vec3 c(float(D), 0, 0);
        const float a = radians(60.0f);
        vec3 q = c + vec3(1.0f + 0.35f * std::cos(a), 0.35f * std::sin(a), 0.0f);
        dvec3 d = dvec3(q) - dvec3(c);  // the exact normal of the float point q, in double
        dvec3 core(glm::normalize(dvec2(d.x, d.z)).x, 0, glm::normalize(dvec2(d.x, d.z)).y);
        dvec3 want = glm::normalize(d - core);
        Sdf f = [c](vec3 x) { return sdf::sdTorus(x - c, vec2(1.0f, 0.35f)); };
        float hb = step_for_point(FdMethod::central, q),
              ht = step_for_point(FdMethod::central, q, 0.35f);
        md << "| " << fmt(D, "%g") << " | " << fmt(std::nextafter(float(D), INFINITY) - float(D))
           << " | " << cell(0, [&] { return result_text(normal_central(f, q, 5e-3f), want); })
           << " | "
           << cell(0, [&] { return result_text(normal_central(f, q, 5e-3f * length(q)), want); })
           << " | "
           << cell(0,
                   [&] {
                       return result_text(normal_central(f, q, hb), want) + " (h = " + fmt(hb) +
                              ")";
                   })
           << " | "
           << cell(0,
                   [&] {
                       return result_text(normal_central(f, q, ht), want) + " (h = " + fmt(ht) +
                              ")";
                   })
           << " | "
           << cell(0,
                   [&] {
                       double best = 1e9, best_h = 0;
                       for (int e = 0; e <= 32; ++e) {
                           float h = std::pow(10.0f, -float(e) / 4.0f);
                           Normal n = normal_central(f, q, h);
                           double err = n ? angle_deg(dvec3(*n), want) : kNoDirectionDeg;
                           if (err < best) best = err, best_h = h;
                       }
                       return fmt(best, "%.3g") + " deg at h = " + fmt(best_h);
                   })
           << " |\n";
    }
    md << "\nOnly x is large here, so only the x steps are rounded: p + h e_x lands on the float "
          "grid "
          "of spacing eps |p|, the step actually taken differs from h, and g_x is off by that "
          "ratio. "
          "With the tube's own radius the balanced step lands on the h found by search at every "
          "distance (the error at one point scatters by a few times with how p + h happens to "
          "round). "
          "Keep scenes near the origin (or move the origin to the camera).\n\n";

    // 5. Fields that are not distances.
    md << "### Fields that are not distances: metaballs and a smooth blend\n\nSurface points of "
          "each "
          "field (Newton steps along the exact gradient), central differences with h = 1e-3. |grad "
          "f| is "
          "far from 1, so g / (2h) is no distance gradient, but its direction is still the "
          "normal.\n\n"
       << "| field | \\|grad f\\| on the surface (min to max) | central: median error | max error "
          "|\n|---|---|---|---|\n";
    auto meta = [](auto q) {
        auto d1 = q - vec3(-0.5f, 0, 0), d2 = q - vec3(0.6f, 0.2f, 0),
             d3 = q - vec3(0, -0.5f, 0.3f);
        return 1.0f - 0.36f / dot(d1, d1) - 0.25f / dot(d2, d2) - 0.16f / dot(d3, d3);
    };
    const Program blend(
        kit::smooth_unite(0.8f, {kit::translate({-0.5f, 0, 0}, kit::sphere(0.6f)),
                                 kit::translate({0.5f, 0.1f, 0}, kit::sphere(0.5f))}));
    auto field_row = [&](const char* name, auto field) {
        Random rng(9);
        std::vector<double> err, mag;
        for (int i = 0; i < 300; ++i) {
            vec3 q = rng.in_box(vec3(-1.5f), vec3(1.5f));
            for (int k = 0; k < 20; ++k) {
                Dual3 g = gradient(field, q);
                float gg = dot(g.d, g.d);
                if (!(gg > 0) || !std::isfinite(g.v)) break;
                q -= g.v * g.d / gg;
            }
            Dual3d g = gradient(field, dvec3(q));
            if (std::abs(g.v) > 1e-5 || !(glm::length(g.d) > 0)) continue;
            mag.push_back(glm::length(g.d));
            if (unfinished[0].empty()) {
                Normal n = normal_central(Sdf([&](vec3 x) { return float(field(x)); }), q, 1e-3f);
                err.push_back(n ? angle_deg(dvec3(*n), glm::normalize(g.d)) : kNoDirectionDeg);
            }
        }
        md << "| " << name << " | " << fmt(percentile(mag, 0)) << " to " << fmt(percentile(mag, 1))
           << " | "
           << (unfinished[0].empty() ? fmt(percentile(err, 0.5)) + " deg"
                                     : unfinished[0] + " not implemented")
           << " | " << (unfinished[0].empty() ? fmt(percentile(err, 1)) + " deg" : "") << " |\n";
    };
    field_row("metaballs 1 - sum r^2 / |p - c|^2", meta);
    field_row("smooth union of two spheres, k = 0.8", blend);
    md << "\nOnly the direction is meaningful for such fields, and normalising is what makes the "
          "estimate usable; the exact gradient comes from the same generic lambda, differentiated "
          "with dual numbers.\n\n";
    return md.str();
}

// --- the stiff-case matrix: each category, what was measured, what the lab does -------------
std::string matrix_section() {
    std::ostringstream md;
    md << "## Stiff-case matrix\n\nEach kind of stiff input, measured here with your "
          "normal_central (lab03.t1), with what the lab does about it and the test that checks "
          "it.\n\n"
       << "| category | case | measured | what the lab does | checked by |\n"
          "|---|---|---|---|---|\n";
    const std::string t1 = unfinished_of(FdMethod::central);
    auto yours = [&](const std::function<std::string()>& f) {
        return t1.empty() ? f() : t1 + " not implemented";
    };
    // A point 60 degrees around the tube of a torus (R, r = 0.35 R) centred c; its exact normal.
    auto torus_case = [&](vec3 c, float R, const std::vector<float>& steps) {
        const float r = 0.35f * R, a = radians(60.0f);
        const vec3 q = c + vec3(R + r * std::cos(a), r * std::sin(a), 0.0f);
        const dvec3 d = dvec3(q) - dvec3(c), core(R * glm::normalize(dvec2(d.x, d.z)).x, 0,
                                                  R * glm::normalize(dvec2(d.x, d.z)).y);
        const dvec3 want = glm::normalize(d - core);
        Sdf f = [c, R, r](vec3 x) { return sdf::sdTorus(x - c, vec2(R, r)); };
        std::string out;
        for (float h : steps)
            out += (out.empty() ? "" : "; ") + std::string("h = ") + fmt(h, "%.2g") + ": " +
                   result_text(normal_central(f, q, h), want);
        return out;
    };
    const vec3 far(1e4f, 0, 0);
    const float far_q = 1e4f + 1.0f;
    md << "| far from the origin | torus (R = 1, r = 0.35) at (1e4, 0, 0); h = 5e-3, then "
          "`step_for_point(central, p, r)` | "
       << yours([&] {
              return torus_case(
                  far, 1.0f, {5e-3f, step_for_point(FdMethod::central, vec3(far_q, 0, 0), 0.35f)});
          })
       << " | h from `kit::step_for_point(m, p, r)` (the section above) | lab03.t1 \"stiff: box "
          "edges and corners, 1e4 from the origin\" |\n";
    const float tiny_r = 0.35e-4f;
    md << "| tiny | the same torus x 1e-4 at the origin; the same two steps | " << yours([&] {
        return torus_case(vec3(0), 1e-4f,
                          {5e-3f, step_for_point(FdMethod::central, vec3(1.2e-4f, 0, 0), tiny_r)});
    })
       << " | a step larger than the shape sees another shape: h must scale with the feature "
          "(step_for_point with r) | kit \"fd_normal: stiff cases\" |\n";
    // Grazing: the floor seen at 0.5 degrees, hits as the window traces them.
    const Scene graze = kit::grazing_floor(160, 90);
    TraceHealth gh;
    const Program floor(graze.root);
    std::vector<Sample> hits = scene_samples(floor, graze.camera, 160, 90, &gh);
    md << "| grazing | " << graze.name << ", traced (" << gh.budget << " of " << gh.pixels
       << " pixels spent the budget) | " << yours([&] {
              double worst = 0;
              long none = 0;
              for (const Sample& h : hits) {
                  Normal n = normal_central(Sdf([&](vec3 p) { return floor.eval(p); }), h.p, 1e-3f);
                  if (!n) ++none;
                  else worst = std::max(worst, angle_deg(dvec3(*n), h.exact));
              }
              return std::to_string(hits.size()) + " hits, largest error " + fmt(worst, "%.3g") +
                     " deg, " + std::to_string(none) + " without a direction";
          })
       << " | a distance's gradient is the same just off the surface: grazing hits get good "
          "normals; the tracer's count and hint say what is missing | kit \"trace health: "
          "grazing rays\" |\n";
    const vec3 p = normalize(vec3(0.6f, 0.8f, 0.3f));
    md << "| NaN in the field | unit sphere, NaN beyond x = " << fmt(p.x + 5e-4f, "%.4g")
       << " (one of the six samples), h = 1e-3 | " << yours([&] {
              Sdf f = [&](vec3 q) {
                  return q.x > p.x + 5e-4f ? std::numeric_limits<float>::quiet_NaN()
                                           : sdf::sdSphere(q, 1.0f);
              };
              Normal n = normal_central(f, p, 1e-3f);
              return n ? "(" + fmt(n->x) + ", " + fmt(n->y) + ", " + fmt(n->z) + ")"
                       : std::string("no direction");
          })
       << " | no direction, never a NaN in the vector | lab03.t1 \"stiff: ... for NaN\" |\n";
    md << "| plateaus | max(sphere, -0.5) at (0.2, 0, 0), where it is flat | " << yours([&] {
        Sdf f = [](vec3 q) { return std::max(sdf::sdSphere(q, 1.0f), -0.5f); };
        Normal n = normal_central(f, vec3(0.2f, 0, 0), 1e-3f);
        return n ? std::string("a direction") : std::string("no direction");
    })
       << " | no direction (all differences 0), as at a sphere's centre | lab03.t1 \"stiff: no "
          "direction at a sphere's centre\"; kit \"fd_normal: stiff cases\" |\n";
    md << "| values exactly at iso | does not apply | the normal is asked at the surface anyway; "
          "its value there (0) is never divided by | – | – |\n"
       << "| odd grid sizes | does not apply | Lab 03 samples no grid | – | – |\n";
    md << "| degenerate parameters | h = 0, -1e-3, NaN, Inf | " << yours([&] {
        std::string out;
        for (float h : {0.0f, -1e-3f, std::numeric_limits<float>::quiet_NaN(),
                        std::numeric_limits<float>::infinity()}) {
            std::string r;
            try {
                Normal n = normal_central([](vec3 q) { return sdf::sdSphere(q, 1.0f); }, p, h);
                r = n ? "a direction" : "no direction";
            } catch (const std::invalid_argument& e) { r = "error"; }
            out += (out.empty() ? "" : ", ") + fmt(h, "%g") + ": " + r;
        }
        return out;
    }) << " | an error naming h | lab03.t1, t2 \"stiff: ... h <= 0\" |\n\n";
    return md.str();
}

}  // namespace

int run_report(const LabOptions& o) {
    std::filesystem::create_directories(o.out);
    Scene scene = builtin_scene("classic");
    Program prog(scene.root);
    progress(1, 4, "sampling points on the classic scene");
    kit::TraceHealth health;
    std::vector<Sample> samples =
        scene_samples(prog, scene.camera, o.quick ? 96 : 192, o.quick ? 54 : 108, &health);
    double scale = 0;
    for (const Sample& s : samples) scale += double(dot(s.p, s.p));
    scale = std::sqrt(scale / double(std::max<size_t>(samples.size(), 1)));
    std::vector<Curve> curves;
    progress(2, 4, "error against h, float and double");
    std::string md = "# Lab 03 — gradient normals: report\n\nThe points are the hits of the "
                     "engine's tracer on the classic "
                     "scene (" +
                     health.summary() + (health.ok() ? "" : "; " + health.hint()) + ").\n\n" +
                     h_section(o.out, prog, samples, o.quick, curves, scale);
    progress(3, 4, "error against run time");
    md += time_section(o.out, prog, samples, curves);
    progress(4, 4, "stiff cases");
    md += stiff_section(o.out);
    md += matrix_section();
    std::ofstream(o.out + "/lab03_report.md") << md;
    std::cout << "lab03: report written to " << o.out << "/lab03_report.md\n";
    return 0;
}

}  // namespace lab03
