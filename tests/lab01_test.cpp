// Lab 01 — SDF modeling: the graded tests. Each test exercises one task only (the shapes the
// CSG, transform and blend tests need come from the engine), so an unfinished task fails
// exactly its own tests.
#include "lab01.hpp"

#include "kit/exactness.hpp"
#include "kit/sdf.hpp"

#include "grading/catch.hpp"

#include "grading/check.hpp"

#include <cmath>
#include <stdexcept>

using namespace lab01;

namespace {
// Analytic values are O(1) and a formula takes a few float operations: 1e-6 is a few ulps of
// slack, tight enough that any wrong formula fails.
constexpr float kTol = 1e-6f;
// Exactness is measured with central differences (h = 1e-3) in float: the gradient length of
// an exact field is 1 within about 1e-3; a bound's error is 1e-1 or more.
constexpr double kGradTol = 0.01;
const vec3 kLo(-2.0f), kHi(2.0f);

float engine_sphere(vec3 p) { return kit::sdf::sdSphere(p, 1.0f); }
float engine_box(vec3 p) { return kit::sdf::sdBox(p, vec3(0.6f, 0.8f, 0.5f)); }

// Your functions, their parameters named as in lab01.hpp.
const auto sdSphere_ = KIT_FN(sdSphere, "p", "r");
const auto sdBox_ = KIT_FN(sdBox, "p", "b");
const auto sdTorus_ = KIT_FN(sdTorus, "p", "t");
const auto sdCylinder_ = KIT_FN(sdCylinder, "p", "r", "h");
const auto opUnion_ = KIT_FN(opUnion, "a", "b");
const auto opIntersection_ = KIT_FN(opIntersection, "a", "b");
const auto opSubtraction_ = KIT_FN(opSubtraction, "a", "b");
const auto opRigid_ = KIT_FN(opRigid, "p", "R", "t");
const auto opScale_ = KIT_FN(opScale, "p", "s", "sdf");
const auto opRepeat_ = KIT_FN(opRepeat, "p", "c");
const auto opSmoothUnion_ = KIT_FN(opSmoothUnion, "a", "b", "k");

/// The exactness of a field as a value a failure can show.
kit_check::Called<std::string> exactness(const char* what, const kit::Exactness& e) {
    return {"p99 | |grad f| - 1 | = " + kit_check::text(e.grad_error_p99) + ", " +
                std::to_string(e.violations) + " of " + std::to_string(e.samples) +
                " samples claiming more than the true distance (worst by " +
                kit_check::text(e.over_max) + ")",
            std::string("the field ") + what + " over [-2, 2]^3"};
}
#define CHECK_EXACT(what, e)                                                                       \
    CHECK_SAYS((e).grad_error_p99 < kGradTol && (e).violations == 0, exactness(what, e),           \
               "an exact distance: p99 | |grad f| - 1 | < 0.01, no sample claiming more")
#define CHECK_BOUND(what, e)                                                                       \
    CHECK_SAYS((e).violations == 0, exactness(what, e), "a bound: no sample claiming more")
}  // namespace

// ---------------------------------------------------------------------------------------------
// lab01.t1 primitives
// ---------------------------------------------------------------------------------------------

TEST_CASE("lab01.t1 sdSphere is the distance to a sphere", "[lab01][t1][points=2]") {
    CHECK_NEAR(sdSphere_({3, 0, 0}, 1.0f), 2.0, kTol);
    CHECK_NEAR(sdSphere_({0, 0.5f, 0}, 0.5f), 0.0, kTol);
    CHECK_NEAR(sdSphere_({0, 0, -0.25f}, 1.0f), -0.75, kTol);
    CHECK_NEAR(sdSphere_({0, 0, 0}, 2.0f), -2.0, kTol);
    CHECK_NEAR(sdSphere_({3, 4, 0}, 0.0f), 5.0, kTol);  // radius 0: a point
    auto nan_point = sdSphere_(vec3(NAN), 1.0f);        // a NaN point has no distance: say so (NaN)
    CHECK_SAYS(std::isnan(nan_point.value), nan_point, "NaN");
}

TEST_CASE("lab01.t1 sdBox is exact outside faces, edges and corners, and inside",
          "[lab01][t1][points=3]") {
    vec3 b(1.0f, 0.5f, 2.0f);
    CHECK_NEAR(sdBox_({3, 0, 0}, b), 2.0, kTol);                // off a face
    CHECK_NEAR(sdBox_({2, 1.5f, 0}, b), std::sqrt(2.0), kTol);  // off an edge
    CHECK_NEAR(sdBox_({2, 1.5f, 3}, b), std::sqrt(3.0), kTol);  // off a corner
    CHECK_NEAR(sdBox_({0.5f, 0, 0}, b), -0.5, kTol);            // inside: nearest face
    CHECK_NEAR(sdBox_({0, 0, 0}, b), -0.5, kTol);
    CHECK_NEAR(sdBox_({1, 0, 0}, b), 0.0, kTol);
    CHECK_NEAR(sdBox_({0, 2, 0}, vec3(0.0f)), 2.0, kTol);  // zero size: a point
}

TEST_CASE("lab01.t1 sdTorus is the distance to a ring around y", "[lab01][t1][points=2]") {
    vec2 t(1.0f, 0.25f);
    CHECK_NEAR(sdTorus_({1.5f, 0, 0}, t), 0.25, kTol);
    CHECK_NEAR(sdTorus_({0, 0, -1}, t), -0.25, kTol);               // in the tube's core
    CHECK_NEAR(sdTorus_({0, 0, 0}, t), 0.75, kTol);                 // the hole's centre
    CHECK_NEAR(sdTorus_({1, 1, 0}, t), 0.75, kTol);                 // above the core
    CHECK_NEAR(sdTorus_({0, 1, 0}, {1, 0}), std::sqrt(2.0), kTol);  // a circle
}

TEST_CASE("lab01.t1 sdCylinder is capped, along y", "[lab01][t1][points=2]") {
    CHECK_NEAR(sdCylinder_({0, 3, 0}, 0.5f, 1.0f), 2.0, kTol);  // above the cap
    CHECK_NEAR(sdCylinder_({2, 0, 0}, 0.5f, 1.0f), 1.5, kTol);  // beside the side
    CHECK_NEAR(sdCylinder_({0, 0, 1.5f}, 0.5f, 1.0f), 1.0, kTol);
    CHECK_NEAR(sdCylinder_({1.5f, 2, 0}, 0.5f, 1.0f), std::sqrt(2.0), kTol);  // rim
    CHECK_NEAR(sdCylinder_({0, 0.8f, 0}, 0.5f, 1.0f), -0.2, kTol);            // inside, near cap
    CHECK_NEAR(sdCylinder_({0, 0, 0}, 0.5f, 1.0f), -0.5, kTol);
}

TEST_CASE("lab01.t1 the primitives are exact distances (|grad f| = 1, never too far)",
          "[lab01][t1][points=1]") {
    auto check = [](const char* what, Sdf f) {
        CHECK_EXACT(what, kit::measure_exactness(f, kLo, kHi, 600, 40));
    };
    check("sdSphere(p, r = 1)", [](vec3 p) { return sdSphere(p, 1.0f); });
    check("sdBox(p, b = (0.8, 0.5, 1.1))", [](vec3 p) { return sdBox(p, {0.8f, 0.5f, 1.1f}); });
    check("sdTorus(p, t = (1, 0.3))", [](vec3 p) { return sdTorus(p, {1.0f, 0.3f}); });
    check("sdCylinder(p, r = 0.6, h = 0.9)", [](vec3 p) { return sdCylinder(p, 0.6f, 0.9f); });
}

// ---------------------------------------------------------------------------------------------
// lab01.t2 CSG
// ---------------------------------------------------------------------------------------------

TEST_CASE("lab01.t2 union, intersection and subtraction of two distances",
          "[lab01][t2][points=3]") {
    CHECK_EQ(opUnion_(0.3f, -0.2f), -0.2f);
    CHECK_EQ(opUnion_(2.0f, 1.0f), 1.0f);
    CHECK_EQ(opIntersection_(0.3f, -0.2f), 0.3f);
    CHECK_EQ(opIntersection_(-1.0f, -0.5f), -0.5f);
    CHECK_EQ(opSubtraction_(-0.5f, 0.2f), -0.2f);  // in a, 0.2 outside b: inside, 0.2 from the cut
    CHECK_EQ(opSubtraction_(-0.5f, -0.2f), 0.2f);  // in a and in b: cut away
    CHECK_EQ(opSubtraction_(0.4f, -1.0f), 1.0f);
    float inf = std::numeric_limits<float>::infinity();
    CHECK_EQ(opUnion_(inf, 1.0f), 1.0f);  // an empty shape changes nothing
}

TEST_CASE("lab01.t2 CSG keeps a bound: never more than the true distance",
          "[lab01][t2][points=3]") {
    auto check = [](const char* what, Sdf f) {
        CHECK_BOUND(what, kit::measure_exactness(f, kLo, kHi, 600, 40));
    };
    auto moved = [](vec3 p) { return engine_box(p - vec3(0.7f, 0, 0)); };
    check("opUnion(a, b) of a = the unit sphere, b = a box (0.6, 0.8, 0.5) at (0.7, 0, 0)",
          [&](vec3 p) { return opUnion(engine_sphere(p), moved(p)); });
    check("opIntersection(a, b) of the same",
          [&](vec3 p) { return opIntersection(engine_sphere(p), moved(p)); });
    check("opSubtraction(a, b) of the same",
          [&](vec3 p) { return opSubtraction(engine_sphere(p), moved(p)); });
}

// ---------------------------------------------------------------------------------------------
// lab01.t3 transforms
// ---------------------------------------------------------------------------------------------

TEST_CASE("lab01.t3 opRigid undoes a translation and a rotation", "[lab01][t3][points=3]") {
    mat3 I(1.0f);
    auto q = opRigid_({1, 2, 3}, I, {1, 1, 1});
    CHECK_NEAR(PART(q, x), 0.0, kTol);
    CHECK_NEAR(PART(q, y), 1.0, kTol);
    CHECK_NEAR(PART(q, z), 2.0, kTol);
    // world_from_object rotates +x onto +y (90 degrees about z), then moves by (0, 0, 5).
    mat3 R(vec3(0, 1, 0), vec3(-1, 0, 0), vec3(0, 0, 1));  // columns: images of x, y, z
    auto o = opRigid_(R * vec3(2, 0, 0) + vec3(0, 0, 5), R, {0, 0, 5});
    CHECK_NEAR(PART(o, x), 2.0, kTol);
    CHECK_NEAR(PART(o, y), 0.0, kTol);
    CHECK_NEAR(PART(o, z), 0.0, kTol);
    // A placed box stays an exact distance.
    kit::Exactness e = kit::measure_exactness(
        [&](vec3 p) {
            return engine_box(opRigid(p, R, {0.2f, -0.3f, 0.1f}));
        },
        kLo, kHi, 600, 40);
    CHECK_EXACT("sdBox(opRigid(p, R, t = (0.2, -0.3, 0.1)), b = (0.6, 0.8, 0.5)), R as above", e);
}

TEST_CASE("lab01.t3 a sphere placed 1e4 and 1e6 away is as exact as float allows",
          "[lab01][t3][points=1]") {
    // A point far away is rounded to the float lattice; opRigid's p - t is then exact, so the
    // distance is off by at most about the lattice spacing (one float ulp at D) — and no more.
    kit::Random rng(11);
    for (double D : {1e4, 1e6}) {
        vec3 c(float(D), 0.0f, 0.0f);
        double spacing = double(std::nextafter(float(D), INFINITY)) - D;
        for (int i = 0; i < 200; ++i) {
            glm::dvec3 p_true = glm::dvec3(c) + glm::dvec3(rng.in_box(vec3(-2), vec3(2)));
            double exact = glm::length(p_true - glm::dvec3(c)) - 1.0;
            auto q = opRigid_(vec3(p_true), mat3(1.0f), c);
            kit_check::Called<double> got{kit::sdf::sdSphere(q.value, 1.0f),
                                          "sdSphere(" + q.call + " = " + kit_check::show(q.value) +
                                              ", r = 1) (the engine's sphere)"};
            REQUIRE_NEAR(got, exact, spacing);  // the float spacing at D
        }
    }
}

TEST_CASE("lab01.t3 opScale scales the distance back (exact), and refuses s <= 0",
          "[lab01][t3][points=3]") {
    Sdf sphere = kit_check::labelled<float(vec3)>("the unit sphere sdSphere(p, 1)", engine_sphere);
    CHECK_NEAR(opScale_({3, 0, 0}, 2.0f, sphere), 1.0, kTol);
    CHECK_NEAR(opScale_({0, 0, 0}, 2.0f, sphere), -2.0, kTol);
    CHECK_NEAR(opScale_({0, 0.5f, 0}, 0.25f, sphere), 0.25, kTol);
    kit::Exactness e = kit::measure_exactness(
        [&](vec3 p) { return opScale(p, 1.7f, [](vec3 q) { return engine_box(q); }); }, kLo, kHi,
        600, 40);
    CHECK_EXACT("opScale(p, s = 1.7, sdf = a box (0.6, 0.8, 0.5))", e);
    CHECK_REFUSES(opScale_({1, 0, 0}, 0.0f, sphere), std::invalid_argument);
    CHECK_REFUSES(opScale_({1, 0, 0}, -1.0f, sphere), std::invalid_argument);
}

TEST_CASE("lab01.t3 opRepeat folds space into one cell, and refuses a zero period",
          "[lab01][t3][points=3]") {
    vec3 c(1.0f, 2.0f, 0.5f);
    auto q = opRepeat_({1.2f, 0.0f, 0.0f}, c);
    CHECK_NEAR(PART(q, x), 0.2, 1e-6);
    q = opRepeat_({-0.4f, 3.5f, 0.3f}, c);
    CHECK_NEAR(PART(q, x), -0.4, 1e-6);
    CHECK_NEAR(PART(q, y), -0.5, 1e-6);
    CHECK_NEAR(PART(q, z), -0.2, 1e-6);
    kit::Random rng(3);
    for (int i = 0; i < 200; ++i) {
        vec3 p = rng.in_box(vec3(-50), vec3(50));
        auto r = opRepeat_(p, c);
        REQUIRE_SAYS(glm::all(glm::lessThanEqual(abs(r.value), c * 0.5f + 1e-4f)), r,
                     "a point in the cell |q| <= c / 2 = " + kit_check::show(c * 0.5f));
        kit_check::Called<double> shift{double(std::remainder(p.x - r->x, c.x)),
                                        "remainder(p.x - q.x, c.x) for q = " + r.call};
        REQUIRE_NEAR(shift, 0.0, 1e-4);  // q moved by whole periods
    }
    CHECK_REFUSES(opRepeat_({1, 1, 1}, {1, 0, 1}), std::invalid_argument);
    CHECK_REFUSES(opRepeat_({1, 1, 1}, {-1, 1, 1}), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// lab01.t4 smooth union
// ---------------------------------------------------------------------------------------------

TEST_CASE("lab01.t4 opSmoothUnion blends within k and is min outside it", "[lab01][t4][points=3]") {
    CHECK_EQ(opSmoothUnion_(0.2f, 1.0f, 0.5f), 0.2f);             // |a - b| >= k: plain min
    CHECK_NEAR(opSmoothUnion_(0.3f, 0.3f, 0.4f), 0.2, kTol);      // a = b: min - k/4
    CHECK_NEAR(opSmoothUnion_(0.3f, 0.4f, 0.4f), 0.24375, kTol);  // h = 0.75: min - 0.75^2 * 0.1
    CHECK_EQ(opSmoothUnion_(0.3f, 0.4f, 0.4f), opSmoothUnion(0.4f, 0.3f, 0.4f));  // symmetric
    kit::Exactness e = kit::measure_exactness(
        [](vec3 p) {
            return opSmoothUnion(kit::sdf::sdSphere(p - vec3(0.5f, 0, 0), 0.6f),
                                 kit::sdf::sdSphere(p + vec3(0.5f, 0, 0), 0.6f), 0.5f);
        },
        kLo, kHi, 600, 40);
    CHECK_BOUND("opSmoothUnion(a, b, k = 0.5) of two spheres r = 0.6 at (+-0.5, 0, 0)", e);
}

TEST_CASE("lab01.t4 opSmoothUnion with k = 0 or k < 0 is a plain min, never NaN",
          "[lab01][t4][points=2]") {
    CHECK_EQ(opSmoothUnion_(0.3f, 0.5f, 0.0f), 0.3f);
    CHECK_EQ(opSmoothUnion_(0.3f, 0.3f, 0.0f), 0.3f);
    CHECK_EQ(opSmoothUnion_(-0.3f, 0.5f, -2.0f), -0.3f);
    for (auto k : {opSmoothUnion_(0.3f, 0.3f, 1e-30f), opSmoothUnion_(1e30f, 1e30f, 1e30f)})
        CHECK_SAYS(std::isfinite(k.value), k, "a finite number");
}
