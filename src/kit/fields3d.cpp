// 3D fields on grids, and a mesh's error against the field it was meshed from: any function
// sampled on a grid (sample_grid), the peers' 3D metaballs (the same balls and bytes as
// ../shared/peers/mc3d.py), their distance, and mesh_error. Lab 05's inputs and its measure,
// not its tasks (those are reference/marching_cubes.cpp).
#include "kit/marching_cubes.hpp"

#include "kit/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <vector>

namespace kit {

vec3 grid_spacing(vec3 lo, vec3 hi, ivec3 n) { return (hi - lo) / vec3(max(n - 1, ivec3(1))); }

Grid3 sample_grid(const std::function<float(vec3)>& f, vec3 lo, vec3 hi, ivec3 n) {
    if (n.x < 1 || n.y < 1 || n.z < 1)
        throw std::invalid_argument("sample_grid: the size must be positive per axis");
    Grid3 g;
    g.nx = n.x, g.ny = n.y, g.nz = n.z;
    g.values.resize(size_t(n.x) * n.y * n.z);
    const dvec3 h = dvec3(grid_spacing(lo, hi, n));
    parallel_for(n.z, thread_count(0), [&](int z, int) {
        for (int y = 0; y < n.y; ++y)
            for (int x = 0; x < n.x; ++x)
                g.values[(size_t(z) * n.y + y) * n.x + x] = f(vec3(dvec3(lo) + h * dvec3(x, y, z)));
    });
    return g;
}

std::vector<Ball3> peers_balls3d(int count, std::uint64_t seed) {
    std::uint64_t state = seed;
    auto uniform = [&] {  // splitmix64, then (u64 >> 11) * 2^-53
        state += 0x9E3779B97F4A7C15ull;
        std::uint64_t z = state;
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        z ^= z >> 31;
        return double(z >> 11) * (1.0 / 9007199254740992.0);
    };
    std::vector<Ball3> balls;
    for (int i = 0; i < count; ++i) {
        Ball3 b;
        b.centre.x = 0.25 + 0.5 * uniform();
        b.centre.y = 0.25 + 0.5 * uniform();
        b.centre.z = 0.25 + 0.5 * uniform();
        b.r = 0.05 + 0.07 * uniform();
        balls.push_back(b);
    }
    return balls;
}

double metaball_field(const std::vector<Ball3>& balls, dvec3 p, dvec3* grad) {
    double f = 0;
    dvec3 g(0.0);
    for (const Ball3& b : balls) {
        dvec3 d = p - b.centre;
        double d2 = std::max(d.x * d.x + d.y * d.y + d.z * d.z, 1e-12);
        double t = b.r * b.r / d2;
        f += t;
        g += (-2.0 * t / d2) * d;
    }
    if (grad) *grad = g;
    return f;
}

Grid3 sample_metaballs3d(const std::vector<Ball3>& balls, int n) {
    if (n < 2) throw std::invalid_argument("sample_metaballs3d: n must be at least 2");
    Grid3 g;
    g.nx = g.ny = g.nz = n;
    g.values.resize(size_t(n) * n * n);
    std::vector<double> c(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) c[size_t(i)] = double(i) / double(n - 1);
    parallel_for(n, thread_count(0), [&](int z, int) {
        std::vector<double> acc(size_t(n) * n, 0.0);
        // As mc3d.py: per ball in order, f += r^2 / max((dz^2 + dy^2) + dx^2, 1e-12).
        for (const Ball3& b : balls) {
            const double rr = b.r * b.r;  // ISO C++ mode: no FMA contraction, as numpy
            double dz = c[size_t(z)] - b.centre.z, dz2 = dz * dz;
            for (int y = 0; y < n; ++y) {
                double dy = c[size_t(y)] - b.centre.y, zy = dz2 + dy * dy;
                for (int x = 0; x < n; ++x) {
                    double dx = c[size_t(x)] - b.centre.x;
                    acc[size_t(y) * n + x] += rr / std::max(zy + dx * dx, 1e-12);
                }
            }
        }
        for (size_t i = 0; i < acc.size(); ++i) g.values[size_t(z) * n * n + i] = float(acc[i]);
    });
    return g;
}

double metaball_distance(const std::vector<Ball3>& balls, dvec3 p0, double iso) {
    dvec3 p = p0;
    for (int i = 0; i < 8; ++i) {
        dvec3 g;
        double f = metaball_field(balls, p, &g);
        double g2 = glm::dot(g, g);
        if (!(g2 > 0)) break;
        p -= ((f - iso) / g2) * g;
    }
    return glm::length(p - p0);
}

MeshError mesh_error(const Mesh& mesh, const std::function<double(dvec3)>& distance) {
    MeshError e;
    const size_t nv = mesh.positions.size(), nt = mesh.triangles.size();
    std::vector<double> dv(nv), dc(nt);
    const int threads = thread_count(0), jobs = threads * 8;
    parallel_for(jobs, threads, [&](int j, int) {
        for (size_t i = nv * size_t(j) / size_t(jobs); i < nv * size_t(j + 1) / size_t(jobs); ++i)
            dv[i] = distance(dvec3(mesh.positions[i]));
        for (size_t t = nt * size_t(j) / size_t(jobs); t < nt * size_t(j + 1) / size_t(jobs); ++t) {
            const auto& tri = mesh.triangles[t];
            dvec3 c = (dvec3(mesh.positions[tri[0]]) + dvec3(mesh.positions[tri[1]]) +
                       dvec3(mesh.positions[tri[2]])) /
                      3.0;
            dc[t] = distance(c);
        }
    });
    e.triangle.resize(nt);
    for (size_t i = 0; i < nv; ++i)
        e.vertex_max = std::max(e.vertex_max, dv[i]), e.vertex_mean += dv[i];
    for (size_t t = 0; t < nt; ++t) {
        e.centroid_max = std::max(e.centroid_max, dc[t]), e.centroid_mean += dc[t];
        const auto& tri = mesh.triangles[t];
        e.triangle[t] = float(std::max({dc[t], dv[tri[0]], dv[tri[1]], dv[tri[2]]}));
    }
    if (nv) e.vertex_mean /= double(nv);
    if (nt) e.centroid_mean /= double(nt);
    return e;
}

}  // namespace kit
