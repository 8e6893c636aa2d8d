// The tracer's non-template parts: tiles over threads, stop-reason names, the shading model,
// and the fast path for compiled scenes (render_packets: 8 rays at a time, structure of arrays).
// Sections: names and shading, tiles, the packet tracer.
#include "kit/trace.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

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
// Why packets: one ray's loop is a chain of dependent scalar operations; eight rays side by side
// are eight independent chains, and laid out as arrays (x of 8 points, then y, then z) each
// instruction of the scene program becomes a loop of 8 the compiler turns into SIMD. A lane
// whose ray stopped takes the tile's next pixel at once, so no lane idles while others finish.
// The arithmetic is the scalar path's, operation for operation (glm's min/max/abs forms, the
// same association), so the images are the same bit for bit.
//
// Build flags (CMakeLists.txt, this file only): -O3 unrolls and vectorises the 8-lane loops
// (-O2's cheap cost model does not always); -fno-math-errno lets sqrt vectorise (the kit never
// reads errno; results are unchanged). On x86-64 the march is also compiled for AVX2 and picked
// at run time (target_clones), so it uses 8-wide SIMD where the CPU has it and still runs on any
// x86-64 (no -march=native: CI machines vary). AVX2 alone has no FMA, and ISO C++ mode does not
// contract a * b + c, so both clones round exactly like the scalar path.

namespace {

constexpr int kLanes = 8;

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__linux__)
#define KIT_PACKET_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define KIT_PACKET_CLONES
#endif

// glm's scalar forms (func_common.inl), so NaN and signed zeros behave as on the scalar path.
inline float gmin(float x, float y) { return (y < x) ? y : x; }
inline float gmax(float x, float y) { return (x < y) ? y : x; }
inline float gabs(float x) { return x >= 0.0f ? x : -x; }

struct Compiled {
    std::vector<Program::Instr> code;
    std::vector<vec3> offset;  ///< per instruction: a translation folded into a primitive
    int values = 0, points = 1, result = 0;
    static bool is_point_op(Program::Op op) {
        return op == Program::Op::translate || op == Program::Op::rotate ||
               op == Program::Op::scale_point || op == Program::Op::repeat;
    }
    static bool is_primitive(Program::Op op) {
        return op == Program::Op::sphere || op == Program::Op::box || op == Program::Op::torus ||
               op == Program::Op::cylinder || op == Program::Op::plane;
    }
    explicit Compiled(const Program& p) {
        const std::vector<Program::Instr>& in = p.code();
        // The compiler emits the root's value last (Program::compile).
        result = in.empty() ? -1 : in.back().dst;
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
    }
};

/// The program at 8 points: pt holds point registers (x[8], y[8], z[8] each), point 0 the input.
/// Returns the 8 values.
[[gnu::always_inline]] inline const float* eval_packet(const Compiled& c, float* __restrict val,
                                                       float* __restrict pt) {
    using Op = Program::Op;
    constexpr int L = kLanes;
    if (c.result < 0) {
        for (int i = 0; i < L; ++i) val[i] = std::numeric_limits<float>::infinity();
        return val;
    }
    for (size_t k = 0; k < c.code.size(); ++k) {
        const Program::Instr& in = c.code[k];
        const float fx = c.offset[k].x, fy = c.offset[k].y, fz = c.offset[k].z;
        const float* __restrict px = pt + in.point * 3 * L;
        const float* __restrict py = px + L;
        const float* __restrict pz = py + L;
        float* __restrict out = val + in.dst * L;
        float* __restrict ox = pt + in.dst * 3 * L;
        float* __restrict oy = ox + L;
        float* __restrict oz = oy + L;
        const float* __restrict a = val + in.a * L;
        const float* __restrict b = val + in.b * L;
        const float s = in.s, vx = in.v.x, vy = in.v.y, vz = in.v.z;
        switch (in.op) {
        // Primitives read p - offset (a folded translation; 0 otherwise: x - 0 is x exactly).
        case Op::sphere:
            for (int i = 0; i < L; ++i) {
                float x = px[i] - fx, y = py[i] - fy, z = pz[i] - fz;
                out[i] = std::sqrt(x * x + y * y + z * z) - s;
            }
            break;
        case Op::box:
            for (int i = 0; i < L; ++i) {
                float qx = gabs(px[i] - fx) - vx, qy = gabs(py[i] - fy) - vy, qz = gabs(pz[i] - fz) - vz;
                float mx = gmax(qx, 0.0f), my = gmax(qy, 0.0f), mz = gmax(qz, 0.0f);
                out[i] = std::sqrt(mx * mx + my * my + mz * mz) + gmin(gmax(qx, gmax(qy, qz)), 0.0f);
            }
            break;
        case Op::torus:
            for (int i = 0; i < L; ++i) {
                float x = px[i] - fx, y = py[i] - fy, z = pz[i] - fz;
                float qx = std::sqrt(x * x + z * z) - vx;
                out[i] = std::sqrt(qx * qx + y * y) - vy;
            }
            break;
        case Op::cylinder:
            for (int i = 0; i < L; ++i) {
                float x = px[i] - fx, y = py[i] - fy, z = pz[i] - fz;
                float dx = gabs(std::sqrt(x * x + z * z)) - vx, dy = gabs(y) - vy;
                float mx = gmax(dx, 0.0f), my = gmax(dy, 0.0f);
                out[i] = gmin(gmax(dx, dy), 0.0f) + std::sqrt(mx * mx + my * my);
            }
            break;
        case Op::plane:
            for (int i = 0; i < L; ++i)
                out[i] = (px[i] - fx) * vx + (py[i] - fy) * vy + (pz[i] - fz) * vz + s;
            break;
        case Op::min:
            for (int i = 0; i < L; ++i) out[i] = gmin(a[i], b[i]);
            break;
        case Op::max:
            for (int i = 0; i < L; ++i) out[i] = gmax(a[i], b[i]);
            break;
        case Op::subtract:
            for (int i = 0; i < L; ++i) out[i] = gmax(a[i], -b[i]);
            break;
        case Op::smooth_min:
            if (!(s > 0.0f)) {
                for (int i = 0; i < L; ++i) out[i] = gmin(a[i], b[i]);
            } else {
                for (int i = 0; i < L; ++i) {
                    float h = gmax(s - std::abs(a[i] - b[i]), 0.0f) / s;
                    out[i] = gmin(a[i], b[i]) - h * h * s * 0.25f;
                }
            }
            break;
        case Op::translate:
            for (int i = 0; i < L; ++i) ox[i] = px[i] - vx, oy[i] = py[i] - vy, oz[i] = pz[i] - vz;
            break;
        case Op::rotate: {
            const mat3& m = in.m;  // transposed at compile time: glm's m * p, written out
            for (int i = 0; i < L; ++i) {
                float x = px[i], y = py[i], z = pz[i];
                ox[i] = m[0][0] * x + m[1][0] * y + m[2][0] * z;
                oy[i] = m[0][1] * x + m[1][1] * y + m[2][1] * z;
                oz[i] = m[0][2] * x + m[1][2] * y + m[2][2] * z;
            }
            break;
        }
        case Op::scale_point:
            for (int i = 0; i < L; ++i) ox[i] = px[i] / s, oy[i] = py[i] / s, oz[i] = pz[i] / s;
            break;
        case Op::scale_value:
            for (int i = 0; i < L; ++i) out[i] = a[i] * s;
            break;
        case Op::repeat:
            for (int i = 0; i < L; ++i) {
                ox[i] = px[i] - vx * std::round(px[i] / vx);
                oy[i] = py[i] - vy * std::round(py[i] / vy);
                oz[i] = pz[i] - vz * std::round(pz[i] / vz);
            }
            break;
        case Op::constant:
            for (int i = 0; i < L; ++i) out[i] = s;
            break;
        }
    }
    return val + c.result * L;
}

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

struct Hit {
    int x, y;
    vec3 p;
};

/// Marches the pixels of one tile, writes depth, steps and reason, and returns the hits.
KIT_PACKET_CLONES
long march_tile(const Compiled& c, const RayGen& gen, const TraceSettings& s, int x0, int y0,
                int x1, int y1, TraceImages& out, std::vector<float>& scratch, std::vector<Hit>& hits) {
    constexpr int L = kLanes;
    float* val = scratch.data();
    float* pt = val + c.values * L;
    const int w = x1 - x0, n = w * (y1 - y0);
    int next = 0, active = 0;
    alignas(32) int pix[L], steps[L], code[L];
    alignas(32) float t[L], ox[L], oy[L], oz[L], dx[L], dy[L], dz[L];
    const float eps = s.epsilon, t_max = s.t_max;
    const int max_steps = s.max_steps;
    long evals = 0;
    auto finish = [&](int i, float ti, int st, StopReason r, const Ray& ray) {
        int x = x0 + i % w, y = y0 + i / w;
        bool hit = r == StopReason::hit;
        out.depth.at(x, y) = hit ? ti : s.t_max;
        out.steps.at(x, y) = float(st);
        out.reason.at(x, y) = float(int(r));
        evals += st;
        if (hit && s.shade) hits.push_back({x, y, ray.at(ti)});
        else if (s.shade) out.shaded.set_rgb(x, y, vec3(0.0f));  // the background
    };
    auto fill = [&](int l) {
        while (next < n) {
            int i = next++;
            Ray ray = gen.ray(x0 + i % w, y0 + i / w);
            if (s.max_steps <= 0) {
                finish(i, 0.0f, 0, StopReason::budget, ray);
                continue;
            }
            pix[l] = i, steps[l] = 0, t[l] = 0.0f;
            ox[l] = ray.origin.x, oy[l] = ray.origin.y, oz[l] = ray.origin.z;
            dx[l] = ray.dir.x, dy[l] = ray.dir.y, dz[l] = ray.dir.z;
            ++active;
            return;
        }
        pix[l] = -1, t[l] = 0.0f;
        ox[l] = oy[l] = oz[l] = dx[l] = dy[l] = dz[l] = 0.0f;
    };
    for (int l = 0; l < L; ++l) fill(l);
    while (active > 0) {
        for (int i = 0; i < L; ++i) {
            pt[i] = ox[i] + t[i] * dx[i];
            pt[L + i] = oy[i] + t[i] * dy[i];
            pt[2 * L + i] = oz[i] + t[i] * dz[i];
        }
        const float* d = eval_packet(c, val, pt);
        // The scalar loop's tests for all lanes at once (branch-free, so it vectorises):
        // NaN -> bad value; d < epsilon -> hit; else t += d, then t >= t_max -> miss, and the
        // budget. code -1: keep marching.
        for (int i = 0; i < L; ++i) {
            const float dl = d[i], tn = t[i] + dl;
            const int st = steps[i] + 1;
            const bool nan = dl != dl, hit = dl < eps;
            t[i] = (nan || hit) ? t[i] : tn;
            steps[i] = st;
            code[i] = nan ? 3 : hit ? 0 : tn >= t_max ? 1 : st >= max_steps ? 2 : -1;
        }
        for (int l = 0; l < L; ++l) {
            if (code[l] < 0 || pix[l] < 0) continue;
            Ray ray{{ox[l], oy[l], oz[l]}, {dx[l], dy[l], dz[l]}};
            --active;
            finish(pix[l], t[l], steps[l], StopReason(code[l]), ray);
            fill(l);
        }
    }
    return evals;
}

/// normal_central at every hit, 8 hits at a time, then shade_phong.
KIT_PACKET_CLONES
long shade_hits(const Compiled& c, const Camera& camera, const TraceSettings& s,
                const std::vector<Hit>& hits, TraceImages& out, std::vector<float>& scratch) {
    constexpr int L = kLanes;
    float* val = scratch.data();
    float* pt = val + c.values * L;
    const float h = s.epsilon;
    for (size_t first = 0; first < hits.size(); first += L) {
        const int m = int(std::min<size_t>(L, hits.size() - first));
        float f[6][L];
        for (int k = 0; k < 6; ++k) {
            const int axis = k / 2;
            const float e = (k % 2 == 0) ? h : -h;
            for (int i = 0; i < L; ++i) {
                vec3 p = hits[first + std::min(i, m - 1)].p;
                // p + vec3(h, 0, 0) and p - vec3(h, 0, 0), component by component, as glm does
                pt[i] = k % 2 == 0 ? p.x + (axis == 0 ? e : 0.0f) : p.x - (axis == 0 ? h : 0.0f);
                pt[L + i] = k % 2 == 0 ? p.y + (axis == 1 ? e : 0.0f) : p.y - (axis == 1 ? h : 0.0f);
                pt[2 * L + i] = k % 2 == 0 ? p.z + (axis == 2 ? e : 0.0f) : p.z - (axis == 2 ? h : 0.0f);
            }
            const float* d = eval_packet(c, val, pt);
            for (int i = 0; i < L; ++i) f[k][i] = d[i];
        }
        for (int i = 0; i < m; ++i) {
            const Hit& hit = hits[first + i];
            vec3 g(f[0][i] - f[1][i], f[2][i] - f[3][i], f[4][i] - f[5][i]);
            float len = length(g);
            vec3 n = (len > 0 && std::isfinite(len)) ? g / len : vec3(0.0f);
            out.shaded.set_rgb(hit.x, hit.y, shade_phong(hit.p, n, camera.eye, s.light));
        }
    }
    return long(hits.size()) * 6;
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
    const Compiled c(program);
    const RayGen gen(camera);
    std::atomic<long> evaluations{0};
    parallel_tiles(W, H, 16, s.threads, [&](int x0, int y0, int x1, int y1) {
        std::vector<float> scratch(size_t(c.values + 3 * c.points) * kLanes, 0.0f);
        std::vector<Hit> hits;
        long evals = march_tile(c, gen, s, x0, y0, x1, y1, out, scratch, hits);
        if (s.shade) evals += shade_hits(c, camera, s, hits, out, scratch);
        evaluations += evals;
    });
    out.evaluations = evaluations;
}

TraceImages render_packets(const Program& program, const Camera& camera, const TraceSettings& s) {
    TraceImages out;
    render_packets_into(program, camera, s, out);
    return out;
}

}  // namespace kit
