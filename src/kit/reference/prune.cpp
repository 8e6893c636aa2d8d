// Pruning: interval ranges of every register over the box (kit/interval), a choice per min/max,
// then a backward pass that keeps only the instructions the result still reads.
#include "kit/prune.hpp"

#include "kit/sdf.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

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

// glm's min(a, b) is (b < a ? b : a): a comparison with NaN is false, so it returns a where
// either may be NaN. Keeping a is therefore exact whenever b < a never holds for the values that
// are not NaN, whatever the NaN flags; keeping b needs b < a to hold at every point, which a NaN
// on either side breaks. The same for max(a, b), (a < b ? b : a).
Choice prune_min(Interval a, Interval b) {
    if (!(a.lo <= a.hi) || !(b.lo <= b.hi)) return Choice::both;  // malformed: says nothing
    if (b.lo >= a.hi) return Choice::a;  // b < a never: glm's min returns a, NaN or not
    if (!a.maybe_nan && !b.maybe_nan && b.hi < a.lo) return Choice::b;  // b < a always
    return Choice::both;
}

Choice prune_max(Interval a, Interval b) {
    if (!(a.lo <= a.hi) || !(b.lo <= b.hi)) return Choice::both;
    if (a.lo >= b.hi) return Choice::a;  // a < b never: glm's max returns a, NaN or not
    if (!a.maybe_nan && !b.maybe_nan && a.hi < b.lo) return Choice::b;  // a < b always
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

// --- expression tapes over sixteen boxes at once ---------------------------------------------
// The kernel is in prune_boxes.inc, compiled here once per instruction set (GCC on x86-64: AVX-512,
// AVX2 and the baseline; elsewhere the baseline), the best the machine runs chosen at the first
// call.
// Its helpers pass vectors by value: inline and in this file only, so the ABI note GCC gives for
// 64-byte vectors on machines without AVX-512 does not apply.
// Each operation is rounded on its own, as interval.cpp's: never fused into a multiply-add (the
// kit's floating-point contract, labkit::float_contract in CMakeLists.txt).
#pragma GCC diagnostic ignored "-Wpsabi"  // GCC and clang
namespace {
using Op = Program::Op;
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define KIT_PRUNE_BOXES_TARGETS 1
#pragma GCC push_options
#pragma GCC target("avx512f")
namespace avx512 {
#include "prune_boxes.inc"
}
#pragma GCC pop_options
#pragma GCC push_options
#pragma GCC target("avx2")
namespace avx2 {
#include "prune_boxes.inc"
}
#pragma GCC pop_options
#endif
namespace baseline {
#include "prune_boxes.inc"
}
using BoxesFn = decltype(&baseline::run);
/// The kernel for `target` when this machine runs it, else nullptr.
BoxesFn boxes_for(const std::string& target) {
    if (target == "baseline") return &baseline::run;
#ifdef KIT_PRUNE_BOXES_TARGETS
    __builtin_cpu_init();
    if (target == "avx512f" && __builtin_cpu_supports("avx512f")) return &avx512::run;
    if (target == "avx2" && __builtin_cpu_supports("avx2")) return &avx2::run;
#endif
    return nullptr;
}
BoxesFn best_boxes() {
    for (const char* t : {"avx512f", "avx2"})
        if (BoxesFn f = boxes_for(t)) return f;
    return &baseline::run;
}
}  // namespace

void prune_boxes(const ExprInstr* code, size_t n, const Interval (&x)[kPruneBoxes],
                 const Interval (&y)[kPruneBoxes], Interval z, const PruneRules* rules,
                 BoxChoice* choice, Interval (&result)[kPruneBoxes], const std::uint8_t* sign) {
    static const BoxesFn run = best_boxes();
    run(code, n, x, y, z, rules, choice, result, sign);
}

bool prune_boxes_on(const std::string& target, const ExprInstr* code, size_t n,
                    const Interval (&x)[kPruneBoxes], const Interval (&y)[kPruneBoxes], Interval z,
                    const PruneRules* rules, BoxChoice* choice, Interval (&result)[kPruneBoxes],
                    const std::uint8_t* sign) {
    const BoxesFn run = boxes_for(target);
    if (run) run(code, n, x, y, z, rules, choice, result, sign);
    return run != nullptr;
}

Tape prune(const Tape& tape, const IntervalBox& box, Interval* range) {
    return prune_with(tape, box, nullptr, range);
}

Tape prune(const Tape& tape, const IntervalBox& box, const PruneRules& rules, Interval* range) {
    return prune_with(tape, box, &rules, range);
}

}  // namespace kit
