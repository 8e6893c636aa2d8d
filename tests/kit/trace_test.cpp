// Tests of kit/trace (sphere_trace's stops: hit, miss, budget, bad value; render of the classic
// scene: finite images, deterministic over threads, a throwing SDF's exception surfaces)
// and kit/figure (panel layout sizes, the not-implemented pattern of an unfinished panel).
#include "kit/trace.hpp"

#include "kit/figure.hpp"
#include "kit/scene.hpp"
#include "kit/scenes.hpp"
#include "kit/sdf.hpp"

#include "grading/catch.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

using namespace kit;
using Catch::Matchers::WithinAbs;

namespace {

const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

const auto unit_sphere = [](vec3 p) { return sdf::sdSphere(p, 1.0f); };

/// The classic scene's camera at a small size (the brief's 64x36 keeps the suite fast).
Camera small_classic_camera(const Scene& s) {
    Camera c = s.camera;
    c.width = 64;
    c.height = 36;
    return c;
}

/// Render settings with a fixed thread count, so a test never depends on the machine.
TraceSettings settings_with_threads(int threads) {
    TraceSettings s;
    s.threads = threads;
    return s;
}

}  // namespace

// --- sphere_trace ------------------------------------------------------------------------------

TEST_CASE("trace sphere_trace hits a unit sphere head-on at t = 4", "[kit][trace]") {
    const Ray ray{{0, 0, 5}, {0, 0, -1}};
    const TraceSettings s;
    const RayResult r = sphere_trace(unit_sphere, ray, s);
    CAPTURE(r.t, r.steps, stop_reason_name(r.reason));
    CHECK(r.reason == StopReason::hit);
    // The tracer stops as soon as d < epsilon, so t is short of the surface by less than eps.
    CHECK(r.t <= 4.0f + 1e-6f);
    CHECK(r.t > 4.0f - s.epsilon);
    CHECK(r.steps >= 1);
    CHECK(r.steps <= 3);  // d = 4 exactly at t = 0: one step lands on the sphere
}

TEST_CASE("trace sphere_trace hits a sphere at a grazing angle within epsilon", "[kit][trace]") {
    // A ray passing 0.9 from the centre: hits at t = 5 - sqrt(1 - 0.81).
    const Ray ray{{0.9f, 0, 5}, {0, 0, -1}};
    TraceSettings s;
    const RayResult r = sphere_trace(unit_sphere, ray, s);
    const float want = 5.0f - std::sqrt(1.0f - 0.81f);
    CAPTURE(r.t, want, r.steps);
    REQUIRE(r.reason == StopReason::hit);
    // Exact SDF: when d < eps the surface is within eps along any direction, but along a ray
    // at angle theta to the normal it is eps / cos(theta) away; cos = sqrt(0.19) here.
    CHECK(r.t <= want + 1e-5f);
    CHECK(r.t > want - s.epsilon / std::sqrt(0.19f) - 1e-5f);
    CHECK_THAT(unit_sphere(ray.at(r.t)), WithinAbs(0.0, s.epsilon));
}

TEST_CASE("trace sphere_trace misses a sphere within max_steps", "[kit][trace]") {
    const Ray ray{{3, 0, 5}, {0, 0, -1}};  // passes 2 units beside the sphere
    TraceSettings s;
    const RayResult r = sphere_trace(unit_sphere, ray, s);
    CAPTURE(r.t, r.steps, stop_reason_name(r.reason));
    CHECK(r.reason == StopReason::miss);
    CHECK(r.t >= s.t_max);
    CHECK(r.steps <= s.max_steps);
}

TEST_CASE("trace sphere_trace stops on the step budget without hanging", "[kit][trace]") {
    SECTION("a grazing ray that creeps along a plane") {
        // The plane y = -1 seen at a tiny angle: each step shrinks the distance by only 0.1%,
        // so the ray is still ~0.95 above the plane when 50 steps are spent.
        const auto floor = [](vec3 p) { return sdf::sdPlane(p, {0, 1, 0}, 1.0f); };
        const Ray ray{{0, 0, 0}, normalize(vec3(0, -1e-3f, 1))};
        TraceSettings s;
        s.epsilon = 1e-6f;
        s.t_max = 1e9f;
        s.max_steps = 50;
        const RayResult r = sphere_trace(floor, ray, s);
        CAPTURE(r.t, r.steps, stop_reason_name(r.reason));
        CHECK(r.reason == StopReason::budget);
        CHECK(r.steps == 50);
    }
    SECTION("max_steps = 0 evaluates nothing") {
        TraceSettings s;
        s.max_steps = 0;
        int calls = 0;
        const auto counting = [&](vec3 p) { return ++calls, unit_sphere(p); };
        const RayResult r = sphere_trace(counting, Ray{{0, 0, 5}, {0, 0, -1}}, s);
        CHECK(r.reason == StopReason::budget);
        CHECK(r.steps == 0);
        CHECK(r.t == 0.0f);
        CHECK(calls == 0);
    }
}

TEST_CASE("trace sphere_trace counts one evaluation per step", "[kit][trace]") {
    int calls = 0;
    const auto counting = [&](vec3 p) { return ++calls, unit_sphere(p); };
    for (vec3 origin : {vec3(0, 0, 5), vec3(3, 0, 5), vec3(0.99f, 0, 5)}) {
        calls = 0;
        const RayResult r = sphere_trace(counting, Ray{origin, {0, 0, -1}}, TraceSettings{});
        CAPTURE(origin, r.steps, calls);
        CHECK(r.steps == calls);
    }
}

TEST_CASE("trace sphere_trace reports NaN as bad_value and treats +inf as a miss", "[kit][trace]") {
    const Ray ray{{0, 0, 5}, {0, 0, -1}};
    const TraceSettings s;
    SECTION("NaN everywhere") {
        const RayResult r = sphere_trace([](vec3) { return kNaN; }, ray, s);
        CHECK(r.reason == StopReason::bad_value);
        CHECK(r.steps == 1);
        CHECK(std::string(stop_reason_name(r.reason)).find("NaN") != std::string::npos);
    }
    SECTION("NaN after a few steps") {
        // A sphere whose inside is NaN-poisoned beyond z < 2: d = 4 then NaN at z = 1.
        const auto f = [](vec3 p) { return p.z < 2.0f ? kNaN : unit_sphere(p) + 0.5f; };
        const RayResult r = sphere_trace(f, ray, s);
        CAPTURE(r.t, r.steps);
        CHECK(r.reason == StopReason::bad_value);
        CHECK(r.steps == 2);
    }
    SECTION("+inf (an empty scene)") {
        const RayResult r = sphere_trace([](vec3) { return kInf; }, ray, s);
        CHECK(r.reason == StopReason::miss);
        CHECK(r.steps == 1);
    }
    SECTION("the compiled empty scene") {
        const Program empty(unite({}));
        const RayResult r = sphere_trace(empty, ray, s);
        CHECK(r.reason == StopReason::miss);
    }
}

TEST_CASE("trace normal_central is the sphere's radial direction", "[kit][trace]") {
    const vec3 p = normalize(vec3(1, 2, -0.5f));
    const vec3 n = normal_central(unit_sphere, p, 1e-4f);
    CAPTURE(p, n);
    // h = 1e-4 on float32 values ~1: ~1e-3 of component noise.
    CHECK_THAT(n.x, WithinAbs(p.x, 2e-3));
    CHECK_THAT(n.y, WithinAbs(p.y, 2e-3));
    CHECK_THAT(n.z, WithinAbs(p.z, 2e-3));
    // A constant field has no direction: (0, 0, 0), not NaN.
    CHECK(normal_central([](vec3) { return 1.0f; }, p, 1e-4f) == vec3(0.0f));
    CHECK(normal_central([](vec3) { return kNaN; }, p, 1e-4f) == vec3(0.0f));
}

TEST_CASE("trace shade_phong lights a surface facing the light and stays in [0, 1]",
          "[kit][trace]") {
    const vec3 eye(0, 0, 5), light(0, 0, 10), p(0, 0, 1), n(0, 0, 1);
    const vec3 lit = shade_phong(p, n, eye, light);
    // A normal across the light: no diffuse (N.L = 0) and R = -L points away from the eye.
    const vec3 across = shade_phong(p, {1, 0, 0}, eye, light);
    CAPTURE(lit, across);
    CHECK(across == vec3(0.15f));  // ambient only
    CHECK(lit.x > 0.9f);
    for (int c = 0; c < 3; ++c) {
        CHECK(lit[c] <= 1.0f);
        CHECK(lit[c] >= 0.15f);
    }
}

// --- render ------------------------------------------------------------------------------------

TEST_CASE("trace render of the classic scene at 64x36 is finite and sensible", "[kit][trace]") {
    const Scene scene = builtin_scene("classic");
    const Program sdf(scene.root);
    const Camera cam = small_classic_camera(scene);
    TraceSettings s = settings_with_threads(2);
    s.light = scene.light;
    const TraceImages img = render(sdf, cam, s);
    REQUIRE(img.depth.width == 64);
    REQUIRE(img.depth.height == 36);
    REQUIRE(img.shaded.channels == 3);
    CHECK(count_non_finite(img.depth) == 0);
    CHECK(count_non_finite(img.steps) == 0);
    CHECK(count_non_finite(img.reason) == 0);
    CHECK(count_non_finite(img.shaded) == 0);

    long hits = 0, steps = 0, other = 0;
    for (int y = 0; y < 36; ++y)
        for (int x = 0; x < 64; ++x) {
            const auto reason = StopReason(int(img.reason.at(x, y)));
            const float depth = img.depth.at(x, y);
            steps += long(img.steps.at(x, y));
            if (reason == StopReason::hit) {
                ++hits;
                CHECK(depth < s.t_max);
                CHECK(img.shaded.rgb(x, y).x >= 0.15f);  // at least the ambient term
            } else {
                CHECK(depth == s.t_max);  // the far plane, never NaN
                CHECK(img.shaded.rgb(x, y) == vec3(0.0f));
                if (reason != StopReason::miss) ++other;
            }
        }
    const double hit_fraction = double(hits) / (64.0 * 36.0);
    CAPTURE(hit_fraction, other, img.evaluations);
    // Three objects ~2 wide in a view ~4.8 units high at distance ~11.7 cover about a quarter
    // of the frame (0.227 at 64x36); 0.1 and 0.5 catch a wrong field of view or a blank image.
    CHECK(hit_fraction > 0.1);
    CHECK(hit_fraction < 0.5);
    CHECK(other == 0);  // an exact-ish scene: no NaN and no spent budgets at 255 steps
    // Every ray evaluates at least once; every hit adds 6 shading evaluations.
    CHECK(img.evaluations == steps + 6 * hits);
    CHECK(img.evaluations > 64 * 36);
    // The centre ray looks at the origin through the box: it enters where x = 0.75, at
    // t = |eye| (1 - 0.75 / 8) = 10.646 (the camera's eye is (8, 5, 7)).
    const RayResult centre = sphere_trace(sdf, cam.ray(32.0f, 18.0f), s);
    CAPTURE(centre.t);
    REQUIRE(centre.reason == StopReason::hit);
    CHECK_THAT(centre.t, WithinAbs(std::sqrt(138.0) * (1.0 - 0.75 / 8.0), 1e-3));
}

TEST_CASE("trace render gives identical images with 1 and 2 threads", "[kit][trace]") {
    const Scene scene = builtin_scene("csg");
    const Program sdf(scene.root);
    const Camera cam = small_classic_camera(scene);
    const TraceImages a = render(sdf, cam, settings_with_threads(1));
    const TraceImages b = render(sdf, cam, settings_with_threads(2));
    // Each pixel is computed by the same code whatever the tile order: bit-identical.
    CHECK(a.depth.pixels == b.depth.pixels);
    CHECK(a.steps.pixels == b.steps.pixels);
    CHECK(a.reason.pixels == b.reason.pixels);
    CHECK(a.shaded.pixels == b.shaded.pixels);
    CHECK(a.evaluations == b.evaluations);
    CHECK(count_non_finite(a.depth) == 0);
    CHECK(count_non_finite(a.shaded) == 0);
}

TEST_CASE("trace render without shading makes no shaded image and no normal evaluations",
          "[kit][trace]") {
    const Scene scene = builtin_scene("classic");
    const Program sdf(scene.root);
    TraceSettings s = settings_with_threads(2);
    s.shade = false;
    const TraceImages img = render(sdf, small_classic_camera(scene), s);
    CHECK(img.shaded.empty());
    long steps = 0;
    for (float v : img.steps.pixels) steps += long(v);
    CHECK(img.evaluations == steps);
}

TEST_CASE("trace render of a NaN field marks bad values and keeps depth finite", "[kit][trace]") {
    Camera cam;
    cam.width = 20;
    cam.height = 10;
    const TraceImages img = render([](vec3 p) { return p.x > 0 ? kNaN : sdf::sdSphere(p, 1.0f); },
                                   cam, settings_with_threads(2));
    long bad = 0;
    for (float r : img.reason.pixels) bad += r == float(int(StopReason::bad_value));
    CAPTURE(bad);
    CHECK(bad >= 20 * 10 / 2 - 10);  // the right half of the image, give or take a column
    CHECK(count_non_finite(img.depth) == 0);
    CHECK(count_non_finite(img.shaded) == 0);
}

TEST_CASE("trace render rethrows an exception of the SDF", "[kit][trace]") {
    Camera cam;
    cam.width = 32;
    cam.height = 16;
    CHECK_THROWS_AS(render([](vec3) -> float { throw std::domain_error("sdf failed"); }, cam,
                           settings_with_threads(2)),
                    std::domain_error);
}

// --- kit/figure --------------------------------------------------------------------------------

namespace {

Image solid(int w, int h, vec3 c) {
    Image img(w, h, 3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) img.set_rgb(x, y, c);
    return img;
}

/// Pixels of `img` in [x0, x1) x [y0, y1) within 2/255 of `c` (8-bit canvas).
long count_colour(const Image& img, int x0, int y0, int x1, int y1, vec3 c) {
    long n = 0;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) n += max_component(abs(img.rgb(x, y) - c)) <= 2.0f / 255.0f;
    return n;
}

}  // namespace

TEST_CASE("figure draw_panels sizes: gaps, titles, colorbars and caption", "[kit][trace][figure]") {
    // The layout constants of figure.cpp: gap 24, title 44, caption 40, colorbar 110.
    const ivec2 size(100, 80);
    const Panel a{"A", solid(100, 80, {1, 0, 0}), "", std::nullopt, "", ""};
    const Panel b{"B", solid(100, 80, {0, 0, 1}), "", std::nullopt, "", ""};
    Panel with_bar = b;
    with_bar.scale = ColorScale{0.0f, 1.0f, Colormap::magma, false};
    with_bar.scale_title = "error";

    const Canvas one = draw_panels({a}, size);
    CHECK(one.width() == 24 + 100 + 24);
    CHECK(one.height() == 80 + 44 + 24);
    const Canvas two = draw_panels({a, b}, size, "a caption");
    CHECK(two.width() == 24 + 2 * (100 + 24));
    CHECK(two.height() == 80 + 44 + 24 + 40);
    const Canvas bar = draw_panels({a, with_bar}, size);
    CHECK(bar.width() == 24 + 2 * (100 + 24) + 110);
    const Canvas none = draw_panels({}, size);
    CHECK(none.width() == 24);
}

TEST_CASE("figure draw_panels puts each image in its panel", "[kit][trace][figure]") {
    const ivec2 size(100, 80);
    const Panel a{"A", solid(50, 40, {1, 0, 0}), "", std::nullopt, "", ""};
    const Panel b{"B", solid(100, 80, {0, 0, 1}), "", std::nullopt, "", ""};
    const Image img = draw_panels({a, b}, size).to_image();
    // Panel 1 at x 24..124, panel 2 at 148..248, both at y 44..124 (a is enlarged to fill).
    CHECK(count_colour(img, 30, 50, 118, 118, {1, 0, 0}) == 88 * 68);
    CHECK(count_colour(img, 154, 50, 242, 118, {0, 0, 1}) == 88 * 68);
    CHECK(count_colour(img, 0, 50, 20, 118, vec3(1.0f)) == 20 * 68);  // white gap
}

TEST_CASE("figure an unfinished panel draws the not-implemented pattern", "[kit][trace][figure]") {
    const ivec2 size(200, 120);
    Panel done{"reference", solid(200, 120, {1, 0, 0}), "", std::nullopt, "", ""};
    Panel todo{"yours", solid(200, 120, {1, 0, 0}), "lab01.t3", std::nullopt, "", ""};
    Panel empty{"empty", Image(), "", std::nullopt, "", ""};
    const Image img = draw_panels({done, todo, empty}, size).to_image();
    const int x_done = 24, x_todo = 24 + 224, x_empty = 24 + 2 * 224, y0 = 44;
    const long area = 200L * 120L;
    // The finished panel shows its image.
    CHECK(count_colour(img, x_done + 4, y0 + 4, x_done + 196, y0 + 116, {1, 0, 0}) == 192L * 112L);
    // The unfinished one ignores its image: grey stripes (0.86 and 0.74) and dark text.
    for (int x0 : {x_todo, x_empty}) {
        CAPTURE(x0);
        const long red = count_colour(img, x0, y0, x0 + 200, y0 + 120, {1, 0, 0});
        const long light = count_colour(img, x0, y0, x0 + 200, y0 + 120, vec3(0.86f));
        const long stripe = count_colour(img, x0, y0, x0 + 200, y0 + 120, vec3(0.74f));
        long ink = 0;
        for (int y = y0; y < y0 + 120; ++y)
            for (int x = x0; x < x0 + 200; ++x) ink += max_component(img.rgb(x, y)) < 0.3f;
        CAPTURE(red, light, stripe, ink);
        CHECK(red == 0);
        CHECK(light > area / 10);
        CHECK(stripe > area / 20);
        CHECK(ink > 100);  // "NOT IMPLEMENTED" and the task ID
    }
    // The two patterns differ: one names the task, the other says "no image".
    long differ = 0;
    for (int y = y0; y < y0 + 120; ++y)
        for (int x = 0; x < 200; ++x) differ += img.rgb(x_todo + x, y) != img.rgb(x_empty + x, y);
    CHECK(differ > 50);
}

TEST_CASE("figure difference_heatmap is black where images agree", "[kit][trace][figure]") {
    const Image a = solid(8, 4, {0.5f, 0.5f, 0.5f});
    Image b = a;
    b.set_rgb(3, 2, {0.5f, 0.9f, 0.5f});
    ColorScale scale{};
    const Image d = difference_heatmap(a, b, 2.5f, &scale);
    REQUIRE(d.width == 8);
    REQUIRE(d.height == 4);
    REQUIRE(d.channels == 3);
    CHECK(scale.map == Colormap::magma);
    // magma(0) is near black; the differing pixel (0.4 * 2.5 = 1) is magma's bright end.
    CHECK(max_component(d.rgb(0, 0)) < 0.05f);
    CHECK(max_component(d.rgb(3, 2)) > 0.8f);
}

// --- render_packets ------------------------------------------------------------------------------

TEST_CASE("trace render_packets gives the same images as render, bit for bit",
          "[kit][trace][bit-for-bit]") {
    // The header promises the same arithmetic, operation for operation, so equality is exact.
    for (const std::string& name : builtin_scene_names()) {
        const Scene scene = builtin_scene(name);
        const Program sdf(scene.root);
        const Camera cam = small_classic_camera(scene);
        for (bool shade : {true, false}) {
            TraceSettings s = settings_with_threads(2);
            s.shade = shade;
            s.light = scene.light;
            const TraceImages a = render(sdf, cam, s);
            const TraceImages b = render_packets(sdf, cam, s);
            CAPTURE(name, shade);
            const ImageDiff depth = compare_images(a.depth, b.depth, 0.0f);
            const ImageDiff steps = compare_images(a.steps, b.steps, 0.0f);
            CAPTURE(depth.max_error, depth.max_x, depth.max_y, depth.failing_pixels);
            CAPTURE(steps.max_error, steps.failing_pixels);
            CHECK(a.depth.pixels == b.depth.pixels);
            CHECK(a.steps.pixels == b.steps.pixels);
            CHECK(a.reason.pixels == b.reason.pixels);
            CHECK(a.shaded.pixels == b.shaded.pixels);
            CHECK(a.evaluations == b.evaluations);
        }
    }
}

TEST_CASE("trace without diagnostics writes depth and shaded only, the same floats",
          "[kit][trace]") {
    const Scene scene = builtin_scene("classic");
    const Program sdf(scene.root);
    const Camera cam = small_classic_camera(scene);
    for (bool prune : {false, true}) {
        TraceSettings s = settings_with_threads(2);
        s.light = scene.light;
        s.prune = prune;
        TraceImages with = render_packets(sdf, cam, s);
        s.diagnostics = false;
        TraceImages without = with;  // a frame reused: the images it no longer needs are dropped
        render_packets_into(sdf, cam, s, without);
        CAPTURE(prune);
        CHECK(without.steps.empty());
        CHECK(without.reason.empty());
        CHECK(without.program_length.empty());
        CHECK(without.depth.pixels == with.depth.pixels);
        CHECK(without.shaded.pixels == with.shaded.pixels);
        CHECK(without.evaluations == with.evaluations);
    }
    TraceSettings s = settings_with_threads(2);
    s.diagnostics = false;
    const TraceImages scalar = render(sdf, cam, s);
    CHECK(scalar.steps.empty());
    CHECK(scalar.reason.empty());
    CHECK(scalar.depth.pixels == render(sdf, cam, settings_with_threads(2)).depth.pixels);
}

TEST_CASE("trace render_packets handles the step budget, zero steps and an empty scene",
          "[kit][trace]") {
    const Scene scene = builtin_scene("classic");
    const Camera cam = small_classic_camera(scene);
    for (int max_steps : {0, 1, 7}) {
        TraceSettings s = settings_with_threads(2);
        s.max_steps = max_steps;
        const Program sdf(scene.root);
        const TraceImages a = render(sdf, cam, s);
        const TraceImages b = render_packets(sdf, cam, s);
        CAPTURE(max_steps);
        CHECK(a.depth.pixels == b.depth.pixels);
        CHECK(a.steps.pixels == b.steps.pixels);
        CHECK(a.reason.pixels == b.reason.pixels);
        CHECK(a.evaluations == b.evaluations);
    }
    const Program empty(unite({}));
    const TraceImages e = render_packets(empty, cam, settings_with_threads(2));
    long misses = 0;
    for (float r : e.reason.pixels) misses += r == float(int(StopReason::miss));
    CHECK(misses == 64 * 36);
    CHECK(count_non_finite(e.depth) == 0);
}
