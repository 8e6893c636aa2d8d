// Lab 01 — the --report: how exact each primitive and operator of lab01.cpp is, what it costs,
// how float precision degrades far from the origin, and the stiff cases the guards are for.
#include "report.hpp"

#include "lab01.hpp"
#include "views.hpp"

#include "kit/exactness.hpp"
#include "kit/figure.hpp"
#include "kit/measure.hpp"
#include "kit/scene.hpp"
#include "kit/scene_bounds.hpp"
#include "kit/scene_file.hpp"
#include "kit/task.hpp"
#include "kit/trace.hpp"
#include "kit/trace_health.hpp"
#include "kit/scenes.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

namespace lab01 {

namespace {

using kit::fmt;

struct Case {
    const char* name;
    const char* claim;  // what the catalogue says: "exact", "bound", "not a bound"
    Sdf f;
};

// The shapes of the exactness table, each built from your functions.
std::vector<Case> cases() {
    const mat3 R =
        mat3(glm::cos(0.5f), glm::sin(0.5f), 0, -glm::sin(0.5f), glm::cos(0.5f), 0, 0, 0, 1);
    auto sphere_at = [](vec3 c, float r) { return [=](vec3 p) { return sdSphere(p - c, r); }; };
    return {
        {"sdSphere", "exact", [](vec3 p) { return sdSphere(p, 1.0f); }},
        {"sdBox", "exact",
         [](vec3 p) {
             return sdBox(p, {0.8f, 0.5f, 0.6f});
         }},
        {"sdTorus", "exact",
         [](vec3 p) {
             return sdTorus(p, {1.0f, 0.3f});
         }},
        {"sdCylinder", "exact", [](vec3 p) { return sdCylinder(p, 0.5f, 0.8f); }},
        {"opUnion", "exact outside",
         [](vec3 p) {
             return opUnion(sdSphere(p - vec3(0.5f, 0, 0), 0.8f),
                            sdBox(p + vec3(0.5f, 0, 0), vec3(0.6f)));
         }},
        {"opIntersection", "bound",
         [](vec3 p) {
             return opIntersection(sdSphere(p - vec3(0.5f, 0, 0), 1.0f),
                                   sdSphere(p + vec3(0.5f, 0, 0), 1.0f));
         }},
        {"opSubtraction", "bound",
         [](vec3 p) { return opSubtraction(sdBox(p, vec3(0.8f)), sdSphere(p, 1.0f)); }},
        {"opRigid", "exact",
         [R](vec3 p) {
             return sdBox(opRigid(p, R, {0.3f, -0.2f, 0.1f}), {0.9f, 0.4f, 0.5f});
         }},
        {"opScale", "exact",
         [](vec3 p) { return opScale(p, 1.7f, [](vec3 q) { return sdBox(q, vec3(0.5f)); }); }},
        {"opRepeat", "exact", [](vec3 p) { return sdSphere(opRepeat(p, vec3(1.0f)), 0.3f); }},
        {"opSmoothUnion k=0.5", "bound",
         [=](vec3 p) {
             return opSmoothUnion(sphere_at({-0.5f, 0, 0}, 0.6f)(p),
                                  sphere_at({0.5f, 0, 0}, 0.6f)(p), 0.5f);
         }},
        {"non-uniform scale, naive", "not a bound",
         [](vec3 p) { return sdSphere(p / vec3(1.8f, 0.6f, 1.0f), 1.0f); }},
        {"non-uniform scale x min(s)", "bound",
         [](vec3 p) { return sdSphere(p / vec3(1.8f, 0.6f, 1.0f), 1.0f) * 0.6f; }},
    };
}

std::string exactness_section(const std::string& out, bool quick, kit::Sweep& sweep) {
    std::ostringstream md;
    std::ofstream csv(out + "/lab01_exactness.csv");
    csv << "case,claim,grad_error_p99,grad_error_max,under_max,over_max,violations,samples,"
           "tolerance,ns_per_eval,verdict\n";
    md << "## Exactness of each primitive and operator\n\n"
       << "Sampled in the box [-2, 2]^3 (" << (quick ? 500 : 2000)
       << " points). `| |grad f| - 1 |` "
          "is 0 for an exact distance. Against a brute-force distance d_true to the zero set: an "
          "exact field has |f| = d_true; a bound has |f| <= d_true (it may say less, never "
          "more).\n\n"
       << "| case | claimed | p99 \\| \\|grad f\\| - 1 \\| | max (d_true - \\|f\\|) | max (\\|f\\| "
          "- d_true) | not-a-bound samples | ns / eval | measured |\n"
       << "|---|---|---|---|---|---|---|---|\n";
    std::vector<Case> list = cases();
    double tolerance = 0;
    for (size_t i = 0; i < list.size(); ++i) {
        const Case& c = list[i];
        kit::progress(int(i + 1), int(list.size()), std::string("measuring ") + c.name);
        std::string unfinished = kit::unfinished_task([&] { c.f(vec3(0.1f)); });
        if (!unfinished.empty()) {
            md << "| " << c.name << " | " << c.claim << " | " << unfinished
               << " is not implemented yet | | | | | |\n";
            continue;
        }
        kit::Exactness e = kit::measure_exactness(c.f, vec3(-2), vec3(2), quick ? 500 : 2000,
                                                  quick ? 64 : 96, true);
        tolerance = e.tolerance;
        std::string verdict = e.exact() ? "exact" : e.bound() ? "bound" : "not a bound";
        md << "| " << c.name << " | " << c.claim << " | " << fmt(e.grad_error_p99) << " | "
           << fmt(e.under_max) << " | " << fmt(e.over_max) << " | " << e.violations << " / "
           << e.samples << " | " << fmt(e.ns_per_eval, "%.1f") << " | " << verdict << " |\n";
        csv << '"' << c.name << "\"," << c.claim << ',' << e.grad_error_p99 << ','
            << e.grad_error_max << ',' << e.under_max << ',' << e.over_max << ',' << e.violations
            << ',' << e.samples << ',' << e.tolerance << ',' << e.ns_per_eval << ',' << verdict
            << "\n";
        kit::SweepRow row;
        row.method = c.name, row.parameter = "case", row.value = double(i);
        row.error = std::max(e.under_max, e.over_max),
        row.error_mean = std::numeric_limits<double>::quiet_NaN();
        row.time.median_s = row.time.min_s = e.ns_per_eval * 1e-9, row.time.repeats = 3;
        row.work = 1, row.note = verdict;
        sweep.rows.push_back(row);
    }
    md << "\nTolerance of the brute-force distance: one grid spacing (" << fmt(tolerance)
       << " units). Kinks (box edges, the "
          "seam of a union) give a few large finite-difference gradients even for exact fields, "
          "which is why the table shows the 99th percentile.\n\n";
    return md.str();
}

// The same sphere and box rendered at the origin, 1e4 and 1e6 units away, camera alongside:
// far away every ray position is rounded to the float lattice, and the surface breaks up.
void precision_figure(const std::string& path) {
    std::vector<kit::Panel> panels;
    for (float D : {0.0f, 1e4f, 1e6f}) {
        vec3 c(D, 0, 0);
        auto scene = [c](vec3 p) {
            return opUnion(sdSphere(opRigid(p, mat3(1.0f), c - vec3(0.8f, 0, 0)), 0.7f),
                           sdBox(opRigid(p, mat3(1.0f), c + vec3(0.8f, 0, 0)), vec3(0.5f)));
        };
        kit::Camera cam{c + vec3(2.0f, 1.5f, 3.5f), c, {0, 1, 0}, 35.0f, 400, 300};
        kit::Panel panel{D == 0 ? std::string("at the origin") : "at x = " + fmt(D, "%g")};
        panel.unfinished = kit::unfinished_task([&] { scene(c); });
        if (panel.unfinished.empty()) panel.image = kit::render(scene, cam, {}).shaded;
        panels.push_back(panel);
    }
    kit::draw_panels(panels, {400, 300},
                     "one scene, three places: floats are 1/1024 apart at 1e4, 1/16 at 1e6")
        .write_png(path);
}

// Float has 24 bits: far from the origin the spacing of representable points grows, and so
// does the error of every distance computed there.
std::string precision_section(const std::string& out, double* worst_far) {
    std::ostringstream md;
    md << "## Float precision far from the origin\n\n"
       << "A unit sphere placed at (D, 0, 0) with `opRigid`, sampled at points within 2 units of "
          "its centre; each point is stored as a float (as a ray's position is), and the error is "
          "against the exact distance of the true point.\n\n"
       << "| D | float spacing at D | max error of f |\n|---|---|---|\n";
    std::string unfinished = kit::unfinished_task([] {
        opRigid(vec3(0), mat3(1), vec3(0));
        sdSphere(vec3(0), 1);
    });
    if (!unfinished.empty())
        return md.str() + "| | " + unfinished + " is not implemented yet | |\n\n";
    std::ofstream csv(out + "/lab01_precision.csv");
    csv << "distance,float_spacing,max_error\n";
    kit::Random rng(7);
    for (double D : {1.0, 1e2, 1e4, 1e6}) {
        vec3 c(float(D), 0, 0);
        double worst = 0;
        for (int i = 0; i < 2000; ++i) {
            glm::dvec3 p_true = glm::dvec3(D, 0, 0) + glm::dvec3(rng.in_box(vec3(-2), vec3(2)));
            vec3 p(p_true);  // the nearest float point: far away, floats are far apart
            double exact = glm::length(p_true - glm::dvec3(D, 0, 0)) - 1.0;
            worst = std::max(worst,
                             std::abs(double(sdSphere(opRigid(p, mat3(1.0f), c), 1.0f)) - exact));
        }
        double spacing = std::nextafter(float(D), INFINITY) - float(D);
        if (D == 1e6) *worst_far = worst;
        md << "| " << fmt(D, "%g") << " | " << fmt(spacing) << " | " << fmt(worst) << " |\n";
        csv << D << ',' << spacing << ',' << worst << "\n";
    }
    md << "\nThe error follows the spacing: at 1e6 a sphere of radius 1 is drawn on a lattice of "
          "1/16 units. Keep scenes near the origin, or move the origin to the camera.\n\n";
    precision_figure(out + "/lab01_precision.png");
    md << "![the same sphere and box at the origin, 1e4 and 1e6 away](lab01_precision.png)\n\n";
    return md.str();
}

// Each stiff input must give a finite, correct answer or a clear error, never a NaN or a crash.
std::string stiff_section(int* as_expected, int* rows) {
    std::ostringstream md;
    md << "## Stiff and extreme cases\n\n| case | your result | expected | ok "
          "|\n|---|---|---|---|\n";
    auto row = [&](const char* name, auto&& run, const char* expected, auto&& ok) {
        std::string result;
        bool good = false;
        try {
            float v = run();
            result = fmt(v, "%.6g");
            good = ok(v);
        } catch (const kit::NotImplemented& e) {
            result = e.task() + " not implemented";
        } catch (const std::invalid_argument& e) {
            result = std::string("error: ") + e.what();
            good = std::string(expected).rfind("error", 0) == 0;
        }
        md << "| " << name << " | " << result << " | " << expected << " | "
           << (good ? "yes" : "**no**") << " |\n";
        *as_expected += good, ++*rows;
    };
    auto any = [](float) { return true; };
    row(
        "opSmoothUnion(0.3, 0.5, k = 0)", [] { return opSmoothUnion(0.3f, 0.5f, 0.0f); },
        "0.3 (plain min)", [](float v) { return v == 0.3f; });
    row(
        "opSmoothUnion(0.3, 0.5, k = -1)", [] { return opSmoothUnion(0.3f, 0.5f, -1.0f); },
        "0.3 (plain min)", [](float v) { return v == 0.3f; });
    row(
        "opSmoothUnion(0.3, 0.3, k = 1e-30)", [] { return opSmoothUnion(0.3f, 0.3f, 1e-30f); },
        "about 0.3, finite", [](float v) { return std::isfinite(v); });
    row(
        "opScale(p, s = 0, sphere)",
        [] { return opScale(vec3(1), 0.0f, [](vec3 q) { return sdSphere(q, 1.0f); }); },
        "error naming s", any);
    row(
        "opRepeat(p, c = (1, 0, 1))",
        [] {
            return opRepeat(vec3(1), {1, 0, 1}).x;
        },
        "error naming c", any);
    row(
        "sdSphere((3, 4, 0), r = 0)",
        [] {
            return sdSphere({3, 4, 0}, 0.0f);
        },
        "5 (distance to a point)", [](float v) { return v == 5.0f; });
    row(
        "sdBox((0, 2, 0), b = 0)",
        [] {
            return sdBox({0, 2, 0}, vec3(0));
        },
        "2", [](float v) { return v == 2.0f; });
    row(
        "sdTorus((0, 1, 0), t = (1, 0))",
        [] {
            return sdTorus({0, 1, 0}, {1, 0});
        },
        "1.41421 (to the circle)", [](float v) { return std::abs(v - 1.41421356f) < 1e-5f; });
    row(
        "sdCylinder((0, 3, 0), r = 0, h = 0)",
        [] {
            return sdCylinder({0, 3, 0}, 0, 0);
        },
        "3", [](float v) { return v == 3.0f; });
    row(
        "sdSphere(NaN, 1)", [] { return sdSphere(vec3(NAN), 1.0f); },
        "NaN: the tracer stops with 'bad value'", [](float v) { return std::isnan(v); });
    md << "\nA NaN distance is not hidden: the engine's tracer stops that ray with the reason "
          "\"bad value\", and figures colour it as \"no value\".\n\n";
    return md.str();
}

// --- the stiff-case matrix: each category, what was measured, what the lab does -------------
std::string matrix_section(double worst_far, int stiff_ok, int stiff_rows) {
    std::ostringstream md;
    md << "## Stiff-case matrix\n\nEach kind of stiff input, measured here, with what the lab "
          "does about it and the test that checks it. The traced frames are the engine's tracer "
          "at 160x90 with the window's settings (epsilon relative to the scene's size, "
          "`kit::scene_epsilon`) unless said.\n\n"
       << "| category | case | measured | what the lab does | checked by |\n"
          "|---|---|---|---|---|\n";
    auto health = [](kit::Scene s, float epsilon) {
        s.camera.width = 160, s.camera.height = 90;
        kit::TraceSettings ts;
        ts.epsilon = epsilon;
        const kit::TraceHealth h = kit::trace_health(s, ts);
        std::cout << "lab01: stiff case '" << s.name << "', epsilon " << fmt(epsilon, "%g") << ": "
                  << h.summary() << "\n";
        return h;
    };
    md << "| far from the origin | unit sphere at (1e6, 0, 0), points rounded to float | max "
          "error "
       << (worst_far >= 0 ? fmt(worst_far) : std::string("not measured (t1, t3 not done)"))
       << " (float spacing there 0.0625) | the section above: keep scenes near the origin | "
          "lab01.t3 \"a sphere placed 1e4 and 1e6 away\" |\n";
    const kit::Scene tiny = kit::scaled_scene(kit::builtin_scene("classic"), 1e-4f);
    const kit::TraceHealth fixed = health(tiny, 1e-4f),
                           relative = health(tiny, kit::scene_epsilon(tiny.camera));
    md << "| tiny | the classic scene x 1e-4 | epsilon 1e-4: " << fixed.hits << " hits, "
       << fixed.coarse_hits << " coarser than 1% of their depth"
       << (fixed.tiny_scene ? ", flagged" : "") << "; the window's epsilon "
       << fmt(relative.epsilon, "%.3g") << ": " << relative.hits << " hits, "
       << relative.coarse_hits << " coarse" << (relative.ok() ? ", no hint" : "")
       << " | epsilon relative to the scene's size; the counts and a hint on stdout | kit \"trace "
          "health: a scene smaller than epsilon is flagged\" |\n";
    const kit::Scene graze = kit::grazing_floor(160, 90);
    const kit::TraceHealth g = health(graze, kit::scene_epsilon(graze.camera));
    md << "| grazing | " << graze.name << " | budget spent on " << g.budget << " of " << g.pixels
       << " pixels; " << (g.ok() ? "no hint" : "hint: " + g.hint().substr(6))
       << " | the window prints the count and the hint | kit \"trace health: grazing rays\" |\n";
    // NaN: your sphere where x >= 0, NaN where x < 0, traced.
    std::string nan_row;
    const std::string unfinished = kit::unfinished_task([] { sdSphere(vec3(0), 1); });
    if (unfinished.empty()) {
        kit::Camera cam{{0, 0, 4}, {0, 0, 0}, {0, 1, 0}, 40.0f, 160, 90};
        kit::TraceImages t = kit::render(
            [](vec3 p) {
                return p.x < 0 ? std::numeric_limits<float>::quiet_NaN() : sdSphere(p, 1.0f);
            },
            cam, {});
        const kit::TraceHealth h = kit::trace_health(t, {}, cam);
        nan_row = std::to_string(h.bad_value) + " of " + std::to_string(h.pixels) +
                  " pixels 'bad value'; non-finite values in the shaded image: " +
                  std::to_string(kit::count_non_finite(t.shaded)) +
                  ", in depth: " + std::to_string(kit::count_non_finite(t.depth));
    } else {
        nan_row = unfinished + " not implemented";
    }
    md << "| NaN in the field | your sphere, NaN for x < 0, traced | " << nan_row
       << " | the ray stops with 'bad value', drawn as no value | kit \"trace render of a NaN "
          "field\"; lab01 table above |\n";
    std::string on, blend;
    const std::string t1 =
        unfinished.empty() ? kit::unfinished_task([] { sdBox(vec3(0), vec3(1)); }) : unfinished;
    if (t1.empty())
        on = "sdSphere((1, 0, 0), 1) = " + fmt(sdSphere({1, 0, 0}, 1.0f), "%g") +
             ", sdBox((0.8, 0.2, 0), (0.8, 0.5, 0.6)) = " +
             fmt(sdBox({0.8f, 0.2f, 0}, {0.8f, 0.5f, 0.6f}), "%g");
    else on = t1 + " not implemented";
    const std::string t4 = kit::unfinished_task([] { opSmoothUnion(0.3f, 0.3f, 0.5f); });
    blend = t4.empty() ? "opSmoothUnion(0.3, 0.3, k = 0.5) = " +
                             fmt(opSmoothUnion(0.3f, 0.3f, 0.5f), "%g") + " (0.3 - k/4 = 0.175)"
                       : t4 + " not implemented";
    md << "| values exactly at iso | points on the surface | " << on
       << " | 0 is on the surface: the tracer stops there | lab01.t1 \"sdBox is exact outside "
          "faces\" |\n"
       << "| plateaus (equal operands) | the smooth union of a distance with itself | " << blend
       << " | the deepest point of the blend, finite | lab01.t4 tests |\n"
       << "| odd grid sizes | does not apply | Lab 01 samples no grid | – | – |\n"
       << "| degenerate parameters | k = 0, k < 0, s = 0, a zero period, zero sizes, NaN | "
       << stiff_ok << " of " << stiff_rows
       << " as expected (the table above) | plain min for k <= 0; an error naming s or c; the "
          "limit distance for zero sizes | lab01.t3, t4 tests |\n\n";
    return md.str();
}

/// The scene's nodes, each exact, a bound, guarded or unsafe to step by, and why; and two repeats
/// a tracer steps through when it believes the child: one guarded, one with its steps checked.
std::string bounds_section(const kit::LabOptions& o) {
    std::ostringstream md;
    const kit::Scene scene = lab_scene(o.scene);
    md << "## The scene's distance, node by node\n\nWhich nodes of the scene (`" << scene.name
       << "`) give the distance itself, which only a bound (never more than the distance: "
          "sphere tracing steps by it safely), and which can claim more than the distance, "
          "decided from what each node holds (`kit::scene_bounds`):\n\n"
       << kit::scene_bounds(scene.root).markdown() << "\n";
    // A repeat whose child sits off the centre of its cell: the copy in the next cell can be
    // nearer than the child says, and a tracer that believes the child steps over it. Copies
    // that overlap are cut at the cell's walls: believed, a step enters one through a wall.
    struct Example {
        const char* text;
        kit::Ray ray;
        int axis;              // the ray's: where it stops is said on it
        const char* ray_text;  // and where the surface is
        const char* engine;    // how the engine's tracers step
    };
    const Example examples[] = {
        {"repeat 2 100 100 { translate 0.8 0 0 { sphere 0.1 } }",
         {vec3(5.0f, 0.0f, 0.0f), vec3(-1.0f, 0.0f, 0.0f)},
         0,
         "one ray from x = 5 towards -x (the first copy's surface is at x = 4.9)",
         "the engine's tracers (the repeat guarded)"},
        {"repeat 1 1 100 { translate 0 0.7 0 { box 0.3 0.3 0.3 } }",
         {vec3(0.1f, 3.25f, 0.0f), vec3(0.0f, -1.0f, 0.0f)},
         1,
         "one ray from (0.1, 3.25, 0) towards -y (the copies overlap, and the field cuts them at "
         "the cell's walls: the first surface is the wall at y = 2.5)",
         "the engine's tracers (each step checked)"},
    };
    kit::TraceSettings ts;
    for (const Example& e : examples) {
        const kit::Program p(kit::parse_scene(e.text).root);
        const kit::RayResult plain =
                                 kit::sphere_trace([&](vec3 q) { return p.eval(q); }, e.ray, ts),
                             engine = kit::sphere_trace(p, e.ray, ts);
        const std::string at = std::string(1, "xyz"[e.axis]) + " at the stop";
        md << "`" << e.text << "`, " << e.ray_text << ":\n\n| stepping by | stop | " << at
           << " | steps |\n|---|---|---|---|\n"
           << "| the child's distance, believed | " << kit::stop_reason_name(plain.reason) << " | "
           << fmt(e.ray.at(plain.t)[e.axis], "%.4f") << " | " << plain.steps << " |\n"
           << "| " << e.engine << " | " << kit::stop_reason_name(engine.reason) << " | "
           << fmt(e.ray.at(engine.t)[e.axis], "%.4f") << " | " << engine.steps << " |\n\n"
           << kit::scene_bounds(kit::parse_scene(e.text).root).markdown() << "\n";
    }
    return md.str();
}

}  // namespace

int run_report(const kit::LabOptions& o) {
    std::filesystem::create_directories(o.out);
    kit::Sweep sweep{"Lab 01: distance error against cost per evaluation",
                     "max | |f| - d_true |",
                     "scene units",
                     "evaluations",
                     {}};
    double worst_far = -1;
    int stiff_ok = 0, stiff_rows = 0;
    std::string md = "# Lab 01 — SDF modeling: report\n\n" +
                     exactness_section(o.out, o.quick, sweep) +
                     precision_section(o.out, &worst_far) + stiff_section(&stiff_ok, &stiff_rows);
    md += matrix_section(worst_far, stiff_ok, stiff_rows);
    md += bounds_section(o);
    kit::write_sweep(o.out + "/lab01_sweep", sweep);
    md += "## Error against run time\n\nOne point per case: how far |f| is from the true "
          "distance (exact fields sit at the brute-force resolution) against the time of one "
          "evaluation.\n\n![distance error against cost](lab01_sweep.png)\n\n"
          "Data: [lab01_exactness.csv](lab01_exactness.csv), [lab01_sweep.csv](lab01_sweep.csv), "
          "[lab01_precision.csv](lab01_precision.csv).\n";
    std::ofstream(o.out + "/lab01_report.md") << md;
    std::cout << "lab01: report written to " << o.out << "/lab01_report.md\n";
    return 0;
}

}  // namespace lab01
