// The engine's sphere tracer: renders any SDF (a compiled scene or any callable, such as a
// student's function) into depth, step-count, stop-reason and shaded images, over tiles on all
// cores. It only computes what is asked for: no shading (and no normal evaluations) unless wanted.
#pragma once

#include "kit/camera.hpp"
#include "kit/function_ref.hpp"
#include "kit/image.hpp"
#include "kit/scene.hpp"

#include <atomic>
#include <cmath>
#include <functional>

namespace kit {

/// Why a ray stopped. Stored in the reason image as its numeric value.
enum class StopReason : int { hit = 0, miss = 1, budget = 2, bad_value = 3 };
const char* stop_reason_name(StopReason r);

struct TraceSettings {
    float epsilon = 1e-4f;  ///< hit when d < epsilon (scene units)
    float t_max = 100.0f;   ///< miss when t >= t_max
    int max_steps = 255;    ///< the step budget: SDF evaluations per ray
    bool shade = true;      ///< compute the shaded image (6 more evaluations per hit)
    /// write the steps and reason images (and render_packets' program_length): what heatmaps
    /// and stop-reason figures show. Off, they are left empty and a frame writes depth and
    /// shaded only: 16 bytes a pixel instead of 28, which is most of a pruned frame's memory
    /// traffic (the march itself stays in cache).
    bool diagnostics = true;
    vec3 light{4.0f, 8.0f, 6.0f};
    int threads = 0;  ///< 0: all cores
    /// render_packets only: leave out what the scene does not need. Tiles and depth ranges of
    /// their rays march a program pruned to what can win there (kit/prune.hpp), and cross ranges
    /// that a bound proves empty without a step. The same hits, depths to about epsilon (a ray
    /// resumes past an empty range where it would have stepped), fewer steps; so a ray that spent
    /// the budget unpruned (grazing a floor) may now end in a hit or a miss.
    bool prune = false;
    /// A compiled scene with a node unsafe to step by (Program::steps_checked) has each step
    /// proved clear of the surface (see sphere_trace). Off, it is stepped by its value as it is:
    /// to show what goes wrong, and to test the packet evaluator on expressions.
    bool check_steps = true;
};

struct RayResult {
    float t = 0;    ///< distance along the ray at the stop
    int steps = 0;  ///< SDF evaluations
    StopReason reason = StopReason::miss;
};

/// Sphere tracing of one ray, with the loop of the classic GLSL tracer: evaluate d at t; hit if
/// d < epsilon; else t += d; miss once t >= t_max; the budget is spent after max_steps.
/// (The engine's reference for Lab 02's lab02.t2; a compiled scene takes the direct overload.)
/// A compiled scene is stepped by its marching program (Program::marching); one with a node
/// unsafe to step by (Program::steps_checked) has every step checked against the program's
/// interval over the step's segment, and halved until it is proved clear of the surface, so
/// it hits the first surface however much the node overstates the distance (slower: each check
/// is an evaluation, and counts as a step).
RayResult sphere_trace(SdfRef sdf, const Ray& ray, const TraceSettings& s);
RayResult sphere_trace(const Program& sdf, const Ray& ray, const TraceSettings& s);

/// Fixed-step marching of one ray (the engine's reference for Lab 02's lab02.t1): samples
/// t = i * dt, a hit at the first sample where d <= 0; same stop reasons and budget as above.
RayResult fixed_step_trace(SdfRef sdf, const Ray& ray, float dt, const TraceSettings& s);

/// Central-difference normal with step h (6 evaluations); (0, 0, 0) when there is no direction.
vec3 normal_central(SdfRef sdf, vec3 p, float h);
vec3 normal_central(const Program& sdf, vec3 p, float h);

/// Ambient + diffuse + specular, as in the classic shader (light, eye, normal n).
vec3 shade_phong(vec3 p, vec3 n, vec3 eye, vec3 light);

struct TraceImages {
    Image depth;   ///< t at the hit; t_max where the ray did not hit (a far plane, never NaN)
    Image steps;   ///< SDF evaluations per pixel (without the shading's); empty without diagnostics
    Image reason;  ///< StopReason as a number; empty without diagnostics
    Image shaded;  ///< RGB, black background (empty unless settings.shade)
    long evaluations = 0;  ///< all SDF evaluations, shading included
    /// render_packets only: instructions executed (program length per evaluation, summed), and
    /// per pixel the mean program length of its march's evaluations (the pruning heatmap; 0 for
    /// a ray that crossed only empty space; empty without diagnostics).
    long node_evaluations = 0;
    Image program_length;
};

/// Renders `sdf` seen by `camera` (any callable: a student's function renders as the engine's).
TraceImages render(SdfRef sdf, const Camera& camera, const TraceSettings& s);
TraceImages render(const Program& sdf, const Camera& camera, const TraceSettings& s);

/// The fast path for a compiled scene: the same images as render(program, camera, s), bit for
/// bit, but rays are marched 48 at a time in structure-of-arrays form (packets of neighbouring
/// pixels), the program is evaluated on arrays the compiler vectorises, and the shading's
/// normals and colours are computed in packets too. Tiles on all cores, as render(). A scene
/// whose steps are checked (Program::steps_checked) is rendered by render(), a ray at a time.
TraceImages render_packets(const Program& program, const Camera& camera, const TraceSettings& s);
/// render_packets into `out`, reusing its images when they already have the right size: a frame
/// loop (the window, a benchmark) then allocates nothing per frame. Every pixel is written.
void render_packets_into(const Program& program, const Camera& camera, const TraceSettings& s,
                         TraceImages& out);

}  // namespace kit
