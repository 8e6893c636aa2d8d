// Lab 03 — gradient normals: the graded tests. Each test calls one task's function only; the
// fields come from the engine and the exact normals from its automatic differentiation
// (kit/gradient.hpp), so an unfinished task fails exactly its own tests.
#include "lab03.hpp"

#include "kit/gradient.hpp"
#include "kit/exactness.hpp"
#include "kit/scene.hpp"
#include "kit/scenes.hpp"
#include "kit/sdf.hpp"

#include "grading/catch.hpp"

#include "grading/check.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

using namespace lab03;

namespace {
// Your functions, their parameters named as in lab03.hpp.
const auto normal_central_ = KIT_FN(lab03::normal_central, "f", "p", "h");
const auto normal_forward_ = KIT_FN(lab03::normal_forward, "f", "p", "h");
const auto normal_tetrahedron_ = KIT_FN(lab03::normal_tetrahedron, "f", "p", "h");
template <class F> Sdf labelled(std::string label, F f) {
    return kit_check::labelled<float(vec3)>(std::move(label), f);
}
/// The angle between a normal and the exact one, named after the call that gave it.
kit_check::Called<double> angle_to(const kit_check::Called<Normal>& n, dvec3 exact) {
    return {n.value ? kit::angle_deg(dvec3(*n.value), exact) : NAN,
            n.call + " = " + kit_check::show(n.value) + ": its angle in degrees to the exact " +
                kit_check::show(exact)};
}
#define REQUIRE_NORMAL(n) REQUIRE_SAYS((n).value.has_value(), n, "a normal")
#define CHECK_NO_NORMAL(call)                                                                      \
    do {                                                                                           \
        auto n_ = (call);                                                                          \
        CHECK_SAYS(!n_.value.has_value(), n_, "none (no direction)");                              \
    } while (0)
constexpr float kH = 1e-3f;  // the step of the accuracy tests
// Tolerances in degrees, from the error model at h = 1e-3 on shapes of size ~1, |p| <= 3:
// rounding ~ eps |p| / h = 1.2e-7 * 3 / 1e-3 = 3.6e-4 rad = 0.02 deg; central and tetrahedron
// truncation ~ h^2 = 1e-6 rad, forward and tetrahedron ~ h / 2 = 5e-4 rad = 0.03 deg. A wrong
// formula (a sign, a swapped axis, a missing term) is off by degrees.
constexpr double kCentralTolDeg = 0.05, kForwardTolDeg = 0.12;
// Normalising in float leaves |n| within a few ulps of 1: 1e-6 is about 8 ulps.
constexpr double kUnitTol = 1e-6;

// Counts the calls of a field, to check how many evaluations a method makes.
struct Counting {
    Sdf f;
    int* calls;
    float operator()(vec3 p) const { return ++*calls, f(p); }
};
Sdf counting(Sdf f, int* calls) {
    return labelled(kit_check::show(f) + ", its calls counted", Counting{f, calls});
}

struct Probe {
    const char* name;
    kit::Node shape;
    vec3 p;  // on (or within 1e-3 of) the surface, away from edges
};
std::vector<Probe> primitives() {
    using namespace kit;
    return {{"sphere r=1", sphere(1.0f), normalize(vec3(1, 2, -2))},
            {"box face", box({0.8f, 0.5f, 0.6f}), {0.3f, 0.5f, -0.1f}},
            {"torus", torus(1.0f, 0.3f), {1.0f + 0.3f * 0.6f, 0.3f * 0.8f, 0.0f}},
            {"cylinder side", cylinder(0.5f, 1.0f), {0.3f, 0.2f, 0.4f}},
            {"cylinder cap", cylinder(0.5f, 1.0f), {0.1f, 1.0f, -0.2f}},
            {"classic scene, torus", builtin_scene("classic").root, {2.2f - 1.35f, 0.0f, 0.0f}}};
}

kit_check::Called<double> error_deg(const kit_check::Called<Normal>& n, const kit::Node& shape,
                                    vec3 p) {
    std::optional<vec3> exact = kit::exact_normal(kit::Program(shape), p);
    REQUIRE(exact);  // the engine's: always there at these probes
    REQUIRE_NORMAL(n);
    return angle_to(n, dvec3(*exact));
}

// A few points on and near the surfaces of the classic scene.
std::vector<vec3> scene_points() {
    kit::Random rng(5);
    std::vector<vec3> ps;
    for (int i = 0; i < 200; ++i)
        ps.push_back(rng.in_box(vec3(-3.5f, -1.5f, -1.5f), vec3(3.5f, 1.5f, 1.5f)));
    return ps;
}

const Sdf sphere_at_origin =
    labelled("the unit sphere sdSphere(p, 1)", [](vec3 p) { return kit::sdf::sdSphere(p, 1.0f); });
// Metaballs: 1 - sum r^2 / |p - c|^2, not a distance (|grad f| is far from 1).
auto metaballs = [](auto p) {
    auto d1 = p - vec3(-0.5f, 0, 0), d2 = p - vec3(0.6f, 0.2f, 0);
    return 1.0f - 0.36f / dot(d1, d1) - 0.25f / dot(d2, d2);
};
const vec3 kFar(1e4f, 0, 0);  // a unit sphere 1e4 units from the origin
const Sdf far_sphere = labelled("a unit sphere at (1e4, 0, 0)",
                                [](vec3 p) { return kit::sdf::sdSphere(p - kFar, 1.0f); });
}  // namespace

// ---------------------------------------------------------------------------------------------
// lab03.t1 central differences
// ---------------------------------------------------------------------------------------------

TEST_CASE("lab03.t1 normal_central of each primitive matches the exact normal",
          "[lab03][t1][points=3]") {
    for (const Probe& pr : primitives()) {
        kit::Program prog(pr.shape);
        auto n = normal_central_(labelled(pr.name, prog), pr.p, kH);
        CHECK_LT(error_deg(n, pr.shape, pr.p), kCentralTolDeg);
    }
}

TEST_CASE("lab03.t1 normal_central gives unit vectors", "[lab03][t1][points=1]") {
    Sdf prog = labelled("the classic scene", kit::Program(kit::builtin_scene("classic").root));
    for (vec3 p : scene_points()) {
        auto n = normal_central_(prog, p, kH);
        REQUIRE_NORMAL(n);
        CHECK_NEAR(kit_check::Called<float>({length(*n.value), n.call + ": its length"}), 1.0,
                   kUnitTol);
    }
}

TEST_CASE("lab03.t1 normal_central has no axis bias: mirror and permutation symmetric",
          "[lab03][t1][points=2]") {
    // f(-p) = f(p) exactly for a sphere at the origin, so central differences must give
    // n(-p) = -n(p) exactly, and equal components on the diagonal.
    for (vec3 p : {vec3(0.6f, 0.0f, 0.8f), vec3(-0.2f, 0.9f, 0.3f), vec3(0.577f)}) {
        auto a = normal_central_(sphere_at_origin, p, 1e-2f),
             b = normal_central_(sphere_at_origin, -p, 1e-2f);
        REQUIRE_NORMAL(a);
        REQUIRE_NORMAL(b);
        CHECK_SAYS(*a.value == -*b.value, a, "minus " + b.call + " = " + kit_check::show(b.value));
    }
    auto d = normal_central_(sphere_at_origin, vec3(0.577f), 1e-2f);
    REQUIRE_NORMAL(d);
    // Equal up to the order of a float sum in length(): 1e-6 is a few ulps.
    CHECK_NEAR(PART(d, value().x), d->value().y, 1e-6);
    CHECK_NEAR(PART(d, value().y), d->value().z, 1e-6);
}

TEST_CASE("lab03.t1 normal_central evaluates f exactly 6 times", "[lab03][t1][points=2]") {
    int calls = 0;
    auto n = normal_central_(counting(sphere_at_origin, &calls), vec3(0, 1, 0), kH);
    CHECK_EQ(kit_check::Called<int>({calls, n.call + ": the calls of f"}), 6);
    REQUIRE_NORMAL(n);
}

TEST_CASE("lab03.t1 stiff: no direction at a sphere's centre, below float resolution, for NaN, and "
          "h <= 0 is an error",
          "[lab03][t1][points=3]") {
    // The centre: f(c + h e) = f(c - h e) on every axis, the gradient is 0.
    CHECK_NO_NORMAL(normal_central_(sphere_at_origin, vec3(0.0f), kH));
    // h = 1e-9 is below half an ulp of 1 (6e-8): p + h e_x rounds to p, every difference is 0.
    CHECK_NO_NORMAL(normal_central_(sphere_at_origin, vec3(1, 0, 0), 1e-9f));
    CHECK_NO_NORMAL(
        normal_central_(labelled("f(p) = NaN", [](vec3) { return NAN; }), vec3(1, 0, 0), kH));
    float inf = std::numeric_limits<float>::infinity();  // an empty scene: inf - inf = NaN
    CHECK_NO_NORMAL(normal_central_(labelled("f(p) = +infinity", [=](vec3) { return inf; }),
                                    vec3(1, 0, 0), kH));
    CHECK_REFUSES(normal_central_(sphere_at_origin, vec3(1, 0, 0), 0.0f), std::invalid_argument);
    CHECK_REFUSES(normal_central_(sphere_at_origin, vec3(1, 0, 0), -1e-3f), std::invalid_argument);
    CHECK_REFUSES(normal_central_(sphere_at_origin, vec3(1, 0, 0), NAN), std::invalid_argument);
}

TEST_CASE("lab03.t1 stiff: box edges and corners, 1e4 from the origin, metaballs",
          "[lab03][t1][points=2]") {
    const Sdf cube =
        labelled("the cube sdBox(p, 0.75)", [](vec3 p) { return kit::sdf::sdBox(p, vec3(0.75f)); });
    // On an edge and on a corner the gradient jumps: the estimate is a unit vector between
    // the faces (here exactly the bisector), never NaN.
    auto e = normal_central_(cube, vec3(0.75f, 0.75f, 0.1f), kH);
    REQUIRE_NORMAL(e);
    CHECK_LT(angle_to(e, glm::normalize(dvec3(1, 1, 0))), 1e-3);
    auto c = normal_central_(cube, vec3(0.75f), kH);
    REQUIRE_NORMAL(c);
    CHECK_LT(angle_to(c, glm::normalize(dvec3(1, 1, 1))), 1e-3);
    // 1e4 from the origin floats are 1e-3 apart: h must grow with |p|. With the balanced step
    // (kit::step_for_point: (eps |p|)^(1/3) = 0.11) the error is ~0.4 degrees; allow 2.
    vec3 p = kFar + normalize(vec3(1, 1, 0));
    float h = kit::step_for_point(kit::FdMethod::central, p);
    auto far = normal_central_(far_sphere, p, h);
    REQUIRE_NORMAL(far);
    CHECK_LT(angle_to(far, glm::normalize(dvec3(p) - dvec3(kFar))), 2.0);
    // Metaballs are not distances, but the direction of the gradient is still the normal.
    vec3 q(0.1f, 0.5f, 0.3f);
    auto m = normal_central_(labelled("metaballs 1 - 0.36 / |p - (-0.5, 0, 0)|^2 - 0.25 / "
                                      "|p - (0.6, 0.2, 0)|^2",
                                      [](vec3 p) { return metaballs(p); }),
                             q, kH);
    REQUIRE_NORMAL(m);
    CHECK_LT(angle_to(m, dvec3(glm::normalize(kit::gradient(metaballs, q).d))), kCentralTolDeg);
}

// ---------------------------------------------------------------------------------------------
// lab03.t2 forward differences
// ---------------------------------------------------------------------------------------------

TEST_CASE("lab03.t2 normal_forward of each primitive matches the exact normal",
          "[lab03][t2][points=3]") {
    for (const Probe& pr : primitives()) {
        kit::Program prog(pr.shape);
        auto n = normal_forward_(labelled(pr.name, prog), pr.p, kH);
        CHECK_LT(error_deg(n, pr.shape, pr.p), kForwardTolDeg);
    }
}

TEST_CASE("lab03.t2 normal_forward gives unit vectors with 4 evaluations",
          "[lab03][t2][points=2]") {
    Sdf prog = labelled("the classic scene", kit::Program(kit::builtin_scene("classic").root));
    for (vec3 p : scene_points()) {
        int calls = 0;
        auto n = normal_forward_(counting(prog, &calls), p, kH);
        CHECK_EQ(kit_check::Called<int>({calls, n.call + ": the calls of f"}), 4);
        REQUIRE_NORMAL(n);
        CHECK_NEAR(kit_check::Called<float>({length(*n.value), n.call + ": its length"}), 1.0,
                   kUnitTol);
    }
}

TEST_CASE("lab03.t2 stiff: below float resolution, NaN, h <= 0, and at a sphere's centre a "
          "(biased) unit vector",
          "[lab03][t2][points=2]") {
    CHECK_NO_NORMAL(normal_forward_(sphere_at_origin, vec3(1, 0, 0), 1e-9f));
    CHECK_NO_NORMAL(
        normal_forward_(labelled("f(p) = NaN", [](vec3) { return NAN; }), vec3(1, 0, 0), kH));
    CHECK_REFUSES(normal_forward_(sphere_at_origin, vec3(1, 0, 0), 0.0f), std::invalid_argument);
    CHECK_REFUSES(normal_forward_(sphere_at_origin, vec3(1, 0, 0), INFINITY),
                  std::invalid_argument);
    // At the centre every forward difference is +h: forward differences see the direction
    // (1, 1, 1), an artefact of stepping only towards +x, +y, +z (central ones see nothing).
    auto c = normal_forward_(sphere_at_origin, vec3(0.0f), kH);
    REQUIRE_NORMAL(c);
    CHECK_LT(angle_to(c, glm::normalize(dvec3(1))), 1e-3);
}

// ---------------------------------------------------------------------------------------------
// lab03.x1 the tetrahedron technique
// ---------------------------------------------------------------------------------------------

TEST_CASE("lab03.x1 normal_tetrahedron of each primitive matches the exact normal",
          "[lab03][x1][points=2]") {
    for (const Probe& pr : primitives()) {
        kit::Program prog(pr.shape);
        auto n = normal_tetrahedron_(labelled(pr.name, prog), pr.p, kH);
        // The four corners share k.x k.y k.z = 1, so the off-diagonal curvature leaves an O(h)
        // term, as for forward differences (but with no axis favoured): the same tolerance.
        CHECK_LT(error_deg(n, pr.shape, pr.p), kForwardTolDeg);
        CHECK_NEAR(kit_check::Called<float>({length(*n.value), n.call + ": its length"}), 1.0,
                   kUnitTol);
    }
}

TEST_CASE("lab03.x1 normal_tetrahedron uses 4 evaluations and has no axis bias",
          "[lab03][x1][points=2]") {
    int calls = 0;
    auto n = normal_tetrahedron_(counting(sphere_at_origin, &calls), vec3(0, 0, 1), kH);
    CHECK_EQ(kit_check::Called<int>({calls, n.call + ": the calls of f"}), 4);
    REQUIRE_NORMAL(n);
    // At a sphere's centre the four corners are equally far: no direction (forward
    // differences would answer (1, 1, 1)).
    CHECK_NO_NORMAL(normal_tetrahedron_(sphere_at_origin, vec3(0.0f), kH));
    CHECK_NO_NORMAL(normal_tetrahedron_(sphere_at_origin, vec3(1, 0, 0), 1e-9f));
    CHECK_NO_NORMAL(
        normal_tetrahedron_(labelled("f(p) = NaN", [](vec3) { return NAN; }), vec3(1, 0, 0), kH));
    CHECK_REFUSES(normal_tetrahedron_(sphere_at_origin, vec3(1, 0, 0), 0.0f),
                  std::invalid_argument);
}
