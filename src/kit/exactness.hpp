// How good a distance is a field? Samples |grad f| (1 for an exact distance) and compares |f|
// with a brute-force distance to its zero set (a bound never exceeds it), in a box of space.
#pragma once

#include "kit/math.hpp"

#include <functional>

namespace kit {

struct Exactness {
    double grad_error_max = 0;  ///< max over samples of | |grad f| - 1 |
    double grad_error_p99 = 0;  ///< its 99th percentile (kinks of exact fields stay below)
    double over_max = 0;        ///< max of |f| - d_true: > 0 where f claims too much
    double under_max = 0;       ///< max of d_true - |f|: > 0 where f is only a bound
    long violations = 0;        ///< samples with |f| > d_true + tolerance: not a bound there
    long samples = 0;
    long non_finite = 0;     ///< samples where f was NaN or Inf
    double tolerance = 0;    ///< of the brute-force distance (its grid spacing)
    double ns_per_eval = 0;  ///< median time of one evaluation
    bool exact() const {
        return grad_error_p99 < 0.01 && violations == 0 && under_max <= tolerance;
    }
    bool bound() const { return violations == 0; }
};

/// Measures f in the box [lo, hi]: `samples` deterministic random points, a `grid`^3 grid for
/// the brute-force zero set (the distance to it is accurate to one grid spacing).
/// With `timed`, also measures ns_per_eval (reports only: tests never read a clock).
Exactness measure_exactness(const std::function<float(vec3)>& f, vec3 lo, vec3 hi,
                            int samples = 2000, int grid = 96, bool timed = false);

/// A deterministic uniform random number in [0, 1) (splitmix64), for reproducible samples.
/// (Inline: a test that draws random points links none of the measuring code.)
struct Random {
    unsigned long long state;
    explicit Random(unsigned long long seed) : state(seed) {}
    double next() {
        unsigned long long z = (state += 0x9e3779b97f4a7c15ULL);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        z ^= z >> 31;
        return double(z >> 11) * 0x1.0p-53;
    }
    vec3 in_box(vec3 lo, vec3 hi) {
        float x = float(next()), y = float(next()), z = float(next());
        return lo + (hi - lo) * vec3(x, y, z);
    }
};

}  // namespace kit
