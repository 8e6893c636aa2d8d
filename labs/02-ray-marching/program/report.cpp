// Lab 02 — the --report: the sweep of dt (fixed steps), epsilon and the step budget (sphere
// tracing) on the classic scene, measured against exact intersections in double; the stiff cases.
#include "report.hpp"

#include "views.hpp"

#include "kit/figure.hpp"
#include "kit/intersect.hpp"
#include "kit/measure.hpp"
#include "kit/sdf.hpp"
#include "kit/task.hpp"
#include "kit/trace_health.hpp"
#include "kit/scenes.hpp"
#include "kit/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

namespace lab02 {

namespace {

using kit::fmt;

/// t_true of every pixel (double; no_hit for a miss), NaN where the field has no exact form.
kit::Image exact_depth(const Field& f) {
    kit::Image img(f.camera.width, f.camera.height, 1);
    kit::parallel_tiles(img.width, img.height, 16, 0, [&](int x0, int y0, int x1, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x)
                img.at(x, y) = float(t_true(f, f.camera.ray(float(x) + 0.5f, float(y) + 0.5f)));
    });
    return img;
}

struct Error {
    double max = 0, mean = 0;
    long wrong = 0, budget = 0, bad = 0, non_finite = 0, hits = 0;
};
/// |t - t_true| over pixels both call a hit; `wrong`: pixels whose hit or miss differs (a
/// budget-spent pixel counts as a miss, as the GLSL tracer treats it).
Error measure(const Frame& fr, const kit::Image& truth, float t_max) {
    Error e;
    double sum = 0;
    for (size_t i = 0; i < fr.t.pixels.size(); ++i) {
        StopReason r = StopReason(int(fr.reason.pixels[i]));
        bool hit = r == StopReason::hit, true_hit = truth.pixels[i] < t_max;
        e.budget += r == StopReason::budget, e.bad += r == StopReason::bad_value;
        e.non_finite += !std::isfinite(fr.t.pixels[i]);
        if (hit != true_hit) ++e.wrong;
        else if (hit) {
            double err = std::abs(double(fr.t.pixels[i]) - double(truth.pixels[i]));
            e.max = std::max(e.max, err), sum += err, ++e.hits;
        }
    }
    e.mean = e.hits ? sum / double(e.hits) : 0;
    return e;
}

MarchSettings base() {
    MarchSettings s;
    s.t_max = 20.0f, s.epsilon = 1e-4f, s.dt = 0.05f, s.max_steps = 255;
    return s;
}

std::string sweep_section(const LabOptions& o, kit::Sweep& sweep) {
    const int w = o.quick ? 160 : 320, h = o.quick ? 90 : 180;
    Field f = make_field("classic", w, h);
    kit::Image truth = exact_depth(f);
    struct Run {
        std::string method, parameter;
        double value;
        MarchSettings s;
        int kind;  // 0 fixed, 1 sphere, 2 relaxed, 3 footprint
    };
    std::vector<Run> runs;
    std::vector<double> dts = o.quick ? std::vector<double>{0.2, 0.05}
                                      : std::vector<double>{0.4, 0.2, 0.1, 0.05, 0.02, 0.01};
    std::vector<double> epss = o.quick ? std::vector<double>{1e-2, 1e-4}
                                       : std::vector<double>{1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6};
    std::vector<int> budgets =
        o.quick ? std::vector<int>{16, 64} : std::vector<int>{8, 16, 32, 64, 128, 255};
    for (double dt : dts) {
        MarchSettings s = base();
        s.dt = float(dt), s.max_steps = int(std::ceil(s.t_max / s.dt));
        runs.push_back({"fixed steps (lab02.t1)", "dt", dt, s, 0});
    }
    for (double eps : epss) {
        MarchSettings s = base();
        s.epsilon = float(eps);
        runs.push_back({"sphere tracing (lab02.t2)", "epsilon", eps, s, 1});
    }
    for (int b : budgets) {
        MarchSettings s = base();
        s.max_steps = b;
        runs.push_back({"sphere tracing, budget (eps 1e-4)", "max_steps", double(b), s, 1});
    }
    for (double eps : epss) {
        MarchSettings s = base();
        s.epsilon = float(eps), s.omega = 1.6f;
        runs.push_back({"over-relaxed w = 1.6 (lab02.x1)", "epsilon", eps, s, 2});
    }
    std::ostringstream md;
    md << "## Error against run time (classic scene, " << w << "x" << h << ")\n\n"
       << "Error = |t - t_true| over the pixels both call a hit, t_true from exact ray-primitive "
          "intersections in double (kit/intersect.hpp); \"wrong\" = pixels whose hit/miss differs "
          "(a spent budget counts as a miss). t_max = 20; fixed steps get a budget of t_max / dt. "
          "Time: median of repeats of the whole frame with your functions, all cores.\n\n"
       << "| method | parameter | max error | mean error | wrong pixels | budget spent | "
          "evaluations | median time (ms) |\n"
       << "|---|---|---|---|---|---|---|---|\n";
    for (size_t i = 0; i < runs.size(); ++i) {
        const Run& r = runs[i];
        kit::progress(int(i + 1), int(runs.size()),
                      "sweep: " + r.method + " " + r.parameter + " = " + fmt(r.value, "%g"));
        MarchSettings s = r.s;
        Marcher m = [s, k = r.kind](const Sdf& sdf, const Ray& ray) {
            return k == 0   ? fixed_step_march(sdf, ray, s)
                   : k == 1 ? sphere_trace(sdf, ray, s)
                   : k == 2 ? sphere_trace_relaxed(sdf, ray, s)
                            : sphere_trace_footprint(sdf, ray, s);
        };
        Frame fr = trace_frame(f, m);
        if (!fr.unfinished.empty()) {
            md << "| " << r.method << " | " << r.parameter << " = " << fmt(r.value, "%g") << " | "
               << fr.unfinished << " is not implemented yet | | | | | |\n";
            continue;
        }
        Error e = measure(fr, truth, s.t_max);
        kit::Timing t = kit::time_runs([&] { trace_frame(f, m); }, o.quick ? 1 : 3, o.quick ? 3 : 9,
                                       o.quick ? 0.2 : 1.0);
        kit::SweepRow row;
        row.method = r.method, row.parameter = r.parameter, row.value = r.value;
        // The plot shows the mean: the max is set by a few grazing silhouette pixels (see table).
        row.error = e.mean, row.error_mean = e.mean, row.time = t,
        row.work = double(fr.evaluations);
        row.note = "max " + fmt(e.max) + ", " + std::to_string(e.wrong) + " wrong pixels";
        sweep.rows.push_back(row);
        md << "| " << r.method << " | " << r.parameter << " = " << fmt(r.value, "%g") << " | "
           << fmt(e.max) << " | " << fmt(e.mean) << " | " << e.wrong << " | " << e.budget << " | "
           << fr.evaluations << " | " << fmt(t.median_s * 1e3, "%.1f") << " |\n";
    }
    md << "\n![mean error against median time, one curve per method](lab02_sweep.png)\n\n"
          "Fixed steps buy each digit of accuracy with 10 times the steps (error ~ dt); sphere "
          "tracing's steps grow with log(1 / epsilon) on most pixels, so at the same error it is "
          "one to two orders of magnitude faster. Its largest errors sit at silhouettes, where "
          "rays graze the surface and an epsilon-close point is far along the ray.\n\n";
    return md.str();
}

// --- stiff and extreme cases -----------------------------------------------------------------

struct StiffRow {
    std::string name, method, result, expected;
    bool ok;
};

std::string stiff_section(const LabOptions& o) {
    const int w = 160, h = 90;
    std::vector<StiffRow> rows;
    auto frame_row = [&](const std::string& name, const std::string& field,
                         const std::string& method, MarchSettings s, int kind,
                         const std::string& expected, auto&& ok_fn) {
        Field f = make_field(field, w, h);
        Marcher m = [s, kind](const Sdf& sdf, const Ray& ray) {
            return kind == 0 ? fixed_step_march(sdf, ray, s) : sphere_trace(sdf, ray, s);
        };
        Frame fr = trace_frame(f, m);
        if (!fr.unfinished.empty()) {
            rows.push_back({name, method, fr.unfinished + " not implemented", expected, false});
            return fr;
        }
        kit::Image truth = f.root ? exact_depth(f) : kit::Image();
        Error e = truth.empty() ? Error{} : measure(fr, truth, s.t_max);
        double mean_steps = double(fr.evaluations) / double(w * h);
        std::string res =
            "mean steps " + fmt(mean_steps) + ", budget spent " + std::to_string(e.budget);
        if (!truth.empty()) res += ", wrong " + std::to_string(e.wrong) + ", max err " + fmt(e.max);
        long nonfinite = kit::count_non_finite(fr.t);
        if (nonfinite) res += ", **" + std::to_string(nonfinite) + " non-finite t**";
        rows.push_back({name, method, res, expected, nonfinite == 0 && ok_fn(e, mean_steps)});
        return fr;
    };
    auto any = [](const Error&, double) { return true; };
    MarchSettings s = base();
    MarchSettings fx = base();
    fx.max_steps = int(std::ceil(fx.t_max / fx.dt));
    kit::progress(1, 4, "stiff cases: grazing, thin, non-Lipschitz");
    Frame graze = frame_row("grazing floor", "grazing", "sphere tracing", s, 1,
                            "steps pile up near the horizon; no NaN", any);
    frame_row("classic (for comparison)", "classic", "sphere tracing", s, 1, "few steps per pixel",
              any);
    frame_row("thin plate, ring, rods", "thin", "fixed steps dt = 0.05", fx, 0,
              "misses thin parts (wrong > 0)", [](const Error& e, double) { return e.wrong > 0; });
    frame_row("thin plate, ring, rods", "thin", "sphere tracing", s, 1,
              "finds them (few wrong pixels)", [](const Error& e, double) { return e.wrong < 20; });
    MarchSettings L1 = s, L25 = s;
    L25.lipschitz = 1.0f / 0.6f;
    Frame holes = frame_row("non-uniform scale 0.6 in y", "stretched", "sphere tracing, L = 1", L1,
                            1, "overshoots: holes (wrong > 0)",
                            [](const Error& e, double) { return e.wrong > 0; });
    Frame fixed_holes =
        frame_row("non-uniform scale 0.6 in y", "stretched", "sphere tracing, L = 1/0.6", L25, 1,
                  "no holes", [](const Error& e, double) { return e.wrong < 20; });
    MarchSettings m1 = s, m4 = s;
    m4.lipschitz = 4.0f;
    frame_row("metaball field", "metaballs", "sphere tracing, L = 1", m1, 1,
              "finite; may overshoot", any);
    frame_row("metaball field", "metaballs", "sphere tracing, L = 4", m4, 1, "finite, safe steps",
              any);
    kit::progress(2, 4, "stiff cases: far from the origin, tiny epsilon, budgets");
    for (const char* far : {"far1e4", "far1e6"})
        frame_row("classic moved " + std::string(far).substr(3), far, "sphere tracing", s, 1,
                  "finite t; error grows with float spacing", any);
    for (float eps : {1e-7f, 1e-9f, 0.0f}) {
        MarchSettings e = s;
        e.epsilon = eps;
        frame_row("epsilon " + fmt(eps, "%g") + " (below float resolution at t ~ 10)", "classic",
                  "sphere tracing", e, 1, "budget spent at hits, never a hang or NaN", any);
    }
    for (int b : {0, 1}) {
        MarchSettings e = s;
        e.max_steps = b;
        frame_row("step budget " + std::to_string(b), "classic", "sphere tracing", e, 1,
                  "every pixel: budget spent",
                  [&](const Error& er, double) { return er.budget == long(w) * h; });
    }
    kit::progress(3, 4, "stiff cases: single rays");
    auto ray_row = [&](const std::string& name, const Sdf& f, Ray r, MarchSettings st,
                       const std::string& expected, StopReason want) {
        std::string res;
        bool ok = false;
        try {
            RayResult x = sphere_trace(f, r, st);
            res = std::string(kit::stop_reason_name(x.reason)) + " at t = " + fmt(x.t, "%.6g") +
                  " after " + std::to_string(x.steps) + " steps";
            ok = x.reason == want &&
                 (std::isfinite(x.t) || want == StopReason::miss);  // +Inf: t = inf, past t_max
        } catch (const kit::NotImplemented& e) { res = e.task() + " not implemented"; }
        rows.push_back({name, "sphere tracing", res, expected, ok});
    };
    Sdf sphere = [](vec3 p) { return kit::sdf::sdSphere(p, 1.0f); };
    MarchSettings tangent = s;
    tangent.epsilon = 1e-6f;
    ray_row("ray tangent to a sphere", sphere, {{1, 0, 5}, {0, 0, -1}}, tangent,
            "budget spent (d -> 0 slowly)", StopReason::budget);
    ray_row("ray starting inside", sphere, {{0, 0, 0.5f}, {0, 0, -1}}, s, "hit at t = 0",
            StopReason::hit);
    ray_row(
        "SDF returns NaN", [](vec3) { return std::numeric_limits<float>::quiet_NaN(); },
        {{0, 0, 5}, {0, 0, -1}}, s, "bad value", StopReason::bad_value);
    ray_row(
        "SDF returns +Inf", [](vec3) { return std::numeric_limits<float>::infinity(); },
        {{0, 0, 5}, {0, 0, -1}}, s, "miss", StopReason::miss);

    kit::progress(4, 4, "stiff figures");
    ivec2 size(w, h);
    if (graze.unfinished.empty())
        kit::draw_panels({{"grazing: steps", steps_image(graze, 255.0f), "",
                           kit::ColorScale{1, 255, kit::Colormap::magma, true}, "steps", "budget"}},
                         size * 2)
            .write_png(o.out + "/lab02_stiff_grazing.png");
    if (holes.unfinished.empty() && fixed_holes.unfinished.empty())
        kit::draw_panels({{"stretched, L = 1: holes", reason_image(holes.reason)},
                          {"L = 1/0.6: none", reason_image(fixed_holes.reason)}},
                         size * 2, "orange hit, navy miss")
            .write_png(o.out + "/lab02_stiff_lipschitz.png");
    std::ostringstream md;
    md << "## Stiff and extreme cases\n\nYour marchers on " << w << "x" << h
       << " frames (t_max 20, epsilon 1e-4, "
       << "255 steps unless said); \"wrong\" = pixels whose hit/miss differs from the exact "
          "one.\n\n"
       << "| case | method | result | expected | ok |\n|---|---|---|---|---|\n";
    for (const StiffRow& r : rows)
        md << "| " << r.name << " | " << r.method << " | " << r.result << " | " << r.expected
           << " | " << (r.ok ? "yes" : "**no**") << " |\n";
    md << "\n![grazing rays: the steps pile up towards the horizon](lab02_stiff_grazing.png)\n\n"
          "![a field that is not 1-Lipschitz: plain steps overshoot (left), a Lipschitz factor "
          "removes the holes (right)](lab02_stiff_lipschitz.png)\n\n"
          "Far from the origin the points of a ray are floats spaced 1e6 * 2^-23 = 0.06 apart: "
          "sphere tracing cannot get closer than that and stops on its budget or with a coarse t. "
          "The cure is to trace in coordinates centred on the camera.\n\n";
    return md.str();
}

// --- does the picture say it is wrong? ----------------------------------------------------------

// The engine's tracer on scenes where a plain epsilon or budget gives a wrong picture, with the
// counts kit::trace_health prints (budget spent, hits coarser than 1% of their depth) against
// the exact hits.
double median_of(std::vector<double> v) {
    if (v.empty()) return 0;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
}

std::string health_section() {
    const int w = 320, h = 180;
    kit::Scene classic = kit::builtin_scene("classic");
    kit::Scene tiny = kit::scaled_scene(classic, 1e-4f), graze = kit::grazing_floor(w, h);
    classic.camera.width = tiny.camera.width = w, classic.camera.height = tiny.camera.height = h;
    struct Case {
        std::string name;
        const kit::Scene* scene;
        float epsilon;
        int budget;
    };
    const std::vector<Case> cases{
        {"classic", &classic, 1e-4f, 255},
        {"tiny (classic x 1e-4)", &tiny, 1e-4f, 255},
        {"tiny (classic x 1e-4)", &tiny, kit::scene_epsilon(tiny.camera), 255},
        {"floor seen at 0.5 degrees", &graze, 1e-4f, 255},
        {"floor seen at 0.5 degrees", &graze, 1e-4f, 4096}};
    std::ostringstream md;
    md << "## Does the picture say it is wrong?\n\nThe engine's tracer (" << w << "x" << h
       << ", t_max 20) on a scene "
       << "smaller than epsilon and on a floor seen at a grazing angle, with the counts every "
          "tracing lab now prints "
       << "(`kit::trace_health`): pixels that spent the budget, and hits where epsilon is at least "
          "1% of the depth. "
       << "\"true hits\" are the exact intersections (double); \"depth error\" the median / "
          "largest |t - t_true| / t_true where both hit (the largest is a silhouette pixel).\n\n"
       << "| scene | epsilon | budget | hits / true hits | budget spent | hits coarser than 1% | "
          "depth error median / max | hint |\n"
       << "|---|---|---|---|---|---|---|---|\n";
    for (const Case& c : cases) {
        kit::TraceSettings ts;
        ts.epsilon = c.epsilon, ts.max_steps = c.budget, ts.t_max = 20.0f, ts.shade = false;
        const kit::Program program(c.scene->root);
        const kit::TraceImages frame = kit::render_packets(program, c.scene->camera, ts);
        const kit::TraceHealth health = kit::trace_health(frame, ts, c.scene->camera);
        long true_hits = 0;
        std::vector<double> errors;  // |t - t_true| / t_true where both hit
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const double t = kit::intersect_node(
                    c.scene->root, kit::to_double(c.scene->camera.ray(x + 0.5f, y + 0.5f)));
                if (t < ts.t_max) ++true_hits;
                if (t < ts.t_max && frame.reason.at(x, y) == 0.0f)
                    errors.push_back(std::abs(double(frame.depth.at(x, y)) - t) / t);
            }
        std::cout << "lab02: " << c.name << ", epsilon " << fmt(c.epsilon, "%g") << ", budget "
                  << c.budget << ": " << health.summary() << "\n";
        if (!health.ok()) std::cout << "lab02:   " << health.hint() << "\n";
        md << "| " << c.name << " | " << fmt(c.epsilon, "%.3g") << " | " << c.budget << " | "
           << health.hits << " / " << true_hits << " | " << health.budget << " | "
           << health.coarse_hits << " | " << fmt(100 * median_of(errors), "%.2g") << "% / "
           << fmt(100 * (errors.empty() ? 0.0 : *std::max_element(errors.begin(), errors.end())),
                  "%.3g")
           << "% | " << (health.ok() ? "none" : health.hint().substr(6)) << " |\n";
    }
    md << "\nThe tiny scene with the absolute epsilon 1e-4 (the size of the scene) hits where it "
          "should miss and its "
          "depths are off by a large share; `kit::scene_epsilon` (1e-5 of the scene's size below "
          "size 10) resolves it. "
          "On the grazing floor each step shrinks the height by sin(0.5 deg), so rays need about "
          "ln(h / epsilon) / sin(0.5 deg) steps: the budget of 255 is spent where the real hit is "
          "far.\n\n";
    return md.str();
}

}  // namespace

int run_report(const LabOptions& o) {
    std::filesystem::create_directories(o.out);
    kit::Sweep sweep{"Lab 02: fixed steps vs sphere tracing, classic scene",
                     "mean |t - t_true|",
                     "scene units",
                     "SDF evaluations",
                     {}};
    std::string md = "# Lab 02 — ray marching: report\n\n" + sweep_section(o, sweep);
    kit::write_sweep(o.out + "/lab02_sweep", sweep);
    md += stiff_section(o);
    md += health_section();
    md += "Data: [lab02_sweep.csv](lab02_sweep.csv), [lab02_sweep.md](lab02_sweep.md).\n";
    std::ofstream(o.out + "/lab02_report.md") << md;
    std::cout << "lab02: report written to " << o.out << "/lab02_report.md\n";
    return 0;
}

kit::Canvas lipschitz_figure() {
    const Field f = make_field("stretched", 320, 180);
    MarchSettings s;
    s.t_max = 20.0f, s.lipschitz = f.lipschitz;
    const Frame yours =
        trace_frame(f, [s](const Sdf& sdf, const Ray& r) { return sphere_trace(sdf, r, s); });
    const ivec2 size(f.camera.width, f.camera.height);
    kit::Panel stops{"your sphere tracing, lipschitz = 1/0.6", {}, yours.unfinished},
        wrong{"red: hit or miss unlike the exact surface", {}, yours.unfinished};
    long holes = 0;
    if (yours.unfinished.empty()) {
        stops.image = reason_image(yours.reason);
        wrong.image = kit::Image(size.x, size.y, 3);
        for (int y = 0; y < size.y; ++y)
            for (int x = 0; x < size.x; ++x) {
                const bool hit = yours.reason.at(x, y) == float(int(StopReason::hit));
                const bool true_hit =
                    t_true(f, f.camera.ray(float(x) + 0.5f, float(y) + 0.5f)) < s.t_max;
                holes += hit != true_hit;
                wrong.image.set_rgb(x, y,
                                    hit != true_hit ? vec3(0.9f, 0.1f, 0.1f)
                                    : true_hit      ? vec3(0.8f)
                                                    : vec3(0.15f));
            }
    }
    return kit::draw_panels(
        {stops, wrong}, size * 2,
        yours.unfinished.empty()
            ? "the classic scene squashed to 0.6 in y: |grad f| <= 1/0.6, steps of d overshoot; " +
                  std::to_string(holes) + " pixels differ"
            : "sphere_trace is lab02.t2");
}

}  // namespace lab02
