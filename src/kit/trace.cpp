// The tracer's non-template parts: tiles over threads, stop-reason names, the shading model,
// and the fast path for compiled scenes (render_packets: 48 rays at a time, structure of arrays).
// Sections: names and shading, tiles, the packet tracer.
#include "kit/trace.hpp"

#include "kit/prune.hpp"

// GCC contracts a * b + c into an FMA in C++ whenever the target has one (-ffp-contract=off is
// only the default for ISO C), and the AVX-512 kernels below have FMA: keep every rounding the
// scalar path's, so the packet images stay bit-identical.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("fp-contract=off")
#endif

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace kit {

const char* stop_reason_name(StopReason r) {
    switch (r) {
    case StopReason::hit: return "hit";
    case StopReason::miss: return "miss";
    case StopReason::budget: return "budget spent";
    case StopReason::bad_value: return "bad value (NaN)";
    }
    return "?";
}

vec3 shade_phong(vec3 p, vec3 n, vec3 eye, vec3 light) {
    vec3 colour(0.15f);
    vec3 L = normalize(light - p), V = normalize(eye - p), R = reflect(-L, n);
    float ndl = dot(n, L), rdv = dot(R, V);
    if (ndl > 0) colour += vec3(0.75f, 0.55f, 0.35f) * ndl;
    if (rdv > 0) colour += vec3(0.6f) * std::pow(rdv, 16.0f);
    return min(colour, vec3(1.0f));
}

void parallel_tiles(int w, int h, int tile, int threads,
                    const std::function<void(int, int, int, int)>& work) {
    if (tile <= 0) throw std::invalid_argument("parallel_tiles: the tile size must be > 0");
    if (w <= 0 || h <= 0) return;
    const int tiles_x = (w + tile - 1) / tile, tiles_y = (h + tile - 1) / tile;
    const int count = tiles_x * tiles_y;
    int n = threads > 0 ? threads : int(std::thread::hardware_concurrency());
    n = std::max(1, std::min(n, count));
    std::atomic<int> next{0};
    std::atomic<bool> failed{false};
    std::exception_ptr error;
    std::mutex error_mutex;
    auto worker = [&] {
        for (int i; !failed && (i = next++) < count;) {
            int x0 = (i % tiles_x) * tile, y0 = (i / tiles_x) * tile;
            try {
                work(x0, y0, std::min(x0 + tile, w), std::min(y0 + tile, h));
            } catch (...) {
                std::lock_guard<std::mutex> lock(error_mutex);
                if (!error) error = std::current_exception();
                failed = true;
            }
        }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < n; ++t) pool.emplace_back(worker);
    worker();
    for (auto& t : pool) t.join();
    if (error) std::rethrow_exception(error);
}

// ---- the packet tracer ----------------------------------------------------------------------
//
// Why packets: one ray's loop is a chain of dependent scalar operations; rays side by side are
// independent chains, and laid out as arrays (x of a packet of points, then y, then z) each
// instruction of the scene program becomes SIMD over the packet. kLanes = 48 rays march together
// as three packets of 16 (one AVX-512 register each): one packet alone is bound by the latency
// of its chain (sqrt after sqrt), three keep the units busy and share the interpreter's dispatch.
// A lane whose ray stopped takes the tile's next ray at once, from a queue of directions made a
// packet at a time. The arithmetic is the scalar path's, operation for operation (glm's min/max/
// abs forms, the same association, no FMA contraction), so the images are the same bit for bit.
//
// Build flags (CMakeLists.txt, this file only): -O3 vectorises the packet loops; -fno-math-errno
// lets sqrt vectorise (the kit never reads errno; results are unchanged). On x86-64 the kernels
// (trace_packet.inc) are compiled three times, for SSE2, AVX2 and AVX-512, and picked at run time
// (kernels()), so any x86-64 runs them (no -march=native: CI machines vary).
//
// Pruning (TraceSettings::prune): per 16 x 16 tile, depth segments of [0, t_max] are halved while
// the program pruned to the segment's box (kit/prune.hpp) is long; every ray marches each
// segment's program in turn (parked at a segment's end, resumed in the next). The pruned program
// computes the same floats inside its box, so the images are the same bit for bit.
// FIXME(kit): pruning costs more than it saves so far (see lab06_bench): the interval pass over a
// long program runs for every tile and segment; it needs cheaper intervals and larger top tiles.

namespace {

constexpr int kLanes = 48;  ///< rays marched together: packets of kPacket, independent chains in flight

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define KIT_X86_DISPATCH 1
#endif
#define KIT_INLINE [[gnu::always_inline]] inline
// Packets are passed by value only between inlined functions: no ABI crosses the targets.
#pragma GCC diagnostic ignored "-Wpsabi"

struct Compiled {
    std::vector<Program::Instr> code;
    std::vector<vec3> offset;  ///< per instruction: a translation folded into a primitive
    /// per instruction: a primitive fused with the min that reads it (0: none; 1: min(other,
    /// primitive); 2: min(primitive, other)), the other operand in its Instr's b
    std::vector<unsigned char> fuse;
    int values = 0, points = 1, result = 0;
    int length = 0;  ///< instructions of the program it was compiled from (node evaluations)
    static bool is_point_op(Program::Op op) {
        return op == Program::Op::translate || op == Program::Op::rotate ||
               op == Program::Op::scale_point || op == Program::Op::repeat;
    }
    static bool is_primitive(Program::Op op) {
        return op == Program::Op::sphere || op == Program::Op::box || op == Program::Op::torus ||
               op == Program::Op::cylinder || op == Program::Op::plane;
    }
    /// A primitive read only by the min right after it computes that min itself: one pass over
    /// the packet fewer, the same operands in the same order.
    void fuse_min() {
        std::vector<int> readers(size_t(values), 0);
        for (const Program::Instr& x : code)
            if (x.op == Program::Op::min || x.op == Program::Op::max ||
                x.op == Program::Op::subtract || x.op == Program::Op::smooth_min)
                ++readers[x.a], ++readers[x.b];
            else if (x.op == Program::Op::scale_value) ++readers[x.a];
        std::vector<Program::Instr> fused;
        std::vector<vec3> fused_offset;
        fuse.clear();
        for (size_t k = 0; k < code.size(); ++k) {
            Program::Instr x = code[k];
            const vec3 off = offset[k];
            unsigned char f = 0;
            if (is_primitive(x.op) && k + 1 < code.size() && code[k + 1].op == Program::Op::min &&
                x.dst != result && readers[x.dst] == 1) {
                const Program::Instr& m = code[k + 1];
                if (m.b == x.dst && m.a != x.dst) f = 1, x.b = m.a;
                else if (m.a == x.dst && m.b != x.dst) f = 2, x.b = m.b;
                if (f) x.dst = m.dst, ++k;
            }
            fused.push_back(x);
            fused_offset.push_back(off);
            fuse.push_back(f);
        }
        code = std::move(fused);
        offset = std::move(fused_offset);
    }
    explicit Compiled(const Program& p) : Compiled(p.code(), p.code().empty() ? -1 : p.code().back().dst) {}
    explicit Compiled(const Tape& t) : Compiled(t.code, t.result) {}
    /// `in` in Program's form; the compiler emits the root's value last (Program::compile),
    /// a pruned tape names it.
    Compiled(const std::vector<Program::Instr>& in, int result_register) {
        result = result_register;
        length = int(in.size());
        // Point registers are written once. A translation read only by primitives is folded
        // into them (they compute p - offset themselves: the same subtraction, one pass fewer).
        std::vector<int> producer, readers_not_primitive;
        for (size_t k = 0; k < in.size(); ++k)
            if (is_point_op(in[k].op)) {
                if (int(producer.size()) <= in[k].dst) producer.resize(in[k].dst + 1, -1);
                producer[in[k].dst] = int(k);
            }
        readers_not_primitive.assign(producer.size() + 1, 0);
        for (const Program::Instr& x : in)
            if (is_point_op(x.op) && x.point < int(readers_not_primitive.size()))
                ++readers_not_primitive[x.point];
        for (const Program::Instr& x : in) {
            if (is_point_op(x.op) && x.op == Program::Op::translate && x.dst < int(producer.size()) &&
                readers_not_primitive[x.dst] == 0)
                continue;  // folded into its primitives below
            Program::Instr y = x;
            vec3 off(0.0f);
            if (is_primitive(y.op) && y.point < int(producer.size()) && producer[y.point] >= 0) {
                const Program::Instr& t = in[producer[y.point]];
                if (t.op == Program::Op::translate && readers_not_primitive[t.dst] == 0)
                    off = t.v, y.point = t.point;
            }
            if (y.op == Program::Op::rotate) y.m = glm::transpose(y.m);  // object_from_world
            if (is_point_op(y.op)) points = std::max(points, y.dst + 1);
            else values = std::max(values, y.dst + 1);
            code.push_back(y);
            offset.push_back(off);
        }
        values = std::max(values, 1);
        fuse_min();
    }
};

/// Camera::ray with the per-image parts (the look-at frame, the image-plane distance) computed
/// once; the same operations, so the same rays.
struct RayGen {
    vec3 eye;
    mat3 world_from_camera;
    float z, half_w, half_h;
    explicit RayGen(const Camera& c)
        : eye(c.eye), world_from_camera(c.world_from_camera()),
          z(0.5f * float(c.height) / std::tan(radians(c.fov_y_deg) * 0.5f)),
          half_w(0.5f * float(c.width)), half_h(0.5f * float(c.height)) {}
    Ray ray(int x, int y) const {
        vec3 d(float(x) + 0.5f - half_w, half_h - (float(y) + 0.5f), -z);
        return {eye, normalize(world_from_camera * d)};
    }
};

/// Rays of a tile stopped at the end of a depth segment, to resume in the next (pruned) one.
struct Parked {
    std::vector<int> pix, steps;
    std::vector<float> t;
};
/// Which rays a march takes: all of the tile (resume null) or those parked; rays reaching
/// t >= t_end are parked into `park` when it is set (else they march on to t_max).
struct Segment {
    const Parked* resume = nullptr;
    Parked* park = nullptr;
    float t_end = 0.0f;
};

struct Hit {
    int x, y;
    vec3 p;
};

// The kernels once per instruction set (see trace_packet.inc): generic x86-64 (SSE2) or any
// other CPU, AVX2 and AVX-512, each compiled whole under its target so GCC's vector types and
// loops use that target's registers; picked once at run time (kernels() below).
#define KIT_ISA 0
namespace generic {
#include "kit/trace_packet.inc"
}  // namespace generic
#undef KIT_ISA
#ifdef KIT_X86_DISPATCH
#pragma GCC push_options
#pragma GCC target("avx2")
#define KIT_ISA 256
namespace avx2 {
#include "kit/trace_packet.inc"
}  // namespace avx2
#undef KIT_ISA
#pragma GCC pop_options
#pragma GCC push_options
#pragma GCC target("avx512f")
#define KIT_ISA 512
namespace avx512 {
#include "kit/trace_packet.inc"
}  // namespace avx512
#undef KIT_ISA
#pragma GCC pop_options
#endif

/// The box holding every point a march evaluates between depths t0 and t1 on the rays of
/// pixels [x0, x1) x [y0, y1): the pyramid of the tile's corner rays between two depths along
/// its axis that enclose the shell t0 <= t <= t1, padded by `pad` (the shading's offsets) and
/// by float rounding of o + t d.
IntervalBox tile_box(const RayGen& gen, int x0, int y0, int x1, int y1, float t0, float t1,
                     float pad) {
    auto dir = [&](float x, float y) {
        return normalize(gen.world_from_camera * vec3(x - gen.half_w, gen.half_h - y, -gen.z));
    };
    const vec3 axis = dir(0.5f * float(x0 + x1), 0.5f * float(y0 + y1));
    const vec3 corner[4] = {dir(float(x0), float(y0)), dir(float(x1), float(y0)),
                            dir(float(x0), float(y1)), dir(float(x1), float(y1))};
    float cos_min = 1.0f;
    for (const vec3& d : corner) cos_min = std::min(cos_min, dot(d, axis));
    cos_min = std::max(cos_min - 1e-6f, 1e-3f);
    vec3 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
    for (float z : {t0 * cos_min, t1})
        for (const vec3& d : corner) {
            const vec3 p = gen.eye + (z / std::max(dot(d, axis), 1e-3f)) * d;
            lo = min(lo, p), hi = max(hi, p);
        }
    const float big = std::max({max_component(abs(lo)), max_component(abs(hi)), 1.0f});
    const vec3 margin(pad + 1e-5f * big + 1e-5f * t1);
    return IntervalBox::of(lo - margin, hi + margin);
}

/// One depth segment of a tile and the program pruned to it.
struct Leaf {
    float t0, t1;
    Tape tape;
};

/// The segments of [t0, t1] for a tile: halved (depth first, in order of t) while the pruned
/// program is longer than 16 instructions, at most 6 times (64 segments of t_max / 64).
void split_depth(const Tape& parent, const RayGen& gen, int x0, int y0, int x1, int y1, float t0,
                 float t1, float pad, int depth, std::vector<Leaf>& leaves) {
    Tape tape = prune(parent, tile_box(gen, x0, y0, x1, y1, t0, t1, pad));
    if (depth >= 6 || tape.size() <= 16) {
        leaves.push_back({t0, t1, std::move(tape)});
        return;
    }
    const float mid = 0.5f * (t0 + t1);
    split_depth(tape, gen, x0, y0, x1, y1, t0, mid, pad, depth + 1, leaves);
    split_depth(tape, gen, x0, y0, x1, y1, mid, t1, pad, depth + 1, leaves);
}

// The kernels of one instruction set. (Not target_clones: GCC lowers the vector types of a
// cloned function for the default target, so its AVX-512 clone would compare lane by lane.)
struct Kernels {
    long (*march)(const Compiled&, const RayGen&, const TraceSettings&, int, int, int, int,
                  TraceImages&, std::vector<float>&, std::vector<Hit>&, const Segment&, long&);
    long (*shade)(const Compiled&, const Camera&, const TraceSettings&, const std::vector<Hit>&,
                  TraceImages&, std::vector<float>&);
};
const Kernels& kernels() {
    // LABKIT_PACKET_ISA=generic or avx2 caps the choice (to test every copy on one machine).
    static const Kernels k = [] {
#ifdef KIT_X86_DISPATCH
        const char* cap = std::getenv("LABKIT_PACKET_ISA");
        const std::string isa = cap ? cap : "";
        __builtin_cpu_init();
        if (isa.empty() && __builtin_cpu_supports("avx512f"))
            return Kernels{avx512::march_tile, avx512::shade_hits};
        if (isa != "generic" && __builtin_cpu_supports("avx2"))
            return Kernels{avx2::march_tile, avx2::shade_hits};
#endif
        return Kernels{generic::march_tile, generic::shade_hits};
    }();
    return k;
}

}  // namespace

void render_packets_into(const Program& program, const Camera& camera, const TraceSettings& s,
                         TraceImages& out) {
    const int W = camera.width, H = camera.height;
    auto fit = [&](Image& img, int channels) {
        if (img.width != W || img.height != H || img.channels != channels) img = Image(W, H, channels);
    };
    fit(out.depth, 1), fit(out.steps, 1), fit(out.reason, 1);
    if (s.shade) fit(out.shaded, 3);
    else out.shaded = Image();
    fit(out.program_length, 1);
    const Compiled c(program);
    const RayGen gen(camera);
    const Kernels& k = kernels();
    const Tape full = tape_of(program);
    std::atomic<long> evaluations{0}, nodes{0};
    const int tile = 16;
    parallel_tiles(W, H, tile, s.threads, [&](int x0, int y0, int x1, int y1) {
        std::vector<float> scratch(size_t(c.values + 3 * c.points) * kLanes, 0.0f);
        std::vector<Hit> hits;
        long evals = 0, n = 0;
        if (!s.prune) {
            evals = k.march(c, gen, s, x0, y0, x1, y1, out, scratch, hits, Segment{}, n);
            for (int y = y0; y < y1; ++y)
                for (int x = x0; x < x1; ++x) out.program_length.at(x, y) = float(c.length);
        } else {
            // Depth segments [t0, t1): [0, t_max] halved while its pruned program is still
            // long (each half pruned from its parent's program: nested, so cheap). Each ray
            // marches every segment's program in turn and is parked at its end: the rays and
            // their arithmetic are unchanged, only the instructions that cannot win are gone.
            std::vector<Leaf> leaves;
            split_depth(full, gen, x0, y0, x1, y1, 0.0f, s.t_max, s.epsilon, 0, leaves);
            Parked queue[2];
            const Parked* resume = nullptr;
            for (size_t j = 0; j < leaves.size(); ++j) {
                const bool last = j + 1 == leaves.size();
                const Compiled ct(leaves[j].tape);
                Parked& park = queue[resume == &queue[0] ? 1 : 0];
                park.pix.clear(), park.t.clear(), park.steps.clear();
                std::vector<float> seg_scratch(size_t(ct.values + 3 * ct.points) * kLanes, 0.0f);
                evals += k.march(ct, gen, s, x0, y0, x1, y1, out, seg_scratch, hits,
                                 Segment{resume, last ? nullptr : &park, leaves[j].t1}, n);
                if (last || park.pix.empty()) break;
                resume = &park;
            }
            // The heatmap: the tile's mean program length per evaluation of its march.
            const float mean = evals > 0 ? float(double(n) / double(evals)) : 0.0f;
            for (int y = y0; y < y1; ++y)
                for (int x = x0; x < x1; ++x) out.program_length.at(x, y) = mean;
        }
        if (s.shade) {
            const long e = k.shade(c, camera, s, hits, out, scratch);
            evals += e, n += e * long(c.length);
        }
        evaluations += evals;
        nodes += n;
    });
    out.evaluations = evaluations;
    out.node_evaluations = nodes;
}

TraceImages render_packets(const Program& program, const Camera& camera, const TraceSettings& s) {
    TraceImages out;
    render_packets_into(program, camera, s, out);
    return out;
}

}  // namespace kit
