// The tracer, its packet part: render_packets, the fast path for compiled scenes (48 rays at a
// time, structure of arrays, pruned by cells), the same images as the scalar tracer (trace.cpp)
// bit for bit. The kernels (trace_packet.inc) are compiled per instruction set.
#include "kit/trace.hpp"

#include "kit/background.hpp"  // cancel_point, in the packet march
#include "kit/parallel.hpp"
#include "kit/prune.hpp"

// The AVX-512 kernels below (and every aarch64 build) have FMA: the kit's floating-point
// contract (labkit::float_contract in CMakeLists.txt) keeps every rounding the scalar path's,
// so the packet images stay bit-identical.

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace kit {

// ---- the packet tracer ----------------------------------------------------------------------
//
// Why packets: one ray's loop is a chain of dependent scalar operations; rays side by side are
// independent chains, and laid out as arrays (x of a packet of points, then y, then z) each
// instruction of the scene program becomes SIMD over the packet. kLanes = 48 rays march together
// as three packets of 16 (one AVX-512 register each): one packet alone is bound by the latency
// of its chain (sqrt after sqrt), three keep the units busy and share the interpreter's dispatch.
// A packet holds neighbouring pixels of a row and takes the next row section once all its
// lanes are done (march_cell): for short programs, such as the classic scene's, refilling lanes
// one by one as rays stop kept more lanes busy but cost more than the idle ones (a quarter of
// the unpruned frame); long programs refill lanes one by one. A work unit's rays live in
// per-pixel arrays (UnitRays). The arithmetic is the scalar path's, operation for
// operation (glm's min/max/abs forms, the same association, no FMA contraction), so the images
// are the same bit for bit.
//
// Build flags (CMakeLists.txt, this file only): -O3 vectorises the packet loops; -fno-math-errno
// lets sqrt vectorise (the kit never reads errno; results are unchanged). On x86-64 the kernels
// (trace_packet.inc) are compiled three times, for SSE2, AVX2 and AVX-512, and picked at run time
// (kernels()), so any x86-64 runs them (no -march=native: CI machines vary).
//
// Pruning (TraceSettings::prune): each 64 x 64 work unit is a tree of cells (UnitMarch), a
// rectangle of pixels and a depth range of their rays each, visited near to far. A cell prunes its
// parent's program to its box (kit/prune.hpp), so the program shrinks as cells do; a cell whose
// range is at least epsilon holds no stop, and its rays cross it without evaluating anything.
// A cell's rays are its pixels still marching below its far end: nothing is copied from cell to
// cell, and a leaf marches them with its program to its far end. Where pruning keeps the floats
// (inside a cell the pruned program computes exactly the full program's), skipping moves where a
// ray resumes: the hits are the same and their depths agree to the tracer's epsilon, not bit for
// bit.
//
// Threads (parallel_tiles) are kept from frame to frame, and every frame writes its images
// once, a work unit's rows at a time: a pruned frame is a few milliseconds, and writing the
// five float images (28 bytes a pixel) is a good part of it when both cores share the memory.
// TraceSettings::diagnostics = false leaves out the three that only heatmaps read.

namespace {

constexpr int kLanes =
    48;  ///< rays marched together: packets of kPacket, independent chains in flight

// (Not under ThreadSanitizer: target_clones' ifunc resolvers run while the program is being
// loaded, before TSan's runtime, and crash in its instrumentation; the default path is used.)
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_THREAD__)
#define KIT_X86_DISPATCH 1
#endif
#define KIT_INLINE [[gnu::always_inline]] inline
#ifdef KIT_X86_DISPATCH
#define KIT_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define KIT_CLONES
#endif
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
    /// The value ops that read a point register (and so take a folded translation).
    static bool reads_point(Program::Op op) {
        return is_primitive(op) || op == Program::Op::var_x || op == Program::Op::var_y ||
               op == Program::Op::var_z;
    }
    /// A primitive read only by the min right after it computes that min itself: one pass over
    /// the packet fewer, the same operands in the same order.
    void fuse_min() {
        readers.assign(size_t(values), 0);
        for (const Program::Instr& x : code) {
            const int inputs = is_point_op(x.op) ? 0 : Program::value_inputs(x.op);
            if (inputs >= 1) ++readers[x.a];
            if (inputs == 2) ++readers[x.b];
        }
        fuse.clear();
        size_t n = 0;  // fused in place: instruction n is written after k >= n is read
        for (size_t k = 0; k < code.size(); ++k, ++n) {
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
            code[n] = x, offset[n] = off;
            fuse.push_back(f);
        }
        code.resize(n), offset.resize(n);
    }
    Compiled() = default;
    explicit Compiled(const Program& p) {
        compile(p.code(), p.code().empty() ? -1 : p.code().back().dst);
    }
    void compile(const Tape& t) { compile(t.code, t.result); }
    /// `in` in Program's form (the compiler emits the root's value last, Program::compile; a
    /// pruned tape names it). Compiling again reuses the buffers: a pruned march compiles a
    /// program per cell.
    void compile(const std::vector<Program::Instr>& in, int result_register) {
        result = result_register;
        length = int(in.size());
        values = 0, points = 1;
        code.clear(), offset.clear();
        // Point registers are written once. A translation read only by primitives is folded
        // into them (they compute p - offset themselves: the same subtraction, one pass fewer).
        producer.clear();
        for (size_t k = 0; k < in.size(); ++k)
            if (is_point_op(in[k].op)) {
                if (int(producer.size()) <= in[k].dst) producer.resize(in[k].dst + 1, -1);
                producer[in[k].dst] = int(k);
            }
        readers.assign(producer.size() + 1, 0);  // point-op readers of each point register
        for (const Program::Instr& x : in)
            if (is_point_op(x.op) && x.point < int(readers.size())) ++readers[x.point];
        for (const Program::Instr& x : in) {
            if (is_point_op(x.op) && x.op == Program::Op::translate &&
                x.dst < int(producer.size()) && readers[x.dst] == 0)
                continue;  // folded into its primitives below
            Program::Instr y = x;
            vec3 off(0.0f);
            if (reads_point(y.op) && y.point < int(producer.size()) && producer[y.point] >= 0) {
                const Program::Instr& t = in[producer[y.point]];
                if (t.op == Program::Op::translate && readers[t.dst] == 0)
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

private:
    std::vector<int> producer, readers;  // compile()'s buffers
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

/// Where shading writes its colours: an RGB image's floats, row by row, pixel (x0, y0) first.
struct RgbOut {
    float* data;
    size_t stride;  ///< floats from a row to the next
    int x0, y0;
    void set(int x, int y, vec3 c) const {
        float* p = data + size_t(y - y0) * stride + 3 * size_t(x - x0);
        p[0] = c.r, p[1] = c.g, p[2] = c.b;
    }
};

/// UnitRays' scans of a rectangle of its pixels (rows of `cols` from `first`, `stride` apart),
/// written without branches so that they vectorise, and compiled for AVX-512 and AVX2 too (the
/// CPU picks): a cell's rows are scanned once per visit, and crossing empty cells is most of
/// the sky's work. Whether a ray there still marches at t < t1:
KIT_CLONES bool unit_any_marching(const float* t, const int* code, size_t first, size_t stride,
                                  int cols, int rows, float t1) {
    for (int r = 0; r < rows; ++r) {
        const float* __restrict tr = t + first + size_t(r) * stride;
        const int* __restrict cr = code + first + size_t(r) * stride;
        int found = 0;
        for (int j = 0; j < cols; ++j) found |= int(cr[j] < 0) & int(tr[j] < t1);
        if (found) return true;
    }
    return false;
}
/// Those rays cross to t1, their code becoming `reached` (-1, or a miss at t_max).
KIT_CLONES void unit_cross(float* t, int* code, size_t first, size_t stride, int cols, int rows,
                           float t1, int reached) {
    for (int r = 0; r < rows; ++r) {
        float* __restrict tr = t + first + size_t(r) * stride;
        int* __restrict cr = code + first + size_t(r) * stride;
        for (int j = 0; j < cols; ++j) {
            const int in = int(cr[j] < 0) & int(tr[j] < t1);
            tr[j] = in ? t1 : tr[j];
            cr[j] = in ? reached : cr[j];
        }
    }
}

/// A work unit's rays while they march, a pixel each, row by row: t so far, the steps and node
/// evaluations, why the ray stopped (-1 while it marches on), and the shaded colour of the hits.
/// The cells of a pruned march are rectangles of these pixels and depth ranges: a cell's rays are
/// the pixels of its rectangle still marching below its far end, so nothing is copied from cell
/// to cell. The unit's images go to the frame's when it is done, a row at a time: rays stop in
/// any order, and scattered writes straight into five frame-sized images cost a third of a
/// frame. Padded by a packet, so a packet loaded at the end of the last row stays inside.
struct UnitRays {
    static constexpr int kPad = 16;
    int x0 = 0, y0 = 0, w = 0, h = 0;
    std::vector<float> t, rgb;
    std::vector<int> steps, nodes, code;
    void start(int ux0, int uy0, int uw, int uh, bool shade) {
        x0 = ux0, y0 = uy0, w = uw, h = uh;
        const size_t n = size_t(w) * size_t(h) + kPad;
        t.assign(n, 0.0f), steps.assign(n, 0), nodes.assign(n, 0), code.assign(n, -1);
        rgb.assign(shade ? 3 * n : 0, 0.0f);  // black where nothing is shaded
    }
    RgbOut rgb_out() { return {rgb.data(), 3 * size_t(w), x0, y0}; }
    /// A step budget of 0: every ray is out of it at t = 0, without a step.
    void out_of_budget() { std::fill(code.begin(), code.end(), int(StopReason::budget)); }
    size_t index(int x, int y) const { return size_t(y - y0) * size_t(w) + size_t(x - x0); }
    /// Whether a ray of [rx0, rx1) x [ry0, ry1) still marches at t < t1. (Both loops here are
    /// written without branches, a row at a time, so that they vectorise: a cell's rows are
    /// scanned once per visit, and crossing empty cells is most of the sky's work.)
    bool any_marching(int rx0, int ry0, int rx1, int ry1, float t1) const {
        return unit_any_marching(t.data(), code.data(), index(rx0, ry0), size_t(w), rx1 - rx0,
                                 ry1 - ry0, t1);
    }
    /// The rays of [rx0, rx1) x [ry0, ry1) still marching at t < t1 cross to t1 without a step
    /// (a cell where nothing can stop them); at t_max they miss.
    void cross(int rx0, int ry0, int rx1, int ry1, float t1, float t_max) {
        unit_cross(t.data(), code.data(), index(rx0, ry0), size_t(w), rx1 - rx0, ry1 - ry0, t1,
                   t1 >= t_max ? int(StopReason::miss) : -1);
    }
    /// Every ray stopped: their depth (t_max unless a hit) and, with diagnostics, steps, reason
    /// and mean program length into the frame's images, and the unit's shaded pixels (black where
    /// nothing hit). Straight into the frame, row by row: in order, unlike the stops themselves.
    void finish(TraceImages& out, float t_max) const {
        const int hit = int(StopReason::hit), miss = int(StopReason::miss);
        const bool diagnostics = !out.steps.empty();
        for (int r = 0; r < h; ++r) {
            const size_t i0 = size_t(r) * size_t(w);
            const float* __restrict ti = t.data() + i0;
            const int* __restrict ci = code.data() + i0;
            float* __restrict depth = &out.depth.at(x0, y0 + r);
            for (int j = 0; j < w; ++j) {
                const float tj = ti[j];  // read unconditionally: the loop vectorises
                depth[j] = ci[j] == hit ? tj : t_max;
            }
            if (diagnostics) {
                const int* __restrict si = steps.data() + i0;
                const int* __restrict ni = nodes.data() + i0;
                float* __restrict st = &out.steps.at(x0, y0 + r);
                float* __restrict reason = &out.reason.at(x0, y0 + r);
                float* __restrict length = &out.program_length.at(x0, y0 + r);
                for (int j = 0; j < w; ++j) {
                    const float k = float(si[j]);
                    st[j] = k, reason[j] = float(ci[j] < 0 ? miss : ci[j]);  // (none is left)
                    length[j] = float(ni[j]) / (k > 0.0f ? k : 1.0f);        // 0 / 1 without a step
                }
            }
            if (!rgb.empty())
                std::copy_n(rgb.data() + 3 * i0, 3 * size_t(w), &out.shaded.at(x0, y0 + r));
        }
    }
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
#include "kit/reference/trace_packet.inc"
}  // namespace generic
#undef KIT_ISA
#ifdef KIT_X86_DISPATCH
#pragma GCC push_options
#pragma GCC target("avx2")
#define KIT_ISA 256
namespace avx2 {
#include "kit/reference/trace_packet.inc"
}  // namespace avx2
#undef KIT_ISA
#pragma GCC pop_options
#pragma GCC push_options
#pragma GCC target("avx512f")
#define KIT_ISA 512
namespace avx512 {
#include "kit/reference/trace_packet.inc"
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

// The kernels of one instruction set. (Not target_clones: GCC lowers the vector types of a
// cloned function for the default target, so its AVX-512 clone would compare lane by lane.)
struct Kernels {
    long (*march_cell)(const Compiled&, const RayGen&, const TraceSettings&, UnitRays&, int, int,
                       int, int, float, std::vector<float>&, std::vector<Hit>&, long&);
    long (*shade)(const Compiled&, const Camera&, const TraceSettings&, const std::vector<Hit>&,
                  const RgbOut&, std::vector<float>&);
};
const Kernels& kernels() {
    // LABKIT_PACKET_ISA=generic or avx2 caps the choice (to test every copy on one machine).
    static const Kernels k = [] {
#ifdef KIT_X86_DISPATCH
        const char* cap = std::getenv("LABKIT_PACKET_ISA");
        const std::string isa = cap ? cap : "";
        __builtin_cpu_init();
        if (isa.empty() && __builtin_cpu_supports("avx512f"))
            return Kernels{avx512::march_cell, avx512::shade_hits};
        if (isa != "generic" && __builtin_cpu_supports("avx2"))
            return Kernels{avx2::march_cell, avx2::shade_hits};
#endif
        return Kernels{generic::march_cell, generic::shade_hits};
    }();
    return k;
}

/// A thread's buffers for marching tiles, kept from tile to tile: allocating them per tile cost
/// more than the march of a pruned tile.
struct Buffers {
    UnitRays unit;
    std::vector<float> scratch;
    std::vector<Hit> hits;
    Compiled compiled;

    /// The buffers of every thread that marched, kept for the next tile and the next frame.
    static Recycler<Buffers>& kept() {
        static Recycler<Buffers> r(256);
        return r;
    }
};

/// The march of one work unit of the image; pruned, a tree of cells, each a rectangle of pixels
/// and a depth range [t0, t1) of their rays, visited in order of depth. A cell prunes its
/// parent's program to the box holding its part of the rays (tile_box). If that program's range
/// there is at least epsilon, no ray can stop in the cell: its rays cross it without a step.
/// Else it is split (in depth while it is deeper than wide, else into four) until its program is
/// one primitive or the cell is small, and its rays march that program to the cell's end.
/// Unpruned, the unit is one cell: march() with the whole program to t_max.
struct UnitMarch {
    const RayGen& gen;
    const Camera& camera;
    const TraceSettings& s;
    const Kernels& k;
    UnitRays& rays;
    Buffers& buf;
    long evals = 0, nodes = 0;

    static constexpr int kMinWidth = 16;  ///< pixels: cells are not split narrower
    static constexpr int kMaxLevel = 28;  ///< levels of the tree at most

    /// Takes every ray of the cell that is still marching (its pixels, at t0 <= t < t1) to t1 or
    /// to its stop.
    void visit(const Tape& parent, int x0, int y0, int x1, int y1, float t0, float t1,
               int level = 0) {
        if (!rays.any_marching(x0, y0, x1, y1, t1)) return;
        Interval range;
        const Tape tape = prune(parent, tile_box(gen, x0, y0, x1, y1, t0, t1, s.epsilon), &range);
        if (!range.maybe_nan && range.lo >= s.epsilon) {  // nothing to stop at: cross it
            rays.cross(x0, y0, x1, y1, t1, s.t_max);
            return;
        }
        const float width = float(x1 - x0) * t1 / gen.z;  // the cell's width at its far end
        const float mid = 0.5f * (t0 + t1);
        const bool deep = t1 - t0 > width && t0 < mid && mid < t1;  // and still splittable
        // A leaf: one primitive left, small enough, or as deep as cells go (far from the origin
        // the boxes' rounding margins keep every cell near the eye from being proven empty).
        if (single_primitive(tape) || (x1 - x0 <= kMinWidth && !deep) || level >= kMaxLevel) {
            march(tape, x0, y0, x1, y1, t1);
            return;
        }
        if (deep || x1 - x0 <= kMinWidth) {  // split the depth: the near half first
            visit(tape, x0, y0, x1, y1, t0, mid, level + 1);
            visit(tape, x0, y0, x1, y1, mid, t1, level + 1);
            return;
        }
        const int xm = (x0 + x1) / 2, ym = std::max(y0 + 1, (y0 + y1) / 2);
        visit(tape, x0, y0, xm, ym, t0, t1, level + 1);
        visit(tape, xm, y0, x1, ym, t0, t1, level + 1);
        if (ym < y1) {
            visit(tape, x0, ym, xm, y1, t0, t1, level + 1);
            visit(tape, xm, ym, x1, y1, t0, t1, level + 1);
        }
    }

    /// Whether a program is one primitive (and its transforms): splitting its cell gains nothing.
    static bool single_primitive(const Tape& tape) {
        int primitives = 0;
        for (const Program::Instr& in : tape.code)
            primitives += Compiled::is_primitive(in.op) ? 1 : 0;
        return primitives <= 1;
    }

    /// The cell's rays march its program to t1; the hits are shaded with it too (their offsets
    /// are inside the box).
    void march(const Tape& tape, int x0, int y0, int x1, int y1, float t1) {
        buf.compiled.compile(tape);
        march(buf.compiled, x0, y0, x1, y1, t1);
    }
    void march(const Compiled& c, int x0, int y0, int x1, int y1, float t1) {
        std::vector<float>& scratch = buf.scratch;
        std::vector<Hit>& hits = buf.hits;
        scratch.assign(size_t(c.values + 3 * c.points) * kLanes, 0.0f);
        hits.clear();
        evals += k.march_cell(c, gen, s, rays, x0, y0, x1, y1, t1, scratch, hits, nodes);
        if (s.shade) {
            const long e = k.shade(c, camera, s, hits, rays.rgb_out(), scratch);
            evals += e, nodes += e * long(c.length);
        }
    }
};

}  // namespace

void render_packets_into(const Program& scene, const Camera& camera, const TraceSettings& s,
                         TraceImages& out) {
    const Program& program = scene.marching();  // as sphere_trace: steps that cross no copy
    // A scene unsafe to step by has each step proved clear: the scalar tracer's way.
    if (program.steps_checked() && s.check_steps) {
        out = render(program, camera, s);
        if (s.diagnostics) {
            out.program_length = Image(camera.width, camera.height, 1);
            for (size_t i = 0; i < out.steps.pixels.size(); ++i)
                out.program_length.pixels[i] = out.steps.pixels[i] > 0 ? float(program.size()) : 0;
        }
        out.node_evaluations = out.evaluations * program.size();
        return;
    }
    const int W = camera.width, H = camera.height;
    auto fit = [&](Image& img, int channels) {
        if (img.width != W || img.height != H || img.channels != channels)
            img = Image(W, H, channels);
    };
    fit(out.depth, 1);
    if (s.shade) fit(out.shaded, 3);
    else out.shaded = Image();
    if (s.diagnostics) fit(out.steps, 1), fit(out.reason, 1), fit(out.program_length, 1);
    else out.steps = out.reason = out.program_length = Image();
    const RayGen gen(camera);
    const Kernels& k = kernels();
    const Tape full = tape_of(program);
    std::atomic<long> evaluations{0}, nodes{0};
    const bool pruned = s.prune && s.max_steps > 0;
    // Work units: 64 x 64 tiles (pruned, a cell tree each, split down to 16 x 16), or 32 x 32
    // when that leaves fewer than 8 units a thread.
    const int threads = thread_count(s.threads);
    const int tile = ((W + 63) / 64) * ((H + 63) / 64) >= 8 * threads ? 64 : 32;
    const Compiled c(program);
    parallel_tiles(W, H, tile, s.threads, [&](int x0, int y0, int x1, int y1) {
        // Buffers live on from tile to tile and frame to frame (fresh pages for every frame's
        // buffers cost more than a pruned frame's march on this kind of VM).
        Recycler<Buffers>::Lease lease(Buffers::kept());
        Buffers& buf = *lease;
        buf.unit.start(x0, y0, x1 - x0, y1 - y0, s.shade);
        UnitMarch m{gen, camera, s, k, buf.unit, buf};
        if (s.max_steps <= 0) buf.unit.out_of_budget();
        else if (pruned) m.visit(full, x0, y0, x1, y1, 0.0f, s.t_max);
        else m.march(c, x0, y0, x1, y1, s.t_max);
        buf.unit.finish(out, s.t_max);
        evaluations += m.evals;
        nodes += m.nodes;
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
