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
    // TODO(lab06.t1): the smallest range holding the float x + y for every x in a, y in b.
    // An unusable input (helper above) gives unknown(); so does a sum that may be inf + -inf.
    // Why the endpoints' own float sums are safe: slides 06-pruning, "1. Interval arithmetic".
    not_implemented("lab06.t1");
}

Interval isub(Interval a, Interval b) {
    // TODO(lab06.t1): the range of x - y. Which range holds -y for y in b? Then reuse iadd.
    not_implemented("lab06.t1");
}

Interval imul(Interval a, Interval b) {
    // TODO(lab06.t1): the range of x * y. With signs mixed, which products can be the
    // extremes? 0 * inf is NaN: a range containing 0 times one reaching an infinity is unknown().
    not_implemented("lab06.t1");
}

Interval idiv(Interval a, Interval b) {
    // TODO(lab06.t1): the range of x / y. A divisor range containing 0 can give inf or NaN
    // (unknown()); so can inf / inf. Otherwise, as for imul.
    not_implemented("lab06.t1");
}

Interval imin(Interval a, Interval b) {
    // TODO(lab06.t1): the range of min(x, y). min never decreases when an operand grows.
    not_implemented("lab06.t1");
}

Interval imax(Interval a, Interval b) {
    // TODO(lab06.t1): the range of max(x, y), the mirror of imin.
    not_implemented("lab06.t1");
}

Interval iabs(Interval a) {
    // TODO(lab06.t1): the range of |x|, never below 0. Where can a range lie relative to 0?
    not_implemented("lab06.t1");
}

Interval isqrt(Interval a) {
    // TODO(lab06.t1): the range of sqrt(x). A range reaching below 0 may give NaN: unknown()
    // (all below 0 too: there is no empty interval, lab06.hpp).
    not_implemented("lab06.t1");
}

Interval ilength(Interval x, Interval y) {
    // TODO(lab06.t1): the range of sqrt(x*x + y*y), from your operators. Why is x * x not
    // imul(x, x) here? Try x in [-1, 1]; the helpers above are yours to use.
    not_implemented("lab06.t1");
}

Interval ilength(Interval x, Interval y, Interval z) {
    // TODO(lab06.t1): the same in 3D. Add in the order glm::length does (x, then y, then z):
    // the endpoints must round as the point evaluation rounds.
    not_implemented("lab06.t1");
}

// ---------------------------------------------------------------------------------------------
// 2. The bound of a primitive over a box (lab06.t2), with the engine's interval operators
// ---------------------------------------------------------------------------------------------

Interval sphere_bound(const IntervalBox& p, float r) {
    // TODO(lab06.t2): a range holding sdSphere's float at every point of the box p: its formula
    // (lab06.hpp) step by step with the engine's interval operators; a constant c enters as
    // Interval::point(c). Slides: "2. The bound of a primitive".
    not_implemented("lab06.t2");
}

Interval box_bound(const IntervalBox& p, vec3 b) {
    // TODO(lab06.t2): the same for sdBox (lab06.hpp): each step of its formula becomes the
    // interval operation of the same name, axis by axis. The tests ask for the engine's
    // tightness: no step may be looser than the formula's own.
    not_implemented("lab06.t2");
}

Interval torus_bound(const IntervalBox& p, vec2 t) {
    // TODO(lab06.t2): the same for sdTorus (lab06.hpp): two lengths, one inside the other.
    not_implemented("lab06.t2");
}

// ---------------------------------------------------------------------------------------------
// 3. The pruning rule for min and max (lab06.t3)
// ---------------------------------------------------------------------------------------------

Choice choose_min(Interval a, Interval b) {
    // TODO(lab06.t3): which operand of glm's min (b < a ? b : a) can win over the ranges:
    // Choice::a when b < a holds for no pair of values, Choice::b when it holds for every pair,
    // else Choice::both; Choice::both whenever a range may be NaN. A tie returns a, and the
    // bits must be the same (min(+0, -0) is +0). Slides: "3. The pruning rule".
    not_implemented("lab06.t3");
}

Choice choose_max(Interval a, Interval b) {
    // TODO(lab06.t3): the same for glm's max, a < b ? b : a (where does its tie go?).
    not_implemented("lab06.t3");
}

}  // namespace lab06
