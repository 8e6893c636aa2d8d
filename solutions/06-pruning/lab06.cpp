// Lab 06 — leaving out what a scene does not need. Your file: fill in the tasks below, in order.
//
// Goals: bound every value of a scene over a box of space with interval arithmetic, bound the
// primitives, and decide which branch of a min or max can still win there, so a tile of the
// image runs a shorter program that computes the same floats.
// Tasks: lab06.t1 interval arithmetic, lab06.t2 primitive bounds, lab06.t3 the pruning rule.
// Run:  ./labkit build && build/student/bin/lab06-pruning      (window; Space refines, H for help)
// Test: ./labkit grade lab06
#include "lab06.hpp"

#include "kit/task.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lab06 {

using kit::not_implemented;

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();

/// A range that says nothing: maybe NaN, or malformed (lo > hi, a NaN endpoint: "empty").
[[maybe_unused]] bool unusable(Interval a) { return a.maybe_nan || !(a.lo <= a.hi); }
[[maybe_unused]] bool contains_zero(Interval a) { return a.lo <= 0.0f && 0.0f <= a.hi; }
[[maybe_unused]] bool reaches_inf(Interval a) { return a.lo == -kInf || a.hi == kInf; }
/// The range of x * x: never negative (a * a of [-1, 1] would say [-1, 1]).
[[maybe_unused]] Interval isquare(Interval a) {
    Interval m = iabs(a);
    return m.maybe_nan ? m : Interval{m.lo * m.lo, m.hi * m.hi, false};
}
}  // namespace

// ---------------------------------------------------------------------------------------------
// 1. Interval arithmetic (lab06.t1)
// ---------------------------------------------------------------------------------------------

Interval iadd(Interval a, Interval b) {
    if (unusable(a) || unusable(b)) return Interval::unknown();
    if ((a.hi == kInf && b.lo == -kInf) || (a.lo == -kInf && b.hi == kInf))
        return Interval::unknown();
    return {a.lo + b.lo, a.hi + b.hi, false};  // float + is monotone in each operand
}

Interval isub(Interval a, Interval b) { return iadd(a, {-b.hi, -b.lo, b.maybe_nan}); }

Interval imul(Interval a, Interval b) {
    if (unusable(a) || unusable(b)) return Interval::unknown();
    if ((contains_zero(a) && reaches_inf(b)) || (contains_zero(b) && reaches_inf(a)))
        return Interval::unknown();  // 0 * inf is NaN
    const float p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
    return {std::min({p[0], p[1], p[2], p[3]}), std::max({p[0], p[1], p[2], p[3]}), false};
}

Interval idiv(Interval a, Interval b) {
    if (unusable(a) || unusable(b) || contains_zero(b)) return Interval::unknown();
    if (reaches_inf(a) && reaches_inf(b)) return Interval::unknown();  // inf / inf is NaN
    const float p[4] = {a.lo / b.lo, a.lo / b.hi, a.hi / b.lo, a.hi / b.hi};
    return {std::min({p[0], p[1], p[2], p[3]}), std::max({p[0], p[1], p[2], p[3]}), false};
}

Interval imin(Interval a, Interval b) {
    if (unusable(a) || unusable(b)) return Interval::unknown();
    return {std::min(a.lo, b.lo), std::min(a.hi, b.hi), false};
}

Interval imax(Interval a, Interval b) {
    if (unusable(a) || unusable(b)) return Interval::unknown();
    return {std::max(a.lo, b.lo), std::max(a.hi, b.hi), false};
}

Interval iabs(Interval a) {
    if (unusable(a)) return Interval::unknown();
    if (a.lo >= 0.0f) return a;
    if (a.hi <= 0.0f) return {-a.hi, -a.lo, false};
    return {0.0f, std::max(-a.lo, a.hi), false};
}

Interval isqrt(Interval a) {
    if (unusable(a) || a.lo < 0.0f) return Interval::unknown();  // sqrt(-1) is NaN
    return {std::sqrt(a.lo), std::sqrt(a.hi), false};
}

Interval ilength(Interval x, Interval y) { return isqrt(iadd(isquare(x), isquare(y))); }

Interval ilength(Interval x, Interval y, Interval z) {
    return isqrt(iadd(iadd(isquare(x), isquare(y)), isquare(z)));
}

// ---------------------------------------------------------------------------------------------
// 2. The bound of a primitive over a box (lab06.t2), with the engine's interval operators
// ---------------------------------------------------------------------------------------------

Interval sphere_bound(const IntervalBox& p, float r) {
    return kit::length(p.x, p.y, p.z) - Interval::point(r);
}

Interval box_bound(const IntervalBox& p, vec3 b) {
    const Interval zero = Interval::point(0.0f);
    Interval qx = kit::abs(p.x) - Interval::point(b.x), qy = kit::abs(p.y) - Interval::point(b.y),
             qz = kit::abs(p.z) - Interval::point(b.z);
    return kit::length(kit::max(qx, zero), kit::max(qy, zero), kit::max(qz, zero)) +
           kit::min(kit::max(qx, kit::max(qy, qz)), zero);
}

Interval torus_bound(const IntervalBox& p, vec2 t) {
    Interval qx = kit::length(p.x, p.z) - Interval::point(t.x);
    return kit::length(qx, p.y) - Interval::point(t.y);
}

// ---------------------------------------------------------------------------------------------
// 3. The pruning rule for min and max (lab06.t3)
// ---------------------------------------------------------------------------------------------

Choice choose_min(Interval a, Interval b) {
    if (a.maybe_nan || b.maybe_nan) return Choice::both;  // never prune on a bound that may be NaN
    if (b.lo >= a.hi) return Choice::a;  // b < a nowhere: glm's min returns a (ties too)
    if (b.hi < a.lo) return Choice::b;   // b < a everywhere (strict: at a tie min returns a)
    return Choice::both;
}

Choice choose_max(Interval a, Interval b) {
    if (a.maybe_nan || b.maybe_nan) return Choice::both;
    if (a.lo >= b.hi) return Choice::a;  // a < b nowhere: glm's max returns a
    if (a.hi < b.lo) return Choice::b;   // a < b everywhere
    return Choice::both;
}

}  // namespace lab06
