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
    // TODO(lab06.t1): [a.lo + b.lo, a.hi + b.hi]: float + is monotone, so this holds every float
    // sum. Unusable inputs, or inf + -inf (one range reaching +inf, the other -inf): unknown().
    not_implemented("lab06.t1");
}

Interval isub(Interval a, Interval b) {
    // TODO(lab06.t1): x - y is exactly x + (-y): add the negated range [-b.hi, -b.lo].
    not_implemented("lab06.t1");
}

Interval imul(Interval a, Interval b) {
    // TODO(lab06.t1): the smallest and largest of the four corner products. 0 * inf is NaN:
    // when one range contains 0 and the other reaches an infinity, unknown().
    not_implemented("lab06.t1");
}

Interval idiv(Interval a, Interval b) {
    // TODO(lab06.t1): a divisor range containing 0 gives anything (inf, NaN): unknown(). So does
    // inf / inf. Otherwise the smallest and largest of the four corner quotients.
    not_implemented("lab06.t1");
}

Interval imin(Interval a, Interval b) {
    // TODO(lab06.t1): min is monotone in both operands: the min of the los, the min of the his.
    not_implemented("lab06.t1");
}

Interval imax(Interval a, Interval b) {
    // TODO(lab06.t1): the max of the los, the max of the his.
    not_implemented("lab06.t1");
}

Interval iabs(Interval a) {
    // TODO(lab06.t1): three cases: all >= 0 (a), all <= 0 (negated), or across 0 ([0, ...]).
    not_implemented("lab06.t1");
}

Interval isqrt(Interval a) {
    // TODO(lab06.t1): sqrt is monotone on [0, inf]. Any part below 0 may give NaN: unknown().
    not_implemented("lab06.t1");
}

Interval ilength(Interval x, Interval y) {
    // TODO(lab06.t1): isqrt of the sum of squares, with isquare (above), not imul(x, x).
    not_implemented("lab06.t1");
}

Interval ilength(Interval x, Interval y, Interval z) {
    // TODO(lab06.t1): the same in 3D, summed in the order x, y, z (as glm::length does).
    not_implemented("lab06.t1");
}

// ---------------------------------------------------------------------------------------------
// 2. The bound of a primitive over a box (lab06.t2), with the engine's interval operators
// ---------------------------------------------------------------------------------------------

Interval sphere_bound(const IntervalBox& p, float r) {
    // TODO(lab06.t2): sdSphere (kit/sdf.hpp) written with the engine's interval operators
    // (kit::length, -); a constant enters as Interval::point(c).
    not_implemented("lab06.t2");
}

Interval box_bound(const IntervalBox& p, vec3 b) {
    // TODO(lab06.t2): sdBox's formula axis by axis, each step an interval operation (kit::abs,
    // kit::max, kit::min, kit::length). Why not x * x for a length? Think of x in [-1, 1].
    not_implemented("lab06.t2");
}

Interval torus_bound(const IntervalBox& p, vec2 t) {
    // TODO(lab06.t2): sdTorus: a length in the xz plane, then a length with y (kit::length).
    not_implemented("lab06.t2");
}

// ---------------------------------------------------------------------------------------------
// 3. The pruning rule for min and max (lab06.t3)
// ---------------------------------------------------------------------------------------------

Choice choose_min(Interval a, Interval b) {
    // TODO(lab06.t3): Choice::both if either may be NaN. glm's min is b < a ? b : a: Choice::a
    // when b < a holds nowhere in the ranges, Choice::b when it holds everywhere. Mind the ties.
    not_implemented("lab06.t3");
}

Choice choose_max(Interval a, Interval b) {
    // TODO(lab06.t3): the same for glm's max, a < b ? b : a.
    not_implemented("lab06.t3");
}

}  // namespace lab06
