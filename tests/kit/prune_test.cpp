// Tests of kit/prune: the rules for min and max (NaN never pruned), pruned tapes equal the full
// program bit for bit inside their box, nesting shortens, and the pruned tracer's images.
#include "kit/prune.hpp"

#include "kit/scenes.hpp"
#include "kit/trace.hpp"

#include <catch2/catch.hpp>

#include <cmath>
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

TEST_CASE("prune tapes equal the full program bit for bit in their box, nested ones are shorter",
          "[kit][prune]") {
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

TEST_CASE("prune the pruned tracer gives the unpruned images bit for bit", "[kit][prune][trace]") {
    for (const char* name : {"classic", "csg", "grazing", "field"}) {
        const Scene scene = builtin_scene(name);
        const Program program(scene.root);
        Camera cam = scene.camera;
        cam.width = 96, cam.height = 54;
        TraceSettings s;
        s.threads = 2;
        s.light = scene.light;
        const TraceImages a = render_packets(program, cam, s);
        s.prune = true;
        const TraceImages b = render_packets(program, cam, s);
        CAPTURE(name, a.node_evaluations, b.node_evaluations);
        CHECK(a.depth.pixels == b.depth.pixels);
        CHECK(a.steps.pixels == b.steps.pixels);
        CHECK(a.reason.pixels == b.reason.pixels);
        CHECK(a.shaded.pixels == b.shaded.pixels);
        CHECK(a.evaluations == b.evaluations);
        CHECK(b.node_evaluations <= a.node_evaluations);
    }
}
