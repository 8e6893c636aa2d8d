// Lab 01 — the program's pictures: your functions where they are done and the engine's where
// not (labelled on every figure), the lab's scene for each task, and the three figures.
#include "views.hpp"

#include "lab01.hpp"

#include "kit/figure.hpp"
#include "kit/scenes.hpp"
#include "kit/slice.hpp"
#include "kit/task.hpp"
#include "kit/trace.hpp"
#include "kit/trace_health.hpp"
#include "kit/measure.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace lab01 {

namespace {

using namespace kit;

constexpr int kFunctions = 11;
// The task of each function, in the order of function_names() and of kit::SdfOps.
const char* const kTask[kFunctions] = {"lab01.t1", "lab01.t1", "lab01.t1", "lab01.t1",
                                       "lab01.t2", "lab01.t2", "lab01.t2", "lab01.t4",
                                       "lab01.t3", "lab01.t3", "lab01.t3"};

// Which functions a scene calls: the tree evaluator visits every node at every point, so one
// evaluation through counting wrappers tells.
std::array<bool, kFunctions> used_by(const Node& root) {
    std::array<bool, kFunctions> used{};
    const SdfOps& e = engine_ops();
    SdfOps ops{
        [&](vec3 p, float r) { return used[0] = true, e.sphere(p, r); },
        [&](vec3 p, vec3 b) { return used[1] = true, e.box(p, b); },
        [&](vec3 p, vec2 t) { return used[2] = true, e.torus(p, t); },
        [&](vec3 p, float r, float h) { return used[3] = true, e.cylinder(p, r, h); },
        [&](float a, float b) { return used[4] = true, e.op_union(a, b); },
        [&](float a, float b) { return used[5] = true, e.op_intersection(a, b); },
        [&](float a, float b) { return used[6] = true, e.op_subtraction(a, b); },
        [&](float a, float b, float k) { return used[7] = true, e.op_smooth_union(a, b, k); },
        [&](vec3 p, mat3 R, vec3 t) { return used[8] = true, e.op_rigid(p, R, t); },
        [&](vec3 p, float s, const SdfFn& f) { return used[9] = true, e.op_scale(p, s, f); },
        [&](vec3 p, vec3 c) { return used[10] = true, e.op_repeat(p, c); }};
    eval_tree(root, vec3(0.3f), ops);
    return used;
}

// The task a figure shows as not implemented: when the scene uses none of your functions, the
// first task (in task order) of those it uses; "" when any of yours is in it.
std::string none_yours(const Node& root, const Mix& mix) {
    std::array<bool, kFunctions> used = used_by(root);
    std::string first;
    for (int i = 0; i < kFunctions; ++i) {
        if (!used[i]) continue;
        if (mix.yours[i]) return {};
        if (first.empty() || std::string(kTask[i]) < first) first = kTask[i];
    }
    return first;
}

// A scene with its parts in a row along x, seen from the front and a little above.
Scene row_scene(const std::string& name, std::vector<Node> parts, float spacing) {
    Scene s;
    s.name = name;
    for (size_t i = 0; i < parts.size(); ++i)
        parts[i] =
            translate({spacing * (float(i) - 0.5f * float(parts.size() - 1)), 0, 0}, parts[i]);
    s.root = unite(std::move(parts));
    s.camera = Camera{{0.0f, 2.6f, 6.5f}, {0, -0.1f, 0}, {0, 1, 0}, 40.0f, 640, 360};
    return s;
}

}  // namespace

const std::vector<std::string>& function_names() {
    static const std::vector<std::string> names{
        "sdSphere",      "sdBox",         "sdTorus", "sdCylinder", "opUnion", "opIntersection",
        "opSubtraction", "opSmoothUnion", "opRigid", "opScale",    "opRepeat"};
    return names;
}

const Mix& student_mix() {
    static const Mix mix = [] {
        const SdfOps& e = engine_ops();
        Mix m;
        m.ops = e;
        auto done = [&](auto&& probe) {
            m.yours.push_back(unfinished_task(probe).empty());
            return m.yours.back();
        };
        auto zero = [](vec3) { return 0.0f; };
        if (done([] { sdSphere(vec3(1), 1); })) m.ops.sphere = sdSphere;
        if (done([] { sdBox(vec3(1), vec3(1)); })) m.ops.box = sdBox;
        if (done([] { sdTorus(vec3(1), vec2(1)); })) m.ops.torus = sdTorus;
        if (done([] { sdCylinder(vec3(1), 1, 1); })) m.ops.cylinder = sdCylinder;
        if (done([] { opUnion(0, 1); })) m.ops.op_union = opUnion;
        if (done([] { opIntersection(0, 1); })) m.ops.op_intersection = opIntersection;
        if (done([] { opSubtraction(0, 1); })) m.ops.op_subtraction = opSubtraction;
        if (done([] { opSmoothUnion(0, 1, 1); })) m.ops.op_smooth_union = opSmoothUnion;
        if (done([] { opRigid(vec3(1), mat3(1), vec3(0)); })) m.ops.op_rigid = opRigid;
        if (done([&] { opScale(vec3(1), 1, zero); })) m.ops.op_scale = opScale;
        if (done([] { opRepeat(vec3(1), vec3(1)); })) m.ops.op_repeat = opRepeat;
        return m;
    }();
    return mix;
}

std::string engine_label(const Node& root, const Mix& mix) {
    std::array<bool, kFunctions> used = used_by(root);
    std::string label;
    for (const char* task : {"lab01.t1", "lab01.t2", "lab01.t3", "lab01.t4"}) {
        std::vector<std::string> engine;
        bool all = true;
        for (int i = 0; i < kFunctions; ++i)
            if (used[i] && kTask[i] == std::string(task)) {
                if (mix.yours[i]) all = false;
                else engine.push_back(function_names()[i]);
            }
        if (engine.empty()) continue;
        label += label.empty() ? "engine: " : ", ";
        if (all) label += task;
        else
            for (size_t j = 0; j < engine.size(); ++j)
                label += (j ? ", " : "") + engine[j] +
                         (j + 1 == engine.size() ? " (" + std::string(task) + ")" : "");
    }
    return label;
}

std::vector<bool> used_functions(const Node& root) {
    std::array<bool, kFunctions> used = used_by(root);
    return std::vector<bool>(used.begin(), used.end());
}

const std::string& function_task(size_t i) {
    static const std::vector<std::string> tasks(kTask, kTask + kFunctions);
    return tasks.at(i);
}

std::string panel_owner(const Node& root, const Mix& mix) {
    const std::string none = none_yours(root, mix), label = engine_label(root, mix);
    if (!none.empty()) return "engine — " + none + " is not done yet";
    return label.empty() ? "yours" : "yours + " + label;
}

std::vector<std::string> task_scene_names() {
    return {"t1-primitives", "t2-csg", "t3-transforms", "t4-smooth"};
}

Scene lab_scene(const std::string& name) {
    if (name == "t1-primitives")  // the four primitives alone, placed in a row
        return row_scene(
            name, {sphere(0.7f), box({0.6f, 0.45f, 0.5f}), torus(0.6f, 0.2f), cylinder(0.4f, 0.6f)},
            1.65f);
    if (name == "t2-csg")  // one shape per operator: union, intersection, subtraction
        return row_scene(name,
                         {unite({box({0.8f, 0.25f, 0.25f}), cylinder(0.3f, 0.75f)}),
                          intersect({box(vec3(0.6f)), sphere(0.8f)}),
                          subtract(box(vec3(0.6f)), sphere(0.75f))},
                         2.3f);
    if (name == "t3-transforms")  // a rotation, a uniform scale, a repetition (cut by a box)
        return row_scene(name,
                         {rotate({1, 1, 0}, 35.0f, box({0.6f, 0.35f, 0.35f})),
                          scale(1.6f, torus(0.4f, 0.13f)),
                          intersect({repeat(vec3(0.45f), sphere(0.16f)), box({0.7f, 0.2f, 0.7f})})},
                         2.3f);
    if (name == "t4-smooth")  // two spheres and a box with a sphere, each pair smoothly united
        return row_scene(name,
                         {smooth_unite(0.5f, {translate({-0.45f, 0, 0}, sphere(0.55f)),
                                              translate({0.5f, 0.15f, 0}, sphere(0.45f))}),
                          smooth_unite(0.35f, {box({0.6f, 0.2f, 0.6f}),
                                               translate({0, 0.4f, 0}, sphere(0.35f))})},
                         3.0f);
    return resolve_scene(name);
}

namespace {
// The slice plane of a figure: z = slice_z, 4.5 units high, as wide as the camera's aspect.
SlicePlane figure_plane(ivec2 size, float slice_z) {
    SlicePlane plane;
    plane.origin = vec3(0, 0, slice_z);
    float aspect = float(size.x) / float(size.y);
    plane.lo = vec2(-2.25f * aspect, -2.25f), plane.hi = vec2(2.25f * aspect, 2.25f);
    return plane;
}
}  // namespace

Canvas figure(const Scene& scene, View view, float slice_z) {
    const Node& root = scene.root;
    const Mix& mix = student_mix();
    auto yours = [&](vec3 p) { return eval_tree(root, p, mix.ops); };
    Program reference(root);
    std::string unfinished = none_yours(root, mix), label = engine_label(root, mix);
    const std::string who =
        label.empty() || !unfinished.empty() ? "your lab01.cpp" : "yours + engine";
    const std::string mixed = label.empty() ? "" : "   |   " + label;
    const Camera& cam = scene.camera;
    ivec2 size(cam.width, cam.height);
    SlicePlane plane = figure_plane(size, slice_z);
    if (view == View::render) {
        TraceSettings ts;
        ts.light = scene.light, ts.epsilon = scene_epsilon(cam);  // relative to the scene's size
        TraceImages traced = render(reference, cam, ts);
        const TraceHealth health = trace_health(traced, ts, cam);
        Image ref = traced.shaded;
        Panel mine{who, {}, unfinished},
            diff{"difference x4", {}, unfinished, ColorScale{0, 1, Colormap::magma, false}, "x4"};
        if (unfinished.empty())
            unfinished = unfinished_task([&] { mine.image = render(yours, cam, ts).shaded; });
        if (unfinished.empty()) {
            diff.image = difference_heatmap(mine.image, ref, 4.0f, &*diff.scale);
        }
        mine.unfinished = diff.unfinished = unfinished;
        return draw_panels({mine, {"reference (engine)", ref}, diff}, size,
                           "scene '" + scene.name + "': sphere traced, eps " +
                               fmt(ts.epsilon, "%.2g") + ", 255 steps" +
                               (health.ok() ? "" : "; " + health.hint()) + mixed);
    }
    if (view == View::slice) {
        float px = plane.pixel_size(size.x);
        Panel mine{who + ", z = " + std::to_string(slice_z).substr(0, 5), {}, unfinished};
        if (unfinished.empty())
            mine.unfinished = unfinished_task([&] {
                mine.image = colour_slice(sample_slice(yours, plane, size.x, size.y), 0.25f, px);
            });
        Panel ref{"reference (engine)",
                  colour_slice(sample_slice(reference, plane, size.x, size.y), 0.25f, px)};
        return draw_panels({mine, ref}, size,
                           "iso-lines every 0.25; white: the surface f = 0" + mixed);
    }
    ColorScale scale{1e-3f, 1.0f, Colormap::magma, true};
    Panel mine{who + ": | |grad f| - 1 |", {}, unfinished, scale, "error"};
    if (unfinished.empty())
        mine.unfinished = unfinished_task([&] {
            mine.image =
                apply_colormap(gradient_error_slice(yours, plane, size.x, size.y, 1e-3f), scale);
        });
    Panel ref{"reference (engine)",
              apply_colormap(gradient_error_slice(reference, plane, size.x, size.y, 1e-3f), scale),
              "", scale, "error"};
    return draw_panels({mine, ref}, size,
                       "dark: an exact distance; bright: only a bound (or worse)" + mixed);
}

Canvas task_figure(const Scene& scene) {
    Canvas top = figure(scene, View::render, 0.0f);
    const Mix& mix = student_mix();
    auto yours = [&](vec3 p) { return eval_tree(scene.root, p, mix.ops); };
    Program reference(scene.root);
    ivec2 size(scene.camera.width, scene.camera.height);
    SlicePlane plane = figure_plane(size, 0.0f);
    float px = plane.pixel_size(size.x);
    Image ref = sample_slice(reference, plane, size.x, size.y);
    std::string unfinished = none_yours(scene.root, mix);
    ColorScale scale{1e-4f, 1.0f, Colormap::magma, true};
    Panel mine{"slice z = 0, yours", {}, unfinished},
        diff{"|your f - engine f|", {}, unfinished, scale, "|df|"};
    if (unfinished.empty())
        mine.unfinished = diff.unfinished = unfinished_task([&] {
            Image f = sample_slice(yours, plane, size.x, size.y), d = f;
            for (size_t i = 0; i < d.pixels.size(); ++i)
                d.pixels[i] = std::max(std::abs(f.pixels[i] - ref.pixels[i]), 1e-6f);
            mine.image = colour_slice(f, 0.25f, px), diff.image = apply_colormap(d, scale);
        });
    Canvas bottom =
        draw_panels({mine, {"reference (engine)", colour_slice(ref, 0.25f, px)}, diff}, size,
                    "the field on the plane z = 0: iso-lines every 0.25, white the surface");
    Canvas both(std::max(top.width(), bottom.width()), top.height() + bottom.height());
    both.image(top.to_image(), {0, 0}, vec2(top.width(), top.height()));
    both.image(bottom.to_image(), {0, float(top.height())}, vec2(bottom.width(), bottom.height()));
    return both;
}

}  // namespace lab01
