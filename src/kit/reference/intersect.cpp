// Exact ray-surface intersections in double (closed forms; the torus by a safe march on its
// exact distance), and the first hit of a scene tree, for measuring tracers against t_true.
#include "kit/intersect.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace kit {

namespace {

struct Interval {
    double lo = -no_hit, hi = no_hit;
    bool empty() const { return !(lo <= hi); }
};

/// The first t >= 0 of an interval of t where the ray is inside, or no_hit.
double first_inside(Interval in) {
    if (in.empty() || in.hi < 0) return no_hit;
    return std::max(in.lo, 0.0);
}

/// The t interval in which the ray is inside the sphere |p| <= r (empty when it never is).
Interval sphere_interval(const RayD& ray, double r) {
    double a = dot(ray.dir, ray.dir), b = dot(ray.origin, ray.dir),
           c = dot(ray.origin, ray.origin) - r * r;
    if (a == 0) return c <= 0 ? Interval{} : Interval{1, 0};
    double disc = b * b - a * c;
    if (disc < 0) return {1, 0};
    // The stable form of the quadratic's roots (no cancellation when b is large).
    double q = -(b + std::copysign(std::sqrt(disc), b));
    double t1 = q / a, t2 = q != 0 ? c / q : -b / a;
    return {std::min(t1, t2), std::max(t1, t2)};
}

/// The t interval of a slab |origin_i + t dir_i| <= h.
Interval slab(double o, double d, double h) {
    if (d == 0) return std::abs(o) <= h ? Interval{} : Interval{1, 0};
    double t1 = (-h - o) / d, t2 = (h - o) / d;
    return {std::min(t1, t2), std::max(t1, t2)};
}

Interval meet(Interval a, Interval b) { return {std::max(a.lo, b.lo), std::min(a.hi, b.hi)}; }

double sd_torus(dvec3 p, double R, double r) {
    double q = std::sqrt(p.x * p.x + p.z * p.z) - R;
    return std::sqrt(q * q + p.y * p.y) - r;
}

}  // namespace

double intersect_sphere(const RayD& ray, double r) { return first_inside(sphere_interval(ray, r)); }

double intersect_box(const RayD& ray, dvec3 b) {
    Interval in;
    for (int i = 0; i < 3; ++i) in = meet(in, slab(ray.origin[i], ray.dir[i], b[i]));
    return first_inside(in);
}

double intersect_plane(const RayD& ray, dvec3 n, double offset) {
    double f = dot(ray.origin, n) + offset, dn = dot(ray.dir, n);
    if (f <= 0) return 0;
    if (!(dn < 0)) return no_hit;
    return -f / dn;
}

double intersect_cylinder(const RayD& ray, double r, double h) {
    RayD flat{{ray.origin.x, 0.0, ray.origin.z}, {ray.dir.x, 0.0, ray.dir.z}};
    return first_inside(meet(sphere_interval(flat, r), slab(ray.origin.y, ray.dir.y, h)));
}

// Why a march and not the quartic: the closed-form quartic loses digits for rays that graze
// the tube. Stepping by the exact distance (in double) never crosses the surface, and it stops
// 1e-12 units before it: far below any float tracer's error.
double intersect_torus(const RayD& ray, double R, double r) {
    Interval bound = sphere_interval(ray, R + r);
    if (bound.empty() || bound.hi < 0) return no_hit;
    double speed = length(ray.dir);
    if (speed == 0) return sd_torus(ray.origin, R, r) <= 0 ? 0 : no_hit;
    double t = std::max(bound.lo, 0.0);
    for (int i = 0; i < 1000000 && t <= bound.hi; ++i) {
        double d = sd_torus(ray.at(t), R, r);
        if (d < 1e-12) return t;
        t += d / speed;
    }
    return no_hit;
}

bool intersect_supported(const Node& n) {
    switch (n.kind) {
    case NodeKind::intersection:
    case NodeKind::subtraction:
    case NodeKind::repeat:
    case NodeKind::expression: return false;
    case NodeKind::smooth_union:
        if (n.s > 0 && n.children.size() > 1) return false;
        break;
    default: break;
    }
    for (const Node& c : n.children)
        if (!intersect_supported(c)) return false;
    return true;
}

double intersect_node(const Node& n, const RayD& ray) {
    auto children = [&](const RayD& r) {
        double t = no_hit;
        for (const Node& c : n.children) t = std::min(t, intersect_node(c, r));
        return t;
    };
    switch (n.kind) {
    case NodeKind::sphere: return intersect_sphere(ray, n.s);
    case NodeKind::box: return intersect_box(ray, dvec3(n.v));
    case NodeKind::torus: return intersect_torus(ray, n.v.x, n.v.y);
    case NodeKind::cylinder: return intersect_cylinder(ray, n.v.x, n.v.y);
    case NodeKind::plane: return intersect_plane(ray, dvec3(n.v), n.s);
    case NodeKind::union_: return children(ray);
    case NodeKind::smooth_union:
        if (n.s > 0 && n.children.size() > 1) break;
        return children(ray);
    case NodeKind::translate: return children({ray.origin - dvec3(n.v), ray.dir});
    case NodeKind::rotate: {
        glm::dmat3 object_from_world = glm::transpose(glm::dmat3(n.rotation));
        return children({object_from_world * ray.origin, object_from_world * ray.dir});
    }
    case NodeKind::scale: return children({ray.origin / double(n.s), ray.dir / double(n.s)});
    default: break;
    }
    throw std::invalid_argument(std::string("intersect_node: no exact intersection for '") +
                                node_keyword(n.kind) +
                                "' nodes (use unions, transforms and primitives only)");
}

}  // namespace kit
