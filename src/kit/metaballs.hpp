// The 2D metaball field f(p) = sum r^2 / max(|p - c|^2, 1e-12) (finite at a centre, as the
// peers' field2d.py), the built-in ball sets, sampling onto a grid, and the true iso-line.
#pragma once

#include "kit/grid.hpp"
#include "kit/math.hpp"

#include <functional>
#include <string>
#include <vector>

namespace kit {

/// One ball: centre and radius (domain units), in double like the peers' reference field.
struct Ball {
    dvec2 c{0.0};
    double r = 0;
};

/// The clamp of the squared distance that keeps f finite at a centre (the peers' 1e-12).
inline constexpr double metaball_min_d2 = 1e-12;

/// Throws std::invalid_argument naming the ball if a radius is negative or not finite, or a
/// centre is not finite.
void validate_balls(const std::vector<Ball>& balls);
/// f(p), summed in ball order exactly as field2d.py: f += (r*r) / max(dy*dy + dx*dx, 1e-12).
double metaball_field(const std::vector<Ball>& balls, dvec2 p);
/// grad f(p) (analytic; zero inside the clamp radius).
dvec2 metaball_gradient(const std::vector<Ball>& balls, dvec2 p);

/// The peers' 8 balls (splitmix64 seed 20240601, /work/shared/peers/README.md), exactly.
std::vector<Ball> peers_balls();
/// Names of the built-in ball sets: "trio" (default), "peers", "pair", "single", "tiny".
std::vector<std::string> builtin_ball_set_names();
std::string builtin_ball_set_description(const std::string& name);
/// A built-in set (all in the unit square); throws std::invalid_argument listing the names.
std::vector<Ball> builtin_ball_set(const std::string& name);

/// The field sampled at the grid corners x = lo + (hi - lo) * (ix / (n - 1)) (so with lo = 0,
/// hi = 1 exactly the peers' x = ix/(N-1)), n x n corners, on all cores. Throws
/// std::invalid_argument for n < 2 or bad balls.
Grid2 sample_metaballs(const std::vector<Ball>& balls, int n, dvec2 lo = dvec2(0.0),
                       dvec2 hi = dvec2(1.0));
/// Any field sampled the same way (n x n corners, rows in parallel).
Grid2 sample_field(const std::function<double(dvec2)>& f, int n, dvec2 lo = dvec2(0.0),
                   dvec2 hi = dvec2(1.0));
/// The bilinear interpolant of a grid whose corners span [lo, hi] (clamped outside): at one
/// point, without copying the grid (a grid of at least 2 x 2 corners).
double bilinear_at(const Grid2& g, dvec2 lo, dvec2 hi, dvec2 p);
/// The same as a function; it holds one copy of the grid, shared by its copies.
std::function<double(dvec2)> bilinear_field(const Grid2& g, dvec2 lo = dvec2(0.0),
                                            dvec2 hi = dvec2(1.0));

/// Newton projection onto f = iso along the gradient, x <- x - (f - iso) grad / |grad|^2
/// (each step at most max_step long, at least 8 and at most 64 steps, stopping when
/// |f - iso| < 1e-13 iso). Returns the foot point; `converged` says whether it got there.
dvec2 project_to_iso(const std::vector<Ball>& balls, dvec2 p, double iso, double max_step,
                     bool* converged = nullptr);

/// The error of contour points against the true iso-line: distances to the projections.
struct IsoError {
    double max = 0, mean = 0;
    long points = 0, not_converged = 0;
};
IsoError iso_distance(const std::vector<Ball>& balls, const std::vector<dvec2>& points, double iso,
                      double max_step);

}  // namespace kit
