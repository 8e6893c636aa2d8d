// Lab 02 — ray marching: the graded tests. Each test calls one task's function only; the
// fields come from the engine (kit/sdf.hpp) and the expected hits from closed forms in double
// (kit/intersect.hpp), so an unfinished task fails exactly its own tests.
#include "lab02.hpp"

#include "kit/intersect.hpp"
#include "kit/sdf.hpp"

#include "grading/catch.hpp"

#include "grading/check.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

using namespace lab02;

namespace lab02 {  // your settings, printed by value in failures
inline std::string kit_show(const MarchSettings& s) {
    using kit_check::text;
    return "{t_max = " + text(s.t_max) + ", max_steps = " + std::to_string(s.max_steps) +
           ", dt = " + text(s.dt) + ", epsilon = " + text(s.epsilon) +
           ", lipschitz = " + text(s.lipschitz) + ", omega = " + text(s.omega) +
           ", pixel_angle = " + text(s.pixel_angle) + "}";
}
}  // namespace lab02

namespace {

// Your functions, their parameters named as in lab02.hpp.
const auto fixed_step_march_ = KIT_FN(lab02::fixed_step_march, "sdf", "ray", "s");
const auto sphere_trace_ = KIT_FN(lab02::sphere_trace, "sdf", "ray", "s");
const auto sphere_trace_relaxed_ = KIT_FN(lab02::sphere_trace_relaxed, "sdf", "ray", "s");
const auto sphere_trace_footprint_ = KIT_FN(lab02::sphere_trace_footprint, "sdf", "ray", "s");
template <class F> Sdf labelled(const char* label, F f) {
    return kit_check::labelled<float(vec3)>(label, f);
}

// A unit sphere at the origin, looked at from z = 5: t_true = 5 - 1 = 4 head-on.
const Sdf unit_sphere =
    labelled("the unit sphere sdSphere(p, 1)", [](vec3 p) { return kit::sdf::sdSphere(p, 1.0f); });
const Ray kHeadOn{{0, 0, 5}, {0, 0, -1}};
const Ray kAway{{0, 0, 5}, {0, 0, 1}};

/// A ray from (0, 0, 5) towards the point (bx, by, 0), i.e. an impact parameter of about |b|.
Ray towards(float bx, float by) { return {{0, 0, 5}, normalize(vec3(bx, by, -5.0f))}; }
double t_true_sphere(const Ray& r) { return kit::intersect_sphere(kit::to_double(r), 1.0); }

// A slab 0.02 thick in front of the sphere, centred between the fixed-step samples z = 2.25 and
// z = 2.375 of kHeadOn with dt = 0.125, so that no sample of that march lands inside it. Its
// near face is at z = 2.3225: t = 2.6775.
float thin_slab(vec3 p) { return kit::sdf::sdBox(p - vec3(0, 0, 2.3125f), {1.0f, 1.0f, 0.01f}); }
constexpr float kSlabT = 5.0f - 2.3225f;

MarchSettings fixed(float dt) {
    MarchSettings s;
    s.dt = dt;
    s.t_max = 100.0f;
    s.max_steps = 100000;
    return s;
}

const Sdf nan_field =
    labelled("f(p) = NaN", [](vec3) { return std::numeric_limits<float>::quiet_NaN(); });
const Sdf inf_field =
    labelled("f(p) = +infinity", [](vec3) { return std::numeric_limits<float>::infinity(); });

}  // namespace

// ---------------------------------------------------------------------------------------------
// lab02.t1 fixed steps
// ---------------------------------------------------------------------------------------------

TEST_CASE("lab02.t1 fixed_step_march hits a sphere head-on at the first sample inside",
          "[lab02][t1][points=3]") {
    // dt = 0.125 is a power of two: the samples t = i dt are exact, the surface is at t = 4 =
    // 32 dt, where d = 0 exactly: 33 evaluations (i = 0..32), t = 4.
    auto r = fixed_step_march_(unit_sphere, kHeadOn, fixed(0.125f));
    CHECK_EQ(PART(r, reason), StopReason::hit);
    CHECK_EQ(PART(r, t), 4.0f);
    CHECK_EQ(PART(r, steps), 33);
}

TEST_CASE("lab02.t1 fixed_step_march error is at most dt, on rays at many angles",
          "[lab02][t1][points=3]") {
    // The first sample inside is at most one step past the surface: t - dt < t_true <= t.
    // Slack 1e-5: the float rounding of t = i dt and of the ray's points near t = 4.
    for (float dt : {0.1f, 0.05f, 0.01f})
        for (float b : {0.0f, 0.3f, 0.6f, 0.9f}) {  // 0.9: an impact parameter of 0.92
            Ray ray = towards(b, 0.3f * b);
            double t_true = t_true_sphere(ray);
            auto r = fixed_step_march_(unit_sphere, ray, fixed(dt));
            REQUIRE(std::isfinite(t_true));
            CHECK_EQ(PART(r, reason), StopReason::hit);
            CHECK_GE(PART(r, t), t_true - 1e-5);
            CHECK_LE(PART(r, t), t_true + dt + 1e-5);  // at most one step past
        }
}

TEST_CASE("lab02.t1 fixed_step_march misses past t_max with ceil(t_max / dt) evaluations",
          "[lab02][t1][points=2]") {
    MarchSettings s = fixed(0.5f);
    s.t_max = 10.0f;  // samples t = 0, 0.5, ..., 9.5; the 20th step reaches t = 10 = t_max
    auto r = fixed_step_march_(unit_sphere, kAway, s);
    CHECK_EQ(PART(r, reason), StopReason::miss);
    CHECK_EQ(PART(r, steps), 20);
    CHECK_GE(PART(r, t), s.t_max);
}

TEST_CASE("lab02.t1 fixed_step_march stops within the step budget", "[lab02][t1][points=2]") {
    MarchSettings s = fixed(0.01f);
    for (int budget : {0, 1, 7}) {
        s.max_steps = budget;
        auto r = fixed_step_march_(unit_sphere, kHeadOn, s);
        CHECK_EQ(PART(r, reason), StopReason::budget);
        CHECK_EQ(PART(r, steps), budget);
        CHECK_SAYS(std::isfinite(r->t), r, "a finite t");
    }
}

TEST_CASE("lab02.t1 fixed_step_march: starting inside, NaN, a bad dt", "[lab02][t1][points=2]") {
    auto inside = fixed_step_march_(unit_sphere, {{0, 0, 0.5f}, {0, 0, -1}}, fixed(0.1f));
    CHECK_EQ(PART(inside, reason), StopReason::hit);
    CHECK_EQ(PART(inside, t), 0.0f);
    CHECK_EQ(PART(inside, steps), 1);
    auto bad = fixed_step_march_(nan_field, kHeadOn, fixed(0.1f));
    CHECK_EQ(PART(bad, reason), StopReason::bad_value);
    CHECK_EQ(PART(bad, steps), 1);
    for (float dt : {0.0f, -0.1f, std::numeric_limits<float>::quiet_NaN(),
                     std::numeric_limits<float>::infinity()}) {
        CHECK_REFUSES(fixed_step_march_(unit_sphere, kHeadOn, fixed(dt)), std::invalid_argument);
    }
}

TEST_CASE("lab02.t1 fixed_step_march jumps over a feature thinner than dt",
          "[lab02][t1][points=1]") {
    // No sample lands inside the slab, so fixed steps cannot see it and hit the sphere behind.
    // (This is the method's failure, and the test checks you march with plain steps.)
    const Sdf scene = labelled("min(a slab 0.02 thick at t = 2.6775, the unit sphere)",
                               [](vec3 p) { return std::min(thin_slab(p), unit_sphere(p)); });
    auto r = fixed_step_march_(scene, kHeadOn, fixed(0.125f));
    CHECK_EQ(PART(r, reason), StopReason::hit);
    CHECK_EQ(PART(r, t), 4.0f);  // the sphere, not the slab at t = 2.6775
}

// ---------------------------------------------------------------------------------------------
// lab02.t2 sphere tracing
// ---------------------------------------------------------------------------------------------

TEST_CASE("lab02.t2 sphere_trace hits a unit sphere head-on in 2 evaluations",
          "[lab02][t2][points=3]") {
    // d(0) = 4: one step lands exactly on the surface, d = 0 < epsilon.
    auto r = sphere_trace_(unit_sphere, kHeadOn, MarchSettings{});
    CHECK_EQ(PART(r, reason), StopReason::hit);
    CHECK_EQ(PART(r, t), 4.0f);
    CHECK_EQ(PART(r, steps), 2);
}

TEST_CASE("lab02.t2 sphere_trace halves the distance each step on a plane at 30 degrees",
          "[lab02][t2][points=2]") {
    // From height 1 at 30 degrees to the plane y = 0, t += d lowers the height by d sin 30 =
    // d / 2: d_k = 2^-k, and the first d below 1e-3 is 2^-10 (a margin of 2 %, far above
    // float rounding): 11 evaluations.
    const Sdf floor = labelled("the plane y = 0", [](vec3 p) {
        return kit::sdf::sdPlane(p, {0, 1, 0}, 0.0f);
    });
    Ray ray{{0, 1, 0}, normalize(vec3(std::sqrt(3.0f), -1.0f, 0.0f))};
    MarchSettings s;
    s.epsilon = 1e-3f;
    auto r = sphere_trace_(floor, ray, s);
    CHECK_EQ(PART(r, reason), StopReason::hit);
    CHECK_EQ(PART(r, steps), 11);
    CHECK_LT(PART(r, t), 2.0f);  // never past the surface (t_true = 2)
    CHECK_GT(PART(r, t), 2.0f - (2.0f * s.epsilon + 1e-6f));
}

TEST_CASE("lab02.t2 sphere_trace stops within epsilon / cos(angle) before the surface",
          "[lab02][t2][points=3]") {
    // Stopping at d < epsilon leaves the point at most epsilon from the surface; along a ray at
    // angle theta to the normal that is epsilon / cos(theta). Impact parameters up to 0.8 keep
    // cos(theta) >= 0.6. Slack 1e-6: float rounding of the ray's points near t = 4.
    MarchSettings s;
    for (float eps : {1e-2f, 1e-4f})
        for (float b : {0.0f, 0.2f, 0.5f, 0.8f}) {
            s.epsilon = eps;
            Ray ray = towards(0.6f * b, 0.8f * b);
            double t_true = t_true_sphere(ray);
            auto r = sphere_trace_(unit_sphere, ray, s);
            CHECK_EQ(PART(r, reason), StopReason::hit);
            CHECK_LE(PART(r, t), t_true + 1e-6);
            CHECK_GE(PART(r, t), t_true - (eps / 0.6 + 1e-6));
        }
}

TEST_CASE("lab02.t2 sphere_trace misses: past t_max, and on a field that is +infinity",
          "[lab02][t2][points=2]") {
    MarchSettings s;
    s.t_max = 50.0f;
    auto away = sphere_trace_(unit_sphere, kAway, s);
    CHECK_EQ(PART(away, reason), StopReason::miss);
    CHECK_GE(PART(away, t), s.t_max);
    // Moving away from a sphere, d doubles: 4, 8, 16, 32 -> t = 4, 12, 28, 60 >= 50. 4 steps.
    CHECK_EQ(PART(away, steps), 4);
    auto empty = sphere_trace_(inf_field, kHeadOn, s);
    CHECK_EQ(PART(empty, reason), StopReason::miss);
    CHECK_EQ(PART(empty, steps), 1);
}

TEST_CASE("lab02.t2 sphere_trace stops within the step budget (0, 1, and a grazing ray)",
          "[lab02][t2][points=2]") {
    MarchSettings s;
    s.max_steps = 0;
    auto none = sphere_trace_(unit_sphere, kHeadOn, s);
    CHECK_EQ(PART(none, reason), StopReason::budget);
    CHECK_EQ(PART(none, steps), 0);
    CHECK_EQ(PART(none, t), 0.0f);
    s.max_steps = 1;
    auto one = sphere_trace_(unit_sphere, kHeadOn, s);
    CHECK_EQ(PART(one, reason),
             StopReason::budget);  // the one evaluation said d = 4: not there yet
    CHECK_EQ(PART(one, steps), 1);
    CHECK_EQ(PART(one, t), 4.0f);
    // A ray tangent to the sphere: d shrinks towards 0 but not below epsilon; 20 steps run out.
    s.max_steps = 20;
    s.epsilon = 1e-7f;
    auto graze = sphere_trace_(unit_sphere, {{1.0f, 0, 5}, {0, 0, -1}}, s);
    CHECK_LE(PART(graze, steps), 20);
    CHECK_EQ(PART(graze, reason), StopReason::budget);
}

TEST_CASE("lab02.t2 sphere_trace: starting inside, NaN, a bad Lipschitz factor",
          "[lab02][t2][points=2]") {
    auto inside = sphere_trace_(unit_sphere, {{0, 0, 0.5f}, {0, 0, -1}}, MarchSettings{});
    CHECK_EQ(PART(inside, reason), StopReason::hit);
    CHECK_EQ(PART(inside, t), 0.0f);
    CHECK_EQ(PART(inside, steps), 1);
    auto bad = sphere_trace_(nan_field, kHeadOn, MarchSettings{});
    CHECK_EQ(PART(bad, reason), StopReason::bad_value);
    CHECK_EQ(PART(bad, steps), 1);
    MarchSettings s;
    for (float L : {0.0f, -1.0f, std::numeric_limits<float>::quiet_NaN()}) {
        s.lipschitz = L;
        CHECK_REFUSES(sphere_trace_(unit_sphere, kHeadOn, s), std::invalid_argument);
    }
}

TEST_CASE("lab02.t2 sphere_trace finds a feature thinner than any fixed step",
          "[lab02][t2][points=2]") {
    const Sdf scene = labelled("min(a slab 0.02 thick at t = 2.6775, the unit sphere)",
                               [](vec3 p) { return std::min(thin_slab(p), unit_sphere(p)); });
    auto r = sphere_trace_(scene, kHeadOn, MarchSettings{});
    CHECK_EQ(PART(r, reason), StopReason::hit);
    CHECK_NEAR(PART(r, t), kSlabT, 2e-4f);  // the slab's near face
}

TEST_CASE("lab02.t2 sphere_trace with a Lipschitz factor removes overshooting",
          "[lab02][t2][points=2]") {
    // A sphere squashed by 3 along z: f = sdSphere(p / (1, 1, 1/3)) overestimates the distance
    // along z by up to 3 (|grad f| <= 3). Plain steps jump through the thin shell of this ring;
    // steps of d / 3 do not.
    const Sdf squashed = labelled("a hollow shell squashed by 3 along z (L = 3)", [](vec3 p) {
        float shell = kit::sdf::sdSphere(p * vec3(1, 1, 3), 1.0f);
        return std::max(shell, -kit::sdf::sdSphere(p * vec3(1, 1, 3), 0.9f));  // a hollow shell
    });
    Ray ray{{0.0f, 0.0f, 5.0f}, {0.0f, 0.0f, -1.0f}};
    double t_true = 5.0 - 1.0 / 3.0;  // the outer face at z = 1/3
    MarchSettings s;
    s.lipschitz = 3.0f;
    auto r = sphere_trace_(squashed, ray, s);
    CHECK_EQ(PART(r, reason), StopReason::hit);
    CHECK_LE(PART(r, t), t_true + 1e-5);
    CHECK_GT(PART(r, t), t_true - 1e-3);
}

TEST_CASE("lab02.t2 sphere_trace far from the origin: a finite t or a clear stop",
          "[lab02][t2][points=1]") {
    // 1e6 units away the spacing of floats is 0.0625: the points of the ray cannot come closer
    // than that, so d < 1e-4 may never hold. Required: no hang, no NaN, a named reason; and a
    // hit, if reported, within a few float spacings of the truth.
    const float D = 1e6f;
    const Sdf far = labelled("a unit sphere at (1e6, 0, 0)",
                             [D](vec3 p) { return kit::sdf::sdSphere(p - vec3(D, 0, 0), 1.0f); });
    Ray ray{{D + 0.3f, 0.2f, 5.0f}, normalize(vec3(-0.05f, 0.0f, -1.0f))};
    double t_true =
        kit::intersect_sphere({dvec3(ray.origin) - dvec3(D, 0, 0), dvec3(ray.dir)}, 1.0);
    MarchSettings s;
    auto r = sphere_trace_(far, ray, s);
    CHECK_SAYS(std::isfinite(r->t), r, "a finite t");
    CHECK_LE(PART(r, steps), s.max_steps);
    CHECK_SAYS(r->reason == StopReason::hit || r->reason == StopReason::budget, r,
               "a hit or a spent budget");
    if (r->reason == StopReason::hit) CHECK_NEAR(PART(r, t), t_true, 4 * 0.0625);
}

// ---------------------------------------------------------------------------------------------
// lab02.x1 over-relaxation
// ---------------------------------------------------------------------------------------------

TEST_CASE("lab02.x1 sphere_trace_relaxed hits where sphere tracing does, in fewer steps on a plane",
          "[lab02][x1][points=2]") {
    const Sdf floor = labelled("the plane y = 0", [](vec3 p) {
        return kit::sdf::sdPlane(p, {0, 1, 0}, 0.0f);
    });
    Ray ray{{0, 1, 0}, normalize(vec3(6.0f, -1.0f, 0.0f))};  // a shallow, grazing-ish ray
    double t_true = std::sqrt(37.0);
    MarchSettings s;
    s.epsilon = 1e-4f;
    s.omega = 1.6f;
    auto r = sphere_trace_relaxed_(floor, ray, s);
    CHECK_EQ(PART(r, reason), StopReason::hit);
    CHECK_NEAR(PART(r, t), t_true, 1e-3);
    // Each plain step leaves (1 - sin a) of the distance, sin a = 1/sqrt(37): ln(1e-4) /
    // ln(1 - 0.164) = 51 steps; a relaxed one leaves (1 - 1.6 sin a) = 0.74: about 31 steps.
    CHECK_LE(PART(r, steps), 35);
}

TEST_CASE("lab02.x1 sphere_trace_relaxed falls back instead of stepping through a thin feature",
          "[lab02][x1][points=2]") {
    const Sdf scene = labelled("min(a slab 0.02 thick at t = 2.6775, the unit sphere)",
                               [](vec3 p) { return std::min(thin_slab(p), unit_sphere(p)); });
    MarchSettings s;
    s.omega = 1.9f;
    auto r = sphere_trace_relaxed_(scene, kHeadOn, s);
    CHECK_EQ(PART(r, reason), StopReason::hit);
    CHECK_NEAR(PART(r, t), kSlabT, 2e-4f);
    s.omega = 2.0f;
    CHECK_REFUSES(sphere_trace_relaxed_(scene, kHeadOn, s), std::invalid_argument);
    s.omega = 0.5f;
    CHECK_REFUSES(sphere_trace_relaxed_(scene, kHeadOn, s), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// lab02.x2 an epsilon that grows with distance
// ---------------------------------------------------------------------------------------------

TEST_CASE("lab02.x2 sphere_trace_footprint stops once d is below the pixel's footprint",
          "[lab02][x2][points=2]") {
    const Sdf floor = labelled("the plane y = 0", [](vec3 p) {
        return kit::sdf::sdPlane(p, {0, 1, 0}, 0.0f);
    });
    Ray ray{{0, 1, 0}, normalize(vec3(20.0f, -1.0f, 0.0f))};  // meets the floor at t = 20.02
    MarchSettings s;
    s.epsilon = 1e-4f;
    s.pixel_angle = 0.0f;
    auto plain = sphere_trace_footprint_(floor, ray, s);
    s.pixel_angle = 1e-3f;  // about a pixel of a 640-wide image with a 40-degree view
    auto wide = sphere_trace_footprint_(floor, ray, s);
    CHECK_EQ(PART(plain, reason), StopReason::hit);
    CHECK_EQ(PART(wide, reason), StopReason::hit);
    CHECK_LT(PART(wide, steps), plain->steps);
    // At the stop d < pixel_angle * t: the point is within one footprint of the floor.
    kit_check::Called<float> d{floor(ray.at(wide->t)), wide.call + ": the floor's distance at t"};
    CHECK_LT(d, s.pixel_angle * wide->t);
    CHECK_GE(d, 0.0f);
}
