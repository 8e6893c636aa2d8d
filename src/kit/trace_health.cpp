// The counts of a traced frame that say whether to trust it (kit/trace_health.hpp).
#include "kit/trace_health.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace kit {

namespace {
std::string share(long n, long of) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.1f%% (%ld of %ld)",
                  of > 0 ? 100.0 * double(n) / double(of) : 0.0, n, of);
    return buf;
}
std::string g3(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", v);
    return buf;
}
}  // namespace

float scene_size(const Camera& camera) { return length(camera.target - camera.eye); }

float scene_epsilon(const Camera& camera) {
    const float size = scene_size(camera);
    return 1e-4f * (size < 10.0f ? size / 10.0f : size > 1000.0f ? size / 1000.0f : 1.0f);
}

Scene scaled_scene(Scene s, float factor) {
    char name[32];
    std::snprintf(name, sizeof name, " x %g", double(factor));
    s.name += name;
    s.root = scale(factor, s.root);
    s.camera.eye *= factor, s.camera.target *= factor, s.light *= factor;
    return s;
}

Scene grazing_floor(int width, int height) {
    Scene s;
    s.name = "floor seen at 0.5 degrees";
    s.root = plane({0, 1, 0}, 0.0f);
    s.camera = Camera{{0.0f, 0.05f, 0.0f},
                      {0.0f, 0.05f - 10.0f * std::tan(radians(0.5f)), -10.0f},
                      {0, 1, 0},
                      2.0f,
                      width,
                      height};
    return s;
}

TraceHealth trace_health(const TraceImages& frame, const TraceSettings& s, const Camera& camera) {
    if (frame.reason.empty() || frame.depth.empty() || frame.reason.width != frame.depth.width ||
        frame.reason.height != frame.depth.height)
        throw std::invalid_argument("trace_health: the frame needs its depth and reason images "
                                    "(TraceSettings::diagnostics on)");
    TraceHealth h;
    h.epsilon = s.epsilon;
    h.scene_size = scene_size(camera);
    h.tiny_scene = h.scene_size < 100.0f * s.epsilon;
    for (int y = 0; y < frame.reason.height; ++y)
        for (int x = 0; x < frame.reason.width; ++x) {
            ++h.pixels;
            switch (StopReason(int(frame.reason.at(x, y)))) {
            case StopReason::hit:
                ++h.hits;
                if (s.epsilon >= 0.01f * frame.depth.at(x, y)) ++h.coarse_hits;
                break;
            case StopReason::miss: ++h.misses; break;
            case StopReason::budget: ++h.budget; break;
            case StopReason::bad_value: ++h.bad_value; break;
            }
        }
    return h;
}

std::string TraceHealth::summary() const {
    std::string s =
        "budget spent on " + share(budget, pixels) +
        " of the pixels; hits coarser than 1% of their depth: " + share(coarse_hits, hits) +
        " of the hits";
    if (bad_value > 0) s += "; NaN distances on " + share(bad_value, pixels) + " of the pixels";
    s += "; epsilon " + g3(epsilon) + ", scene size " + g3(scene_size);
    if (tiny_scene) s += " (smaller than 100 epsilon)";
    return s;
}

std::string TraceHealth::hint() const {
    if (tiny_scene || coarse_hits > hits / 100)
        return "hint: epsilon is a large share of this scene: scale epsilon with the scene (about "
               "1e-5 of "
               "its size) or use a footprint epsilon";
    if (budget > pixels / 100)
        return "hint: rays graze the surface and creep: raise the step budget, over-relax, or use "
               "a "
               "footprint epsilon that grows with t";
    if (bad_value > 0)
        return "hint: the field gives NaN somewhere along these rays: check the scene's parameters";
    return "";
}

TraceHealth trace_health(const Scene& scene, TraceSettings settings) {
    settings.shade = false;
    return trace_health(render_packets(Program(scene.root), scene.camera, settings), settings,
                        scene.camera);
}

}  // namespace kit
