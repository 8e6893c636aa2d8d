// Exactness of a field: gradient length and lower-bound checks against a brute-force distance.
#include "kit/exactness.hpp"

#include "kit/measure.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace kit {

namespace {

// Points on the zero set: linear interpolation on every grid edge whose ends change sign.
std::vector<vec3> zero_set_points(const std::function<float(vec3)>& f, vec3 lo, vec3 hi, int n) {
    std::vector<float> v(size_t(n) * n * n);
    vec3 h = (hi - lo) / float(n - 1);
    auto at = [&](int i, int j, int k) -> float& { return v[(size_t(k) * n + j) * n + i]; };
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) at(i, j, k) = f(lo + h * vec3(i, j, k));
    std::vector<vec3> pts;
    const ivec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
                for (ivec3 a : axes) {
                    ivec3 q = ivec3(i, j, k) + a;
                    if (q.x >= n || q.y >= n || q.z >= n) continue;
                    float f0 = at(i, j, k), f1 = at(q.x, q.y, q.z);
                    if (!std::isfinite(f0) || !std::isfinite(f1) || (f0 > 0) == (f1 > 0)) continue;
                    float s = f0 / (f0 - f1);
                    pts.push_back(lo + h * (vec3(i, j, k) + s * vec3(a)));
                }
    return pts;
}

}  // namespace

Exactness measure_exactness(const std::function<float(vec3)>& f, vec3 lo, vec3 hi, int samples,
                            int grid, bool timed) {
    Exactness e;
    std::vector<vec3> surface = zero_set_points(f, lo, hi, grid);
    // The cloud of zero-set points lies on grid edges: the distance to it can exceed the true
    // distance by up to about one grid spacing (between the points of the cloud).
    e.tolerance = max_component(hi - lo) / double(grid - 1);
    Random rng(20240601);
    std::vector<vec3> points(samples);
    for (vec3& p : points) p = rng.in_box(lo, hi);

    std::vector<double> grad_errors;
    const float h = 1e-3f;
    for (vec3 p : points) {
        float d = f(p);
        ++e.samples;
        if (!std::isfinite(d)) {
            ++e.non_finite;
            continue;
        }
        vec3 g(f(p + vec3(h, 0, 0)) - f(p - vec3(h, 0, 0)),
               f(p + vec3(0, h, 0)) - f(p - vec3(0, h, 0)),
               f(p + vec3(0, 0, h)) - f(p - vec3(0, 0, h)));
        grad_errors.push_back(std::abs(double(length(g)) / (2.0 * h) - 1.0));
        if (surface.empty()) continue;
        double best = 1e30;
        for (vec3 s : surface) best = std::min(best, double(length(p - s)));
        double over = std::abs(double(d)) - best;
        e.over_max = std::max(e.over_max, over);
        e.under_max = std::max(e.under_max, -over);
        if (over > e.tolerance) ++e.violations;
    }
    if (!grad_errors.empty()) {
        std::sort(grad_errors.begin(), grad_errors.end());
        e.grad_error_max = grad_errors.back();
        e.grad_error_p99 = grad_errors[size_t(0.99 * double(grad_errors.size() - 1))];
    }
    if (!timed) return e;
    volatile float sink = 0;
    Timing t = time_runs([&] {
        float acc = 0;
        for (vec3 p : points) acc += f(p);
        sink = acc;
    });
    (void)sink;
    e.ns_per_eval = t.median_s * 1e9 / double(points.size());
    return e;
}

}  // namespace kit
