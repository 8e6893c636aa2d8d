// Lab 06 — the --report: node evaluations and run time of the slice with and without pruning
// (yours and the engine's) against the quadtree depth; the stiff cases of interval arithmetic
// and of the pruning rule; scenes whose bounds are loose; a wrong rule, caught; the 3D tracer.
// Sections: the sweep against depth, stiff cases, loose bounds, a wrong rule, the tracer, the
// report.
#include "report.hpp"

#include "lab06.hpp"
#include "views.hpp"

#include "kit/trace_health.hpp"
#include "kit/measure.hpp"
#include "kit/scenes.hpp"
#include "kit/task.hpp"
#include "kit/trace.hpp"
#include "kit/vm_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <sstream>

namespace lab06 {

namespace {

using kit::fmt;
constexpr float kInf = std::numeric_limits<float>::infinity();

std::string show(Interval r) {
    if (r.maybe_nan) return "maybe NaN";
    return "[" + fmt(r.lo, "%g") + ", " + fmt(r.hi, "%g") + "]";
}
const char* show(Choice c) { return c == Choice::a ? "a" : c == Choice::b ? "b" : "both"; }

// --- the sweep: node evaluations and time against the quadtree depth ---------------------------
struct Depths {
    std::string md;
    kit::Sweep sweep;
};

Depths depth_section(const kit::LabOptions& o, const StudentRules& student) {
    const int n = o.quick ? 256 : 512, deepest = o.quick ? 6 : 8;
    kit::Scene scene = kit::options_scene(o);
    const kit::SlicePlane plane = default_slice(scene);
    const float height = plane.origin.y, half = plane.hi.x;
    const kit::Program program(scene.root);
    const kit::Image reference = reference_slice(program, plane, n);
    const double samples = double(n) * n;
    Depths out{"",
               {"Lab 06: slice of '" + scene.name + "', pruned or not",
                "samples differing from the whole program",
                "",
                "node evaluations",
                {}}};
    std::ostringstream md;
    md << "## Node evaluations and run time against the quadtree depth\n\n"
       << "Scene '" << scene.name << "' (" << program.size()
       << " instructions), sliced at y = " << fmt(height, "%g") << " over a square of half-size "
       << fmt(half, "%g") << " with " << n << "^2 samples. At depth d "
       << "the slice is cut into 2^d x 2^d tiles, each running its parent's program pruned over "
          "the box of its "
          "samples. *Interval nodes* are the instructions evaluated over intervals to prune (every "
          "level down to d); "
          "*point nodes* those evaluated at the samples. Time: pruning every level plus evaluating "
          "every sample (the fastest "
          "of the repeats, all cores: the machine is shared). Every sample is compared bit for bit "
          "with the whole program: *wrong* must be 0.\n\n"
       << "| rules | depth | tiles | mean program length | point nodes / sample | interval nodes / "
          "sample | "
          "total vs whole program | time | wrong samples "
          "|\n|---|--:|--:|--:|--:|--:|--:|--:|--:|\n";
    kit::Timing whole = kit::time_runs([&] { reference_slice(program, plane, n); }, o.quick ? 1 : 3,
                                       o.quick ? 2 : 15, o.quick ? 0.1 : 1.0);
    md << "| no pruning | – | 1 | " << program.size() << " | " << program.size() << " | 0 | 1 | "
       << fmt(whole.min_s * 1e3, "%.1f") << " ms | 0 |\n";
    kit::SweepRow none{
        "no pruning",       "quadtree depth", 0, 0, 0, whole, double(program.size()) * samples,
        "the whole program"};
    out.sweep.rows.push_back(none);
    struct Method {
        std::string name;
        const kit::PruneRules* rules;
    };
    std::vector<Method> methods{{"engine pruning", nullptr}};
    if (student.unfinished.empty())
        methods.push_back({"your pruning" + student.note, &student.rules});
    for (const Method& m : methods) {
        for (int d = 0; d <= deepest; ++d) {
            kit::progress(d + 1, deepest + 1, m.name + ", depth " + std::to_string(d));
            auto build = [&] {
                Quadtree t(program, plane, n, m.rules);
                for (int k = 0; k < d; ++k) t.refine();
                return t;
            };
            Quadtree tree = build();
            long interval = 0;
            for (const Level& l : tree.levels) interval += l.interval_nodes;
            SliceRun run = run_level(tree, d, reference);
            kit::Timing time =
                kit::time_runs([&] { run_level(build(), d, reference); }, o.quick ? 1 : 3,
                               o.quick ? 2 : 15, o.quick ? 0.1 : 1.0);
            double total = (double(run.node_evaluations) + double(interval)) /
                           (double(program.size()) * samples);
            md << "| " << m.name << " | " << d << " | " << (1 << (2 * d)) << " | "
               << fmt(run.mean_length, "%.1f") << " | "
               << fmt(double(run.node_evaluations) / samples, "%.1f") << " | "
               << fmt(double(interval) / samples, "%.2f") << " | " << fmt(total, "%.3f") << " | "
               << fmt(time.min_s * 1e3, "%.1f") << " ms | "
               << (run.wrong_pixels ? "**" + std::to_string(run.wrong_pixels) + "**" : "0")
               << " |\n";
            out.sweep.rows.push_back({m.name, "quadtree depth", double(d), double(run.wrong_pixels),
                                      std::nan(""), time, double(run.node_evaluations + interval),
                                      "mean program " + fmt(run.mean_length, "%.1f") +
                                          ", interval nodes " + std::to_string(interval)});
        }
    }
    if (!student.unfinished.empty())
        md << "| your pruning | " << student.unfinished
           << " is not implemented yet | | | | | | | |\n";
    md << "\nPruning costs interval work once per tile and saves point work at every sample inside "
          "it. The node "
          "counts keep falling with depth, but an interval node costs several point nodes and "
          "every tile pays a "
          "fixed price (three passes over its parent's program): past a few levels the time rises "
          "again.\n\n";
    out.md = md.str();
    return out;
}

// --- stiff cases
// -----------------------------------------------------------------------------------
std::string interval_section() {
    std::ostringstream md;
    md << "## Stiff cases of interval arithmetic (lab06.t1)\n\n"
       << "Your functions beside the engine's operators (`kit/interval.hpp`, which also round "
          "outward by an ulp or two). "
          "*maybe NaN* is a range that says nothing: it is never pruned on.\n\n"
       << "| case | yours | engine | expected |\n|---|---|---|---|\n";
    auto iv = [](float lo, float hi) { return Interval{lo, hi, false}; };
    auto row = [&](const char* name, const std::function<Interval()>& yours, Interval engine,
                   const char* expected) {
        std::string mine;
        try {
            mine = show(yours());
        } catch (const kit::NotImplemented& e) { mine = e.task() + " not implemented"; }
        md << "| " << name << " | " << mine << " | " << show(engine) << " | " << expected << " |\n";
    };
    row(
        "sqrt [-1, 4]: reaches below 0", [&] { return isqrt(iv(-1, 4)); }, kit::sqrt(iv(-1, 4)),
        "maybe NaN (sqrt(-1))");
    row(
        "sqrt [-4, -1]: all below 0", [&] { return isqrt(iv(-4, -1)); }, kit::sqrt(iv(-4, -1)),
        "maybe NaN (NaN everywhere)");
    row(
        "[1, 2] / [-1, 1]: divisor contains 0", [&] { return idiv(iv(1, 2), iv(-1, 1)); },
        iv(1, 2) / iv(-1, 1), "maybe NaN (unbounded)");
    row(
        "[0, 0] / [0, 0]", [&] { return idiv(iv(0, 0), iv(0, 0)); }, iv(0, 0) / iv(0, 0),
        "maybe NaN (0 / 0)");
    row(
        "[0, inf] + [-inf, 0]", [&] { return iadd(iv(0, kInf), iv(-kInf, 0)); },
        iv(0, kInf) + iv(-kInf, 0), "maybe NaN (inf - inf)");
    row(
        "[0, 0] * [1, inf]", [&] { return imul(iv(0, 0), iv(1, kInf)); }, iv(0, 0) * iv(1, kInf),
        "maybe NaN (0 * inf)");
    row(
        "[-1, 1] * [1, inf]: 0 inside", [&] { return imul(iv(-1, 1), iv(1, kInf)); },
        iv(-1, 1) * iv(1, kInf), "maybe NaN (0 * inf)");
    row(
        "empty [2, 1] + [1, 2]", [&] { return iadd(iv(2, 1), iv(1, 2)); }, iv(2, 1) + iv(1, 2),
        "maybe NaN (malformed input)");
    row(
        "[NaN, 1] + [1, 2]", [&] { return iadd(iv(NAN, 1), iv(1, 2)); }, iv(NAN, 1) + iv(1, 2),
        "maybe NaN");
    row(
        "length [-1, 1], [-1, 1]", [&] { return ilength(iv(-1, 1), iv(-1, 1)); },
        kit::length(iv(-1, 1), iv(-1, 1)), "[0, 1.41421]");
    row(
        "sqrt(x * x + y * y), x, y in [-1, 1], with *",
        [&] { return isqrt(iadd(imul(iv(-1, 1), iv(-1, 1)), imul(iv(-1, 1), iv(-1, 1)))); },
        kit::sqrt(iv(-1, 1) * iv(-1, 1) + iv(-1, 1) * iv(-1, 1)),
        "maybe NaN: x * x of [-1, 1] is [-1, 1]; use a square");
    md << "\n";
    md << "## The pruning rule on ties and NaN (lab06.t3)\n\n| case | yours | engine | why "
          "|\n|---|---|---|---|\n";
    auto choice = [&](const char* name, bool is_min, Interval a, Interval b, const char* why) {
        std::string mine;
        try {
            mine = show(is_min ? choose_min(a, b) : choose_max(a, b));
        } catch (const kit::NotImplemented& e) { mine = e.task() + " not implemented"; }
        md << "| " << name << " | " << mine << " | "
           << show(is_min ? kit::prune_min(a, b) : kit::prune_max(a, b)) << " | " << why << " |\n";
    };
    choice("min([0, 1], [2, 3])", true, iv(0, 1), iv(2, 3), "a always smaller");
    choice("min([0, 1], [1, 2]): touching", true, iv(0, 1), iv(1, 2),
           "b < a never (at the tie min returns a)");
    choice("min([1, 2], [0, 1]): touching", true, iv(1, 2), iv(0, 1),
           "at 1 = 1 min returns a: b does not always win");
    choice("min(+0, -0)", true, iv(0, 0), iv(-0.0f, -0.0f), "-0 < +0 is false: +0, bit for bit");
    choice("min([5, 6] maybe NaN, [0, 1])", true, {5, 6, true}, iv(0, 1),
           "never prune on a bound that may be NaN");
    choice("max([0, 1], unknown)", false, iv(0, 1), Interval::unknown(),
           "never prune on a bound that may be NaN");
    md << "\n";
    return md.str();
}

// --- the slice's stiff cases: far, tiny, NaN, ties and plateaus, odd sizes, degenerate ---------
std::string slice_cases_section(const StudentRules& student) {
    std::ostringstream md;
    md << "## Stiff cases of the slice\n\n"
       << "Each scene sliced on n^2 samples and refined to the depth asked (or as deep as tiles of "
          "one sample allow); every sample compared bit for bit with the whole program. "
          "*mean length*: instructions a sample after pruning; *NaN*: samples whose value is NaN "
          "(the same bits pruned or not).\n\n"
       << "| case | program | n, depth | mean length, engine | wrong, engine | yours: mean length, "
          "wrong | NaN samples | expected | as expected |\n"
       << "|---|--:|---|--:|--:|---|--:|---|---|\n";
    auto row = [&](const std::string& name, const kit::Node& root, const kit::SlicePlane& plane,
                   int n, int depth, const std::string& expected, bool must_prune) {
        const kit::Program program(root);
        const kit::Image reference = reference_slice(program, plane, n);
        auto at_depth = [&](const kit::PruneRules* rules) {
            Quadtree t(program, plane, n, rules);
            for (int k = 0; k < depth; ++k) t.refine();
            return std::pair{int(t.levels.size()) - 1,
                             run_level(t, int(t.levels.size()) - 1, reference)};
        };
        const auto [reached, e] = at_depth(nullptr);
        std::string yours = student.unfinished + " not done";
        bool ok = e.wrong_pixels == 0 && (!must_prune || e.mean_length < program.size());
        if (student.unfinished.empty()) {
            const SliceRun y = at_depth(&student.rules).second;
            yours = fmt(y.mean_length, "%.1f") + ", " +
                    (y.wrong_pixels ? "**" + std::to_string(y.wrong_pixels) + "**" : "0");
        }
        md << "| " << name << " | " << program.size() << " | " << n << ", " << reached
           << (reached < depth ? " (of " + std::to_string(depth) + " asked)" : "") << " | "
           << fmt(e.mean_length, "%.1f") << " | " << e.wrong_pixels << " | " << yours << " | "
           << kit::count_non_finite(reference) << " | " << expected << " | "
           << (ok ? "yes" : "**no**") << " |\n";
    };
    const kit::Scene field = kit::builtin_scene("field");
    const kit::SlicePlane top = top_slice(0.1f, 7.2f);
    row("the field (for comparison)", field.root, top, 128, 4, "0 wrong, pruned", true);
    const kit::vec3 far(1e4f, 0.0f, 1e4f);
    row("the field moved to (1e4, 0, 1e4)", kit::translate(far, field.root),
        top_slice(0.1f, 7.2f, {far.x, far.z}), 128, 4, "0 wrong, pruned", true);
    row("the field scaled by 1e-4", kit::scale(1e-4f, field.root), top_slice(1e-5f, 7.2e-4f), 128,
        4, "0 wrong, pruned", true);
    // NaN: sqrt(x) - 0.5 is NaN wherever x < 0; its range there is "maybe NaN", never pruned on.
    // (First in the union: min(NaN, d) is the NaN, min(d, NaN) is d.)
    const kit::Node nan_field =
        kit::unite({kit::expression(kit::parse_vm(
                        "_0 var-x\n_1 sqrt _0\n_2 const 0.5\n_3 sub _1 _2\n", "sqrt(x) - 0.5")),
                    kit::translate({0, 0, 3}, kit::sphere(1.5f))});
    row("sphere and sqrt(x) - 0.5 (NaN for x < 0)", nan_field, top_slice(0.0f, 4.0f), 128, 4,
        "0 wrong; NaN kept where it is", false);
    // Ties: the same sphere twice (min of equal operands everywhere), sliced through its centre;
    // a plateau: the slice in the floor's own plane, where the floor is exactly 0.
    const kit::Node twin = kit::unite({kit::sphere(2.0f), kit::sphere(2.0f)});
    row("the same sphere twice (ties everywhere)", twin, top_slice(0.0f, 3.0f), 128, 4, "0 wrong",
        false);
    row("the field sliced in its floor's plane (values exactly 0)", field.root,
        top_slice(0.0f, 7.2f), 128, 4, "0 wrong, pruned", true);
    // Odd sizes: tiles of 3 and 4 samples; one sample; more depth than samples allow.
    row("97^2 samples at depth 5 (tiles of 3 or 4)", field.root, top, 97, 5, "0 wrong, pruned",
        true);
    row("one sample, depth 3 asked", field.root, top, 1, 3, "depth 0, 0 wrong", false);
    row("a slice of size 0 (every sample one point)", field.root, top_slice(0.1f, 0.0f), 16, 3,
        "0 wrong, pruned to the point", true);
    md << "\nThe stiff-case matrix: which rows are each kind of stiff input, and the kit test "
          "that checks the engine on them.\n\n"
          "| category | rows | checked by |\n|---|---|---|\n"
          "| far from the origin, tiny | moved to (1e4, 0, 1e4), scaled by 1e-4 | "
          "tests/kit/prune_test.cpp \"prune stiff cases\" |\n"
          "| grazing | the tracer's table below: the floor seen at 0.5 degrees | prune_test.cpp "
          "\"the pruned tracer: the same hits\" (its 'grazing' scene) |\n"
          "| NaN in the field | sqrt(x) - 0.5; the interval table above (maybe NaN) | \"prune "
          "stiff cases\"; interval_test.cpp \"interval stiff cases\" |\n"
          "| ties, values exactly at 0 | the same sphere twice, the floor's plane; the rule's "
          "table above | \"prune stiff cases\"; \"prune rules for min and max\" |\n"
          "| odd grid sizes, degenerate parameters | 97^2 samples, one sample, a slice of size 0 "
          "| \"prune stiff cases\" (a box of one point) |\n";
    md << "\nFar away the intervals round outward by a few ulps of 1e4 (1e-3) and still prune; "
          "a tiny scene keeps its ratios. NaN samples stay NaN, the same bits: a range that may be "
          "NaN decides nothing. Equal operands have equal ranges: no rule may drop either, so "
          "the twin program stays whole. The quadtree stops at tiles of one sample, whatever depth "
          "is asked.\n\n";
    return md.str();
}

/// The field with its shapes in one smooth union of blend width k, or the whole field rotated.
kit::Scene blended_field(float k) {
    kit::Scene s = kit::builtin_scene("field");
    const kit::Node& floor = s.root.children.at(0);
    const kit::Node& shapes = s.root.children.at(1);
    s.root = kit::unite({floor, kit::smooth_unite(k, shapes.children)});
    s.name = "field, smooth union k = " + fmt(k, "%g");
    return s;
}
kit::Scene rotated_field(float degrees) {
    kit::Scene s = kit::builtin_scene("field");
    s.root = kit::rotate({0, 1, 0}, degrees, s.root);
    s.name = "field rotated " + fmt(degrees, "%g") + " degrees about y";
    return s;
}

std::string loose_section(const kit::LabOptions& o, const StudentRules& student) {
    const int n = o.quick ? 128 : 256, depth = o.quick ? 4 : 5;
    std::ostringstream md;
    md << "## Loose bounds: less pruning, never a wrong one\n\n"
       << "Depth " << depth << " (" << (1 << depth) << "^2 tiles), " << n
       << "^2 samples at y = 0.1. A smooth union "
          "can only be pruned where its operands are k apart (there it is a plain min), and the "
          "caps that let a "
          "union chain drop every shape that cannot matter are k looser through it; a rotation "
          "turns the tile's box into a larger box "
          "around the rotated one (the wrapping effect), so every range grows. The 'blend' scene "
          "is the classic "
          "shapes in a smooth union of k = 1.5 (sliced through its camera's target).\n\n"
       << "| scene | program | mean length, engine | yours | wrong, engine | wrong, yours "
          "|\n|---|--:|--:|--:|--:|--:|\n";
    std::vector<kit::Scene> scenes{kit::builtin_scene("field"), blended_field(0.5f),
                                   blended_field(2.0f), rotated_field(30.0f),
                                   kit::builtin_scene("blend")};
    for (size_t i = 0; i < scenes.size(); ++i) {
        const kit::Scene& s = scenes[i];
        kit::progress(int(i + 1), int(scenes.size()), "loose bounds: " + s.name);
        kit::SlicePlane plane = s.name == "blend" ? default_slice(s) : top_slice(0.1f, 7.2f);
        kit::Program program(s.root);
        kit::Image reference = reference_slice(program, plane, n);
        auto at_depth = [&](const kit::PruneRules* rules) {
            Quadtree t(program, plane, n, rules);
            for (int k = 0; k < depth; ++k) t.refine();
            return run_level(t, depth, reference);
        };
        SliceRun e = at_depth(nullptr);
        md << "| " << s.name << " | " << program.size() << " | " << fmt(e.mean_length, "%.1f")
           << " | ";
        if (student.unfinished.empty()) {
            SliceRun y = at_depth(&student.rules);
            md << fmt(y.mean_length, "%.1f") << " | " << e.wrong_pixels << " | "
               << (y.wrong_pixels ? "**" + std::to_string(y.wrong_pixels) + "**" : "0") << " |\n";
        } else {
            md << student.unfinished << " not done | " << e.wrong_pixels << " | |\n";
        }
    }
    md << "\n";
    return md.str();
}

std::string wrong_section(const std::string& out) {
    const int n = 256, depth = 4;
    kit::Scene s = kit::builtin_scene("field");
    kit::Program program(s.root);
    kit::SlicePlane plane = top_slice(0.1f, 7.2f);
    kit::Image reference = reference_slice(program, plane, n);
    kit::PruneRules wrong = midpoint_rules();
    Quadtree t(program, plane, n, &wrong);
    for (int k = 0; k < depth; ++k) t.refine();
    SliceRun r = run_level(t, depth, reference);
    kit::Panel panel{"midpoint rule: " + std::to_string(r.wrong_pixels) + " wrong samples",
                     length_image(t, depth, r, length_scale(program.size())), "",
                     length_scale(program.size()), "length"};
    kit::draw_panels(
        {{"the field's slice", kit::colour_slice(reference, 0.25f, plane.pixel_size(n))}, panel},
        {440, 440},
        "a rule that guesses (keeps the operand whose midpoint wins) is caught: red samples differ")
        .write_png(out + "/lab06_wrong.png");
    std::ostringstream md;
    md << "## A wrong rule is caught, never hidden\n\n"
       << "A rule that keeps the operand whose *midpoint* wins (a guess, not a proof) prunes the "
          "field to "
       << fmt(r.mean_length, "%.1f") << " instructions a sample at depth " << depth << ", and "
       << r.wrong_pixels << " of " << n * n
       << " samples differ from the whole program. They are drawn red and counted, in the report "
          "and the program alike.\n\n![a wrong pruning rule: the red samples "
          "differ](lab06_wrong.png)\n\n";
    return md.str();
}

std::string trace_section(const kit::LabOptions& o) {
    std::ostringstream md;
    md << "## The engine's tracer with and without pruning\n\n"
       << "`render_packets` with `TraceSettings::prune` (the engine's rules), shading on, all "
          "cores, the scene's camera. "
          "Pruning on against off: depths compared bit for bit, the largest depth difference where "
          "both hit, and the "
          "pixels whose stop reason (hit, miss, budget) changed.\n\n"
       << "| scene | pixels | prune | time | node evaluations / pixel | depths differing | max "
          "depth difference | stop reasons differing |\n"
          "|---|--:|---|--:|--:|--:|--:|--:|\n";
    // The chosen scene (the one the figure shows), then the field and the classic scene for
    // comparison: many primitives against a handful.
    const kit::Scene chosen = kit::options_scene(o);
    std::string notes;  // each frame's trace_health line
    std::vector<kit::Scene> scenes{chosen};
    for (const char* name : {"field", "classic"})
        if (chosen.name != name) scenes.push_back(kit::builtin_scene(name));
    scenes.push_back(kit::grazing_floor(640, 360));  // rays that graze: the budget, counted
    for (size_t i = 0; i < scenes.size(); ++i) {
        kit::Scene s = scenes[i];
        const std::string& name = s.name;
        kit::progress(int(i + 1), int(scenes.size()),
                      "tracing '" + name + "' with and without pruning");
        if (o.quick) s.camera.width /= 2, s.camera.height /= 2;  // --quick: a quarter of the pixels
        kit::Program program(s.root);
        kit::TraceSettings ts;
        ts.light = s.light,
        ts.epsilon = kit::scene_epsilon(s.camera);  // relative to the scene's size
        kit::TraceImages off = kit::render_packets(program, s.camera, ts);
        ts.prune = true;
        kit::TraceImages on = kit::render_packets(program, s.camera, ts);
        const kit::TraceHealth health =
            kit::trace_health(on, ts, s.camera);  // say it when the picture is wrong
        std::cout << "lab06: '" << name << "' pruned frame: " << health.summary() << "\n"
                  << (health.ok() ? "" : "lab06: " + health.hint() + "\n");
        notes += "- '" + name + "': " + health.summary() +
                 (health.ok() ? "" : ". " + health.hint()) + "\n";
        long differ = 0, reasons = 0;
        double worst = 0;  // largest |t_on - t_off| where both hit
        for (size_t i = 0; i < off.depth.pixels.size(); ++i) {
            differ += std::memcmp(&off.depth.pixels[i], &on.depth.pixels[i], sizeof(float)) != 0;
            reasons += off.reason.pixels[i] != on.reason.pixels[i];
            if (off.reason.pixels[i] == 0 && on.reason.pixels[i] == 0)
                worst = std::max(worst, double(std::abs(off.depth.pixels[i] - on.depth.pixels[i])));
        }
        const double px = double(s.camera.width) * s.camera.height;
        for (bool prune : {false, true}) {
            ts.prune = prune;
            kit::Timing t = kit::time_runs([&] { kit::render_packets(program, s.camera, ts); },
                                           o.quick ? 1 : 3, o.quick ? 2 : 15, o.quick ? 0.1 : 1.0);
            const kit::TraceImages& img = prune ? on : off;
            md << "| " << name << " | " << s.camera.width << "x" << s.camera.height << " | "
               << (prune ? "on" : "off") << " | " << fmt(t.min_s * 1e3, "%.1f") << " ms | "
               << fmt(double(img.node_evaluations) / px, "%.0f") << " | "
               << (prune ? std::to_string(differ) + " | " + fmt(worst) + " | " +
                               std::to_string(reasons)
                         : " | | ")
               << " |\n";
        }
    }
    md << "\nThe pruned frames, counted (`kit::trace_health`):\n\n" << notes;
    md << "\nEvery evaluation of the pruned tracer computes the whole program's float, bit for "
          "bit. The image is "
          "not bit for bit the same: the tracer also crosses depth ranges a bound proves empty "
          "without a step, so a "
          "ray resumes where the unpruned one would have stepped. The hits are the same (a ray "
          "that spent its budget "
          "may now finish) and the depths agree to the tracer's epsilon (kit::scene_epsilon: 1e-4 "
          "for these scenes); the columns above count both.\n";
    md << "\nThe figure: scene '" << chosen.name
       << "' traced with pruning, its program length beside its step count.\n"
       << "\n![the engine's pruned tracer on '" << chosen.name
       << "': program length beside step count](lab06_trace.png)\n\n";
    lab06::trace_figure(chosen).write_png(o.out + "/lab06_trace.png");
    return md.str();
}

}  // namespace

int run_report(const kit::LabOptions& o) {
    std::filesystem::create_directories(o.out);
    StudentRules student = student_rules();
    Depths depths = depth_section(o, student);
    kit::write_sweep(o.out + "/lab06_sweep", depths.sweep);
    // Every row's error is 0 by construction (bit for bit) unless a rule is wrong, which a log
    // axis cannot show: the plot shows the work against the time, its title the wrong samples.
    kit::PlotSpec plot;
    double wrong = 0;
    for (const kit::SweepRow& r : depths.sweep.rows) wrong += r.error;
    plot.title = "Pruning the slice of '" + kit::options_scene(o).name + "' (" +
                 fmt(wrong, "%.0f") + " wrong)";
    plot.x_label = "time, fastest of the repeats (s)",
    plot.y_label = "node evaluations (point + interval)";
    for (const kit::SweepRow& r : depths.sweep.rows) {
        auto s = std::find_if(plot.series.begin(), plot.series.end(),
                              [&](const kit::Series& x) { return x.name == r.method; });
        if (s == plot.series.end())
            s = plot.series.insert(plot.series.end(), kit::Series{r.method});
        s->x.push_back(r.time.min_s), s->y.push_back(r.work);
        // Each point says its depth, so the plot reads without the table (the whole program is one
        // point).
        s->labels.push_back(r.method == "no pruning" ? "" : "depth " + fmt(r.value, "%.0f"));
    }
    kit::write_plot(o.out + "/lab06_sweep", plot);
    std::string md =
        "# Lab 06 — leaving out what a scene does not need: report\n\n" + depths.md +
        "![node evaluations against run time, one point per depth](lab06_sweep.png)\n\n"
        "Data: [lab06_sweep.csv](lab06_sweep.csv) (error column: samples differing from the whole "
        "program).\n\n";
    md += interval_section();  // one at a time, in order (their progress lines too)
    md += slice_cases_section(student);
    md += loose_section(o, student);
    md += wrong_section(o.out);
    md += trace_section(o);
    std::ofstream(o.out + "/lab06_report.md") << md;
    std::cout << "lab06: report written to " << o.out << "/lab06_report.md\n";
    return 0;
}

}  // namespace lab06
