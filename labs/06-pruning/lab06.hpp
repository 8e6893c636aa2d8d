// Lab 06 — leaving out what a scene does not need: what each task's function must do. You fill
// them in, in lab06.cpp. An Interval [lo, hi] bounds every value a quantity takes over a box.
#pragma once

#include "kit/interval.hpp"
#include "kit/prune.hpp"

namespace lab06 {

using kit::Choice;       // both, a, b: which operand of a min/max can win
using kit::Interval;     // {lo, hi, maybe_nan}
using kit::IntervalBox;  // {x, y, z}: one Interval per axis
using kit::vec2;
using kit::vec3;

// --- lab06.t1 interval arithmetic ---------------------------------------------------------------
// Each function bounds the float operation of the same name: for every x in a and y in b, the
// float result of x op y lies in the result. The i- prefix (interval) keeps them apart from the
// engine's kit::min, kit::sqrt, ... which take the same types.
// maybe_nan: the value may be NaN, and then lo and hi say nothing. A maybe-NaN input gives a
// maybe-NaN result (Interval::unknown()). There is no empty interval: a malformed input (lo > hi,
// or a NaN endpoint) is treated as maybe-NaN too, so nothing is ever pruned on it.
Interval iadd(Interval a, Interval b);  // maybe NaN when inf + -inf is possible
Interval isub(Interval a, Interval b);
Interval imul(Interval a, Interval b);  // the four corner products; maybe NaN for 0 * inf
Interval idiv(Interval a, Interval b);  // maybe NaN (unbounded) when b contains 0
Interval imin(Interval a, Interval b);
Interval imax(Interval a, Interval b);
Interval iabs(Interval a);   // never below 0
Interval isqrt(Interval a);  // maybe NaN when a reaches below 0 (all of it: NaN everywhere)
Interval ilength(Interval x, Interval y);              // sqrt(x*x + y*y), each square >= 0
Interval ilength(Interval x, Interval y, Interval z);  // sqrt(x*x + y*y + z*z)

// --- lab06.t2 the bound of a primitive over a box
// ------------------------------------------------- The range of the engine's distance
// (kit/sdf.hpp) at every point of the box p, written with the ENGINE's interval operators
// (kit::operator+, kit::abs, kit::length, ... in kit/interval.hpp), which round outward, so the
// float evaluation at any point of p lies inside.
// Each follows the formula of its SDF as you wrote it in lab01.t1 (kit/sdf.hpp declares the
// engine's): the same operations, on intervals.
Interval sphere_bound(const IntervalBox& p, float r);  // of sdSphere(p, r)
Interval box_bound(const IntervalBox& p, vec3 b);      // of sdBox(p, b)
Interval torus_bound(const IntervalBox& p, vec2 t);    // of sdTorus(p, t)

// --- lab06.t3 the pruning rule for min and max --------------------------------------------------
/// Which operand of min(a, b) can win over ranges a and b. glm's min is `b < a ? b : a`:
/// Choice::a when b < a can hold nowhere, Choice::b when it holds everywhere, else Choice::both.
/// Always Choice::both when a range may be NaN.
Choice choose_min(Interval a, Interval b);
/// The same for max(a, b), glm's `a < b ? b : a`.
Choice choose_max(Interval a, Interval b);

}  // namespace lab06
