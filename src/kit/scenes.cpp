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
    Node blob = smooth_unite(0.5f, {translate({-0.45f, 0, 0}, sphere(0.5f)),
                                    translate({0.45f, 0.1f, 0}, sphere(0.4f))});
    Node ring = rotate({1, 0, 0}, 90.0f, scale(0.8f, torus(1.0f, 0.25f)));
    Node studs = intersect({repeat(vec3(0.5f), sphere(0.15f)), box({1.0f, 0.2f, 1.0f})});
    s.root = unite({translate({-2.3f, 0, 0}, carved), blob, translate({2.3f, 0, 0}, ring),
                    translate({0, -1.2f, 0}, studs)});
    s.camera = Camera{{0.4f, 2.8f, 6.0f}, {0, -0.3f, 0}, {0, 1, 0}, 40.0f, 640, 360};
    s.light = {4, 8, 6};
    return s;
}

struct Entry {
    const char* name;
    const char* about;
    Scene (*make)();
};
const Entry kScenes[] = {
    {"classic", "sphere, box and torus of the peer benchmarks (camera (8, 5, 7))", classic},
    {"csg", "every Lab 01 operation: CSG, rotation, scale, smooth union, repetition", csg},
};

}  // namespace

std::vector<std::string> builtin_scene_names() {
    std::vector<std::string> names;
    for (const Entry& e : kScenes) names.push_back(e.name);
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
    throw std::invalid_argument("no built-in scene '" + name + "'; the built-in scenes are " + list);
}

Scene resolve_scene(const std::string& arg) {
    for (const Entry& e : kScenes)
        if (arg == e.name) return e.make();
    if (std::filesystem::exists(arg)) return load_scene(arg);
    std::string list;
    for (const Entry& e : kScenes) list += std::string(list.empty() ? "" : ", ") + e.name;
    throw std::invalid_argument("--scene '" + arg + "' is neither a built-in scene (" + list +
                                ") nor a scene file that exists");
}

}  // namespace kit
