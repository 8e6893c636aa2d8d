// Interval arithmetic: each operation bounds its float counterpart (outward by one or two ulps per
// result, which covers the point evaluation's rounding and any order of association it uses).
// Sections: the operations, a program over a box.
#include "kit/interval.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace kit {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();

/// A float below x by at least one ulp (x not NaN): x - (|x| 2^-23 + 2^-149), since |x| 2^-23 is
/// at least an ulp of x, and exact (a power of two times x); the smallest subnormal covers 0 and
/// subnormals. Branch-free (the interval pass runs it twice per operation); +inf stays +inf.
inline float down(float x) {
    const float r = x - (std::fabs(x) * 0x1p-23f + 0x1p-149f);
    return r == r ? r : x;  // inf - inf
}
inline float up(float x) {
    const float r = x + (std::fabs(x) * 0x1p-23f + 0x1p-149f);
    return r == r ? r : x;
}

/// [lo, hi] widened by an ulp or two each way, maybe NaN when `nan`; a NaN endpoint says
/// nothing about the range: unknown.
inline Interval outward(float lo, float hi, bool nan) {
    if (lo != lo || hi != hi) return Interval::unknown();
    return {down(lo), up(hi), nan};
}
/// A range that says nothing: malformed (lo > hi, or a NaN end: never made by these operations,
/// but a caller's may be); every operation answers unknown() for it. A maybe-NaN range is not
/// malformed: NaN gives NaN, and the values that are not NaN stay in [lo, hi], so each operation
/// works on the ranges and carries the flag.
bool malformed(Interval a) { return !(a.lo <= a.hi); }
bool malformed(Interval a, Interval b) { return malformed(a) || malformed(b); }
}  // namespace

Interval Interval::unknown() { return {-kInf, kInf, true}; }

// --- the operations ----------------------------------------------------------------------------
Interval operator+(Interval a, Interval b) {
    if (malformed(a, b)) return Interval::unknown();
    // inf + -inf is NaN: possible only when the ranges reach opposite infinities.
    bool nan = a.maybe_nan || b.maybe_nan || (a.hi == kInf && b.lo == -kInf) ||
               (a.lo == -kInf && b.hi == kInf);
    Interval r = outward(a.lo + b.lo, a.hi + b.hi, nan);
    if (a.lo >= 0.0f && b.lo >= 0.0f) r.lo = std::max(r.lo, 0.0f);  // x + y >= 0
    return r;
}
Interval operator-(Interval a) { return {-a.hi, -a.lo, a.maybe_nan}; }
Interval operator-(Interval a, Interval b) { return a + (-b); }
Interval operator*(Interval a, Interval b) {
    if (malformed(a, b)) return Interval::unknown();
    const float p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
    for (float x : p)
        if (x != x) return Interval::unknown();  // 0 * inf at the ends: no range of the others
    // 0 * inf inside: one range holds 0, the other reaches an infinity
    auto zero = [](Interval r) { return r.lo <= 0.0f && r.hi >= 0.0f; };
    auto infinite = [](Interval r) { return std::isinf(r.lo) || std::isinf(r.hi); };
    const bool nan =
        a.maybe_nan || b.maybe_nan || (zero(a) && infinite(b)) || (zero(b) && infinite(a));
    return outward(std::min({p[0], p[1], p[2], p[3]}), std::max({p[0], p[1], p[2], p[3]}), nan);
}
Interval operator/(Interval a, Interval b) {
    if (malformed(a, b)) return Interval::unknown();
    if (b.lo <= 0.0f && b.hi >= 0.0f) return Interval::unknown();  // a divisor that may be 0
    const float p[4] = {a.lo / b.lo, a.lo / b.hi, a.hi / b.lo, a.hi / b.hi};
    for (float x : p)
        if (x != x) return Interval::unknown();  // inf / inf
    return outward(std::min({p[0], p[1], p[2], p[3]}), std::max({p[0], p[1], p[2], p[3]}),
                   a.maybe_nan || b.maybe_nan);
}
// glm's min(x, y) is (y < x ? y : x) and max(x, y) is (x < y ? y : x): where either is NaN the
// comparison is false and x is returned. So the result is NaN only where x is, and where y is
// NaN it is x, anywhere in x's range.
Interval min(Interval a, Interval b) {
    if (malformed(a, b)) return Interval::unknown();
    return {std::min(a.lo, b.lo), b.maybe_nan ? a.hi : std::min(a.hi, b.hi), a.maybe_nan};
}
Interval max(Interval a, Interval b) {
    if (malformed(a, b)) return Interval::unknown();
    return {b.maybe_nan ? a.lo : std::max(a.lo, b.lo), std::max(a.hi, b.hi), a.maybe_nan};
}
Interval abs(Interval a) {
    if (malformed(a)) return Interval::unknown();
    if (a.lo >= 0.0f) return a;
    if (a.hi <= 0.0f) return -a;
    return {0.0f, std::max(-a.lo, a.hi), a.maybe_nan};
}
Interval square(Interval a) {
    if (malformed(a)) return Interval::unknown();
    Interval m = abs(a), r = outward(m.lo * m.lo, m.hi * m.hi, a.maybe_nan);
    r.lo = std::max(r.lo, 0.0f);  // x * x is never negative
    return r;
}
Interval sqrt(Interval a) {
    // sqrt of a negative is NaN: below 0 the result may be NaN, and the square roots of the
    // rest, [0, hi], are still the range of every value that is not. All below 0: NaN only.
    if (malformed(a) || a.hi < 0.0f) return Interval::unknown();
    Interval r = outward(std::sqrt(std::max(a.lo, 0.0f)), std::sqrt(std::max(a.hi, 0.0f)),
                         a.maybe_nan || a.lo < 0.0f);
    r.lo = std::max(r.lo, 0.0f);  // a square root is never negative
    return r;
}
Interval length(Interval x, Interval y) { return sqrt(square(x) + square(y)); }
Interval length(Interval x, Interval y, Interval z) {
    return sqrt(square(x) + square(y) + square(z));
}

// --- a program over a box ----------------------------------------------------------------------
namespace {
Interval clamp0_below(Interval a) { return max(a, Interval::point(0.0f)); }
Interval clamp0_above(Interval a) { return min(a, Interval::point(0.0f)); }
Interval times(float k, Interval a) { return Interval::point(k) * a; }

/// The cell coordinate p - c * round(p / c) of one axis (opRepeat).
Interval repeat_axis(Interval p, float c) {
    if (malformed(p)) return Interval::unknown();
    // p / c not finite (p infinite, or a period so small that the quotient overflows): the
    // cell index is infinite and p - c * inf is -inf, inf or NaN, in no cell at all.
    const float q_lo = p.lo / c, q_hi = p.hi / c;
    if (!std::isfinite(q_lo) || !std::isfinite(q_hi)) return Interval::unknown();
    const float k_lo = std::round(q_lo), k_hi = std::round(q_hi);
    if (k_lo == k_hi) return p - Interval::point(c * k_lo);  // one cell: a shift
    // Several cells: the whole cell, widened by the rounding of c * k (about an ulp of |p|, far
    // more than an ulp of c / 2 when p is many cells away) and of p / c at a cell's edge.
    const float slack = (std::max(std::fabs(p.lo), std::fabs(p.hi)) + std::fabs(c)) * 0x1p-21f;
    const float half = 0.5f * std::fabs(c) + slack;
    return outward(-half, half, p.maybe_nan);
}
}  // namespace

[[gnu::flatten]] Interval primitive_bound(const Program::Instr& in, const IntervalBox& p) {
    using Op = Program::Op;
    const Interval s = Interval::point(in.s);
    switch (in.op) {
    case Op::sphere: return length(p.x, p.y, p.z) - s;
    case Op::box: {
        Interval qx = abs(p.x) - Interval::point(in.v.x), qy = abs(p.y) - Interval::point(in.v.y),
                 qz = abs(p.z) - Interval::point(in.v.z);
        return length(clamp0_below(qx), clamp0_below(qy), clamp0_below(qz)) +
               clamp0_above(max(qx, max(qy, qz)));
    }
    case Op::torus: {
        Interval qx = length(p.x, p.z) - Interval::point(in.v.x);
        return length(qx, p.y) - Interval::point(in.v.y);
    }
    case Op::cylinder: {
        Interval dx = abs(length(p.x, p.z)) - Interval::point(in.v.x);
        Interval dy = abs(p.y) - Interval::point(in.v.y);
        return clamp0_above(max(dx, dy)) + length(clamp0_below(dx), clamp0_below(dy));
    }
    case Op::plane: return times(in.v.x, p.x) + times(in.v.y, p.y) + times(in.v.z, p.z) + s;
    default: return Interval::unknown();  // not a primitive
    }
}

[[gnu::flatten]] void eval_intervals(const std::vector<Program::Instr>& code,
                                     const IntervalBox& box, std::vector<Interval>& val,
                                     std::vector<IntervalBox>& pt,
                                     const PrimitiveBoundFn* primitive) {
    using Op = Program::Op;
    int values = 1, points = 1;
    for (const Program::Instr& in : code) {
        const bool point_op = Program::is_point_op(in.op);
        if (point_op) points = std::max(points, in.dst + 1);
        else values = std::max(values, in.dst + 1);
    }
    const Interval u = Interval::unknown();
    val.assign(size_t(values), u);
    pt.assign(size_t(points), {u, u, u});
    pt[0] = box;
    for (const Program::Instr& in : code) {
        const IntervalBox& p = pt[in.point];
        const Interval s = Interval::point(in.s);
        switch (in.op) {
        case Op::sphere:
        case Op::box:
        case Op::torus:
        case Op::cylinder:
        case Op::plane:
            val[in.dst] = primitive && *primitive ? (*primitive)(in, p) : primitive_bound(in, p);
            break;
        case Op::min: val[in.dst] = min(val[in.a], val[in.b]); break;
        case Op::max: val[in.dst] = max(val[in.a], val[in.b]); break;
        case Op::subtract: val[in.dst] = max(val[in.a], -val[in.b]); break;
        case Op::smooth_min: {
            const Interval a = val[in.a], b = val[in.b];
            if (!(in.s > 0.0f)) {
                val[in.dst] = min(a, b);
                break;
            }
            // min(a, b) - h^2 k / 4 with h in [0, 1]: at most k / 4 below the plain min.
            const Interval h = clamp0_below(s - abs(a - b)) / s;
            val[in.dst] = min(a, b) - square(h) * s * Interval::point(0.25f);
            break;
        }
        case Op::translate:
            pt[in.dst] = {p.x - Interval::point(in.v.x), p.y - Interval::point(in.v.y),
                          p.z - Interval::point(in.v.z)};
            break;
        case Op::rotate: {
            const mat3 m = glm::transpose(in.m);  // Program::eval's transpose(m) * p
            IntervalBox q;
            q.x = times(m[0][0], p.x) + times(m[1][0], p.y) + times(m[2][0], p.z);
            q.y = times(m[0][1], p.x) + times(m[1][1], p.y) + times(m[2][1], p.z);
            q.z = times(m[0][2], p.x) + times(m[1][2], p.y) + times(m[2][2], p.z);
            pt[in.dst] = q;
            break;
        }
        case Op::scale_point: pt[in.dst] = {p.x / s, p.y / s, p.z / s}; break;
        case Op::scale_value: val[in.dst] = val[in.a] * s; break;
        case Op::repeat:
            pt[in.dst] = {repeat_axis(p.x, in.v.x), repeat_axis(p.y, in.v.y),
                          repeat_axis(p.z, in.v.z)};
            break;
        case Op::constant: val[in.dst] = {in.s, in.s, in.s != in.s}; break;
        case Op::var_x: val[in.dst] = p.x; break;
        case Op::var_y: val[in.dst] = p.y; break;
        case Op::var_z: val[in.dst] = p.z; break;
        case Op::add: val[in.dst] = val[in.a] + val[in.b]; break;
        case Op::sub: val[in.dst] = val[in.a] - val[in.b]; break;
        case Op::mul: val[in.dst] = val[in.a] * val[in.b]; break;
        case Op::neg: val[in.dst] = -val[in.a]; break;
        case Op::square: val[in.dst] = square(val[in.a]); break;
        case Op::sqrt: val[in.dst] = sqrt(val[in.a]); break;  // maybe NaN below 0
        }
    }
}

std::vector<Interval> eval_intervals(const std::vector<Program::Instr>& code,
                                     const IntervalBox& box) {
    std::vector<Interval> val;
    std::vector<IntervalBox> pt;
    eval_intervals(code, box, val, pt);
    return val;
}

Interval eval_interval(const Program& program, const IntervalBox& box) {
    if (program.code().empty()) return {kInf, kInf, false};
    return eval_intervals(program.code(), box)[program.code().back().dst];
}

}  // namespace kit
