// Built-in scenes. "classic" is exactly the scene of shared/peers/README.md (glsl_trace.py):
// sphere, box and torus in a row, seen from (8, 5, 7) with the shader's 45-degree convention.
#include "kit/scenes.hpp"

#include "kit/scene_file.hpp"

#include <filesystem>
#include <stdexcept>

namespace kit {

namespace {

Scene classic() {
    Scene s;
    s.name = "classic";
    s.root = unite({translate({-2.0f, 0.0f, 0.0f}, sphere(1.0f)), box(vec3(0.75f)),
                    translate({2.2f, 0.0f, 0.0f}, torus(1.0f, 0.35f))});
    s.camera = camera_classic_convention({8, 5, 7}, {0, 0, 0}, {0, 1, 0}, 45.0f, 640, 360);
    s.light = {4, 8, 6};
    return s;
}

// Every operation of Lab 01 once: CSG, a rotation, a uniform scale, a smooth blend, repetition.
Scene csg() {
    Scene s;
    s.name = "csg";
    Node carved = subtract(intersect({box(vec3(0.8f)), sphere(1.05f)}), cylinder(0.45f, 1.2f));
    Node blob = smooth_unite(
        0.5f, {translate({-0.45f, 0, 0}, sphere(0.5f)), translate({0.45f, 0.1f, 0}, sphere(0.4f))});
    Node ring = rotate({1, 0, 0}, 90.0f, scale(0.8f, torus(1.0f, 0.25f)));
    Node studs = intersect({repeat(vec3(0.5f), sphere(0.15f)), box({1.0f, 0.2f, 1.0f})});
    s.root = unite({translate({-2.3f, 0, 0}, carved), blob, translate({2.3f, 0, 0}, ring),
                    translate({0, -1.2f, 0}, studs)});
    s.camera = Camera{{0.4f, 2.8f, 6.0f}, {0, -0.3f, 0}, {0, 1, 0}, 40.0f, 640, 360};
    s.light = {4, 8, 6};
    return s;
}

// --- the stiff scenes of Lab 02 (ray marching) ------------------------------------------------

// A floor seen at a low angle, and a sphere on it: far rays graze the plane, steps pile up.
Scene grazing() {
    Scene s;
    s.name = "grazing";
    s.root = unite({plane({0, 1, 0}, 1.0f), translate({0.0f, 0.0f, -2.0f}, sphere(1.0f))});
    s.camera = Camera{{0.0f, -0.75f, 6.0f}, {0.0f, -0.85f, 0.0f}, {0, 1, 0}, 40.0f, 640, 360};
    s.light = {4, 8, 6};
    return s;
}

// Features thinner than a fixed step of 0.05: a plate 0.02 thick, a ring with a 0.01 tube and
// a rod of radius 0.01. Fixed steps jump over them; sphere tracing cannot.
Scene thin() {
    Scene s;
    s.name = "thin";
    s.root = unite({translate({-1.8f, 0, 0}, rotate({0, 1, 0}, 30.0f, box({0.9f, 0.9f, 0.01f}))),
                    torus(0.9f, 0.01f), translate({1.8f, 0, 0}, cylinder(0.01f, 1.0f)),
                    translate({1.8f, 0, 0}, rotate({1, 0, 0}, 90.0f, cylinder(0.01f, 0.8f)))});
    s.camera = Camera{{0.0f, 2.0f, 6.0f}, {0, 0, 0}, {0, 1, 0}, 40.0f, 640, 360};
    s.light = {4, 8, 6};
    return s;
}

// The classic spheres blended with a strong smooth union (k = 1.5): still a bound, so no
// holes, but it under-estimates the distance around the blend and costs more steps there.
Scene blend() {
    Scene s = classic();
    s.name = "blend";
    s.root = smooth_unite(1.5f, {translate({-2.0f, 0.0f, 0.0f}, sphere(1.0f)), box(vec3(0.75f)),
                                 translate({2.2f, 0.0f, 0.0f}, torus(1.0f, 0.35f))});
    return s;
}

// The classic scene and its camera moved D units along x: the picture is the same, but every
// point on a ray is a float near D, spaced D * 2^-23 apart.
Scene classic_far(float D, const char* name) {
    Scene s = classic();
    s.name = name;
    s.root = translate({D, 0.0f, 0.0f}, s.root);
    s.camera.eye += vec3(D, 0, 0), s.camera.target += vec3(D, 0, 0);
    s.light += vec3(D, 0, 0);
    return s;
}
Scene far1e4() { return classic_far(1e4f, "far1e4"); }
Scene far1e6() { return classic_far(1e6f, "far1e6"); }

// Many primitives (Lab 06): a 12 x 12 field of small blended and intersected shapes on a floor,
// 289 primitives in all, seen at an angle, so most shapes are far from most tiles of the image.
Scene field() {
    Scene s;
    s.name = "field";
    std::vector<Node> shapes;
    for (int i = 0; i < 12; ++i)
        for (int j = 0; j < 12; ++j) {
            const vec3 at(float(i) - 5.5f, 0.0f, float(j) - 5.5f);
            const float r = 0.22f + 0.04f * float((i * 7 + j * 3) % 5);
            Node shape =
                (i + j) % 2 == 0
                    ? smooth_unite(0.15f, {sphere(r), translate({0, r, 0}, sphere(0.6f * r))})
                    : intersect({box(vec3(r)), sphere(1.3f * r)});
            shapes.push_back(translate(at + vec3(0, r, 0), shape));
        }
    Node floor = translate({0, -0.02f, 0}, box({7.0f, 0.02f, 7.0f}));
    s.root = unite({floor, unite(std::move(shapes))});
    s.camera = Camera{{0.0f, 6.0f, 11.0f}, {0.0f, 0.0f, 1.0f}, {0, 1, 0}, 45.0f, 640, 360};
    s.light = {4, 8, 6};
    return s;
}

struct Entry {
    const char* name;
    const char* about;
    Scene (*make)();
    bool many_primitives = false;  ///< left out of window_scene_names()
};
const Entry kScenes[] = {
    {"classic", "sphere, box and torus of the peer benchmarks (camera (8, 5, 7))", classic},
    {"csg", "every Lab 01 operation: CSG, rotation, scale, smooth union, repetition", csg},
    {"grazing", "a floor seen at a low angle and a sphere: grazing rays pile up steps", grazing},
    {"thin", "a plate, a ring and rods thinner than a fixed step of 0.05", thin},
    {"blend", "the classic shapes in a strong smooth union (k = 1.5): a bound, more steps", blend},
    {"far1e4", "the classic scene and camera moved 1e4 units along x (float precision of t)",
     far1e4},
    {"far1e6", "the classic scene and camera moved 1e6 units along x (float precision of t)",
     far1e6},
    {"field", "many primitives: 12 x 12 blended and intersected shapes on a floor (Lab 06)", field,
     true},
};

}  // namespace

std::vector<std::string> builtin_scene_names() {
    std::vector<std::string> names;
    for (const Entry& e : kScenes) names.push_back(e.name);
    return names;
}

std::vector<std::string> window_scene_names() {
    std::vector<std::string> names;
    for (const Entry& e : kScenes)
        if (!e.many_primitives) names.push_back(e.name);
    return names;
}

std::string builtin_scene_description(const std::string& name) {
    for (const Entry& e : kScenes)
        if (name == e.name) return e.about;
    return {};
}

Scene builtin_scene(const std::string& name) {
    for (const Entry& e : kScenes)
        if (name == e.name) return e.make();
    std::string list;
    for (const Entry& e : kScenes) list += std::string(list.empty() ? "" : ", ") + e.name;
    throw std::invalid_argument("no built-in scene '" + name + "'; the built-in scenes are " +
                                list);
}

Scene resolve_scene(const std::string& arg) {
    for (const Entry& e : kScenes)
        if (arg == e.name) return e.make();
    if (std::filesystem::exists(arg)) return load_scene(arg);
    std::string list;
    for (const Entry& e : kScenes) list += std::string(list.empty() ? "" : ", ") + e.name;
    throw std::invalid_argument("--scene '" + arg + "' is neither a built-in scene (" + list +
                                ") nor a scene file (a .scene or a .vm expression) that exists");
}

}  // namespace kit
