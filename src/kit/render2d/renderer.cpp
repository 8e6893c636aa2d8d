// The 2D renderer itself: register allocation for the leaves, the SIMD leaf kernel, the quadtree
// on all threads, and the figures. Its tapes are kit/render2d/tape.cpp, their shortening over a
// tile kit/render2d/shorten.cpp.
// Sections: leaves | the quadtree on all threads | figures.
#include "kit/render2d.hpp"

#include "kit/parallel.hpp"
#include "kit/render2d/shorten.hpp"
#include "kit/slice.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

// Each instruction is one IEEE operation stored on its own, as in Program::run: never fused
// (the kit's floating-point contract, labkit::float_contract in CMakeLists.txt).

namespace kit {

using namespace render2d_detail;

// --- leaves ------------------------------------------------------------------------------------
namespace {
constexpr int kLeaf = 16;              ///< a batch is kLeaf x kLeaf pixels
constexpr int kBatch = kLeaf * kLeaf;  ///< one leaf is one batch of lanes
typedef float Vec __attribute__((vector_size(64), aligned(4), may_alias));  // 16 lanes
constexpr int kVec = 16;
constexpr int kMaxDepth = 16;  ///< levels below a task's tile: 8 << 16 pixels, more than any image

/// Registers for the tape: a value lives in a register from its instruction to its last reader,
/// then the register is reused (Prospero needs a few dozen instead of thousands).
/// `known_last_use`, when given, holds each value's last reader (-1: none), as shortening
/// recorded it.
void allocate(const ExprInstr* code, size_t n, const int* known_last_use, Workspace& w) {
    w.reg_of.resize(n);
    w.reg_code.resize(n);
    w.free_regs.resize(n + 1);
    int* reg_of = w.reg_of.data();
    int* free_regs = w.free_regs.data();
    const int* last_use = known_last_use;
    if (!last_use) {
        w.last_use.resize(n);
        int* lu = w.last_use.data();
        std::fill(lu, lu + n, -1);
        for (size_t k = 0; k < n; ++k) {
            const int ni = inputs(code[k].op);
            if (ni >= 1) lu[code[k].a] = int(k);
            if (ni == 2) lu[code[k].b] = int(k);
        }
        last_use = lu;
    }
    int regs = 0, free = 0;
    for (size_t k = 0; k < n; ++k) {
        const ExprInstr& in = code[k];
        // Fields written one by one: a whole instruction built and copied stalls on the store.
        Workspace::RegInstr& r = w.reg_code[k];
        r.op = in.op, r.c = in.c, r.a = r.b = 0;
        const int ni = inputs(in.op);
        if (ni >= 1) {
            r.a = reg_of[in.a];
            if (last_use[in.a] == int(k)) free_regs[free++] = r.a;
        }
        if (ni == 2) {
            r.b = reg_of[in.b];
            if (in.b != in.a && last_use[in.b] == int(k)) free_regs[free++] = r.b;
        }
        r.d = free ? free_regs[--free] : regs++;
        reg_of[k] = r.d;
    }
    w.registers = std::max(regs, 1);
    w.result_reg = n ? reg_of[n - 1] : 0;
    w.regs.reserve(size_t(w.registers) * kBatch);
}

// (Not under ThreadSanitizer: the ifunc resolvers of target_clones run before its runtime is
// up and crash in its instrumentation; the default path is used there.)
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_THREAD__)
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
    long inside = 0;  ///< pixels found inside, counted where they are written
    long stack_peak = 0;
    void add(const Stats& s) {
        pixel_instructions += s.pixel_instructions,
            interval_instructions += s.interval_instructions;
        tiles += s.tiles, leaves += s.leaves, filled += s.filled, inside += s.inside;
        stack_peak = std::max(stack_peak, s.stack_peak);
    }
};

/// An expression tape's instructions, where they are stored (a tape, or a split's buffer).
struct Code {
    const ExprInstr* at;
    size_t n;
    const int* last_use = nullptr;  ///< each value's last reader (-1: none), when known
};

/// One depth's buffers of the tile walk: the choices of a split and the children's tapes.
struct Split {
    std::vector<BoxChoice> choice;
    std::vector<std::uint8_t> sign;  ///< per instruction: 1 where only its sign is read
    std::vector<std::uint16_t> live;
    std::vector<int> index;
    ExprTape child[kPruneBoxes];
    std::vector<int> last_use[kPruneBoxes];  ///< per child, when the children are leaves
    unsigned open = 0;  ///< the children still undecided (their tapes are held)
    Code tape(int q, bool leaves) const {
        return {child[q].code.data(), child[q].code.size(), leaves ? last_use[q].data() : nullptr};
    }
};

class Renderer {
public:
    Renderer(const Render2DSettings& s, Render2D& out)
        : s_(s), out_(out), n_(s.size), leaf_(s.leaf), axis_(pixel_axis(s.size)) {}

    Interval xs(int x0, int x1) const { return {axis_[size_t(x0)], axis_[size_t(x1 - 1)], false}; }
    Interval ys(int y0, int y1) const {
        return {-axis_[size_t(y1 - 1)], -axis_[size_t(y0)], false};
    }

    /// How a tile of `size` pixels splits: 4 x 4 children, or 2 x 2 when size / leaf is an odd
    /// power of 2 (then the rest of the way is 4 x 4 down to the leaves).
    int ways(int size) const {
        int k = 0;
        while ((leaf_ << k) < size) ++k;
        return k % 2 ? 2 : 4;
    }

    void fill(int x0, int y0, int x1, int y1, bool inside, Stats& st) const {
        x1 = std::min(x1, n_), y1 = std::min(y1, n_);
        for (int y = y0; y < y1; ++y)
            std::memset(out_.inside.data() + size_t(y) * size_t(n_) + size_t(x0), inside ? 1 : 0,
                        size_t(x1 - x0));
        st.filled += long(x1 - x0) * long(y1 - y0);
        if (inside) st.inside += long(x1 - x0) * long(y1 - y0);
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
            long in = 0;
            for (int x = x0; x < x1; ++x) {
                const float v = f[(y - y0) * kLeaf + (x - x0)];
                row[x] = v < 0.0f;
                in += v < 0.0f;
                if (frow) frow[x] = v;
            }
            st.inside += in;
        }
        st.pixel_instructions += long(length) * long(x1 - x0) * long(y1 - y0);
    }

    /// The pixels of a leaf tile with its tape: registers allocated once, batches of 16 x 16.
    void evaluate(Code tape, int x0, int y0, int size, Workspace& w, Stats& st) const {
        allocate(tape.at, tape.n, tape.last_use, w);
        const int x1 = std::min(x0 + size, n_), y1 = std::min(y0 + size, n_);
        for (int y = y0; y < y1; y += kLeaf)
            for (int x = x0; x < x1; x += kLeaf) leaf(x, y, w, w.regs.at, st);
        st.leaves += 1;
    }

    /// The children of tile (x0, y0, size), `ways` x `ways` of them, over its tape in one
    /// interval pass: each is decided (and filled) or gets its shortened tape in sp.child[q]
    /// (q = row * ways + column); returns the open ones' bits (1 << q).
    unsigned split(Code tape, int x0, int y0, int size, int ways, Split& sp, Stats& st) const {
        const int h = size / ways, children = ways * ways;
        Interval qx[kPruneBoxes], qy[kPruneBoxes], range[kPruneBoxes];
        unsigned exists = 0;
        for (int q = 0; q < kPruneBoxes; ++q) {
            const int cx = x0 + (q % ways) * h, cy = y0 + (q / ways) * h;
            if (q >= children || cx >= n_ || cy >= n_) {
                qx[q] = qx[0], qy[q] = qy[0];  // no such child: a copy of the first, ignored
                continue;
            }
            exists |= 1u << q;
            qx[q] = xs(cx, std::min(cx + h, n_)), qy[q] = ys(cy, std::min(cy + h, n_));
        }
        const size_t n = tape.n;
        sp.choice.resize(n);
        const bool signs = s_.signs && !s_.field && !s_.rules;
        if (signs) sign_demand(tape, sp.sign);
        prune_boxes(tape.at, n, qx, qy, Interval::point(s_.z), s_.rules, sp.choice.data(), range,
                    signs ? sp.sign.data() : nullptr);
        unsigned open = 0;
        for (int q = 0; q < children; ++q) {
            if (!(exists >> q & 1)) continue;
            st.tiles += 1;
            st.interval_instructions += long(n);
            const Interval r = range[q];
            if (!s_.field && !r.maybe_nan && r.lo <= r.hi && (r.hi < 0.0f || r.lo >= 0.0f)) {
                const int cx = x0 + (q % ways) * h, cy = y0 + (q / ways) * h;
                fill(cx, cy, cx + h, cy + h, r.hi < 0.0f, st);
                continue;
            }
            open |= 1u << q;
        }
        sp.open = open;
        if (open && h <= leaf_) shorten<true>(tape, sp, open);
        else if (open) shorten<false>(tape, sp, open);
        return open;
    }

    /// Which values of a tape only their sign is read of: f's (a pixel is inside where f < 0),
    /// and the operands of such a min or max that nothing else reads (kit/prune.hpp's sign
    /// rules). A backward pass: every reader of a value comes after it.
    static void sign_demand(Code tape, std::vector<std::uint8_t>& sign) {
        sign.assign(tape.n, 1);
        for (size_t k = tape.n; k-- > 0;) {
            const ExprInstr& in = tape.at[k];
            if ((in.op == Op::min || in.op == Op::max) && sign[k]) continue;
            const int ni = inputs(in.op);
            if (ni >= 1) sign[size_t(in.a)] = 0;
            if (ni == 2) sign[size_t(in.b)] = 0;
        }
    }

    /// The children's tapes from a split's choices: what f still reads in each (a backward
    /// pass for all at once, a bit per child), renumbered; a decided min or max reads as the
    /// operand it returns.
    /// With `leaves`, also each value's last reader in each tape (for allocate).
    template <bool leaves> static void shorten(Code tape, Split& sp, unsigned open) {
        const size_t n = tape.n;
        const ExprInstr* code = tape.at;
        const BoxChoice* choice = sp.choice.data();
        sp.live.assign(n, 0);
        std::uint16_t* live = sp.live.data();
        live[n - 1] = std::uint16_t(open);
        for (size_t k = n; k-- > 0;) {
            const unsigned m = live[k];
            if (!m) continue;
            const ExprInstr& in = code[k];
            const int ni = inputs(in.op);
            // a decided min or max reads only the operand it returns (its choice is 0 elsewhere)
            if (ni >= 1) live[in.a] = std::uint16_t(live[in.a] | (m & ~unsigned(choice[k].b)));
            if (ni == 2) live[in.b] = std::uint16_t(live[in.b] | (m & ~unsigned(choice[k].a)));
        }
        // One forward pass writes the tapes; index[16 k + q]: value k's number in tape q.
        sp.index.resize(kPruneBoxes * n);
        int* index = sp.index.data();
        std::vector<ExprInstr>* out[kPruneBoxes];
        std::vector<int>* last[kPruneBoxes];
        for (int q = 0; q < kPruneBoxes; ++q) {
            out[q] = &sp.child[q].code;
            last[q] = &sp.last_use[q];
            if (open >> q & 1) out[q]->clear(), last[q]->clear();
        }
        for (size_t k = 0; k < n; ++k) {
            unsigned m = live[k];
            if (!m) continue;
            const ExprInstr& in = code[k];
            const int ni = inputs(in.op);
            int* at = index + kPruneBoxes * k;
            const int* ia = index + kPruneBoxes * size_t(in.a);
            const int* ib = index + kPruneBoxes * size_t(in.b);
            // Where a min or max is decided it is the operand it returns, or where only its
            // sign is asked and known, a constant of that sign; elsewhere it is written into
            // the tape (no branch per tape on the decision).
            const unsigned known = m & choice[k].a & choice[k].b;
            const unsigned pa = m & choice[k].a & ~known, pb = m & choice[k].b & ~known;
            for (unsigned r = pa; r; r &= r - 1) at[__builtin_ctz(r)] = ia[__builtin_ctz(r)];
            for (unsigned r = pb; r; r &= r - 1) at[__builtin_ctz(r)] = ib[__builtin_ctz(r)];
            for (m &= ~(pa | pb); m; m &= m - 1) {
                const int q = __builtin_ctz(m);
                const int j = int(out[q]->size());
                at[q] = j;
                // Fields written in place (an instruction built aside and copied in stalls on
                // the store).
                ExprInstr& e = out[q]->emplace_back();
                if (known >> q & 1) {
                    e.op = Op::constant, e.c = in.op == Op::min ? -1.0f : 1.0f, e.a = e.b = 0;
                    if constexpr (leaves) last[q]->push_back(-1);
                    continue;
                }
                e.op = in.op, e.c = in.c;
                e.a = ni >= 1 ? ia[q] : 0;
                e.b = ni == 2 ? ib[q] : 0;
                if constexpr (leaves) {
                    std::vector<int>& lu = *last[q];
                    lu.push_back(-1);
                    if (ni >= 1) lu[size_t(e.a)] = j;
                    if (ni == 2) lu[size_t(e.b)] = j;
                }
            }
        }
        for (int q = 0; q < kPruneBoxes; ++q) {
            if (!(open >> q & 1)) continue;
            const int r = index[kPruneBoxes * (n - 1) + size_t(q)];
            if (r != int(out[q]->size()) - 1) {
                out[q]->push_back({Op::min, r, r, 0.0f});  // min(v, v) is v
                if constexpr (leaves) {
                    last[q]->push_back(-1);
                    (*last[q])[size_t(r)] = int(out[q]->size()) - 1;
                }
            }
        }
    }

    /// A tile still undecided, with its tape shortened over it: split (depth-first), or its
    /// pixels evaluated once it is a leaf.
    void tile(Code tape, int x0, int y0, int size, int depth, Workspace& w,
              std::vector<Split>& splits, Stats& st) const {
        if (size <= leaf_) return evaluate(tape, x0, y0, size, w, st);
        Split& sp = splits[size_t(depth)];
        const int k = ways(size);
        const unsigned open = split(tape, x0, y0, size, k, sp, st);
        long held = 0;
        for (int d = 0; d <= depth; ++d)
            for (int q = 0; q < kPruneBoxes; ++q)
                if (splits[size_t(d)].open >> q & 1)
                    held += long(splits[size_t(d)].child[q].code.size());
        st.stack_peak = std::max(st.stack_peak, held);
        const int h = size / k;
        for (int q = 0; q < k * k; ++q)
            if (open >> q & 1)
                tile(sp.tape(q, h <= leaf_), x0 + (q % k) * h, y0 + (q / k) * h, h, depth + 1, w,
                     splits, st);
        sp.open = 0;
    }

    void run(const ExprTape& tape) {
        Stats total;
        std::mutex m;
        const int threads = s_.threads;
        if (!s_.prune) {
            // The whole tape at every pixel: registers allocated once, leaves on all threads.
            Workspace shared;
            allocate(tape.code.data(), tape.code.size(), nullptr, shared);
            parallel_tiles(n_, n_, 64, threads, [&](int x0, int y0, int x1, int y1) {
                thread_local Workspace::Registers regs;
                regs.reserve(shared.regs.size);
                Stats st;
                for (int y = y0; y < y1; y += kLeaf)
                    for (int x = x0; x < x1; x += kLeaf) leaf(x, y, shared, regs.at, st);
                std::lock_guard<std::mutex> lock(m);
                total.add(st);
            });
            finish(total, 0);
            return;
        }
        int top = leaf_;
        while (top < n_) top *= 2;
        // Breadth-first from the whole image until a level holds enough undecided tiles for
        // every thread (8 each); then depth-first per tile on all threads. The breadth-first
        // levels' splits (their children's tapes) are this thread's, kept from frame to frame:
        // the tapes are read where they were written, and their memory is not faulted in anew.
        const int hw = thread_count(threads);
        struct Item {
            int x0, y0;
            Code tape;
        };
        thread_local std::vector<std::vector<Split>> kept;
        std::vector<std::vector<Split>>& levels = kept;  // the workers use this thread's
        // In runs of one operation for the interval passes and the shortening (the whole tape
        // keeps the program's order: grouped, it would hold ten times the values at once).
        const ExprTape grouped = grouped_by_operation(tape);
        std::vector<Item> items{{0, 0, {grouped.code.data(), grouped.code.size()}}};
        int size = top;
        long stored = long(tape.code.size());
        for (size_t level = 0; size > leaf_ && int(items.size()) < 8 * hw; ++level) {
            const int k = ways(size), h = size / k;
            if (levels.size() <= level) levels.resize(level + 1);
            std::vector<Split>& sps = levels[level];
            if (sps.size() < items.size()) sps.resize(items.size());
            std::vector<unsigned> open(items.size(), 0);
            parallel_tiles(int(items.size()), 1, 1, threads, [&](int i0, int, int i1, int) {
                Stats st;
                for (int i = i0; i < i1; ++i) {
                    const Item& it = items[size_t(i)];
                    open[size_t(i)] = split(it.tape, it.x0, it.y0, size, k, sps[size_t(i)], st);
                }
                std::lock_guard<std::mutex> lock(m);
                total.add(st);
            });
            std::vector<Item> next;
            for (size_t i = 0; i < items.size(); ++i)
                for (int q = 0; q < k * k; ++q)
                    if (open[i] >> q & 1) {
                        next.push_back({items[i].x0 + (q % k) * h, items[i].y0 + (q / k) * h,
                                        sps[i].tape(q, h <= leaf_)});
                        stored += long(sps[i].child[q].code.size());
                    }
            items = std::move(next);
            size = h;
        }
        const long stored_peak = stored;  // every level's tapes are held until the end
        // The longest tapes first (the threads take tiles in order): the last tile taken is a
        // short one, so no thread is left working alone at the end.
        std::stable_sort(items.begin(), items.end(),
                         [](const Item& a, const Item& b) { return a.tape.n > b.tape.n; });
        parallel_tiles(int(items.size()), 1, 1, threads, [&](int i0, int, int i1, int) {
            thread_local Workspace w;
            thread_local std::vector<Split> splits(kMaxDepth);
            Stats st;
            for (int i = i0; i < i1; ++i) {
                const Item& it = items[size_t(i)];
                tile(it.tape, it.x0, it.y0, size, 0, w, splits, st);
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
        out_.inside_count = st.inside;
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
