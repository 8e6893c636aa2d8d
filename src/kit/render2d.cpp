// The 2D renderer: tapes, the interval pass that decides min/max per tile, the compaction into
// a shortened tape, register allocation for the leaves, the SIMD leaf kernel, the quadtree.
// Sections: tapes | pruning | leaves | the quadtree on all threads | figures.
#include "kit/render2d.hpp"

#include "kit/slice.hpp"
#include "kit/trace.hpp"  // parallel_tiles

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

// Each instruction is one IEEE operation stored on its own, as in Program::run: never fused.
#pragma GCC optimize("fp-contract=off")

namespace kit {

namespace {
using Op = Program::Op;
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
int inputs(Op op) { return Program::value_inputs(op); }
}  // namespace

// --- tapes -------------------------------------------------------------------------------------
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

std::vector<float> pixel_axis(int n) {
    std::vector<float> axis(size_t(std::max(n, 0)));
    // numpy.linspace(-1, 1, n): arange(n) * step + start in double, the last set to stop.
    const double step = n > 1 ? 2.0 / double(n - 1) : 0.0;
    for (int i = 0; i < n; ++i) axis[size_t(i)] = float(double(i) * step + -1.0);
    if (n > 1) axis.back() = 1.0f;
    return axis;
}

// --- pruning -----------------------------------------------------------------------------------
namespace {

/// One thread's buffers, kept between tiles (allocating them per tile would cost more than the
/// interval pass of a short tape).
struct Workspace {
    std::vector<Interval> range;
    std::vector<int> alias;
    std::vector<ExprTape::Instr> code;
    std::vector<int> index;
    // the leaves
    struct RegInstr {
        Op op;
        int d, a, b;
        float c;
    };
    std::vector<RegInstr> reg_code;
    std::vector<int> last_use, reg_of, free_regs;
    std::vector<float, std::allocator<float>> regs;
    int registers = 0, result_reg = 0;
};

/// The interval pass over a tile: the range of every value, min and max decided by the rule
/// (a decided one aliases the operand it returns), arguments rewritten through the aliases.
/// Returns the range of f over the tile.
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

/// After interval_pass: the instructions f still reads, renumbered, into `out`.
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

}  // namespace

ExprTape prune_expr(const ExprTape& tape, Interval x, Interval y, Interval z,
                    const PruneRules* rules, Interval* range) {
    Workspace w;
    const Interval r = interval_pass(tape, x, y, z, rules, w);
    if (range) *range = r;
    ExprTape out;
    compact(w, tape.code.size(), out, w.index);
    return out;
}

// --- leaves ------------------------------------------------------------------------------------
namespace {
constexpr int kLeaf = 16;              ///< a batch is kLeaf x kLeaf pixels
constexpr int kBatch = kLeaf * kLeaf;  ///< one leaf is one batch of lanes
typedef float Vec __attribute__((vector_size(64), aligned(4), may_alias));  // 16 lanes
constexpr int kVec = 16;
constexpr int kMaxDepth = 16;  ///< levels below a task's tile: 8 << 16 pixels, more than any image

/// Registers for the tape: a value lives in a register from its instruction to its last reader,
/// then the register is reused (Prospero needs a few dozen instead of thousands).
void allocate(const ExprTape& t, Workspace& w) {
    const size_t n = t.code.size();
    w.last_use.assign(n, -1);
    for (size_t k = 0; k < n; ++k) {
        const int ni = inputs(t.code[k].op);
        if (ni >= 1) w.last_use[size_t(t.code[k].a)] = int(k);
        if (ni == 2) w.last_use[size_t(t.code[k].b)] = int(k);
    }
    w.reg_of.resize(n);
    w.free_regs.clear();
    w.reg_code.resize(n);
    int regs = 0;
    for (size_t k = 0; k < n; ++k) {
        const ExprTape::Instr& in = t.code[k];
        Workspace::RegInstr r{in.op, 0, 0, 0, in.c};
        const int ni = inputs(in.op);
        if (ni >= 1) r.a = w.reg_of[size_t(in.a)];
        if (ni == 2) r.b = w.reg_of[size_t(in.b)];
        if (ni >= 1 && w.last_use[size_t(in.a)] == int(k)) w.free_regs.push_back(r.a);
        if (ni == 2 && in.b != in.a && w.last_use[size_t(in.b)] == int(k))
            w.free_regs.push_back(r.b);
        if (w.free_regs.empty()) r.d = regs++;
        else r.d = w.free_regs.back(), w.free_regs.pop_back();
        w.reg_of[k] = r.d;
        w.reg_code[k] = r;
    }
    w.registers = std::max(regs, 1);
    w.result_reg = n ? w.reg_of[n - 1] : 0;
    w.regs.resize(size_t(w.registers) * kBatch);
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define KIT_RENDER2D_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define KIT_RENDER2D_CLONES
#endif

/// The tape at kBatch points (xs, ys per lane): every instruction over all lanes, in registers
/// of kBatch floats. Returns the result register.
KIT_RENDER2D_CLONES
void run_batch(const Workspace::RegInstr* code, size_t n, float* regs, const float* xs,
               const float* ys, float z) {
#define KIT_LANES(expr)                                                                            \
    for (int o = 0; o < kBatch; o += kVec) {                                                       \
        const Vec A = *reinterpret_cast<const Vec*>(a + o);                                        \
        const Vec B = *reinterpret_cast<const Vec*>(b + o);                                        \
        (void)A, (void)B;                                                                          \
        *reinterpret_cast<Vec*>(d + o) = (expr);                                                   \
    }
    for (size_t k = 0; k < n; ++k) {
        const Workspace::RegInstr& in = code[k];
        float* d = regs + in.d * kBatch;
        const float* a = regs + in.a * kBatch;
        const float* b = regs + in.b * kBatch;
        switch (in.op) {
        case Op::var_x: std::memcpy(d, xs, sizeof(float) * kBatch); break;
        case Op::var_y: std::memcpy(d, ys, sizeof(float) * kBatch); break;
        case Op::var_z:
            for (int i = 0; i < kBatch; ++i) d[i] = z;
            break;
        case Op::constant:
            for (int i = 0; i < kBatch; ++i) d[i] = in.c;
            break;
        case Op::add: KIT_LANES(A + B); break;
        case Op::sub: KIT_LANES(A - B); break;
        case Op::mul: KIT_LANES(A * B); break;
        case Op::neg: KIT_LANES(-A); break;
        case Op::square: KIT_LANES(A * A); break;
        case Op::min: KIT_LANES(B < A ? B : A); break;  // glm's min
        case Op::max: KIT_LANES(A < B ? B : A); break;  // glm's max
        case Op::sqrt: {
            alignas(64) float t[kBatch];
            for (int i = 0; i < kBatch; ++i) t[i] = __builtin_sqrtf(a[i]);
            std::memcpy(d, t, sizeof t);
            break;
        }
        default:
            for (int i = 0; i < kBatch; ++i) d[i] = std::numeric_limits<float>::quiet_NaN();
            break;
        }
    }
#undef KIT_LANES
}

}  // namespace

// --- the quadtree on all threads ---------------------------------------------------------------
namespace {

struct Stats {
    long pixel_instructions = 0, interval_instructions = 0, tiles = 0, leaves = 0, filled = 0;
    long stack_peak = 0;
    void add(const Stats& s) {
        pixel_instructions += s.pixel_instructions,
            interval_instructions += s.interval_instructions;
        tiles += s.tiles, leaves += s.leaves, filled += s.filled;
        stack_peak = std::max(stack_peak, s.stack_peak);
    }
};

/// One depth's buffers of the quadtree walk: the choices of a split and the quarters' tapes.
struct Split {
    std::vector<unsigned char> choice, live;
    std::vector<int> index;
    ExprTape child[4];
};

class Renderer {
public:
    Renderer(const Render2DSettings& s, Render2D& out)
        : s_(s), out_(out), n_(s.size), leaf_(s.leaf), axis_(pixel_axis(s.size)) {}

    Interval xs(int x0, int x1) const { return {axis_[size_t(x0)], axis_[size_t(x1 - 1)], false}; }
    Interval ys(int y0, int y1) const {
        return {-axis_[size_t(y1 - 1)], -axis_[size_t(y0)], false};
    }

    void fill(int x0, int y0, int x1, int y1, bool inside, Stats& st) const {
        x1 = std::min(x1, n_), y1 = std::min(y1, n_);
        for (int y = y0; y < y1; ++y)
            std::memset(out_.inside.data() + size_t(y) * size_t(n_) + size_t(x0), inside ? 1 : 0,
                        size_t(x1 - x0));
        st.filled += long(x1 - x0) * long(y1 - y0);
    }

    /// One batch of kLeaf x kLeaf pixels at (x0, y0) with the tape allocated in `a` (its
    /// registers in `regs`).
    void leaf(int x0, int y0, const Workspace& a, float* regs, Stats& st) const {
        const size_t length = a.reg_code.size();
        alignas(64) float lx[kBatch], ly[kBatch];
        const int x1 = std::min(x0 + kLeaf, n_), y1 = std::min(y0 + kLeaf, n_);
        for (int r = 0; r < kLeaf; ++r)
            for (int c = 0; c < kLeaf; ++c) {
                lx[r * kLeaf + c] = axis_[size_t(std::min(x0 + c, x1 - 1))];
                ly[r * kLeaf + c] = -axis_[size_t(std::min(y0 + r, y1 - 1))];
            }
        run_batch(a.reg_code.data(), length, regs, lx, ly, s_.z);
        const float* f = regs + a.result_reg * kBatch;
        for (int y = y0; y < y1; ++y) {
            std::uint8_t* row = out_.inside.data() + size_t(y) * size_t(n_);
            float* frow = s_.field ? out_.field.data() + size_t(y) * size_t(n_) : nullptr;
            for (int x = x0; x < x1; ++x) {
                const float v = f[(y - y0) * kLeaf + (x - x0)];
                row[x] = v < 0.0f;
                if (frow) frow[x] = v;
            }
        }
        st.pixel_instructions += long(length) * long(x1 - x0) * long(y1 - y0);
    }

    /// The pixels of a leaf tile with its tape: registers allocated once, batches of 8 x 8.
    void evaluate(const ExprTape& tape, int x0, int y0, int size, Workspace& w, Stats& st) const {
        allocate(tape, w);
        const int x1 = std::min(x0 + size, n_), y1 = std::min(y0 + size, n_);
        for (int y = y0; y < y1; y += kLeaf)
            for (int x = x0; x < x1; x += kLeaf) leaf(x, y, w, w.regs.data(), st);
        st.leaves += 1;
    }

    /// The four quarters of tile (x0, y0, size) over its tape in one interval pass: each is
    /// decided (and filled) or gets its shortened tape in sp.child[q]; returns the open ones'
    /// bits (1 << q).
    unsigned split(const ExprTape& tape, int x0, int y0, int size, Split& sp, Stats& st) const {
        const int h = size / 2;
        Interval qx[4], qy[4], range[4];
        unsigned exists = 0;
        for (int q = 0; q < 4; ++q) {
            const int cx = x0 + (q & 1) * h, cy = y0 + (q >> 1) * h;
            if (cx >= n_ || cy >= n_) {
                qx[q] = qx[0], qy[q] = qy[0];  // outside the image: a copy, ignored
                continue;
            }
            exists |= 1u << q;
            qx[q] = xs(cx, std::min(cx + h, n_)), qy[q] = ys(cy, std::min(cy + h, n_));
        }
        const size_t n = tape.code.size();
        sp.choice.resize(n);
        prune_expr4(tape.code.data(), n, qx, qy, Interval::point(s_.z), s_.rules, sp.choice.data(),
                    range);
        unsigned open = 0;
        for (int q = 0; q < 4; ++q) {
            if (!(exists >> q & 1)) continue;
            st.tiles += 1;
            st.interval_instructions += long(n);
            const Interval r = range[q];
            if (!s_.field && !r.maybe_nan && r.lo <= r.hi && (r.hi < 0.0f || r.lo >= 0.0f)) {
                const int cx = x0 + (q & 1) * h, cy = y0 + (q >> 1) * h;
                fill(cx, cy, cx + h, cy + h, r.hi < 0.0f, st);
                continue;
            }
            open |= 1u << q;
        }
        if (open) shorten(tape, sp, open);
        return open;
    }

    /// The quarters' tapes from a split's choices: what f still reads in each (a backward pass
    /// for all four at once, a bit per quarter), renumbered; a decided min or max reads as the
    /// operand it returns.
    static void shorten(const ExprTape& tape, Split& sp, unsigned open) {
        // Per choice byte (2 bits per quarter): the quarters that read a, and those that read b.
        struct Masks {
            unsigned char a[256], b[256];
            Masks() {
                for (int c = 0; c < 256; ++c) {
                    a[c] = b[c] = 0;
                    for (int q = 0; q < 4; ++q) {
                        const int ch = c >> (2 * q) & 3;
                        if (ch != 2) a[c] |= (unsigned char)(1u << q);
                        if (ch != 1) b[c] |= (unsigned char)(1u << q);
                    }
                }
            }
        };
        static const Masks masks;
        const size_t n = tape.code.size();
        const ExprInstr* code = tape.code.data();
        const unsigned char* choice = sp.choice.data();
        sp.live.assign(n, 0);
        unsigned char* live = sp.live.data();
        live[n - 1] = (unsigned char)open;
        for (size_t k = n; k-- > 0;) {
            const unsigned m = live[k];
            if (!m) continue;
            const ExprInstr& in = code[k];
            if (in.op == Op::min || in.op == Op::max) {
                live[in.a] |= (unsigned char)(m & masks.a[choice[k]]);
                live[in.b] |= (unsigned char)(m & masks.b[choice[k]]);
            } else {
                const int ni = inputs(in.op);
                if (ni >= 1) live[in.a] |= (unsigned char)m;
                if (ni == 2) live[in.b] |= (unsigned char)m;
            }
        }
        // One forward pass writes the four tapes; index[4 k + q]: value k's number in tape q.
        sp.index.resize(4 * n);
        int* index = sp.index.data();
        std::vector<ExprInstr>* out[4];
        for (int q = 0; q < 4; ++q) out[q] = &sp.child[q].code, out[q]->clear();
        for (size_t k = 0; k < n; ++k) {
            unsigned m = live[k];
            if (!m) continue;
            const ExprInstr& in = code[k];
            const bool minmax = in.op == Op::min || in.op == Op::max;
            const int ni = inputs(in.op);
            for (; m; m &= m - 1) {
                const int q = __builtin_ctz(m);
                if (minmax) {
                    const unsigned c = choice[k] >> (2 * q) & 3u;
                    if (c == 1) {
                        index[4 * k + q] = index[4 * size_t(in.a) + q];
                        continue;
                    }
                    if (c == 2) {
                        index[4 * k + q] = index[4 * size_t(in.b) + q];
                        continue;
                    }
                }
                ExprInstr e = in;
                if (ni >= 1) e.a = index[4 * size_t(in.a) + q];
                if (ni == 2) e.b = index[4 * size_t(in.b) + q];
                index[4 * k + q] = int(out[q]->size());
                out[q]->push_back(e);
            }
        }
        for (int q = 0; q < 4; ++q) {
            if (!(open >> q & 1)) continue;
            const int r = index[4 * (n - 1) + q];
            if (r != int(out[q]->size()) - 1)
                out[q]->push_back({Op::min, r, r, 0.0f});  // min(v, v) is v
        }
    }

    /// A tile still undecided, with its tape shortened over it: split (depth-first), or its
    /// pixels evaluated once it is a leaf.
    void tile(const ExprTape& tape, int x0, int y0, int size, int depth, Workspace& w,
              std::vector<Split>& splits, Stats& st) const {
        if (size <= leaf_) return evaluate(tape, x0, y0, size, w, st);
        Split& sp = splits[size_t(depth)];
        const unsigned open = split(tape, x0, y0, size, sp, st);
        long held = 0;
        for (int d = 0; d <= depth; ++d)
            for (const ExprTape& c : splits[size_t(d)].child) held += long(c.code.size());
        st.stack_peak = std::max(st.stack_peak, held);
        const int h = size / 2;
        for (int q = 0; q < 4; ++q)
            if (open >> q & 1)
                tile(sp.child[q], x0 + (q & 1) * h, y0 + (q >> 1) * h, h, depth + 1, w, splits, st);
    }

    void run(const ExprTape& tape) {
        Stats total;
        std::mutex m;
        const int threads = s_.threads;
        if (!s_.prune) {
            // The whole tape at every pixel: registers allocated once, leaves on all threads.
            Workspace shared;
            allocate(tape, shared);
            parallel_tiles(n_, n_, 64, threads, [&](int x0, int y0, int x1, int y1) {
                thread_local std::vector<float> regs;
                regs.resize(shared.regs.size());
                Stats st;
                for (int y = y0; y < y1; y += kLeaf)
                    for (int x = x0; x < x1; x += kLeaf) leaf(x, y, shared, regs.data(), st);
                std::lock_guard<std::mutex> lock(m);
                total.add(st);
            });
            finish(total, 0);
            return;
        }
        int top = kLeaf;
        while (top < n_) top *= 2;
        // Breadth-first from the whole image until a level holds enough undecided tiles for
        // every thread (16 each): their tapes are kept; then depth-first per tile on all threads.
        const int hw =
            threads > 0 ? threads : std::max(1, int(std::thread::hardware_concurrency()));
        struct Item {
            int x0, y0, tape;
        };
        std::vector<ExprTape> tapes(1);
        tapes[0] = tape;
        std::vector<Item> items{{0, 0, 0}};
        int size = top;
        long stored_peak = long(tape.code.size());
        while (size > leaf_ && int(items.size()) < 16 * hw) {
            std::vector<ExprTape> next_tapes(4 * items.size());
            std::vector<unsigned char> open(items.size(), 0);
            parallel_tiles(int(items.size()), 1, 1, threads, [&](int i0, int, int i1, int) {
                thread_local Split sp;
                Stats st;
                for (int i = i0; i < i1; ++i) {
                    const Item& it = items[size_t(i)];
                    open[size_t(i)] =
                        (unsigned char)split(tapes[size_t(it.tape)], it.x0, it.y0, size, sp, st);
                    for (int q = 0; q < 4; ++q)
                        if (open[size_t(i)] >> q & 1) next_tapes[4 * size_t(i) + q] = sp.child[q];
                }
                std::lock_guard<std::mutex> lock(m);
                total.add(st);
            });
            std::vector<Item> next;
            const int h = size / 2;
            long stored = 0;
            for (size_t i = 0; i < items.size(); ++i)
                for (int q = 0; q < 4; ++q)
                    if (open[i] >> q & 1) {
                        next.push_back({items[i].x0 + (q & 1) * h, items[i].y0 + (q >> 1) * h,
                                        int(4 * i) + q});
                        stored += long(next_tapes[4 * i + q].code.size());
                    }
            stored_peak = std::max(stored_peak, stored);
            tapes = std::move(next_tapes);
            items = std::move(next);
            size = h;
        }
        parallel_tiles(int(items.size()), 1, 1, threads, [&](int i0, int, int i1, int) {
            thread_local Workspace w;
            thread_local std::vector<Split> splits(kMaxDepth);
            Stats st;
            for (int i = i0; i < i1; ++i) {
                const Item& it = items[size_t(i)];
                tile(tapes[size_t(it.tape)], it.x0, it.y0, size, 0, w, splits, st);
            }
            std::lock_guard<std::mutex> lock(m);
            total.add(st);
        });
        finish(total, stored_peak);
    }

    void finish(const Stats& st, long stored_peak) {
        out_.pixel_instructions = st.pixel_instructions;
        out_.interval_instructions = st.interval_instructions;
        out_.tiles = st.tiles, out_.leaves = st.leaves, out_.filled_pixels = st.filled;
        out_.peak_tape_instructions = stored_peak + st.stack_peak;
        long count = 0;
        for (std::uint8_t v : out_.inside) count += v;
        out_.inside_count = count;
    }

private:
    const Render2DSettings& s_;
    Render2D& out_;
    int n_, leaf_;
    std::vector<float> axis_;
};

}  // namespace

Render2D render2d(const ExprTape& tape, const Render2DSettings& s) {
    if (!(s.size >= 1 && s.size <= 16384))
        throw std::invalid_argument("render2d: the image size must be 1 to 16384 pixels, got " +
                                    std::to_string(s.size));
    if (tape.code.empty())
        throw std::invalid_argument("render2d: the expression has no instructions");
    if (s.threads < 0)
        throw std::invalid_argument("render2d: the thread count must be >= 0 (0: all cores)");
    if (s.leaf < kLeaf || s.leaf > 4096 || (s.leaf & (s.leaf - 1)))
        throw std::invalid_argument(
            "render2d: the leaf size must be a power of 2 from 16 to 4096, got " +
            std::to_string(s.leaf));
    Render2D out;
    out.size = s.size;
    out.inside.assign(size_t(s.size) * size_t(s.size), 0);
    if (s.field) out.field.assign(out.inside.size(), 0.0f);
    Renderer(s, out).run(tape);
    return out;
}

std::vector<Tile2D> quadtree2d(const ExprTape& tape, int n, int levels, const PruneRules* rules,
                               float z) {
    if (!(n >= 1 && n <= 16384))
        throw std::invalid_argument("quadtree2d: the image size must be 1 to 16384 pixels");
    const std::vector<float> axis = pixel_axis(n);
    int top = 1;
    while (top < n) top *= 2;
    struct Open {
        int x0, y0;
        ExprTape tape;
    };
    std::vector<Tile2D> tiles;
    std::vector<Open> level{{0, 0, tape}};
    Workspace w;
    for (int l = 0, size = top; l <= levels && !level.empty() && size >= 1; ++l, size /= 2) {
        std::vector<Open> next;
        for (Open& o : level) {
            const int x1 = std::min(o.x0 + size, n), y1 = std::min(o.y0 + size, n);
            const Interval x{axis[size_t(o.x0)], axis[size_t(x1 - 1)], false};
            const Interval y{-axis[size_t(y1 - 1)], -axis[size_t(o.y0)], false};
            const Interval r = interval_pass(o.tape, x, y, Interval::point(z), rules, w);
            ExprTape shorter;
            compact(w, o.tape.code.size(), shorter, w.index);
            Tile2D t{o.x0, o.y0, x1, y1, l, shorter.size(), Tile2D::ambiguous};
            if (!r.maybe_nan && r.hi < 0.0f) t.state = Tile2D::inside;
            else if (!r.maybe_nan && r.lo >= 0.0f) t.state = Tile2D::outside;
            tiles.push_back(t);
            if (t.state != Tile2D::ambiguous || size == 1) continue;
            const int h = size / 2;
            for (int q = 0; q < 4; ++q) {
                const int cx = o.x0 + (q & 1) * h, cy = o.y0 + (q >> 1) * h;
                if (cx < n && cy < n) next.push_back({cx, cy, shorter});
            }
        }
        level = std::move(next);
    }
    return tiles;
}

// --- figures -----------------------------------------------------------------------------------
Image Render2D::inside_image() const {
    Image img(size, size, 1);
    for (size_t i = 0; i < inside.size(); ++i) img.pixels[i] = inside[i] ? 0.0f : 1.0f;
    return img;
}

Image Render2D::field_image() const {
    if (field.empty()) throw std::logic_error("Render2D::field_image: rendered without the field");
    Image values(size, size, 1);
    values.pixels = field;
    const float pixel = size > 1 ? 2.0f / float(size - 1) : 1.0f;
    return colour_slice(values, 0.5f, pixel);
}

}  // namespace kit
