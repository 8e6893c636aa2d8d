// The 2D renderer's tapes (kit/render2d.hpp): an expression program in SSA form, evaluated
// one point at a time, reordered into runs of one operation, and the pixels' axis.
#include "kit/render2d.hpp"

#include "kit/render2d/shorten.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

// Each instruction is one IEEE operation stored on its own, as in Program::run: never fused
// (the kit's floating-point contract, labkit::float_contract in CMakeLists.txt).

namespace kit {

using namespace render2d_detail;

namespace {
bool is_expr_op(Op op) {
    switch (op) {
    case Op::var_x:
    case Op::var_y:
    case Op::var_z:
    case Op::constant:
    case Op::add:
    case Op::sub:
    case Op::mul:
    case Op::neg:
    case Op::square:
    case Op::sqrt:
    case Op::min:
    case Op::max: return true;
    default: return false;
    }
}
}  // namespace

float ExprTape::eval(float x, float y, float z) const {
    if (code.empty()) return std::numeric_limits<float>::infinity();
    thread_local std::vector<float> v;
    v.resize(code.size());
    for (size_t k = 0; k < code.size(); ++k) {
        const Instr& in = code[k];
        switch (in.op) {  // Program::run's operations (glm's min and max)
        case Op::var_x: v[k] = x; break;
        case Op::var_y: v[k] = y; break;
        case Op::var_z: v[k] = z; break;
        case Op::constant: v[k] = in.c; break;
        case Op::add: v[k] = v[in.a] + v[in.b]; break;
        case Op::sub: v[k] = v[in.a] - v[in.b]; break;
        case Op::mul: v[k] = v[in.a] * v[in.b]; break;
        case Op::neg: v[k] = -v[in.a]; break;
        case Op::square: v[k] = v[in.a] * v[in.a]; break;
        case Op::sqrt: v[k] = std::sqrt(v[in.a]); break;
        case Op::min: v[k] = v[in.b] < v[in.a] ? v[in.b] : v[in.a]; break;
        case Op::max: v[k] = v[in.a] < v[in.b] ? v[in.b] : v[in.a]; break;
        default: v[k] = std::numeric_limits<float>::quiet_NaN(); break;
        }
    }
    return v.back();
}

ExprTape ExprTape::of(const Program& program) {
    ExprTape t;
    std::vector<int> index(size_t(std::max(program.values(), 1)), -1);  // value register -> k
    for (const Program::Instr& in : program.code()) {
        if (!is_expr_op(in.op) ||
            ((in.op == Op::var_x || in.op == Op::var_y || in.op == Op::var_z) && in.point != 0))
            throw std::invalid_argument(
                "the 2D renderer draws expressions of x and y (a .vm file, an expression node, "
                "and their unions and intersections); this scene has a primitive or a transform");
        Instr e{in.op, 0, 0, in.s};
        const int n = inputs(in.op);
        if (n >= 1) e.a = index[size_t(in.a)];
        if (n >= 2) e.b = index[size_t(in.b)];
        index[size_t(in.dst)] = int(t.code.size());
        t.code.push_back(e);
    }
    // The program's value last (the compiler emits it last; kept explicit).
    const int r = index[size_t(program.result())];
    if (r != int(t.code.size()) - 1) {
        Instr keep{Op::min, r, r, 0.0f};  // min(v, v) is v, bit for bit
        t.code.push_back(keep);
    }
    return t;
}

ExprTape grouped_by_operation(const ExprTape& t) {
    const size_t n = t.code.size();
    if (n < 2) return t;
    // Who reads each value (compressed rows), and how many of its inputs each still waits for.
    std::vector<int> first(n + 1, 0), readers, waiting(n, 0);
    for (const ExprTape::Instr& in : t.code) {
        const int ni = inputs(in.op);
        if (ni >= 1) ++first[size_t(in.a) + 1];
        if (ni == 2) ++first[size_t(in.b) + 1];
    }
    for (size_t k = 0; k < n; ++k) first[k + 1] += first[k];
    readers.resize(size_t(first[n]));
    std::vector<int> fill(first.begin(), first.end() - 1);
    for (size_t k = 0; k < n; ++k) {
        const ExprTape::Instr& in = t.code[k];
        const int ni = inputs(in.op);
        if (ni >= 1) readers[size_t(fill[size_t(in.a)]++)] = int(k), ++waiting[k];
        if (ni == 2) readers[size_t(fill[size_t(in.b)]++)] = int(k), ++waiting[k];
    }
    // Kahn's order, taking the same operation as the last one while one is ready, else the
    // operation with the most ready (the result, which nothing reads, is held back to stay
    // last).
    std::vector<std::vector<int>> ready(256);
    std::vector<int> ops;  // the operations the tape has
    bool seen[256] = {};
    for (const ExprTape::Instr& in : t.code) {
        const int o = static_cast<unsigned char>(in.op);
        if (!seen[o]) seen[o] = true, ops.push_back(o), ready[size_t(o)].reserve(n);
    }
    auto make_ready = [&](int k) {
        if (k != int(n) - 1) ready[static_cast<unsigned char>(t.code[size_t(k)].op)].push_back(k);
    };
    for (size_t k = 0; k < n; ++k)
        if (!waiting[k]) make_ready(int(k));
    std::vector<int> order, at(n);
    order.reserve(n);
    int op = -1;
    while (order.size() + 1 < n) {
        if (op < 0 || ready[size_t(op)].empty()) {
            op = -1;
            for (int o : ops)
                if (!ready[size_t(o)].empty() &&
                    (op < 0 || ready[size_t(o)].size() > ready[size_t(op)].size()))
                    op = o;
        }
        const int k = ready[size_t(op)].back();
        ready[size_t(op)].pop_back();
        order.push_back(k);
        for (int r = first[size_t(k)]; r < first[size_t(k) + 1]; ++r)
            if (--waiting[size_t(readers[size_t(r)])] == 0) make_ready(readers[size_t(r)]);
    }
    order.push_back(int(n) - 1);
    ExprTape g;
    g.code.resize(n);
    for (size_t j = 0; j < n; ++j) at[size_t(order[j])] = int(j);
    for (size_t j = 0; j < n; ++j) {
        ExprTape::Instr in = t.code[size_t(order[j])];
        const int ni = inputs(in.op);
        if (ni >= 1) in.a = at[size_t(in.a)];
        if (ni == 2) in.b = at[size_t(in.b)];
        g.code[j] = in;
    }
    return g;
}

std::vector<float> pixel_axis(int n) {
    std::vector<float> axis(size_t(std::max(n, 0)));
    // numpy.linspace(-1, 1, n): arange(n) * step + start in double, the last set to stop.
    const double step = n > 1 ? 2.0 / double(n - 1) : 0.0;
    for (int i = 0; i < n; ++i) axis[size_t(i)] = float(double(i) * step + -1.0);
    if (n > 1) axis.back() = 1.0f;
    return axis;
}

}  // namespace kit
