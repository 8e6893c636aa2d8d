// Interval arithmetic over the compiled scene: the range of every value of a kit::Program over
// an axis-aligned box of space, for pruning (kit/prune.hpp). NaN-safe: a range that may be NaN says
// so.
#pragma once

#include "kit/scene.hpp"

#include <functional>
#include <vector>

namespace kit {

/// A closed range [lo, hi] of floats; maybe_nan when the value it bounds may be NaN. The
/// engine's operations keep [lo, hi] the range of the values that are not NaN even then (sqrt
/// of [-1, 4] is [0, 2] or NaN), so that pruning can still decide where NaN cannot change the
/// choice; contains() reads a maybe-NaN range as "anything", as Lab 06's contract does. An
/// interval is never "empty": lo <= hi always (every operation treats a malformed one, lo > hi
/// or a NaN end, as unknown).
struct Interval {
    float lo = 0.0f, hi = 0.0f;
    bool maybe_nan = false;
    static Interval point(float x) { return {x, x, x != x}; }
    static Interval unknown();  ///< [-inf, inf], maybe NaN
    bool contains(float x) const { return maybe_nan || (lo <= x && x <= hi); }
};

// Each bounds the float operation of the same name on every pair of values in its inputs
// (endpoints rounded outward, so the ordinary rounding of the point evaluation stays inside).
Interval operator+(Interval a, Interval b);
Interval operator-(Interval a, Interval b);
Interval operator-(Interval a);
Interval operator*(Interval a, Interval b);
Interval operator/(Interval a, Interval b);  ///< maybe NaN or infinite when b contains 0
Interval min(Interval a, Interval b);
Interval max(Interval a, Interval b);
Interval abs(Interval a);
Interval square(Interval a);  ///< x * x: never negative, unlike a * a
Interval sqrt(Interval a);    ///< maybe NaN when a reaches below 0, the roots of [0, hi] beside
Interval length(Interval x, Interval y);
Interval length(Interval x, Interval y, Interval z);

/// A box of space, one interval per axis.
struct IntervalBox {
    Interval x, y, z;
    static IntervalBox of(vec3 lo, vec3 hi) {
        return {{lo.x, hi.x, false}, {lo.y, hi.y, false}, {lo.z, hi.z, false}};
    }
};

/// The range of a primitive instruction of a program (sphere, box, torus, cylinder, plane) over
/// `p`, the box of the point register it reads.
Interval primitive_bound(const Program::Instr& primitive, const IntervalBox& p);
using PrimitiveBoundFn = std::function<Interval(const Program::Instr&, const IntervalBox&)>;

/// The range of every value register of `code` (a Program's instructions, or a pruned subset
/// of them, see kit/prune.hpp) over `box`, indexed by register; registers not written are unknown.
std::vector<Interval> eval_intervals(const std::vector<Program::Instr>& code,
                                     const IntervalBox& box);
/// The same into `values` and `points` (resized as needed: reused, they allocate nothing), with
/// `primitive` (when set) in place of primitive_bound.
void eval_intervals(const std::vector<Program::Instr>& code, const IntervalBox& box,
                    std::vector<Interval>& values, std::vector<IntervalBox>& points,
                    const PrimitiveBoundFn* primitive = nullptr);
/// The range of the program's distance over `box` (an empty scene: [inf, inf]).
Interval eval_interval(const Program& program, const IntervalBox& box);

}  // namespace kit
