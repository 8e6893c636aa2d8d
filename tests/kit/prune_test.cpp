// Tests of kit/prune: the rules for min and max (NaN never pruned), pruned tapes equal the full
// program bit for bit inside their box, nesting shortens, and the pruned tracer's images.
#include "kit/prune.hpp"

#include "kit/scene_file.hpp"
#include "kit/scenes.hpp"
#include "kit/trace.hpp"
#include "kit/vm_file.hpp"

#include "grading/catch.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

using namespace kit;

TEST_CASE("prune rules for min and max, and never on a bound that may be NaN", "[kit][prune]") {
    const Interval lo{0.0f, 1.0f}, hi{2.0f, 3.0f}, overlap{0.5f, 2.5f};
    CHECK(prune_min(lo, hi) == Choice::a);
    CHECK(prune_min(hi, lo) == Choice::b);
    CHECK(prune_min(lo, overlap) == Choice::both);
    CHECK(prune_max(lo, hi) == Choice::b);
    CHECK(prune_max(hi, lo) == Choice::a);
    CHECK(prune_min(Interval::unknown(), hi) == Choice::both);
    CHECK(prune_min(lo, Interval::point(std::nanf(""))) == Choice::both);
    // Touching ranges: min(a, b) with b >= a everywhere returns a (glm's b < a ? b : a).
    CHECK(prune_min(Interval{0.0f, 1.0f}, Interval{1.0f, 2.0f}) == Choice::a);
}

TEST_CASE("prune with another interval pass: the engine's own gives the same tape, one that knows "
          "nothing prunes nothing",
          "[kit][prune]") {
    const Program program(builtin_scene("field").root);
    const Tape full = tape_of(program);
    const IntervalBox box = IntervalBox::of(vec3(-1.0f, 0.0f, -1.0f), vec3(0.0f, 0.5f, 0.0f));
    PruneRules same, nothing;
    int calls = 0;
    same.intervals = [&](const std::vector<Program::Instr>& code, const IntervalBox& b,
                         std::vector<Interval>& values, std::vector<IntervalBox>& points,
                         const PrimitiveBoundFn* primitive) {
        ++calls;
        eval_intervals(code, b, values, points, primitive);
    };
    nothing.intervals = [](const std::vector<Program::Instr>& code, const IntervalBox& b,
                           std::vector<Interval>& values, std::vector<IntervalBox>& points,
                           const PrimitiveBoundFn*) {
        eval_intervals(code, b, values, points);
        std::fill(values.begin(), values.end(), Interval::unknown());
    };
    const Tape engine = prune(full, box), with_same = prune(full, box, same);
    CHECK(calls == 1);
    CHECK(with_same.size() == engine.size());
    CHECK(engine.size() < full.size());
    CHECK(prune(full, box, nothing).size() == full.size());
}

TEST_CASE("prune tapes equal the full program bit for bit in their box, nested ones are shorter",
          "[kit][prune][bit-for-bit]") {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (const std::string& name : builtin_scene_names()) {
        const Scene scene = builtin_scene(name);
        const Program program(scene.root);
        const Tape full = tape_of(program);
        for (int k = 0; k < 20; ++k) {
            const vec3 c(10.0f * u(rng) - 5.0f, 3.0f * u(rng) - 1.0f, 10.0f * u(rng) - 5.0f);
            const vec3 h(0.1f + u(rng), 0.1f + u(rng), 0.1f + u(rng));
            const Tape outer = prune(full, IntervalBox::of(c - h, c + h));
            const Tape inner = prune(outer, IntervalBox::of(c - 0.5f * h, c + 0.5f * h));
            CHECK(outer.size() <= full.size());
            CHECK(inner.size() <= outer.size());
            for (int j = 0; j < 20; ++j) {
                const vec3 p = c + 0.5f * h * vec3(2 * u(rng) - 1, 2 * u(rng) - 1, 2 * u(rng) - 1);
                const float want = program.eval(p);
                CAPTURE(name, p.x, p.y, p.z, want, outer.size(), inner.size());
                CHECK(outer.eval(p) == want);
                CHECK(inner.eval(p) == want);
            }
        }
    }
}

TEST_CASE("prune stiff cases: far, tiny, NaN, ties and a box of one point, bit for bit",
          "[kit][prune][stiff][bit-for-bit]") {
    std::mt19937 rng(12);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const Node field = builtin_scene("field").root;
    const Node nan_first =
        unite({expression(parse_vm("_0 var-x\n_1 sqrt _0\n_2 const 0.5\n_3 sub _1 _2\n", "nan")),
               translate({0, 0, 3}, sphere(1.5f))});
    struct Case {
        const char* name;
        Node root;
        vec3 centre;
        float size;  // of the region the boxes are drawn in
    };
    const std::vector<Case> cases{
        {"far", translate({1e4f, 0, 1e4f}, field), {1e4f, 0.1f, 1e4f}, 6.0f},
        {"tiny", scale(1e-4f, field), {0, 1e-5f, 0}, 6e-4f},
        {"nan", nan_first, {0, 0, 0}, 4.0f},
        {"twin", unite({sphere(2.0f), sphere(2.0f)}), {0, 0, 0}, 3.0f},
    };
    for (const Case& c : cases) {
        const Program program(c.root);
        const Tape full = tape_of(program);
        long nan_samples = 0, shorter = 0;
        for (int k = 0; k < 40; ++k) {
            const vec3 m = c.centre + c.size * vec3(2 * u(rng) - 1, 0.1f * u(rng), 2 * u(rng) - 1);
            const vec3 h = 0.05f * c.size * vec3(u(rng), u(rng), u(rng));
            const Tape t = prune(full, IntervalBox::of(m - h, m + h));
            shorter += t.size() < full.size();
            for (int j = 0; j < 10; ++j) {
                const vec3 p = m + h * vec3(2 * u(rng) - 1, 2 * u(rng) - 1, 2 * u(rng) - 1);
                const float want = program.eval(p), got = t.eval(p);
                nan_samples += std::isnan(want);
                CAPTURE(c.name, p.x, p.y, p.z, want, got, t.size());
                CHECK(std::memcmp(&want, &got, sizeof want) == 0);
            }
            // A box of one point: pruned to almost nothing, the same float there.
            const Tape point = prune(full, IntervalBox::of(m, m));
            const float want = program.eval(m), got = point.eval(m);
            CHECK(std::memcmp(&want, &got, sizeof want) == 0);
        }
        CAPTURE(c.name, shorter, nan_samples);
        if (std::string(c.name) == "twin") CHECK(shorter == 0);  // equal ranges decide nothing
        else CHECK(shorter > 0);
        if (std::string(c.name) == "nan") CHECK(nan_samples > 0);
    }
}

TEST_CASE("prune the pruned tracer: the same hits, depths to epsilon, fewer evaluations",
          "[kit][prune][trace]") {
    // Pruning keeps every float a march computes inside a cell; crossing an empty cell moves where
    // a ray resumes, so a hit's depth may move by up to about epsilon / cos(angle of incidence)
    // (sphere tracing stops anywhere within epsilon of the surface). A ray that spent its budget
    // unpruned (grazing a floor) may now reach a hit or a miss with steps to spare; any other
    // change of stop reason (a silhouette ray far from the origin) is rare: at most 0.1%.
    // The many-primitive scenes: the built-in field, and a file of 289 primitives (Lab 06's).
    const std::string forest = std::string(LABKIT_SOURCE_DIR) + "/labs/06-pruning/forest.scene";
    for (const std::string name :
         {"classic", "csg", "grazing", "thin", "blend", "field", "far1e4", forest.c_str()}) {
        const Scene scene = resolve_scene(name);
        const Program program(scene.root);
        Camera cam = scene.camera;
        cam.width = 160, cam.height = 90;
        TraceSettings s;
        s.threads = 2;
        s.light = scene.light;
        const TraceImages a = render_packets(program, cam, s);
        s.prune = true;
        const TraceImages b = render_packets(program, cam, s);
        long differ = 0, hits = 0;
        float depth = 0.0f;
        for (size_t i = 0; i < a.reason.pixels.size(); ++i) {
            if (a.reason.pixels[i] != b.reason.pixels[i])
                differ += a.reason.pixels[i] != float(int(StopReason::budget));
            else if (a.reason.pixels[i] == float(int(StopReason::hit))) {
                ++hits;
                depth = std::max(depth, std::abs(a.depth.pixels[i] - b.depth.pixels[i]) /
                                            a.depth.pixels[i]);
            }
            CHECK(std::isfinite(b.depth.pixels[i]));
        }
        CAPTURE(name, a.node_evaluations, b.node_evaluations, differ, hits, depth);
        CHECK(hits > 0);
        CHECK(differ <= long(a.reason.pixels.size()) / 1000);
        CHECK(depth <= 20.0f * s.epsilon);  // relative: far1e4's t is float-rounded at 1e4
        CHECK(b.node_evaluations < a.node_evaluations);
        CHECK(b.evaluations <= a.evaluations);
        for (float v : b.shaded.pixels) CHECK(std::isfinite(v));
    }
}

TEST_CASE("prune the pruned tracer stops on NaN and spends no budget in empty space",
          "[kit][prune][trace]") {
    // A scene that is NaN everywhere is never pruned or crossed: every ray stops with a bad value.
    const Program nan_scene(parse_scene("smooth_union 1 { union { } union { } }").root);
    Camera cam = builtin_scene("classic").camera;
    cam.width = 40, cam.height = 24;
    TraceSettings s;
    s.prune = true;
    s.threads = 2;
    const TraceImages bad = render_packets(nan_scene, cam, s);
    for (float r : bad.reason.pixels) CHECK(r == float(int(StopReason::bad_value)));
    // A budget of 1 step: rays that would have spent it far from the surface cross to it first.
    s.max_steps = 1;
    const TraceImages one = render_packets(Program(builtin_scene("classic").root), cam, s);
    for (float st : one.steps.pixels) CHECK(st <= 1.0f);
}

TEST_CASE("prune a repeat many cells away is not pruned on a bound its rounding escapes",
          "[kit][prune]") {
    const Program program(
        unite({repeat(vec3(1.3f, 1e9f, 1e9f), plane({1, 0, 0}, 0)), plane({0, 1, 0}, 0.6500004f)}));
    const Tape pruned =
        prune(tape_of(program), IntervalBox::of(vec3(-20.0f, 0.0f, 0.0f), vec3(20.0f, 0.0f, 0.0f)));
    for (int i = 0; i <= 400001; ++i) {
        const vec3 p(i == 400001 ? -14.9499989f : -20.0f + 40.0f * float(i) / 400000.0f, 0.0f,
                     0.0f);
        if (pruned.eval(p) != program.eval(p)) {
            CAPTURE(p.x, pruned.eval(p), program.eval(p), pruned.size(), program.size());
            FAIL("the pruned program differs from the whole program");
        }
    }
}

TEST_CASE("prune rules on ranges that may be NaN: keep the first operand, bit for bit",
          "[kit][prune][bit-for-bit]") {
    // glm's min(a, b) = b < a ? b : a and max(a, b) = a < b ? b : a return a where either is
    // NaN. So a rule that keeps a is exact when b < a (max: a < b) never holds for the values
    // that are not NaN, NaN flags or not; one that keeps b needs neither to be NaN. Proved here
    // on every pair of ranges with ends in -4..4 (ties common), with and without the NaN flag
    // (8,100 pairs: all of them, not a sample), at every pair of their samples and NaN.
    const float nan = std::nanf("");
    long decided_with_nan = 0, wrong = 0;
    auto same = [](float x, float y) { return std::memcmp(&x, &y, sizeof x) == 0; };
    std::vector<Interval> ranges;
    for (int lo = -4; lo <= 4; ++lo)
        for (int hi = lo; hi <= 4; ++hi)
            for (bool maybe_nan : {false, true})
                ranges.push_back({float(lo), float(hi), maybe_nan});
    for (const Interval& a : ranges)
        for (const Interval& b : ranges) {
            const Choice cmin = prune_min(a, b), cmax = prune_max(a, b);
            decided_with_nan += (a.maybe_nan || b.maybe_nan) && cmin != Choice::both;
            for (int i = 0; i <= 5; ++i)
                for (int j = 0; j <= 5; ++j) {
                    const float x =
                        i == 5 ? (a.maybe_nan ? nan : a.lo) : a.lo + (a.hi - a.lo) * i / 4;
                    const float y =
                        j == 5 ? (b.maybe_nan ? nan : b.lo) : b.lo + (b.hi - b.lo) * j / 4;
                    const bool ok_min =
                        cmin == Choice::both || same(glm::min(x, y), cmin == Choice::a ? x : y);
                    const bool ok_max =
                        cmax == Choice::both || same(glm::max(x, y), cmax == Choice::a ? x : y);
                    if (ok_min && ok_max) continue;
                    ++wrong;
                    CAPTURE(a.lo, a.hi, a.maybe_nan, b.lo, b.hi, b.maybe_nan, x, y);
                    CHECK(ok_min);
                    CHECK(ok_max);
                }
        }
    CHECK(wrong == 0);
    CHECK(decided_with_nan > 1000);  // the rules do decide where NaN may be: not a vacuous pass
}

TEST_CASE("prune decides past a sqrt that may be NaN: sqrt(1 - x^2) over |x| <= 2",
          "[kit][prune][bit-for-bit]") {
    // min(sqrt(1 - x^2), 3): the root is at most 1 where it is not NaN, so the min is the root
    // (NaN where it is: glm's min returns its first operand). max(5, root): always 5. Before the
    // root kept its range beside the NaN flag, neither could be decided.
    const char* text = "_0 var-x\n_1 square _0\n_2 const 1\n_3 sub _2 _1\n_4 sqrt _3\n"
                       "_5 const 3\n_6 min _4 _5\n_7 const 5\n_8 max _7 _6\n_9 add _8 _6\n";
    const Program program(expression(parse_vm(text, "root")));
    const Tape full = tape_of(program);
    const Tape t = prune(full, IntervalBox::of(vec3(-2.0f, 0.0f, 0.0f), vec3(2.0f, 0.0f, 0.0f)));
    CAPTURE(full.size(), t.size());
    CHECK(t.size() == full.size() - 3);  // min -> the root, max -> 5, the 3 left out
    long nan = 0;
    for (int i = 0; i <= 400; ++i) {
        const vec3 p(-2.0f + 4.0f * float(i) / 400.0f, 0.0f, 0.0f);
        const float want = program.eval(p), got = t.eval(p);
        nan += std::isnan(want);
        CAPTURE(p.x, want, got);
        CHECK(std::memcmp(&want, &got, sizeof want) == 0);
    }
    CHECK(nan > 100);
}
