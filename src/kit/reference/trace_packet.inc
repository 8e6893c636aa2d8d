// The packet kernels of the tracer (included by trace.cpp once per instruction set, inside a
// namespace of its own and under a "#pragma GCC target"): evaluate, march, shade 16 rays at once.
// Not a header: it uses trace.cpp's Compiled, RayGen, UnitRays, RgbOut, Hit and kLanes.

// glm's scalar forms (func_common.inl), so NaN and signed zeros behave as on the scalar path.
KIT_INLINE float gmin(float x, float y) { return (y < x) ? y : x; }
KIT_INLINE float gmax(float x, float y) { return (x < y) ? y : x; }
KIT_INLINE float gabs(float x) { return x >= 0.0f ? x : -x; }

// A whole packet as one GCC vector (one zmm register with AVX-512, two ymm with AVX2), loaded
// and stored unaligned; the same glm forms of min and max, lane by lane.
// One register of this instruction set: 16 floats (AVX-512), 8 (AVX2) or 4 (SSE2). Wider GCC
// vectors than the target's registers would have their compares lowered lane by lane.
constexpr int kPacket = KIT_ISA == 512 ? 16 : KIT_ISA == 256 ? 8 : 4;
/// Programs at least this long march with lanes refilled one by one (march_cell): measured on
/// the built-in scenes, 16 instructions is about where an idle lane starts to cost more.
constexpr size_t kRefillLength = 16;
static_assert(kLanes % kPacket == 0, "whole packets");
typedef float Packet __attribute__((vector_size(kPacket * sizeof(float)), aligned(4), may_alias));
KIT_INLINE Packet vin(const float* p) { return *reinterpret_cast<const Packet*>(p); }
KIT_INLINE void vout(float* p, Packet v) { *reinterpret_cast<Packet*>(p) = v; }
KIT_INLINE Packet splat(float x) { return Packet{} + x; }
typedef int IPacket __attribute__((vector_size(kPacket * sizeof(int)), aligned(4), may_alias));
KIT_INLINE IPacket iin(const int* p) { return *reinterpret_cast<const IPacket*>(p); }
KIT_INLINE void iout(int* p, IPacket v) { *reinterpret_cast<IPacket*>(p) = v; }

/// The bit mask of the lanes where m is true (-1; a comparison's result), by this include's
/// instruction set (KIT_ISA: 512, 256 or 0; GCC's C++ front end does not define __AVX512F__
/// under "#pragma GCC target").
KIT_INLINE unsigned lanes_set(IPacket m) {
#if KIT_ISA == 512
    return _mm512_test_epi32_mask((__m512i)m, (__m512i)m);
#elif KIT_ISA == 256
    return unsigned(_mm256_movemask_ps(_mm256_castsi256_ps((__m256i)m)));
#elif defined(__SSE2__)
    return unsigned(_mm_movemask_ps(_mm_castsi128_ps((__m128i)m)));
#else
    unsigned mask = 0;
    for (int i = 0; i < kPacket; ++i) mask |= unsigned(m[i] != 0) << i;
    return mask;
#endif
}

/// `stmt` once per packet of the kLanes lanes, with o the first lane of the packet.
#define KIT_HALVES(...)                                                                            \
    do {                                                                                           \
        for (int o = 0; o < kLanes; o += kPacket) __VA_ARGS__;                                     \
    } while (0)

KIT_INLINE Packet vmin(Packet x, Packet y) { return (y < x) ? y : x; }
KIT_INLINE Packet vmax(Packet x, Packet y) { return (x < y) ? y : x; }

/// The program at kLanes points: pt holds point registers (x, y, z of kLanes each), point 0 the
/// input. Returns the kLanes values.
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
                float qx = gabs(px[i] - fx) - vx, qy = gabs(py[i] - fy) - vy,
                      qz = gabs(pz[i] - fz) - vz;
                float mx = gmax(qx, 0.0f), my = gmax(qy, 0.0f), mz = gmax(qz, 0.0f);
                out[i] =
                    std::sqrt(mx * mx + my * my + mz * mz) + gmin(gmax(qx, gmax(qy, qz)), 0.0f);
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
        // The value-only ops on whole packets (GCC's vector types: a 16-lane loop this short is
        // unrolled into scalar code before the vectoriser sees it).
        case Op::min: KIT_HALVES(vout(out + o, vmin(vin(a + o), vin(b + o)))); break;
        case Op::max: KIT_HALVES(vout(out + o, vmax(vin(a + o), vin(b + o)))); break;
        case Op::subtract: KIT_HALVES(vout(out + o, vmax(vin(a + o), -vin(b + o)))); break;
        case Op::smooth_min:
            if (!(s > 0.0f)) {
                KIT_HALVES(vout(out + o, vmin(vin(a + o), vin(b + o))));
            } else {
                KIT_HALVES({
                    const Packet A = vin(a + o), B = vin(b + o), D = A - B, Z = splat(0.0f);
                    const Packet h = vmax(splat(s) - vmax(D, -D), Z) / s;  // |D|, as std::abs
                    vout(out + o, vmin(A, B) - h * h * s * 0.25f);
                });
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
        case Op::scale_value: KIT_HALVES(vout(out + o, vin(a + o) * s)); break;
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
        // Arithmetic (expression nodes); var_* read p - offset like the primitives.
        case Op::var_x:
            for (int i = 0; i < L; ++i) out[i] = px[i] - fx;
            break;
        case Op::var_y:
            for (int i = 0; i < L; ++i) out[i] = py[i] - fy;
            break;
        case Op::var_z:
            for (int i = 0; i < L; ++i) out[i] = pz[i] - fz;
            break;
        case Op::add: KIT_HALVES(vout(out + o, vin(a + o) + vin(b + o))); break;
        case Op::sub: KIT_HALVES(vout(out + o, vin(a + o) - vin(b + o))); break;
        case Op::mul: KIT_HALVES(vout(out + o, vin(a + o) * vin(b + o))); break;
        case Op::neg: KIT_HALVES(vout(out + o, -vin(a + o))); break;
        case Op::square: KIT_HALVES(vout(out + o, vin(a + o) * vin(a + o))); break;
        case Op::sqrt:
            for (int i = 0; i < L; ++i) out[i] = std::sqrt(a[i]);
            break;
        }
        // A fused min (Compiled::fuse_min): glm's min with the operands in the program's order.
        if (c.fuse[k] == 1) KIT_HALVES(vout(out + o, vmin(vin(b + o), vin(out + o))));
        else if (c.fuse[k] == 2) KIT_HALVES(vout(out + o, vmin(vin(out + o), vin(b + o))));
    }
    return val + c.result * L;
}

/// The directions of the rays through pixels (px[i], py[i]), a packet at a time: RayGen::ray's
/// operations in its order (glm's m * v, dot, 1 / sqrt), so the same floats.
KIT_INLINE void ray_dirs(const RayGen& g, const int* px, const int* py, float* dx, float* dy,
                         float* dz) {
    constexpr int L = kPacket;
    alignas(64) float fx[L], fy[L];
    for (int i = 0; i < L; ++i) fx[i] = float(px[i]), fy[i] = float(py[i]);
    const mat3& m = g.world_from_camera;
    const Packet cx = (vin(fx) + 0.5f) - g.half_w, cy = g.half_h - (vin(fy) + 0.5f);
    const float cz = -g.z;
    const Packet wx = (m[0][0] * cx + m[1][0] * cy) + m[2][0] * cz;
    const Packet wy = (m[0][1] * cx + m[1][1] * cy) + m[2][1] * cz;
    const Packet wz = (m[0][2] * cx + m[1][2] * cy) + m[2][2] * cz;
    const Packet dd = (wx * wx + wy * wy) + wz * wz;
    Packet root;
    for (int i = 0; i < L; ++i) root[i] = std::sqrt(dd[i]);
    const Packet inv = 1.0f / root;
    vout(dx, wx * inv), vout(dy, wy * inv), vout(dz, wz * inv);
}

/// Marches the rays of pixels [x0, x1) x [y0, y1) of a work unit that still march at t < t1:
/// each evaluates c, stops on NaN (bad value), d < epsilon (hit), t >= t_max (miss) or its step
/// budget, else steps t += d; at t >= t1 it waits for the next cell of a pruned march (the whole
/// frame is one cell with t1 = t_max when unpruned). Their state stays in `u`. Returns the SDF
/// evaluations; hits are queued for shading.
///
/// A packet holds kPacket neighbouring pixels of a row, kLanes / kPacket packets march side by
/// side, and a packet takes the next row section only once all its lanes are done: each step is
/// branch-free over the lanes, and for a short program loading and storing rays a packet at a
/// time costs less than the lanes a slow ray keeps idle. For a long one it does not, and a lane
/// whose ray stopped takes the cell's next ray at once (kRefillLength).
long march_cell(const Compiled& c, const RayGen& gen, const TraceSettings& s, UnitRays& u, int x0,
                int y0, int x1, int y1, float t1, std::vector<float>& scratch,
                std::vector<Hit>& hits, long& nodes) {
    constexpr int L = kLanes, P = kLanes / kPacket;
    float* val = scratch.data();
    float* pt = val + c.values * L;
    const int size = c.length;
    const float eps = s.epsilon, t_max = s.t_max;
    const int max_steps = s.max_steps;
    const vec3 eye = gen.eye;
    // The cell's row sections: kPacket pixels of a row each (the last of a row may be short).
    const int per_row = (x1 - x0 + kPacket - 1) / kPacket, sections = per_row * (y1 - y0);
    int next = 0;
    long evals = 0;
    IPacket lane_x;
    for (int i = 0; i < kPacket; ++i) lane_x[i] = i;
    alignas(64) float t[L], dx[L], dy[L], dz[L];
    alignas(64) int steps[L], first_steps[L], lane_nodes[L], code[L];  // (nodes as loaded)
    alignas(64) int lx[L], ly[L];                                      // each lane's pixel
    int sec_x[P], sec_y[P];
    IPacket act[P];  // -1 in the lanes still marching in this cell
    // Packet j takes the next section with a ray to march; false when there is none.
    auto load = [&](int j) {
        const int o = j * kPacket;
        while (next < sections) {
            const int x = x0 + (next % per_row) * kPacket, y = y0 + next / per_row;
            ++next;
            const size_t i = u.index(x, y);
            const Packet T = vin(&u.t[i]);
            const IPacket C = iin(&u.code[i]);
            const IPacket a = ((lane_x + x) < x1) & (C < 0) & (T < t1);
            if (!lanes_set(a)) continue;
            sec_x[j] = x, sec_y[j] = y, act[j] = a;
            vout(t + o, T), iout(code + o, C);
            iout(steps + o, iin(&u.steps[i])), iout(lane_nodes + o, iin(&u.nodes[i]));
            iout(first_steps + o, iin(steps + o));
            for (int l = 0; l < kPacket; ++l) lx[o + l] = x + l, ly[o + l] = y;
            ray_dirs(gen, lx + o, ly + o, dx + o, dy + o, dz + o);
            return true;
        }
        act[j] = IPacket{};
        return false;
    };
    // A long program (the field unpruned: hundreds of instructions a step) makes an idle lane
    // cost more than filling it: then a lane whose ray stopped takes the cell's next ray at once.
    const bool refill_lanes = c.code.size() >= kRefillLength;
    int cx = x0, cy = y0;  // the next pixel for a lane
    auto load_lane = [&](int l) {
        for (; cy < y1; cx = cx + 1 < x1 ? cx + 1 : (++cy, x0)) {
            const size_t i = u.index(cx, cy);
            if (u.code[i] >= 0 || !(u.t[i] < t1)) continue;
            t[l] = u.t[i], code[l] = u.code[i], steps[l] = first_steps[l] = u.steps[i];
            lane_nodes[l] = u.nodes[i], lx[l] = cx, ly[l] = cy;
            const vec3 dir = gen.ray(cx, cy).dir;  // ray_dirs' floats
            dx[l] = dir.x, dy[l] = dir.y, dz[l] = dir.z;
            cx = cx + 1 < x1 ? cx + 1 : (++cy, x0);
            return true;
        }
        t[l] = 0.0f, dx[l] = dy[l] = dz[l] = 0.0f;  // an idle lane: any point
        return false;
    };
    auto store_lane = [&](int l) {
        const size_t i = u.index(lx[l], ly[l]);
        u.t[i] = t[l], u.code[i] = code[l], u.steps[i] = steps[l];
        u.nodes[i] = lane_nodes[l] + (steps[l] - first_steps[l]) * size;
    };
    // Packet j's rays back into the unit's state (its lanes inside the cell only). Every step
    // in the cell evaluated `size` nodes.
    auto store = [&](int j) {
        const int o = j * kPacket, x = sec_x[j];
        iout(lane_nodes + o, iin(lane_nodes + o) + (iin(steps + o) - iin(first_steps + o)) * size);
        const size_t i = u.index(x, sec_y[j]);
        if (x + kPacket <= x1) {
            vout(&u.t[i], vin(t + o)), iout(&u.code[i], iin(code + o));
            iout(&u.steps[i], iin(steps + o)), iout(&u.nodes[i], iin(lane_nodes + o));
            return;
        }
        for (int l = 0; l < x1 - x; ++l) {
            u.t[i + l] = t[o + l], u.code[i + l] = code[o + l];
            u.steps[i + l] = steps[o + l], u.nodes[i + l] = lane_nodes[o + l];
        }
    };
    int in_flight = 0;
    for (int j = 0; j < P; ++j) {
        if (refill_lanes) {
            act[j] = IPacket{};
            for (int l = 0; l < kPacket; ++l) act[j][l] = load_lane(j * kPacket + l) ? -1 : 0;
            in_flight += lanes_set(act[j]) ? 1 : 0;
        } else {
            in_flight += load(j) ? 1 : 0;
        }
    }
    while (in_flight > 0) {
        ::kit::cancel_point();  // a window's job stops within one step of the cell's rays
        KIT_HALVES({
            const Packet T = vin(t + o);
            vout(pt + o, eye.x + T * vin(dx + o));
            vout(pt + L + o, eye.y + T * vin(dy + o));
            vout(pt + 2 * L + o, eye.z + T * vin(dz + o));
        });
        const float* d = eval_packet(c, val, pt);
        for (int j = 0; j < P; ++j) {
            const IPacket A = act[j];
            const unsigned marching = lanes_set(A);
            if (!marching) continue;
            const int o = j * kPacket, live = __builtin_popcount(marching);
            evals += live, nodes += long(live) * size;
            // The scalar loop's tests, in the lanes still marching; and t >= t1: on to the next
            // cell.
            const Packet T = vin(t + o), D = vin(d + o), TN = T + D;
            const IPacket nan = D != D, hit = D < eps;
            const IPacket st = iin(steps + o) - A;  // + 1 where marching
            iout(steps + o, st);
            vout(t + o, (A & ~(nan | hit)) ? TN : T);
            const IPacket stop = A & (nan | hit | (TN >= t_max) | (st >= max_steps));
            act[j] = A & ~stop & (TN < t1);
            if (lanes_set(stop)) {  // why, for the few lanes that stopped (NaN, hit, miss, budget)
                IPacket r = (st >= max_steps) ? IPacket{} + 2 : IPacket{} - 1;
                r = (TN >= t_max) ? IPacket{} + 1 : r;
                r = hit ? IPacket{} : r;
                r = nan ? IPacket{} + 3 : r;
                iout(code + o, stop ? r : iin(code + o));
                if (s.shade)
                    for (unsigned m = lanes_set(stop & (r == 0)); m; m &= m - 1) {
                        const int l = __builtin_ctz(m);
                        hits.push_back(
                            {lx[o + l], ly[o + l],
                             Ray{eye, vec3(dx[o + l], dy[o + l], dz[o + l])}.at(t[o + l])});
                    }
            }
            if (refill_lanes) {
                for (unsigned done = marching & ~lanes_set(act[j]); done; done &= done - 1) {
                    const int l = __builtin_ctz(done);
                    store_lane(o + l);
                    if (load_lane(o + l)) act[j][l] = -1;
                }
                if (!lanes_set(act[j])) --in_flight;
                continue;
            }
            if (!lanes_set(act[j])) {
                store(j);
                if (!load(j)) --in_flight;
            }
        }
    }
    return evals;
}

/// normal_central at every hit, kLanes hits at a time, then shade_phong on the whole packet:
/// both written out with glm's operations in glm's order (length, g / len, normalize as
/// v * (1 / sqrt(dot)), reflect, dot as (x + y) + z), so the colours are shade_phong's bit for bit.
long shade_hits(const Compiled& c, const Camera& camera, const TraceSettings& s,
                const std::vector<Hit>& hits, const RgbOut& out, std::vector<float>& scratch) {
    constexpr int L = kLanes;
    float* val = scratch.data();
    float* pt = val + c.values * L;
    const float h = s.epsilon;
    const vec3 eye = camera.eye, light = s.light;
    for (size_t first = 0; first < hits.size(); first += L) {
        const int m = int(std::min<size_t>(L, hits.size() - first));
        alignas(64) float f[6][L], hx[L], hy[L], hz[L], rgb[3][L];
        for (int i = 0; i < L; ++i) {
            const vec3 p = hits[first + std::min(i, m - 1)].p;
            hx[i] = p.x, hy[i] = p.y, hz[i] = p.z;
        }
        for (int k = 0; k < 6; ++k) {
            const int axis = k / 2;
            // p + vec3(h, 0, 0) and p - vec3(h, 0, 0), component by component, as glm does
            const float e = k % 2 == 0 ? h : -h, zero = k % 2 == 0 ? 0.0f : -0.0f;
            const float ex = axis == 0 ? e : zero, ey = axis == 1 ? e : zero,
                        ez = axis == 2 ? e : zero;
            for (int i = 0; i < L; ++i)
                pt[i] = hx[i] + ex, pt[L + i] = hy[i] + ey, pt[2 * L + i] = hz[i] + ez;
            const float* d = eval_packet(c, val, pt);
            for (int i = 0; i < L; ++i) f[k][i] = d[i];
        }
        for (int i = 0; i < L; ++i) {
            const float gx = f[0][i] - f[1][i], gy = f[2][i] - f[3][i], gz = f[4][i] - f[5][i];
            const float len = std::sqrt((gx * gx + gy * gy) + gz * gz);
            const bool ok = len > 0.0f && len <= std::numeric_limits<float>::max();  // > 0, finite
            const float nx = ok ? gx / len : 0.0f, ny = ok ? gy / len : 0.0f,
                        nz = ok ? gz / len : 0.0f;
            const float lx = light.x - hx[i], ly = light.y - hy[i], lz = light.z - hz[i];
            const float il = 1.0f / std::sqrt((lx * lx + ly * ly) + lz * lz);
            const float Lx = lx * il, Ly = ly * il, Lz = lz * il;
            const float vx = eye.x - hx[i], vy = eye.y - hy[i], vz = eye.z - hz[i];
            const float iv = 1.0f / std::sqrt((vx * vx + vy * vy) + vz * vz);
            const float Vx = vx * iv, Vy = vy * iv, Vz = vz * iv;
            const float Ix = -Lx, Iy = -Ly, Iz = -Lz;  // reflect(-L, n) = I - n * dot(n, I) * 2
            const float ni = (nx * Ix + ny * Iy) + nz * Iz;
            const float Rx = Ix - nx * ni * 2.0f, Ry = Iy - ny * ni * 2.0f,
                        Rz = Iz - nz * ni * 2.0f;
            const float ndl = (nx * Lx + ny * Ly) + nz * Lz, rdv = (Rx * Vx + Ry * Vy) + Rz * Vz;
            const float r2 = rdv * rdv, r4 = r2 * r2, r8 = r4 * r4, spec = 0.6f * (r8 * r8);
            float cr = 0.15f, cg = 0.15f, cb = 0.15f;
            cr = ndl > 0.0f ? cr + 0.75f * ndl : cr;
            cg = ndl > 0.0f ? cg + 0.55f * ndl : cg;
            cb = ndl > 0.0f ? cb + 0.35f * ndl : cb;
            cr = rdv > 0.0f ? cr + spec : cr;
            cg = rdv > 0.0f ? cg + spec : cg;
            cb = rdv > 0.0f ? cb + spec : cb;
            rgb[0][i] = gmin(cr, 1.0f), rgb[1][i] = gmin(cg, 1.0f), rgb[2][i] = gmin(cb, 1.0f);
        }
        for (int i = 0; i < m; ++i) {
            const Hit& hit = hits[first + i];
            out.set(hit.x, hit.y, vec3(rgb[0][i], rgb[1][i], rgb[2][i]));
        }
    }
    return long(hits.size()) * 6;
}

#undef KIT_HALVES
