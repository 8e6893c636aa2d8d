// Lab 06 — leaving out what a scene does not need: the graded tests. Each test calls only its
// own task's functions: t2 and t3 are checked through the engine's interval operators and the
// engine's pruning (kit/prune.hpp), so an unfinished task fails exactly its own tests.
#include "lab06.hpp"

#include "kit/exactness.hpp"
#include "kit/scenes.hpp"
#include "kit/sdf.hpp"

#include "grading/catch.hpp"

#include "grading/check.hpp"

#include <cmath>
#include <cstring>
#include <limits>

using kit::Choice;
using kit::Interval;
using kit::IntervalBox;
using kit::vec2;
using kit::vec3;

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
const Interval kUnknown = Interval::unknown();

Interval iv(float lo, float hi) { return {lo, hi, false}; }
bool same(Interval r, float lo, float hi) { return !r.maybe_nan && r.lo == lo && r.hi == hi; }
using kit_check::show;
/// CHECK that a call gives exactly [lo, hi], saying what it gave when not.
#define CHECK_RANGE(call, lo, hi) CHECK_SAYS(same((call).value, lo, hi), call, show(iv(lo, hi)))

// Your functions, their parameters named as in lab06.hpp.
const auto iadd_ = KIT_FN(lab06::iadd, "a", "b");
const auto isub_ = KIT_FN(lab06::isub, "a", "b");
const auto imul_ = KIT_FN(lab06::imul, "a", "b");
const auto idiv_ = KIT_FN(lab06::idiv, "a", "b");
const auto imin_ = KIT_FN(lab06::imin, "a", "b");
const auto imax_ = KIT_FN(lab06::imax, "a", "b");
const auto iabs_ = KIT_FN(lab06::iabs, "a");
const auto isqrt_ = KIT_FN(lab06::isqrt, "a");
const auto ilength2_ = kit_check::fn(
    "ilength", static_cast<Interval (*)(Interval, Interval)>(lab06::ilength), "x", "y");
const auto ilength3_ = kit_check::fn(
    "ilength", static_cast<Interval (*)(Interval, Interval, Interval)>(lab06::ilength), "x", "y",
    "z");
const auto sphere_bound_ = KIT_FN(lab06::sphere_bound, "p", "r");
const auto box_bound_ = KIT_FN(lab06::box_bound, "p", "b");
const auto torus_bound_ = KIT_FN(lab06::torus_bound, "p", "t");
const auto choose_min_ = KIT_FN(lab06::choose_min, "a", "b");
const auto choose_max_ = KIT_FN(lab06::choose_max, "a", "b");

/// A bound of t2 may use your interval operators of t1 (length, abs, sub, max, min): when it
/// is wrong, was one of them wrong on this box? Compared with the engine's, which round outward:
/// a few ulps apart is the same range.
std::string blame_t1(const IntervalBox& p) {
    auto close = [](Interval a, Interval b) {
        auto near = [](float x, float y) {
            return x == y || std::abs(x - y) <= 1e-5f * (1 + std::abs(y));
        };
        return a.maybe_nan == b.maybe_nan &&
               (a.maybe_nan || (near(a.lo, b.lo) && near(a.hi, b.hi)));
    };
    auto one = [&](auto call, Interval engine) {
        return kit_check::uses_task("lab06.t1", call, engine, close);
    };
    const Interval c[3] = {p.x, p.y, p.z};
    for (int i = 0; i < 3; ++i) {
        for (std::string why :
             {one([&] { return iabs_(c[i]); }, kit::abs(c[i])),
              one([&] { return imul_(c[i], c[i]); }, c[i] * c[i]),
              one([&] { return imul_(c[i], c[(i + 1) % 3]); }, c[i] * c[(i + 1) % 3]),
              one([&] { return iadd_(c[i], c[(i + 1) % 3]); }, c[i] + c[(i + 1) % 3]),
              one([&] { return isub_(c[i], c[(i + 1) % 3]); }, c[i] - c[(i + 1) % 3]),
              one([&] { return imax_(c[i], c[(i + 1) % 3]); }, kit::max(c[i], c[(i + 1) % 3])),
              one([&] { return imin_(c[i], c[(i + 1) % 3]); }, kit::min(c[i], c[(i + 1) % 3]))})
            if (!why.empty()) return why;
    }
    for (std::string why :
         {one([&] { return ilength3_(p.x, p.y, p.z); }, kit::length(p.x, p.y, p.z)),
          one([&] { return ilength2_(p.x, p.z); }, kit::length(p.x, p.z))})
        if (!why.empty()) return why;
    return "";
}
/// The same on the tile's box and on boxes across zero (pruning reads boxes of the scene's own
/// coordinates, which straddle zero where the tile does not).
std::string blame_t1_anywhere(const IntervalBox& tile) {
    for (const IntervalBox& b : {tile, IntervalBox{iv(-2, 1), iv(-1, 3), iv(-0.5f, 0.25f)},
                                 IntervalBox{iv(1, 2), iv(-3, -1), iv(-2, 2)}})
        if (std::string why = blame_t1(b); !why.empty()) return why;
    return "";
}
bool bits_equal(float x, float y) { return std::memcmp(&x, &y, sizeof x) == 0; }

/// A float uniformly in [r.lo, r.hi], endpoints included now and then.
float sample(kit::Random& rng, Interval r) {
    double u = rng.next();
    if (u < 0.05) return r.lo;
    if (u > 0.95) return r.hi;
    return std::clamp(r.lo + float((u - 0.05) / 0.9) * (r.hi - r.lo), r.lo, r.hi);
}
Interval random_range(kit::Random& rng, float scale) {
    float a = float(rng.next() * 2 - 1) * scale, b = float(rng.next() * 2 - 1) * scale;
    if (rng.next() < 0.15) b = a;  // degenerate ranges: a point
    return iv(std::min(a, b), std::max(a, b));
}
IntervalBox random_box(kit::Random& rng, float scale) {
    return {random_range(rng, scale), random_range(rng, scale), random_range(rng, scale)};
}
/// Prunes the field scene over 40 random tiles with `rules` (the engine's pruning with a
/// student's rule plugged in) and checks, at 30 points of each tile, that the pruned program
/// gives the whole program's float bit for bit; sizes(yours, engine's, whole) checks the lengths.
/// `blame(box)`, when given, names a task the rules depend on that is wrong on the tile.
template <class Sizes>
void check_field_tiles(const kit::PruneRules& rules, const std::string& with, unsigned seed,
                       Sizes sizes,
                       std::function<std::string(const IntervalBox&)> blame = nullptr) {
    auto blame_on = [&](const IntervalBox& box) { return blame ? blame(box) : std::string(); };
    const kit::Program program(kit::builtin_scene("field").root);
    const kit::Tape full = kit::tape_of(program);
    kit::Random rng(seed);
    for (int tile = 0; tile < 40; ++tile) {
        const vec3 c = rng.in_box({-7, 0, -7}, {7, 0.6f, 7});
        const vec3 lo = c - vec3(0.4f, 0.05f, 0.4f), hi = c + vec3(0.4f, 0.05f, 0.4f);
        const IntervalBox box = IntervalBox::of(lo, hi);
        const kit::Tape yours = kit::prune(full, box, rules), engine = kit::prune(full, box);
        const std::string what = "prune(the field scene, tile = " + show(box) + ") with " + with;
        sizes(kit_check::Called<int>{yours.size(), what + ": its length"}, engine.size(),
              full.size(), blame_on(box));
        for (int k = 0; k < 30; ++k) {
            const vec3 p =
                kit::clamp(rng.in_box(lo, hi), lo, hi);  // inside the box, rounding or not
            const kit_check::Called<float> mine{yours.eval(p),
                                                what + ", evaluated at p = " + show(p)};
            const float whole = program.eval(p);
            CHECK_SAYS_BLAME(bits_equal(mine.value, whole), mine, blame_on(box),
                             "the whole program's " + show(whole) + ", bit for bit");
        }
    }
}
}  // namespace

// ---------------------------------------------------------------------------------------------
// lab06.t1 interval arithmetic. Small integers and powers of two are exact in float, so the
// expected endpoints below are exact: no tolerance.
// ---------------------------------------------------------------------------------------------

TEST_CASE("lab06.t1 iadd, isub, imul, idiv give the exact ranges", "[lab06][t1][points=3]") {
    CHECK_RANGE(iadd_(iv(1, 2), iv(3, 5)), 4, 7);
    CHECK_RANGE(isub_(iv(1, 2), iv(3, 5)), -4, -1);
    CHECK_RANGE(isub_(iv(-1, 1), iv(-1, 1)), -2,
                2);  // x - x is 0, but x and y are independent
    CHECK_RANGE(imul_(iv(-2, 3), iv(-1, 4)), -8, 12);
    CHECK_RANGE(imul_(iv(-3, -2), iv(-5, -1)), 2, 15);
    CHECK_RANGE(imul_(iv(-1, 1), iv(-1, 1)), -1, 1);  // x * y, not x * x
    CHECK_RANGE(idiv_(iv(1, 2), iv(4, 8)), 0.125f, 0.5f);
    CHECK_RANGE(idiv_(iv(-2, 1), iv(-4, -2)), -0.5f, 1);
    CHECK_RANGE(imul_(iv(1, 2), iv(3, 5)), 3, 10);
}

TEST_CASE("lab06.t1 imin, imax, iabs, isqrt, ilength give the exact ranges",
          "[lab06][t1][points=3]") {
    CHECK_RANGE(imin_(iv(1, 5), iv(2, 3)), 1, 3);
    CHECK_RANGE(imax_(iv(1, 5), iv(2, 3)), 2, 5);
    CHECK_RANGE(iabs_(iv(-3, 2)), 0, 3);
    CHECK_RANGE(iabs_(iv(-3, -1)), 1, 3);
    CHECK_RANGE(iabs_(iv(1, 3)), 1, 3);
    CHECK_RANGE(isqrt_(iv(4, 9)), 2, 3);
    CHECK_RANGE(isqrt_(iv(0, 0)), 0, 0);
    CHECK_RANGE(ilength2_(iv(3, 3), iv(4, 4)), 5, 5);
    CHECK_RANGE(ilength3_(iv(1, 2), iv(2, 2), iv(2, 4)), 3, std::sqrt(24.0f));
    // The squares of a range across 0 are [0, ...]: with imul(x, x) this would be sqrt([-2, 2]).
    CHECK_RANGE(ilength2_(iv(-1, 1), iv(-1, 1)), 0, std::sqrt(2.0f));
}

TEST_CASE("lab06.t1 every result holds the float result at every point of the inputs",
          "[lab06][t1][points=3]") {
    // Float rounding is monotone (x <= y gives round(x) <= round(y)), so the endpoints evaluated
    // the way the point is evaluated bound it exactly: no tolerance, not even an ulp.
    kit::Random rng(6);
    for (int trial = 0; trial < 300; ++trial) {
        Interval a = random_range(rng, 4), b = random_range(rng, 4), c = random_range(rng, 4);
        if (trial % 3 == 0)
            b.lo = std::max(b.lo, 0.25f), b.hi = std::max(b.hi, b.lo);  // divisors clear of 0
        auto add = iadd_(a, b), sub = isub_(a, b), mul = imul_(a, b), div = idiv_(a, b),
             mn = imin_(a, b), mx = imax_(a, b), ab = iabs_(a), sq = isqrt_(lab06::iabs(a)),
             l2 = ilength2_(a, b), l3 = ilength3_(a, b, c);
        for (int k = 0; k < 20; ++k) {
            float x = sample(rng, a), y = sample(rng, b), z = sample(rng, c);
            const std::string at = " at a = " + show(x) + ", b = " + show(y) + ", c = " + show(z);
            auto holds = [&](const kit_check::Called<Interval>& r, float v, const char* what) {
                CHECK_SAYS(r.value.contains(v), r,
                           std::string("a range holding ") + what + " = " + show(v) + at);
            };
            holds(add, x + y, "a + b");
            holds(sub, x - y, "a - b");
            holds(mul, x * y, "a * b");
            if (!(b.lo <= 0 && b.hi >= 0)) holds(div, x / y, "a / b");
            holds(mn, kit::min(x, y), "min(a, b)");
            holds(mx, kit::max(x, y), "max(a, b)");
            holds(ab, std::abs(x), "abs(a)");
            holds(sq, std::sqrt(std::abs(x)), "sqrt(abs(a))");
            holds(l2, kit::length(vec2(x, y)), "length(a, b)");
            holds(l3, kit::length(vec3(x, y, z)), "length(a, b, c)");
        }
    }
}

TEST_CASE("lab06.t1 stiff cases: 0 under sqrt and division, infinities, NaN and empty ranges",
          "[lab06][t1][points=3]") {
#define CHECK_MAYBE_NAN(call)                                                                      \
    do {                                                                                           \
        auto r_ = (call);                                                                          \
        CHECK_SAYS(r_.value.maybe_nan, r_, "a range that may be NaN");                             \
    } while (0)
    CHECK_MAYBE_NAN(isqrt_(iv(-1, 4)));           // sqrt(-1) is NaN
    CHECK_MAYBE_NAN(isqrt_(iv(-4, -1)));          // NaN everywhere: no range at all
    CHECK_MAYBE_NAN(idiv_(iv(1, 2), iv(-1, 1)));  // 1 / 0 = inf, 0 / 0 = NaN
    CHECK_MAYBE_NAN(idiv_(iv(1, 2), iv(0, 1)));
    CHECK_MAYBE_NAN(idiv_(iv(0, 0), iv(0, 0)));
    CHECK_MAYBE_NAN(iadd_(iv(0, kInf), iv(-kInf, 0)));   // inf + -inf
    CHECK_MAYBE_NAN(isub_(iv(0, kInf), iv(0, kInf)));    // inf - inf, through isub
    CHECK_RANGE(iadd_(iv(0, kInf), iv(1, 2)), 1, kInf);  // an infinity alone is a number
    CHECK_MAYBE_NAN(imul_(iv(0, 0), iv(1, kInf)));       // 0 * inf at a corner
    CHECK_MAYBE_NAN(imul_(iv(-1, 1), iv(1, kInf)));      // 0 * inf inside a
    CHECK_MAYBE_NAN(idiv_(iv(1, kInf), iv(1, kInf)));    // inf / inf
    CHECK_RANGE(isqrt_(iv(-0.0f, 4)), -0.0f, 2);         // -0 is not below 0: sqrt(-0) = -0
    // A range that may be NaN says nothing: whatever it meets, the result may be NaN too.
    for (Interval x : {kUnknown, Interval{1, 2, true}, Interval{2, 1, false} /* empty: lo > hi */,
                       Interval{NAN, 1, false}}) {
        CHECK_MAYBE_NAN(iadd_(x, iv(1, 2)));
        CHECK_MAYBE_NAN(isub_(iv(1, 2), x));
        CHECK_MAYBE_NAN(imul_(x, iv(1, 2)));
        CHECK_MAYBE_NAN(idiv_(iv(1, 2), x));
        CHECK_MAYBE_NAN(imin_(x, iv(1, 2)));
        CHECK_MAYBE_NAN(imax_(iv(1, 2), x));
        CHECK_MAYBE_NAN(iabs_(x));
        CHECK_MAYBE_NAN(isqrt_(x));
        CHECK_MAYBE_NAN(ilength2_(x, iv(1, 2)));
        CHECK_MAYBE_NAN(ilength3_(iv(1, 2), iv(1, 2), x));
    }
}

// ---------------------------------------------------------------------------------------------
// lab06.t2 the bound of a primitive over a box
// ---------------------------------------------------------------------------------------------

namespace {
kit::Program::Instr primitive_instr(const kit::Node& shape) {
    return kit::Program(shape).code().at(0);
}
}  // namespace

TEST_CASE("lab06.t2 the bounds hold the engine's distance at every point of the box",
          "[lab06][t2][points=3]") {
    // The engine's operators round outward, so the float distance at any point lies inside:
    // containment is checked exactly.
    kit::Random rng(62);
    for (int trial = 0; trial < 200; ++trial) {
        IntervalBox box = random_box(rng, 2.5f);
        const float r = 0.8f;
        const vec3 b(0.6f, 0.3f, 0.9f);
        const vec2 t(1.0f, 0.25f);
        auto s = sphere_bound_(box, r), bx = box_bound_(box, b), to = torus_bound_(box, t);
        for (int k = 0; k < 20; ++k) {
            vec3 p(sample(rng, box.x), sample(rng, box.y), sample(rng, box.z));
            auto holds = [&](const kit_check::Called<Interval>& got, float d, const char* what) {
                kit_check::Called<Interval> bound{got.value, got.call};
                CHECK_SAYS_BLAME(got->contains(d), bound, blame_t1(box),
                                 std::string("a range holding ") + what + " = " + show(d) +
                                     " at p = " + show(p));
            };
            holds(s, kit::sdf::sdSphere(p, r), "the engine's sdSphere(p, r)");
            holds(bx, kit::sdf::sdBox(p, b), "the engine's sdBox(p, b)");
            holds(to, kit::sdf::sdTorus(p, t), "the engine's sdTorus(p, t)");
        }
    }
}

TEST_CASE("lab06.t2 the bounds are as tight as the engine's", "[lab06][t2][points=3]") {
    // The same formula with the same operators gives the same floats; written another way
    // (another order of the sums) an endpoint may move by a few ulps of O(1) values: 1e-5.
    // A looser bound still holds, but it prunes less: this is what pruning is worth.
    constexpr float kTol = 1e-5f;
    const kit::Node shapes[] = {kit::sphere(0.8f), kit::box({0.6f, 0.3f, 0.9f}),
                                kit::torus(1.0f, 0.25f)};
    kit::Random rng(63);
    for (int trial = 0; trial < 200; ++trial) {
        IntervalBox box = random_box(rng, 2.5f);
        for (int k = 0; k < 3; ++k) {
            Interval engine = kit::primitive_bound(primitive_instr(shapes[k]), box);
            auto yours = k == 0   ? sphere_bound_(box, 0.8f)
                         : k == 1 ? box_bound_(box, {0.6f, 0.3f, 0.9f})
                                  : torus_bound_(box, {1.0f, 0.25f});
            const bool tight = !yours->maybe_nan && std::abs(yours->lo - engine.lo) <= kTol &&
                               std::abs(yours->hi - engine.hi) <= kTol;
            CHECK_SAYS_BLAME(tight, yours, blame_t1(box),
                             "the engine's " + show(engine) + " (tolerance 1e-05 on each end)");
        }
    }
    // A box far from the sphere: its range is its nearest and farthest distances.
    auto far = sphere_bound_({iv(3, 4), iv(0, 0), iv(0, 0)}, 1.0f);
    CHECK_NEAR(PART(far, lo), 2.0, kTol);
    CHECK_NEAR(PART(far, hi), 3.0, kTol);
}

TEST_CASE("lab06.t2 a box that may be NaN gives a bound that may be NaN", "[lab06][t2][points=1]") {
    IntervalBox p{iv(0, 1), kUnknown, iv(0, 1)};
    CHECK_MAYBE_NAN(sphere_bound_(p, 1.0f));
    CHECK_MAYBE_NAN(box_bound_(p, vec3(0.5f)));
    CHECK_MAYBE_NAN(torus_bound_(p, {1.0f, 0.2f}));
}

TEST_CASE("lab06.t2 pruning the field scene with your bounds keeps every float",
          "[lab06][t2][points=2]") {
    // The engine prunes with your primitive bounds (its own min/max rule): evaluating the pruned
    // program must give the same float as the whole program, bit for bit, at points of the tile.
    kit::PruneRules rules;
    rules.primitive = [](const kit::Program::Instr& in, const IntervalBox& p) {
        using Op = kit::Program::Op;
        if (in.op == Op::sphere) return lab06::sphere_bound(p, in.s);
        if (in.op == Op::box) return lab06::box_bound(p, in.v);
        if (in.op == Op::torus) return lab06::torus_bound(p, {in.v.x, in.v.y});
        return kit::primitive_bound(in, p);
    };
    check_field_tiles(
        rules, "your sphere_bound, box_bound, torus_bound", 64,
        [](const kit_check::Called<int>& yours, int engine, int, const std::string& blame) {
            // The engine's length: as tight, as short a program.
            CHECK_SAYS_BLAME(yours.value <= engine + 2, yours, blame,
                             "at most " + std::to_string(engine + 2));
        },
        blame_t1_anywhere);  // your bounds may use your t1 operators
}

// ---------------------------------------------------------------------------------------------
// lab06.t3 the pruning rule
// ---------------------------------------------------------------------------------------------

TEST_CASE("lab06.t3 choose_min keeps the operand that always wins", "[lab06][t3][points=3]") {
    struct Row {
        Interval a, b;
        Choice expected;
    };
    const Row rows[] = {
        {iv(0, 1), iv(2, 3), Choice::a},      // a always smaller
        {iv(2, 3), iv(0, 1), Choice::b},      // b always smaller
        {iv(0, 2), iv(1, 3), Choice::both},   // overlap: either may win
        {iv(-1, 5), iv(1, 2), Choice::both},  // b inside a
        {iv(0.5f, 0.5f), iv(0.75f, 0.75f), Choice::a},
        {iv(kInf, kInf), iv(1, 2), Choice::b},  // an empty scene (+inf) never wins
        {iv(-kInf, 0), iv(1, kInf), Choice::a},
    };
    for (const Row& r : rows) { CHECK_EQ(choose_min_(r.a, r.b), r.expected); }
}

TEST_CASE("lab06.t3 choose_max keeps the operand that always wins", "[lab06][t3][points=2]") {
    struct Row {
        Interval a, b;
        Choice expected;
    };
    const Row rows[] = {
        {iv(0, 1), iv(2, 3), Choice::b},         {iv(2, 3), iv(0, 1), Choice::a},
        {iv(0, 2), iv(1, 3), Choice::both},      {iv(1, 2), iv(-1, 5), Choice::both},
        {iv(-kInf, -kInf), iv(0, 1), Choice::b},
    };
    for (const Row& r : rows) { CHECK_EQ(choose_max_(r.a, r.b), r.expected); }
}

TEST_CASE("lab06.t3 ties and NaN: never prune what could change a bit", "[lab06][t3][points=2]") {
    // glm's min(a, b) is b < a ? b : a: where a == b it returns a. So when the ranges only touch
    // (b.lo == a.hi), a always wins; when b.hi == a.lo, at the tie a wins (+0 against -0 differ
    // in their bits), so b does not always win: both stay.
    CHECK_EQ(choose_min_(iv(0, 1), iv(1, 2)), Choice::a);
    CHECK_EQ(choose_min_(iv(1, 2), iv(0, 1)), Choice::both);
    CHECK_EQ(choose_min_(iv(0, 0), iv(-0.0f, -0.0f)), Choice::a);  // min(+0, -0) is +0
    CHECK_EQ(choose_max_(iv(1, 2), iv(0, 1)), Choice::a);
    CHECK_EQ(choose_max_(iv(0, 1), iv(1, 2)), Choice::both);
    CHECK_EQ(choose_max_(iv(-0.0f, -0.0f), iv(0, 0)), Choice::a);  // max(-0, +0) is -0
    // A bound that may be NaN says nothing: never prune on it, however far apart lo and hi say.
    const Interval maybe{5, 6, true};
    CHECK_EQ(choose_min_(maybe, iv(0, 1)), Choice::both);
    CHECK_EQ(choose_min_(iv(0, 1), maybe), Choice::both);
    CHECK_EQ(choose_max_(maybe, iv(0, 1)), Choice::both);
    CHECK_EQ(choose_max_(iv(0, 1), kUnknown), Choice::both);
}

TEST_CASE("lab06.t3 pruning the field scene with your rule keeps every float",
          "[lab06][t3][points=3]") {
    // The engine prunes with your min/max rule (its own primitive bounds) over tiles of the
    // field; the pruned program must give the whole program's float, bit for bit, and be as
    // short as the engine's (same rule, same decisions).
    kit::PruneRules rules;
    rules.min = lab06::choose_min;
    rules.max = lab06::choose_max;
    check_field_tiles(
        rules, "your choose_min, choose_max", 65,
        [](const kit_check::Called<int>& yours, int engine, int full, const std::string&) {
            CHECK_EQ(yours, engine);  // the engine's length: the same decisions
            CHECK_LT(yours, full);    // shorter than the whole program
        });
}
