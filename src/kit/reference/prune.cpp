// Pruning: interval ranges of every register over the box (kit/interval), a choice per min/max,
// then a backward pass that keeps only the instructions the result still reads.
#include "kit/prune.hpp"

#include "kit/sdf.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace kit {

float Tape::eval(vec3 p) const {
    if (result < 0) return std::numeric_limits<float>::infinity();
    int values = 1, points = 1;
    for (const Program::Instr& in : code) {
        const bool point_op = Program::is_point_op(in.op);
        (point_op ? points : values) = std::max(point_op ? points : values, in.dst + 1);
    }
    return Program::run(code, result, values, points, p);
}

Tape tape_of(const Program& program) {
    Tape t;
    t.code = program.code();
    t.result = t.code.empty() ? -1 : t.code.back().dst;
    return t;
}

Choice prune_min(Interval a, Interval b) {
    if (a.maybe_nan || b.maybe_nan) return Choice::both;  // never prune on a bound that may be NaN
    if (b.lo >= a.hi) return Choice::a;                   // b < a never: glm's min returns a
    if (b.hi < a.lo) return Choice::b;                    // b < a always
    return Choice::both;
}

Choice prune_max(Interval a, Interval b) {
    if (a.maybe_nan || b.maybe_nan) return Choice::both;
    if (a.lo >= b.hi) return Choice::a;  // a < b never: glm's max returns a
    if (a.hi < b.lo) return Choice::b;   // a < b always
    return Choice::both;
}

namespace {
bool is_point_op(Program::Op op) { return Program::is_point_op(op); }
}  // namespace

namespace {
/// One thread's buffers for prune(), kept between calls: a tracer prunes thousands of times a
/// frame, and allocating them each time cost more than the interval pass itself.
struct Workspace {
    std::vector<Interval> range;
    std::vector<IntervalBox> points;
    std::vector<int> alias;
    std::vector<float> cap;
    std::vector<Program::Instr> code;
    std::vector<char> live_val, live_pt, keep;
};

Tape prune_with(const Tape& tape, const IntervalBox& box, const PruneRules* rules,
                Interval* out_range) {
    using Op = Program::Op;
    if (tape.result < 0) {
        if (out_range)
            *out_range = {std::numeric_limits<float>::infinity(),
                          std::numeric_limits<float>::infinity(), false};
        return tape;
    }
    thread_local Workspace w;
    if (rules && rules->intervals)
        rules->intervals(tape.code, box, w.range, w.points, &rules->primitive);
    else eval_intervals(tape.code, box, w.range, w.points, rules ? &rules->primitive : nullptr);
    const std::vector<Interval>& range = w.range;
    if (out_range) *out_range = range[tape.result];
    auto choose_min = [&](Interval a, Interval b) {
        return rules && rules->min ? rules->min(a, b) : prune_min(a, b);
    };
    auto choose_max = [&](Interval a, Interval b) {
        return rules && rules->max ? rules->max(a, b) : prune_max(a, b);
    };
    int values = 1;
    for (const Program::Instr& in : tape.code)
        if (!is_point_op(in.op)) values = std::max(values, in.dst + 1);
    constexpr float kInf = std::numeric_limits<float>::infinity();
    // The cap of operand x of min or smooth_min `in` (other operand y), from the cap c of `in`.
    // min: min(c, y.hi). smooth_min with k > 0: x at least y + k makes h exactly 0 (the value
    // is y, whatever x is); and x above c + 1.25 k leaves the value y or above c (where y is
    // within k of x, min(x, y) > c + k / 4 and the blend takes at most k / 4 off), for the old
    // x and the new alike (smooth_min grows with x). So min(c + 1.25 k, y.hi + k), rounded up.
    const auto operand_cap = [&](const Program::Instr& in, float c, Interval x, Interval y) {
        if (x.maybe_nan || y.maybe_nan) return kInf;
        const auto up = [](float v) {
            return std::isfinite(v) ? v + (std::fabs(v) * 0x1p-20f + 0x1p-126f) : v;
        };
        if (in.op == Op::min || (in.op == Op::smooth_min && !(in.s > 0.0f)))
            return std::min(c, y.hi);
        if (in.op == Op::smooth_min) return std::min(up(c + 1.25f * in.s), up(y.hi + in.s));
        return kInf;  // max, subtract: their inputs are needed exactly
    };
    // Caps, from the result down: a register r of a chain of mins matters only where it is at
    // most cap[r]. The result's cap is +inf; min(x, y) with cap C gives x the cap min(C, y.hi)
    // (above y.hi, y wins; above C, the value is ignored further up) and y the cap min(C, x.hi);
    // a smooth min, operand_cap's; every other reader needs its inputs exactly (+inf). Where a
    // value is above its cap, the new program's is too, and below it they are equal: so an
    // operand whose range lies above its cap can be left out, and the result (cap +inf) is the
    // same float everywhere in the box. This is what prunes a long union chain, where each min
    // alone sees only the shapes before it.
    std::vector<float>& cap = w.cap;
    cap.assign(size_t(values), -kInf);  // -inf: not read
    cap[tape.result] = kInf;
    for (size_t k = tape.code.size(); k-- > 0;) {
        const Program::Instr& in = tape.code[k];
        const int inputs = is_point_op(in.op) ? 0 : Program::value_inputs(in.op);
        if (inputs == 0) continue;
        const float c = cap[in.dst];
        if (c == -kInf) continue;
        if (in.op != Op::min && in.op != Op::smooth_min) {  // needed exactly
            cap[in.a] = kInf;
            if (inputs == 2) cap[in.b] = kInf;
            continue;
        }
        const Interval a = range[in.a], b = range[in.b];
        cap[in.a] = std::max(cap[in.a], operand_cap(in, c, a, b));
        cap[in.b] = std::max(cap[in.b], operand_cap(in, c, b, a));
    }
    // Forward: a min/max that has a winner becomes an alias of it (alias[r] = the register r
    // reads as); a subtraction whose subtrahend always wins becomes b * -1 (exactly -b). The
    // decisions read the ranges of the instruction's own operands (what the caps assume).
    std::vector<int>& alias = w.alias;
    alias.resize(size_t(values));
    for (int r = 0; r < values; ++r) alias[r] = r;
    std::vector<Program::Instr>& code = w.code;
    code.clear();
    for (Program::Instr in : tape.code) {
        const Interval a = range[in.a], b = range[in.b];
        const int inputs = is_point_op(in.op) ? 0 : Program::value_inputs(in.op);
        if (inputs >= 1) in.a = alias[in.a];
        if (inputs == 2) in.b = alias[in.b];
        Choice c = Choice::both;
        switch (in.op) {
        case Op::min: c = choose_min(a, b); break;
        case Op::max: c = choose_max(a, b); break;
        case Op::smooth_min:
            // h = max(k - |a - b|, 0) / k is exactly 0 when |a - b| >= k: then it is min(a, b).
            if (!(in.s > 0.0f)) c = choose_min(a, b);
            else if (!a.maybe_nan && !b.maybe_nan) {
                const Interval d = abs(a - b);
                if (!d.maybe_nan && d.lo >= in.s) c = choose_min(a, b);
            }
            break;
        case Op::subtract:
            c = choose_max(a, -b);
            if (c == Choice::b) {  // max(a, -b) is -b: b * -1 (exact), keeping the register
                in.op = Op::scale_value, in.a = in.b, in.s = -1.0f;
                c = Choice::both;
            }
            break;
        default: break;
        }
        // An operand of a min or smooth min whose range lies above its cap: the value is the
        // other operand wherever it matters.
        if (c == Choice::both && (in.op == Op::min || in.op == Op::smooth_min) &&
            cap[in.dst] != -kInf) {
            if (a.lo > operand_cap(in, cap[in.dst], a, b)) c = Choice::b;
            else if (b.lo > operand_cap(in, cap[in.dst], b, a)) c = Choice::a;
        }
        if (c == Choice::a) alias[in.dst] = in.a;
        else if (c == Choice::b) alias[in.dst] = in.b;
        else code.push_back(in);
    }
    Tape out;
    out.result = alias[tape.result];
    // Backward: keep what the result reads, through values and point registers.
    std::vector<char>&live_val = w.live_val, &live_pt = w.live_pt, &keep = w.keep;
    live_val.assign(size_t(values), 0);
    live_pt.assign(w.points.size(), 0);
    live_val[out.result] = 1;
    keep.assign(code.size(), 0);
    for (size_t k = code.size(); k-- > 0;) {
        const Program::Instr& in = code[k];
        if (is_point_op(in.op)) {
            if (!live_pt[in.dst]) continue;
            live_pt[in.point] = 1;
        } else {
            if (!live_val[in.dst]) continue;
            const int inputs = Program::value_inputs(in.op);
            if (inputs >= 1) live_val[in.a] = 1;
            if (inputs == 2) live_val[in.b] = 1;
            if (inputs == 0 && in.op != Op::constant) live_pt[in.point] = 1;  // primitives, var_*
        }
        keep[k] = 1;
    }
    size_t kept = 0;
    for (char k : keep) kept += k;
    out.code.reserve(kept);
    for (size_t k = 0; k < code.size(); ++k)
        if (keep[k]) out.code.push_back(code[k]);
    return out;
}
}  // namespace

// --- expression tapes over four boxes at once ------------------------------------------------
// The operations of interval.cpp, four boxes per instruction in SSE vectors: lane for lane the
// same floats (the same roundings outward, the same NaN rules, std::min / std::max's choice of
// operand), so the renderer's decisions are those of the scalar pass (tests/kit/expression_test).
namespace {
typedef float F4 __attribute__((vector_size(16)));
typedef int I4 __attribute__((vector_size(16)));
struct R4 {
    F4 lo, hi;
    I4 nan;  ///< -1 where maybe NaN
};
constexpr float kInf4 = std::numeric_limits<float>::infinity();
inline F4 splat4(float v) { return F4{v, v, v, v}; }
inline F4 fabs4(F4 x) { return (F4)((I4)x & 0x7fffffff); }
inline F4 down4(F4 x) {
    const F4 r = x - (fabs4(x) * 0x1p-23f + 0x1p-149f);
    return r == r ? r : x;
}
inline F4 up4(F4 x) {
    const F4 r = x + (fabs4(x) * 0x1p-23f + 0x1p-149f);
    return r == r ? r : x;
}
inline R4 unknown_where(R4 r, I4 bad) {
    return {bad ? splat4(-kInf4) : r.lo, bad ? splat4(kInf4) : r.hi, bad ? I4{} - 1 : r.nan};
}
inline R4 outward4(F4 lo, F4 hi, I4 nan) {
    const I4 bad = (lo != lo) | (hi != hi) | nan;
    return unknown_where({down4(lo), up4(hi), I4{}}, bad);
}
inline I4 unusable4(const R4& a) { return a.nan | ~(a.lo <= a.hi); }
inline F4 min4(F4 x, F4 y) { return y < x ? y : x; }  // std::min(x, y)
inline F4 max4(F4 x, F4 y) { return x < y ? y : x; }  // std::max(x, y)
inline R4 add4(const R4& a, const R4& b) {
    const I4 nan = ((a.hi == kInf4) & (b.lo == -kInf4)) | ((a.lo == -kInf4) & (b.hi == kInf4));
    R4 r = outward4(a.lo + b.lo, a.hi + b.hi, nan);
    const I4 pos = ~r.nan & (a.lo >= 0.0f) & (b.lo >= 0.0f);
    r.lo = pos ? max4(r.lo, splat4(0.0f)) : r.lo;
    return unknown_where(r, unusable4(a) | unusable4(b));
}
inline R4 neg4(const R4& a) { return {-a.hi, -a.lo, a.nan}; }
inline R4 mul4(const R4& a, const R4& b) {
    const F4 p0 = a.lo * b.lo, p1 = a.lo * b.hi, p2 = a.hi * b.lo, p3 = a.hi * b.hi;
    I4 nan = (p0 != p0) | (p1 != p1) | (p2 != p2) | (p3 != p3);
    const I4 zero_a = (a.lo <= 0.0f) & (a.hi >= 0.0f), zero_b = (b.lo <= 0.0f) & (b.hi >= 0.0f);
    const I4 inf_a = (fabs4(a.lo) == kInf4) | (fabs4(a.hi) == kInf4);
    const I4 inf_b = (fabs4(b.lo) == kInf4) | (fabs4(b.hi) == kInf4);
    nan |= (zero_a & inf_b) | (zero_b & inf_a);
    // std::min({p0, p1, p2, p3}): the first of the smallest; std::max: the first of the largest
    const F4 lo = min4(min4(min4(p0, p1), p2), p3);
    F4 hi = p0;
    hi = hi < p1 ? p1 : hi, hi = hi < p2 ? p2 : hi, hi = hi < p3 ? p3 : hi;
    return unknown_where(outward4(lo, hi, nan), unusable4(a) | unusable4(b));
}
inline R4 square4(const R4& a) {
    const I4 pos = a.lo >= 0.0f, neg = ~pos & (a.hi <= 0.0f);
    const F4 mlo = pos ? a.lo : neg ? -a.hi : splat4(0.0f);
    const F4 mhi = pos ? a.hi : neg ? -a.lo : max4(-a.lo, a.hi);
    R4 r = outward4(mlo * mlo, mhi * mhi, I4{});
    r.lo = max4(r.lo, splat4(0.0f));
    return unknown_where(r, unusable4(a));
}
inline R4 sqrt4(const R4& a) {
    F4 lo, hi;
    for (int i = 0; i < 4; ++i) lo[i] = std::sqrt(a.lo[i]), hi[i] = std::sqrt(a.hi[i]);
    R4 r = outward4(lo, hi, I4{});
    r.lo = max4(r.lo, splat4(0.0f));
    return unknown_where(r, unusable4(a) | (a.lo < 0.0f));
}
inline R4 rmin4(const R4& a, const R4& b) {
    return unknown_where({min4(a.lo, b.lo), min4(a.hi, b.hi), I4{}}, unusable4(a) | unusable4(b));
}
inline R4 rmax4(const R4& a, const R4& b) {
    return unknown_where({max4(a.lo, b.lo), max4(a.hi, b.hi), I4{}}, unusable4(a) | unusable4(b));
}
inline R4 range4(const Interval (&v)[4]) {
    R4 r;
    for (int i = 0; i < 4; ++i)
        r.lo[i] = v[i].lo, r.hi[i] = v[i].hi, r.nan[i] = v[i].maybe_nan ? -1 : 0;
    return r;
}
inline Interval lane(const R4& r, int i) { return {r.lo[i], r.hi[i], r.nan[i] != 0}; }
}  // namespace

void prune_expr4(const ExprInstr* code, size_t n, const Interval (&x)[4], const Interval (&y)[4],
                 Interval z, const PruneRules* rules, unsigned char* choice,
                 Interval (&result)[4]) {
    using Op = Program::Op;
    thread_local std::vector<R4> ranges;
    if (ranges.size() < n) ranges.resize(n);
    R4* R = ranges.data();
    const R4 X = range4(x), Y = range4(y);
    const Interval zs[4] = {z, z, z, z};
    const R4 Z = range4(zs);
    const bool custom_min = rules && rules->min, custom_max = rules && rules->max;
    for (size_t k = 0; k < n; ++k) {
        const ExprInstr& in = code[k];
        unsigned char c = 0;
        switch (in.op) {
        case Op::var_x: R[k] = X; break;
        case Op::var_y: R[k] = Y; break;
        case Op::var_z: R[k] = Z; break;
        case Op::constant: {
            const int nan = in.c != in.c ? -1 : 0;
            R[k] = {splat4(in.c), splat4(in.c), I4{nan, nan, nan, nan}};
            break;
        }
        case Op::add: R[k] = add4(R[in.a], R[in.b]); break;
        case Op::sub: R[k] = add4(R[in.a], neg4(R[in.b])); break;
        case Op::mul: R[k] = mul4(R[in.a], R[in.b]); break;
        case Op::neg: R[k] = neg4(R[in.a]); break;
        case Op::square: R[k] = square4(R[in.a]); break;
        case Op::sqrt: R[k] = sqrt4(R[in.a]); break;
        case Op::min:
        case Op::max: {
            const R4 A = R[in.a], B = R[in.b];
            R4 r = in.op == Op::min ? rmin4(A, B) : rmax4(A, B);
            if (!(in.op == Op::min ? custom_min : custom_max)) {
                // prune_min / prune_max, four boxes at once: never on a range that may be NaN;
                // min: a when b.lo >= a.hi, b when b.hi < a.lo; max: a when a.lo >= b.hi, b when
                // a.hi < b.lo.
                const I4 ok = ~(A.nan | B.nan);
                const I4 pick_a = ok & (in.op == Op::min ? B.lo >= A.hi : A.lo >= B.hi);
                const I4 pick_b = ok & ~pick_a & (in.op == Op::min ? B.hi < A.lo : A.hi < B.lo);
                r.lo = pick_a ? A.lo : pick_b ? B.lo : r.lo;
                r.hi = pick_a ? A.hi : pick_b ? B.hi : r.hi;
                r.nan = pick_a ? A.nan : pick_b ? B.nan : r.nan;
                // The lanes through arrays: GCC 12's UBSan misreads a subscript of a comparison
                // mask (a false "index out of bounds for type int[4]").
                int pa[4], pb[4];
                std::memcpy(pa, &pick_a, sizeof pa), std::memcpy(pb, &pick_b, sizeof pb);
                for (int i = 0; i < 4; ++i) c |= (pa[i] ? 1 : pb[i] ? 2 : 0) << (2 * i);
                R[k] = r;
                break;
            }
            for (int i = 0; i < 4; ++i) {
                const Interval a = lane(A, i), b = lane(B, i);
                const Choice ch = in.op == Op::min
                                      ? (custom_min ? rules->min(a, b) : prune_min(a, b))
                                      : (custom_max ? rules->max(a, b) : prune_max(a, b));
                if (ch == Choice::both) continue;
                const R4& w = ch == Choice::a ? A : B;
                r.lo[i] = w.lo[i], r.hi[i] = w.hi[i], r.nan[i] = w.nan[i];
                c |= (ch == Choice::a ? 1 : 2) << (2 * i);
            }
            R[k] = r;
            break;
        }
        default: R[k] = unknown_where(R4{}, I4{} - 1); break;
        }
        choice[k] = c;
    }
    for (int i = 0; i < 4; ++i)
        result[i] = n ? lane(R[n - 1], i) : Interval::point(std::numeric_limits<float>::infinity());
}

Tape prune(const Tape& tape, const IntervalBox& box, Interval* range) {
    return prune_with(tape, box, nullptr, range);
}

Tape prune(const Tape& tape, const IntervalBox& box, const PruneRules& rules, Interval* range) {
    return prune_with(tape, box, &rules, range);
}

}  // namespace kit
