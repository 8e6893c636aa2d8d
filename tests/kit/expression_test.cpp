// Tests of expression programs (kit/scene's Expression, kit/vm_file, kit/render2d): the .vm
// reader and its errors, the scene format's expression node, and differential tests of every
// fast path against the scalar reference (Program::eval) on thousands of random programs drawn
// with a fixed seed: the pruned tapes and the SIMD leaves of the 2D renderer, kit::prune's
// tapes, the packet tracer; bit for bit, NaN included (any NaN equals any NaN).
#include "kit/glsl.hpp"
#include "kit/gradient.hpp"
#include "kit/interval.hpp"
#include "kit/prune.hpp"
#include "kit/render2d.hpp"
#include "kit/scene_file.hpp"
#include "kit/scenes.hpp"
#include "kit/trace.hpp"
#include "kit/vm_file.hpp"

#include "grading/catch.hpp"

#include <cmath>
#include <cstring>
#include <random>
#include <string>

using namespace kit;

namespace {

bool same(float a, float b) {
    if (a != a && b != b) return true;
    std::uint32_t x, y;
    std::memcpy(&x, &a, 4), std::memcpy(&y, &b, 4);
    return x == y;
}

using E = Expression::Op;

struct Builder {
    Expression e;
    int add(E op, int a = 0, int b = 0, float c = 0.0f) {
        e.code.push_back({op, a, b, c});
        return int(e.code.size()) - 1;
    }
};

/// A random program: circles, lines and sqrt's that may see negatives (NaN), combined with
/// min/max as left-deep chains or balanced trees, with random arithmetic in between; or (one in
/// four) a fully random SSA list, whose values overflow and make NaN from inf - inf.
Expression random_expression(std::mt19937& rng) {
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::uniform_int_distribution<int> pick(0, 99);
    Builder b;
    const int x = b.add(E::var_x), y = b.add(E::var_y);
    if (pick(rng) < 25) {  // wild
        const int n = 5 + pick(rng) % 40;
        for (int k = 0; k < n; ++k) {
            const int size = int(b.e.code.size());
            std::uniform_int_distribution<int> arg(0, size - 1);
            const E ops[] = {E::constant, E::add,  E::sub, E::mul, E::neg,
                             E::square,   E::sqrt, E::min, E::max};
            const E op = ops[pick(rng) % 9];
            if (op == E::constant) b.add(op, 0, 0, 8.0f * u(rng));
            else b.add(op, arg(rng), arg(rng));
        }
        return b.e;
    }
    std::vector<int> shapes;
    const int count = 2 + pick(rng) % 12;
    for (int s = 0; s < count; ++s) {
        const int kind = pick(rng) % 4;
        int v;
        if (kind <= 1) {  // a circle
            const int dx = b.add(E::sub, x, b.add(E::constant, 0, 0, u(rng)));
            const int dy = b.add(E::sub, y, b.add(E::constant, 0, 0, u(rng)));
            const int r2 = b.add(E::add, b.add(E::square, dx), b.add(E::square, dy));
            v = b.add(E::sub, b.add(E::sqrt, r2),
                      b.add(E::constant, 0, 0, 0.05f + 0.3f * std::fabs(u(rng))));
        } else if (kind == 2) {  // a half-plane
            const int ax = b.add(E::mul, x, b.add(E::constant, 0, 0, u(rng)));
            const int by = b.add(E::mul, y, b.add(E::constant, 0, 0, u(rng)));
            v = b.add(E::add, b.add(E::add, ax, by), b.add(E::constant, 0, 0, 0.3f * u(rng)));
        } else {  // sqrt of something that goes negative: NaN on part of the square
            const int lin = b.add(E::add, b.add(E::mul, x, b.add(E::constant, 0, 0, u(rng))),
                                  b.add(E::constant, 0, 0, 0.5f * u(rng)));
            v = b.add(E::sub, b.add(E::sqrt, lin), b.add(E::constant, 0, 0, 0.2f));
        }
        if (pick(rng) < 20) v = b.add(E::neg, v);
        if (pick(rng) < 10) v = b.add(E::mul, v, b.add(E::constant, 0, 0, 2.0f * u(rng)));
        shapes.push_back(v);
    }
    const E combine = pick(rng) < 70 ? E::min : E::max;
    auto other = [&] { return pick(rng) < 20 ? (combine == E::min ? E::max : E::min) : combine; };
    if (pick(rng) < 50) {  // a left-deep chain: min(min(min(a, b), c), d)
        int acc = shapes[0];
        for (size_t i = 1; i < shapes.size(); ++i) acc = b.add(other(), acc, shapes[i]);
    } else {  // a balanced tree
        while (shapes.size() > 1) {
            std::vector<int> next;
            for (size_t i = 0; i + 1 < shapes.size(); i += 2)
                next.push_back(b.add(other(), shapes[i], shapes[i + 1]));
            if (shapes.size() % 2) next.push_back(shapes.back());
            shapes = next;
        }
    }
    return b.e;
}

std::string vm_path() { return std::string(LABKIT_SOURCE_DIR) + "/labs/06-pruning/prospero.vm"; }

}  // namespace

TEST_CASE("vm files: read, written back, and errors that name the line", "[kit][expression]") {
    const Expression e =
        parse_vm("# a circle\n_0 var-x\n_1 var-y\n_2 square _0\n_3 square _1\n_4 add _2 _3\n"
                 "_5 sqrt _4\n_6 const 0.5\n_7 sub _5 _6\n");
    REQUIRE(e.code.size() == 8);
    const Program p(expression(e));
    CHECK(p.eval({0.3f, 0.4f, 7.0f}) == std::sqrt(0.3f * 0.3f + 0.4f * 0.4f) - 0.5f);
    const Expression back = parse_vm(vm_to_text(e));
    REQUIRE(back.code.size() == e.code.size());
    for (size_t k = 0; k < e.code.size(); ++k) {
        CHECK(back.code[k].op == e.code[k].op);
        CHECK(back.code[k].c == e.code[k].c);
    }
    auto error_of = [](const std::string& text) {
        try {
            parse_vm(text, "bad.vm");
        } catch (const SceneError& err) { return std::string(err.what()); }
        return std::string("no error");
    };
    CHECK_THAT(error_of("_0 var-x\n_1 cube _0\n"),
               Catch::Matchers::ContainsSubstring("bad.vm:2:") &&
                   Catch::Matchers::ContainsSubstring("unknown opcode 'cube'"));
    CHECK_THAT(error_of("_0 var-x\n\n_1 add _0 _2\n"),
               Catch::Matchers::ContainsSubstring("bad.vm:3:") &&
                   Catch::Matchers::ContainsSubstring("before its definition"));
    CHECK_THAT(error_of("_0 var-x\n_1 add _0\n"),
               Catch::Matchers::ContainsSubstring("bad.vm:2:") &&
                   Catch::Matchers::ContainsSubstring("takes 2 arguments, found 1"));
    CHECK_THAT(error_of("_0 const\n"), Catch::Matchers::ContainsSubstring("bad.vm:1:") &&
                                           Catch::Matchers::ContainsSubstring("takes 1 argument"));
    CHECK_THAT(error_of("_0 const x1\n"), Catch::Matchers::ContainsSubstring("bad.vm:1:") &&
                                              Catch::Matchers::ContainsSubstring("finite number"));
    CHECK_THAT(error_of("_0 var-x\n_0 var-y\n"),
               Catch::Matchers::ContainsSubstring("bad.vm:2:") &&
                   Catch::Matchers::ContainsSubstring("second time"));
    CHECK_THAT(error_of("# nothing\n"), Catch::Matchers::ContainsSubstring("no instructions"));
}

TEST_CASE("the scene format's expression node, and --scene FILE.vm", "[kit][expression]") {
    const Scene s = parse_scene(
        "intersection {\n  expression {\n    a var-x\n    b const 0.25\n    c sub a b\n  }\n"
        "  box 1 1 1\n}\n");
    const Program p(s.root);
    CHECK(p.eval({1.0f, 0.0f, 0.0f}) == 0.75f);
    const Scene again = parse_scene(scene_to_text(s));
    CHECK(Program(again.root).eval({0.5f, 0.2f, 0.1f}) == p.eval({0.5f, 0.2f, 0.1f}));
    auto error_of = [](const std::string& text) {
        try {
            parse_scene(text, "bad.scene");
        } catch (const SceneError& err) { return std::string(err.what()); }
        return std::string("no error");
    };
    CHECK_THAT(error_of("expression {\n a var-x\n b add a z\n}\n"),
               Catch::Matchers::ContainsSubstring("bad.scene:3:") &&
                   Catch::Matchers::ContainsSubstring("'z' is not one"));
    CHECK_THAT(error_of("expression {\n a var-w\n}\n"),
               Catch::Matchers::ContainsSubstring("bad.scene:2:") &&
                   Catch::Matchers::ContainsSubstring("unknown opcode"));
    // The GLSL export writes one statement per instruction.
    const std::string glsl = export_glsl(s);
    CHECK_THAT(glsl, Catch::Matchers::ContainsSubstring(".x;"));
    const Scene vm = resolve_scene(vm_path());
    CHECK(vm.name == "prospero.vm");
    CHECK(Program(vm.root).size() > 7866);
}

TEST_CASE("expression gradients by dual numbers, intervals that contain every value",
          "[kit][expression]") {
    Builder b;
    const int x = b.add(E::var_x), y = b.add(E::var_y);
    b.add(E::sub, b.add(E::sqrt, b.add(E::add, b.add(E::square, x), b.add(E::mul, y, y))),
          b.add(E::constant, 0, 0, 1.0f));
    const Program p(expression(b.e));
    const Dual3 g = gradient(p, vec3(0.6f, 0.8f, 3.0f));
    CHECK(g.d.x == Approx(0.6f));
    CHECK(g.d.y == Approx(0.8f));
    CHECK(g.d.z == 0.0f);
    // sqrt of a range reaching below 0 may be NaN; a division by a range holding 0 too.
    CHECK(sqrt(Interval{-1.0f, 4.0f, false}).maybe_nan);
    CHECK(!sqrt(Interval{0.0f, 4.0f, false}).maybe_nan);
    CHECK((Interval{1.0f, 2.0f, false} / Interval{-1.0f, 1.0f, false}).maybe_nan);
}

TEST_CASE("differential: random expressions, pruned and SIMD against the scalar reference",
          "[kit][expression][differential][bit-for-bit]") {
    std::mt19937 rng(20260601);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    constexpr int kPrograms = 3000, kN = 40;  // 40: one 4 x 4 split, edge tiles cut
    const std::vector<float> axis = pixel_axis(kN);
    long nan_programs = 0, pruned_shorter = 0, checked = 0;
    for (int i = 0; i < kPrograms; ++i) {
        const Expression e = random_expression(rng);
        const Program program(expression(e));
        const ExprTape tape = ExprTape::of(program), grouped = grouped_by_operation(tape);
        // The 2D renderer, pruned and not, field and inside/outside, against Program::eval.
        Render2DSettings s;
        s.size = kN, s.threads = 1, s.field = true;
        const Render2D pruned = render2d(tape, s);
        s.prune = false;
        const Render2D full = render2d(tape, s);
        s.prune = true, s.field = false;
        const Render2D filled = render2d(tape, s);
        bool any_nan = false;
        for (int py = 0; py < kN; ++py)
            for (int px = 0; px < kN; ++px) {
                const size_t at = size_t(py) * kN + size_t(px);
                const float want = program.eval({axis[size_t(px)], -axis[size_t(py)], 0.0f});
                any_nan |= want != want;
                if (!same(pruned.field[at], want) || !same(full.field[at], want) ||
                    filled.inside[at] != (want < 0.0f) ||
                    !same(tape.eval(axis[size_t(px)], -axis[size_t(py)]), want) ||
                    !same(grouped.eval(axis[size_t(px)], -axis[size_t(py)]), want)) {
                    CAPTURE(i, px, py, want, pruned.field[at], full.field[at],
                            int(filled.inside[at]));
                    CAPTURE(vm_to_text(e));
                    FAIL("a fast path differs from the reference");
                }
                ++checked;
            }
        nan_programs += any_nan;
        // Tapes pruned over random boxes: the same floats inside the box (2D and kit::prune).
        const Tape whole = tape_of(program);
        for (int k = 0; k < 3; ++k) {
            const float cx = u(rng), cy = u(rng), hx = 0.02f + 0.5f * std::fabs(u(rng)),
                        hy = 0.02f + 0.5f * std::fabs(u(rng));
            Interval range;
            const ExprTape t =
                prune_expr(tape, {cx - hx, cx + hx, false}, {cy - hy, cy + hy, false},
                           Interval::point(0.0f), nullptr, &range);
            const Tape kt =
                prune(whole, IntervalBox::of({cx - hx, cy - hy, 0.0f}, {cx + hx, cy + hy, 0.0f}));
            pruned_shorter += t.size() < tape.size();
            for (int j = 0; j < 8; ++j) {
                const vec3 p(cx + hx * u(rng), cy + hy * u(rng), 0.0f);
                const float want = program.eval(p);
                if (!same(t.eval(p.x, p.y), want) || !same(kt.eval(p), want) ||
                    !range.contains(want)) {
                    CAPTURE(i, p.x, p.y, want, t.eval(p.x, p.y), kt.eval(p), range.lo, range.hi,
                            range.maybe_nan);
                    CAPTURE(vm_to_text(e));
                    FAIL("a pruned tape differs from the whole program in its box");
                }
            }
        }
    }
    CAPTURE(nan_programs, pruned_shorter, checked);
    CHECK(nan_programs > kPrograms / 20);   // NaN-producing programs are among them
    CHECK(pruned_shorter > kPrograms / 2);  // and pruning had work to do
}

TEST_CASE("differential: the sixteen-box interval pass equals the scalar one, bit for bit",
          "[kit][expression][differential][bit-for-bit]") {
    std::mt19937 rng(99);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    auto bits = [](float v) {
        std::uint32_t b;
        std::memcpy(&b, &v, 4);
        return b;
    };
    for (int i = 0; i < 1000; ++i) {
        const ExprTape tape = ExprTape::of(random_expression(rng));
        Interval x[kPruneBoxes], y[kPruneBoxes], got[kPruneBoxes];
        for (int q = 0; q < kPruneBoxes; ++q) {
            const float cx = u(rng), cy = u(rng),
                        h = std::ldexp(1.0f, -(i % 12)) * std::fabs(u(rng));
            x[q] = {cx - h, cx + h, false}, y[q] = {cy - h, cy + h, false};
        }
        std::vector<BoxChoice> choice(tape.code.size());
        prune_boxes(tape.code.data(), tape.code.size(), x, y, Interval::point(0.0f), nullptr,
                    choice.data(), got);
        for (const BoxChoice& c : choice) REQUIRE((c.a & c.b) == 0);  // a or b, never both
        // The kernel of every instruction set this machine runs: the same ranges and choices.
        for (const char* target : {"avx512f", "avx2", "baseline"}) {
            std::vector<BoxChoice> other(tape.code.size());
            Interval r[kPruneBoxes];
            if (!prune_boxes_on(target, tape.code.data(), tape.code.size(), x, y,
                                Interval::point(0.0f), nullptr, other.data(), r))
                continue;
            for (size_t k = 0; k < other.size(); ++k) {
                CAPTURE(target, k);
                REQUIRE(other[k].a == choice[k].a);
                REQUIRE(other[k].b == choice[k].b);
            }
            for (int q = 0; q < kPruneBoxes; ++q) {
                CAPTURE(target, q);
                REQUIRE(r[q].maybe_nan == got[q].maybe_nan);
                CHECK(bits(r[q].lo) == bits(got[q].lo));
                CHECK(bits(r[q].hi) == bits(got[q].hi));
            }
        }
        for (int q = 0; q < kPruneBoxes; ++q) {
            Interval want;
            prune_expr(tape, x[q], y[q], Interval::point(0.0f), nullptr, &want);
            CAPTURE(i, q, want.lo, want.hi, want.maybe_nan, got[q].lo, got[q].hi, got[q].maybe_nan);
            REQUIRE(want.maybe_nan == got[q].maybe_nan);
            if (!want.maybe_nan) {
                CHECK(bits(want.lo) == bits(got[q].lo));
                CHECK(bits(want.hi) == bits(got[q].hi));
            }
        }
    }
}

TEST_CASE(
    "differential: the packet tracer on expression scenes and kit::prune on every built-in scene",
    "[kit][expression][differential]") {
    std::mt19937 rng(7);
    for (int i = 0; i < 40; ++i) {
        Scene scene;
        scene.root = intersect({expression(random_expression(rng)), box({1.0f, 1.0f, 0.2f})});
        scene.camera = Camera{{0.3f, -0.4f, 3.0f}, {0, 0, 0}, {0, 1, 0}, 40.0f, 40, 30};
        const Program sdf(scene.root);
        TraceSettings s;
        s.threads = 1;
        s.check_steps = false;  // stepped by the expressions' values: the packet evaluator's
        const TraceImages a = render(sdf, scene.camera, s);
        const TraceImages b = render_packets(sdf, scene.camera, s);
        CAPTURE(i);
        CHECK(a.depth.pixels == b.depth.pixels);
        CHECK(a.reason.pixels == b.reason.pixels);
    }
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (const std::string& name : builtin_scene_names()) {
        const Program program(builtin_scene(name).root);
        const Tape whole = tape_of(program);
        for (int k = 0; k < 30; ++k) {
            const vec3 c(5.0f * u(rng), 2.0f * u(rng), 5.0f * u(rng)), h(0.05f + std::fabs(u(rng)));
            const Tape t = prune(whole, IntervalBox::of(c - h, c + h));
            for (int j = 0; j < 10; ++j) {
                const vec3 p = c + h * vec3(u(rng), u(rng), u(rng));
                CAPTURE(name, p.x, p.y, p.z);
                CHECK(same(t.eval(p), program.eval(p)));
            }
        }
    }
}

TEST_CASE("the Prospero expression: pruned equals unpruned equals the reference",
          "[kit][expression][bit-for-bit]") {
    const Expression e = load_vm(vm_path());
    REQUIRE(e.code.size() == 7866);
    const Program program(expression(e));
    const ExprTape tape = ExprTape::of(program);
    // Grouped by operation (as render2d prunes it): runs of one operation, the same values.
    const ExprTape grouped = grouped_by_operation(tape);
    int runs = 1;
    for (size_t k = 1; k < grouped.code.size(); ++k)
        runs += grouped.code[k].op != grouped.code[k - 1].op;
    CAPTURE(runs);
    CHECK(runs < tape.size() / 100);
    REQUIRE(grouped.size() == tape.size());
    for (const float x : {-0.7f, 0.0f, 0.3f, 0.9f})
        CHECK(grouped.eval(x, 0.5f * x - 0.2f) == tape.eval(x, 0.5f * x - 0.2f));
    Render2DSettings s;
    s.size = 96, s.threads = 2;
    const Render2D pruned = render2d(tape, s);
    s.prune = false;
    const Render2D full = render2d(tape, s);
    CHECK(pruned.inside == full.inside);
    const std::vector<float> axis = pixel_axis(s.size);
    long differ = 0;
    for (int y = 0; y < s.size; ++y)
        for (int x = 0; x < s.size; ++x)
            differ += pruned.inside[size_t(y) * s.size + size_t(x)] !=
                      (program.eval({axis[size_t(x)], -axis[size_t(y)], 0.0f}) < 0.0f);
    CHECK(differ == 0);
    CHECK(pruned.pixel_instructions < full.pixel_instructions / 5);  // 8x fewer at 96 x 96
    // Pruned by the values alone (the min/max choices, no sign rules): the same pixels, and
    // more than twice the instructions (2.6 times at 96 x 96).
    s.prune = true, s.signs = false;
    const Render2D by_value = render2d(tape, s);
    CHECK(by_value.inside == full.inside);
    CHECK(pruned.pixel_instructions < by_value.pixel_instructions / 2);
    // Rules given as functions (Lab 06 plugs in the student's) take the per-box path of the
    // interval pass: the engine's rules that way decide the same tiles as by the values.
    PruneRules rules;
    rules.min = prune_min, rules.max = prune_max;
    s.signs = true, s.rules = &rules;
    const Render2D ruled = render2d(tape, s);
    CHECK(ruled.inside == pruned.inside);
    CHECK(ruled.pixel_instructions == by_value.pixel_instructions);
    CHECK(ruled.tiles == by_value.tiles);
}
