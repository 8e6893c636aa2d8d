// Tests of kit/scene_bounds: each node said exact, bound, guarded or unsafe from what it holds,
// and the guarded repeat traced where it should hit by the scalar and the packet tracers.
#include "kit/scene_bounds.hpp"

#include "kit/exactness.hpp"
#include "kit/glsl.hpp"
#include "kit/scene_file.hpp"
#include "kit/trace.hpp"

#include "grading/catch.hpp"

#include <algorithm>
#include <cmath>

using namespace kit;
using Catch::Matchers::ContainsSubstring;
using Catch::Matchers::WithinAbs;

namespace {
const char* const kOffCentre = "repeat 2 100 100 { translate 0.8 0 0 { sphere 0.1 } }";

/// The node of `b` whose path ends with `keyword ...` (the last one listed).
const NodeBound* find(const SceneBounds& b, const std::string& keyword) {
    const NodeBound* found = nullptr;
    for (const NodeBound& n : b.nodes) {
        const size_t at = n.path.rfind(" > ");
        const std::string last = at == std::string::npos ? n.path : n.path.substr(at + 3);
        if (last.rfind(keyword, 0) == 0) found = &n;
    }
    return found;
}
}  // namespace

TEST_CASE("scene_bounds an off-centre repeat is guarded, and says why", "[kit][scene_bounds]") {
    const SceneBounds b = scene_bounds(parse_scene(kOffCentre).root);
    const NodeBound* r = find(b, "repeat");
    REQUIRE(r != nullptr);
    CHECK(r->path == "repeat 2 100 100");
    CHECK(r->bound == Bound::guarded);
    CHECK_THAT(r->why, ContainsSubstring("on x [0.7, 0.9] against half the period 1"));
    CHECK(b.worst() == Bound::guarded);
    CHECK_THAT(b.hint(), ContainsSubstring("guarded: repeat 2 100 100"));
    CHECK_THAT(b.markdown(), ContainsSubstring("| `repeat 2 100 100` | guarded |"));
}

TEST_CASE("scene_bounds a centred, symmetric child keeps repeat exact, and overlapping copies are "
          "unsafe",
          "[kit][scene_bounds]") {
    struct Case {
        const char* text;
        Bound bound;
        const char* why;
    };
    const Case cases[] = {
        {"repeat 2 2 2 { sphere 0.5 }", Bound::exact, "as exact as its child"},
        {"repeat 2 2 2 { rotate 0 1 0 90 { torus 0.6 0.2 } }", Bound::exact, "mirror-symmetric"},
        {"repeat 2 2 2 { union { sphere 0.5 box 0.2 0.9 0.2 } }", Bound::bound, "a bound"},
        {"repeat 1 1 1 { sphere 0.8 }", Bound::unsafe, "the copies overlap"},
        {"repeat 2 2 2 { plane 1 0 0 0 }", Bound::unsafe, "unbounded"},
        // a slab |y| <= 0.5: the same along x and z; on y its box fits, its symmetry unproved
        {"repeat 2 2 2 { intersection { plane 0 1 0 -0.5 plane 0 -1 0 -0.5 } }", Bound::guarded,
         "on y [-0.5, 0.5]"},
        {"repeat 2 2 2 { translate 0 0.5 0 { box 0.3 0.3 0.3 } }", Bound::guarded, "on y"},
        {"repeat 2 2 2 { translate 0 0.8 0 { box 0.3 0.3 0.3 } }", Bound::unsafe, "overlap"},
        // blended: min(child, guard) in a smooth union could move the surface
        {"smooth_union 0.4 { repeat 2 2 2 { translate 0.5 0 0 { sphere 0.2 } } sphere 3 }",
         Bound::unsafe, "inside a smooth union"},
    };
    for (const Case& c : cases) {
        CAPTURE(c.text);
        const SceneBounds b = scene_bounds(parse_scene(c.text).root);
        const NodeBound* r = find(b, "repeat");
        REQUIRE(r != nullptr);
        CAPTURE(r->why);
        CHECK(r->bound == c.bound);
        CHECK_THAT(r->why, ContainsSubstring(c.why));
        const Program p(parse_scene(c.text).root);
        CHECK((&p.marching() != &p) == (c.bound == Bound::guarded));  // only guarded is changed
    }
}

TEST_CASE("scene_bounds the off-centre repeat hits at x = 4.9 in both tracers",
          "[kit][scene_bounds][trace]") {
    // Unguarded, the sphere tracer steps over every copy (the child says 4.2 from x = 5, the
    // copy at x = 4.8 is 0.1 away) and stops far beyond. The guard limits each step to the
    // distance to the neighbouring copies' boxes, so the ray stops at the first copy's surface.
    const Program program(parse_scene(kOffCentre).root);
    TraceSettings s;
    const Ray ray{vec3(5.0f, 0.0f, 0.0f), vec3(-1.0f, 0.0f, 0.0f)};
    const RayResult r = sphere_trace(program, ray, s);
    CHECK(r.reason == StopReason::hit);
    CHECK_THAT(ray.at(r.t).x, WithinAbs(4.9, 2e-4));  // epsilon 1e-4, and the float sums

    Camera cam;  // the same ray through the centre pixel of a 3 x 3 image
    cam.eye = vec3(5.0f, 0.0f, 0.0f), cam.target = vec3(0.0f), cam.width = cam.height = 3;
    for (int packets = 0; packets < 3; ++packets) {
        s.prune = packets == 2;
        CAPTURE(packets, s.prune);
        const TraceImages img = packets ? render_packets(program, cam, s) : render(program, cam, s);
        CHECK(img.reason.at(1, 1) == float(StopReason::hit));
        CHECK_THAT(5.0f - img.depth.at(1, 1), WithinAbs(4.9, 2e-4));
    }
}

TEST_CASE("scene_bounds a guarded repeat never says more than the distance, same surface",
          "[kit][scene_bounds]") {
    // Random off-centre spheres in random periods, all fitting in their cell: the marching value
    // at random points is at most the distance to the nearest copy (brute force over the copies
    // around), and has the program's sign (the surface is not moved).
    Random rng(23);
    long guarded = 0;
    for (int scene = 0; scene < 60; ++scene) {
        const vec3 c(0.5f + 2.0f * float(rng.next()), 0.5f + 2.0f * float(rng.next()),
                     0.5f + 2.0f * float(rng.next()));
        const float r = 0.05f + 0.2f * float(rng.next()) * std::min(c.x, std::min(c.y, c.z));
        vec3 o;  // the centre, off the cell's middle but with the sphere inside it
        for (int k = 0; k < 3; ++k) o[k] = (float(rng.next()) - 0.5f) * (c[k] - 2.2f * r);
        const Program p(repeat(c, translate(o, sphere(r))));
        guarded += &p.marching() != &p;
        for (int i = 0; i < 400; ++i) {
            const vec3 x = rng.in_box(vec3(-6.0f), vec3(6.0f));
            float d = 1e30f;
            const vec3 cell = glm::round(x / c);
            for (int a = -2; a <= 2; ++a)
                for (int b = -2; b <= 2; ++b)
                    for (int e = -2; e <= 2; ++e)
                        d = std::min(d, length(x - (o + c * (cell + vec3(a, b, e)))) - r);
            const float m = p.marching().eval(x), f = p.eval(x);
            CAPTURE(scene, c, r, o, x, d, m, f);
            CHECK(m <= d + 1e-5f);  // float rounding of the lengths
            CHECK((m < 0.0f) == (f < 0.0f));
        }
    }
    CHECK(guarded > 50);  // almost every centre is off the middle
}

TEST_CASE("scene_bounds the exported shader steps by the guarded tree too", "[kit][scene_bounds]") {
    // The guard on x: var-x, two constants, a sub, an add and their min.
    CHECK_THAT(export_glsl(parse_scene(kOffCentre)),
               ContainsSubstring("expression of 6 instructions"));
    CHECK_THAT(export_glsl(parse_scene("repeat 2 2 2 { sphere 0.5 }")),
               !ContainsSubstring("expression of") && !ContainsSubstring("Unsafe"));
    // An unsafe scene: the shader, without intervals, says its rays can cross the surface.
    CHECK_THAT(export_glsl(parse_scene("repeat 1 1 1 { sphere 0.8 }")),
               ContainsSubstring("// Unsafe to step by: repeat 1 1 1: a step may cross") &&
                   ContainsSubstring("kit::render (which checks each step)"));
}

TEST_CASE("scene_bounds an unsafe scene is traced with checked steps: it stops at its first zero",
          "[kit][scene_bounds][trace]") {
    // Stepping by their values crosses the surface: an expression four times the distance to the
    // unit sphere jumps through it, and overlapping copies (cut at the cell's walls) are entered
    // through a wall. Checked, each step is proved clear by the program's interval over it, so
    // the scalar and the packet tracers stop where a fine scan of the field first finds it <= 0.
    const char* const four_times =
        "expression {\n x var-x\n y var-y\n z var-z\n xx square x\n yy square y\n zz square z\n"
        " s add xx yy\n s2 add s zz\n r sqrt s2\n one const 1\n d sub r one\n four const 4\n"
        " e mul d four\n}\n";
    struct Case {
        const char* text;
        vec3 eye, dir;
    };
    const Case cases[] = {
        {four_times, vec3(5.0f, 0.0f, 0.0f), vec3(-1.0f, 0.0f, 0.0f)},
        {"repeat 1 100 100 { translate 0.3 0 0 { sphere 0.35 } }", vec3(5.0f, 0.2f, 0.0f),
         vec3(-1.0f, 0.0f, 0.0f)},
        {"union { repeat 1 1 100 { translate 0 0.7 0 { box 0.3 0.3 0.3 } } sphere 0.2 }",
         vec3(0.1f, 3.25f, 0.0f), vec3(0.0f, -1.0f, 0.0f)},
    };
    TraceSettings s;
    s.shade = false;
    for (const Case& c : cases) {
        CAPTURE(c.text);
        const Program program(parse_scene(c.text).root);
        REQUIRE(program.marching().steps_checked());
        const Ray ray{c.eye, c.dir};
        // the first sample of the field at or below 0, 1e-4 apart
        float t_zero = NAN;
        for (int i = 0; i < 200000 && std::isnan(t_zero); ++i)
            if (program.eval(ray.at(float(i) * 1e-4f)) <= 0.0f) t_zero = float(i) * 1e-4f;
        REQUIRE(std::isfinite(t_zero));
        const RayResult plain = [&] {  // stepping by the value: the tracer without the checks
            float t = 0.0f;
            for (int i = 0; i < s.max_steps; ++i) {
                const float d = program.marching().eval(ray.at(t));
                if (d < s.epsilon) return RayResult{t, i + 1, StopReason::hit};
                if ((t += d) >= s.t_max) return RayResult{t, i + 1, StopReason::miss};
            }
            return RayResult{t, s.max_steps, StopReason::budget};
        }();
        CAPTURE(t_zero, plain.t, plain.reason);
        CHECK((plain.reason != StopReason::hit || plain.t > t_zero + 1e-3f));  // it crosses

        const RayResult r = sphere_trace(program, ray, s);
        CAPTURE(r.t, r.steps);
        CHECK(r.reason == StopReason::hit);
        CHECK(r.t <= t_zero + 1e-4f);  // never past the zero
        CHECK(r.t >= t_zero - 1e-3f);  // and at it

        Camera cam;  // the same ray through the centre pixel of a 3 x 3 image
        cam.eye = ray.origin, cam.target = ray.origin + ray.dir, cam.up = vec3(0.0f, 0.0f, 1.0f);
        cam.width = cam.height = 3;
        const TraceImages one = render(program, cam, s);
        CHECK(one.reason.at(1, 1) == float(StopReason::hit));
        CHECK_THAT(one.depth.at(1, 1), WithinAbs(r.t, 1e-3));
        for (int prune = 0; prune < 2; ++prune) {
            s.prune = prune == 1;
            const TraceImages img = render_packets(program, cam, s);
            CHECK(img.depth.pixels == one.depth.pixels);
            CHECK(img.steps.pixels == one.steps.pixels);
        }
        s.prune = false;
    }
}

TEST_CASE("scene_bounds a checked step blocked only by NaN is a bad value, not a hit",
          "[kit][scene_bounds][trace]") {
    // sqrt(x) + 1: at least 1 wherever it is a number, NaN for x < 0. No surface: a ray from
    // x = 5 towards -x cannot prove the steps past x = 0 clear (the interval there may be NaN),
    // and says so when it gives up, instead of reporting a surface that is not there.
    const Program program(parse_scene("expression {\n x var-x\n r sqrt x\n one const 1\n"
                                      " f add r one\n}\n")
                              .root);
    REQUIRE(program.steps_checked());
    const Ray ray{vec3(5.0f, 0.0f, 0.0f), vec3(-1.0f, 0.0f, 0.0f)};
    const RayResult r = sphere_trace(program, ray, TraceSettings{});
    CAPTURE(r.t, r.steps);
    CHECK(r.reason == StopReason::bad_value);
    CHECK(ray.at(r.t).x >= 0.0f);  // it stopped before the NaN, at x = 0
    CHECK(ray.at(r.t).x < 1e-3f);
}
