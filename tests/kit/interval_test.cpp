// Tests of kit/interval: each operation bounds its float operation at sampled points, the
// stiff cases (a divisor containing 0, sqrt below 0, infinities, NaN), and a program over a box.
#include "kit/interval.hpp"

#include "kit/scenes.hpp"

#include "grading/catch.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

using namespace kit;

namespace {
const float kInf = std::numeric_limits<float>::infinity();
}

TEST_CASE("interval operations contain the float results at sampled points", "[kit][interval]") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-3.0f, 3.0f);
    for (int k = 0; k < 2000; ++k) {
        float a0 = u(rng), a1 = u(rng), b0 = u(rng), b1 = u(rng);
        const Interval a{std::min(a0, a1), std::max(a0, a1)}, b{std::min(b0, b1), std::max(b0, b1)};
        for (int j = 0; j < 10; ++j) {
            // Samples inside the ranges (clamped: the interpolation itself rounds).
            const float x = std::min(a.hi, a.lo + (a.hi - a.lo) * float(j) / 9.0f);
            const float y = std::max(b.lo, b.hi - (b.hi - b.lo) * float(j) / 9.0f);
            CAPTURE(a.lo, a.hi, b.lo, b.hi, x, y);
            CHECK((a + b).contains(x + y));
            CHECK((a - b).contains(x - y));
            CHECK((a * b).contains(x * y));
            CHECK(min(a, b).contains(std::fmin(x, y)));
            CHECK(max(a, b).contains(std::fmax(x, y)));
            CHECK(abs(a).contains(std::fabs(x)));
            CHECK(square(a).contains(x * x));
            CHECK(length(a, b).contains(std::sqrt(x * x + y * y)));
            if (b.lo > 0.0f || b.hi < 0.0f) CHECK((a / b).contains(x / y));
        }
    }
}

TEST_CASE("interval stiff cases: zero divisors, sqrt below zero, infinities, NaN",
          "[kit][interval]") {
    const Interval around0{-1.0f, 1.0f};
    CHECK((Interval{1.0f, 2.0f} / around0).maybe_nan);  // may divide by 0
    CHECK(sqrt(Interval{-1.0f, 4.0f}).maybe_nan);       // sqrt of a negative is NaN
    CHECK(!sqrt(Interval{0.0f, 4.0f}).maybe_nan);
    CHECK((Interval{-kInf, 0.0f} + Interval{0.0f, kInf}).maybe_nan);  // -inf + inf
    CHECK((Interval{0.0f, 1.0f} * Interval{1.0f, kInf}).maybe_nan);   // 0 * inf
    const Interval nan = Interval::point(std::nanf(""));
    CHECK(nan.maybe_nan);
    CHECK((nan + Interval{1.0f, 2.0f}).maybe_nan);
    CHECK(min(nan, Interval{1.0f, 2.0f}).maybe_nan);
    CHECK(square(Interval{-2.0f, 1.0f}).lo >= 0.0f);  // x * x is never negative
    CHECK(!length(Interval{-1.0f, 1.0f}, Interval{-1.0f, 1.0f}).maybe_nan);
}

TEST_CASE("interval eval_interval of every built-in scene contains Program::eval in the box",
          "[kit][interval]") {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (const std::string& name : builtin_scene_names()) {
        const Scene scene = builtin_scene(name);
        const Program program(scene.root);
        for (int k = 0; k < 20; ++k) {
            const vec3 c(8.0f * u(rng) - 4.0f, 4.0f * u(rng) - 2.0f, 8.0f * u(rng) - 4.0f);
            const vec3 h(0.05f + u(rng), 0.05f + u(rng), 0.05f + u(rng));
            const Interval r = eval_interval(program, IntervalBox::of(c - h, c + h));
            for (int j = 0; j < 20; ++j) {
                const vec3 p = c + h * vec3(2 * u(rng) - 1, 2 * u(rng) - 1, 2 * u(rng) - 1);
                CAPTURE(name, c.x, c.y, c.z, p.x, p.y, p.z, r.lo, r.hi);
                CHECK(r.contains(program.eval(p)));
            }
        }
    }
}

TEST_CASE("interval repeat many cells away: the rounding of c * round(p / c) stays inside",
          "[kit][interval]") {
    // p - c round(p / c) computed in float can exceed c / 2 by about an ulp of |p| (the product
    // c * k is rounded), far more than an ulp of c / 2: the bound of a range spanning several
    // cells must allow for it, or a plane beside it is pruned wrongly (a reviewer's repro).
    const Program program(
        unite({repeat(vec3(1.3f, 1e9f, 1e9f), plane({1, 0, 0}, 0)), plane({0, 1, 0}, 0.6500004f)}));
    const IntervalBox box = IntervalBox::of(vec3(-20.0f, 0.0f, 0.0f), vec3(20.0f, 0.0f, 0.0f));
    const Interval r = eval_interval(program, box);
    long outside = 0;
    for (int i = 0; i <= 400000; ++i) {
        const vec3 p(-20.0f + 40.0f * float(i) / 400000.0f, 0.0f, 0.0f);
        outside += r.contains(program.eval(p)) ? 0 : 1;
    }
    CAPTURE(r.lo, r.hi);
    CHECK(outside == 0);
    CHECK(r.contains(program.eval(vec3(-14.9499989f, 0.0f, 0.0f))));
}

namespace {
/// The engine's promise, stricter than contains(): a NaN only where maybe_nan says so, and every
/// other value in [lo, hi] even when it does.
bool holds(Interval r, float x) { return x != x ? r.maybe_nan : r.lo <= x && x <= r.hi; }
}  // namespace

TEST_CASE("interval sqrt below 0 keeps the range of its non-negative part beside the NaN flag",
          "[kit][interval]") {
    const Interval r = sqrt(Interval{-1.0f, 4.0f});
    CHECK(r.maybe_nan);
    CHECK(r.lo == 0.0f);
    CHECK(r.hi >= 2.0f);
    CHECK(r.hi <= 2.0000005f);                       // two ulps out
    CHECK(sqrt(Interval{-4.0f, -1.0f}).hi == kInf);  // NaN everywhere: no range at all
    // glm's min(x, y) and max(x, y) return x where either is NaN: the flag follows x only, and
    // y's NaN lets x through anywhere in its range.
    const Interval five{5.0f, 6.0f};
    CHECK(min(r, five).maybe_nan);
    CHECK(min(r, five).hi == r.hi);
    CHECK(!min(five, r).maybe_nan);
    CHECK(min(five, r).lo == 0.0f);
    CHECK(min(five, r).hi == 6.0f);  // y NaN: x = 6 is the result
    CHECK(!max(five, r).maybe_nan);
    CHECK(max(five, r).lo == 5.0f);
    // sqrt(r^2 - x^2) with x beyond r: a range, not "unknown", so a max or min can still decide.
    const Interval x{-2.0f, 2.0f}, s = sqrt(Interval::point(1.0f) - square(x));
    CHECK(s.maybe_nan);
    CHECK(s.hi <= 1.0000005f);
}

TEST_CASE("interval operations on ranges that may be NaN hold every value they bound",
          "[kit][interval]") {
    // Random ranges, some maybe-NaN (a sqrt of a range below 0 made them), sampled with NaN
    // where the flag allows it: each result holds the float result at every pair of samples.
    std::mt19937 rng(23);
    std::uniform_real_distribution<float> u(-3.0f, 3.0f);
    const float nan = std::nanf("");
    long nan_results = 0;
    for (int k = 0; k < 20000; ++k) {
        float a0 = u(rng), a1 = u(rng), b0 = u(rng), b1 = u(rng);
        const Interval a{std::min(a0, a1), std::max(a0, a1), rng() % 3 == 0},
            b{std::min(b0, b1), std::max(b0, b1), rng() % 3 == 0};
        for (int j = 0; j < 12; ++j) {
            float x = std::min(a.hi, a.lo + (a.hi - a.lo) * float(j % 10) / 9.0f);
            float y = std::max(b.lo, b.hi - (b.hi - b.lo) * float((j * 7) % 10) / 9.0f);
            if (j == 10 && a.maybe_nan) x = nan;
            if (j == 11 && b.maybe_nan) y = nan;
            CAPTURE(a.lo, a.hi, a.maybe_nan, b.lo, b.hi, b.maybe_nan, x, y);
            CHECK(holds(a + b, x + y));
            CHECK(holds(a - b, x - y));
            CHECK(holds(a * b, x * y));
            CHECK(holds(-a, -x));
            CHECK(holds(min(a, b), glm::min(x, y)));  // the program's min and max: glm's
            CHECK(holds(max(a, b), glm::max(x, y)));
            CHECK(holds(abs(a), std::fabs(x)));
            CHECK(holds(square(a), x * x));
            CHECK(holds(sqrt(a), std::sqrt(x)));
            CHECK(holds(length(a, b), std::sqrt(x * x + y * y)));
            nan_results += std::isnan(std::sqrt(x)) && sqrt(a).hi < kInf;
        }
    }
    CHECK(nan_results > 1000);  // the NaN of a range with a range beside it was sampled
}

TEST_CASE("interval repeat with a period whose quotient p / c overflows is unknown",
          "[kit][interval]") {
    // c = 1.2e-38 (about the smallest normal float, which the scene text accepts): p / c is
    // finite below x = 4.08 and inf beyond, where the cell point is p - c * inf = -inf. A range
    // across that edge is not "several cells of [-c/2, c/2]".
    const Program program(repeat(vec3(1.2e-38f, 1.0f, 1.0f), sphere(0.1f)));
    const IntervalBox box = IntervalBox::of(vec3(3.0f, -0.1f, -0.1f), vec3(5.0f, 0.1f, 0.1f));
    const Interval r = eval_interval(program, box);
    CAPTURE(r.lo, r.hi, r.maybe_nan);
    for (float x : {3.0f, 4.0f, 4.5f, 5.0f}) {
        const float v = program.eval(vec3(x, 0.0f, 0.0f));
        CAPTURE(x, v);
        CHECK(holds(r, v));
    }
    CHECK(r.hi == kInf);
}
