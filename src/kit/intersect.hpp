// Exact ray-surface intersections in double: the t_true that tracers are measured against.
// Closed forms for spheres, boxes and planes; the torus by a safe march on its exact distance.
#pragma once

#include "kit/camera.hpp"
#include "kit/scene.hpp"

#include <limits>

namespace kit {

/// A ray in double; `dir` need not be unit length (t is a parameter: the point is origin + t dir).
struct RayD {
    dvec3 origin{0.0};
    dvec3 dir{0.0, 0.0, -1.0};
    dvec3 at(double t) const { return origin + t * dir; }
};
/// The float ray as it is (each component widened exactly), so t_true is for the same ray.
inline RayD to_double(const Ray& r) { return {dvec3(r.origin), dvec3(r.dir)}; }

inline constexpr double no_hit = std::numeric_limits<double>::infinity();

// Each returns the smallest t >= 0 at which the ray is on or inside the solid (0 when the
// origin is inside), or no_hit. t is a ray parameter: the point is origin + t * dir.
double intersect_sphere(const RayD& ray, double r);                    ///< centred at the origin
double intersect_box(const RayD& ray, dvec3 half_extents);             ///< centred at the origin
double intersect_plane(const RayD& ray, dvec3 normal, double offset);  ///< dot(p, n) + offset <= 0
double intersect_torus(const RayD& ray, double R, double r);           ///< around y, as sdTorus
double intersect_cylinder(const RayD& ray, double r, double h);  ///< capped, axis y, half-height h

/// The first hit of a scene tree: unions, translations, rotations and uniform scales of the
/// primitives. Other nodes (intersection, subtraction, smooth union, repetition) throw
/// std::invalid_argument naming the node: their exact intersection is not closed-form here.
double intersect_node(const Node& node, const RayD& ray);
/// True when intersect_node handles every node of the tree.
bool intersect_supported(const Node& node);

}  // namespace kit
