// The 2D renderer's shortening of a tape over a tile (kit/render2d/shorten.hpp), and
// prune_expr, the same for tests and figures.
#include "kit/render2d/shorten.hpp"

#include <limits>

// Each instruction is one IEEE operation stored on its own, as in Program::run: never fused
// (the kit's floating-point contract, labkit::float_contract in CMakeLists.txt).

namespace kit {

namespace render2d_detail {

Interval interval_pass(const ExprTape& t, Interval x, Interval y, Interval z,
                       const PruneRules* rules, Workspace& w) {
    const size_t n = t.code.size();
    w.range.resize(n), w.alias.resize(n), w.code.resize(n);
    Interval* R = w.range.data();
    int* alias = w.alias.data();
    const bool custom_min = rules && rules->min, custom_max = rules && rules->max;
    for (size_t k = 0; k < n; ++k) {
        ExprTape::Instr in = t.code[k];
        alias[k] = int(k);
        const int ni = inputs(in.op);
        if (ni >= 1) in.a = alias[in.a];
        if (ni == 2) in.b = alias[in.b];
        w.code[k] = in;
        switch (in.op) {
        case Op::var_x: R[k] = x; break;
        case Op::var_y: R[k] = y; break;
        case Op::var_z: R[k] = z; break;
        case Op::constant: R[k] = Interval::point(in.c); break;
        case Op::add: R[k] = R[in.a] + R[in.b]; break;
        case Op::sub: R[k] = R[in.a] - R[in.b]; break;
        case Op::mul: R[k] = R[in.a] * R[in.b]; break;
        case Op::neg: R[k] = -R[in.a]; break;
        case Op::square: R[k] = square(R[in.a]); break;
        case Op::sqrt: R[k] = sqrt(R[in.a]); break;
        case Op::min:
        case Op::max: {
            const Interval a = R[in.a], b = R[in.b];
            const Choice c = in.op == Op::min ? (custom_min ? rules->min(a, b) : prune_min(a, b))
                                              : (custom_max ? rules->max(a, b) : prune_max(a, b));
            if (c == Choice::a) alias[k] = in.a, R[k] = a;
            else if (c == Choice::b) alias[k] = in.b, R[k] = b;
            else R[k] = in.op == Op::min ? min(a, b) : max(a, b);
            break;
        }
        default: R[k] = Interval::unknown(); break;
        }
    }
    return n ? R[n - 1] : Interval::point(std::numeric_limits<float>::infinity());
}

void compact(const Workspace& w, size_t n, ExprTape& out, std::vector<int>& live) {
    out.code.clear();
    if (n == 0) return;
    live.assign(n, 0);
    const int result = w.alias[n - 1];
    live[size_t(result)] = 1;
    for (size_t k = size_t(result) + 1; k-- > 0;) {
        if (!live[k]) continue;
        const ExprTape::Instr& in = w.code[k];
        const int ni = inputs(in.op);
        if (ni >= 1) live[size_t(in.a)] = 1;
        if (ni == 2) live[size_t(in.b)] = 1;
    }
    for (size_t k = 0; k <= size_t(result); ++k) {
        if (!live[k]) continue;
        ExprTape::Instr in = w.code[k];
        const int ni = inputs(in.op);
        if (ni >= 1) in.a = live[size_t(in.a)] - 1;  // live[] now holds new index + 1
        if (ni == 2) in.b = live[size_t(in.b)] - 1;
        live[k] = int(out.code.size()) + 1;
        out.code.push_back(in);
    }
}

}  // namespace render2d_detail

using namespace render2d_detail;

ExprTape prune_expr(const ExprTape& tape, Interval x, Interval y, Interval z,
                    const PruneRules* rules, Interval* range) {
    Workspace w;
    const Interval r = interval_pass(tape, x, y, z, rules, w);
    if (range) *range = r;
    ExprTape out;
    compact(w, tape.code.size(), out, w.index);
    return out;
}

}  // namespace kit
