// Saying it when a traced picture is wrong: how many pixels spent the step budget, how many hit
// with an epsilon that is a visible share of their depth, whether the scene is smaller than
// epsilon can resolve, and a one-line hint. Counted from a frame's images after the render.
#pragma once

#include "kit/scene.hpp"
#include "kit/trace.hpp"

#include <string>

namespace kit {

struct TraceHealth {
    long pixels = 0, hits = 0, misses = 0, budget = 0, bad_value = 0;
    /// Hits where epsilon is at least 1% of the depth: the ray stopped at a distance that is a
    /// visible share of the scene, so depths and silhouettes are off by about that much.
    long coarse_hits = 0;
    float epsilon = 0, scene_size = 0;
    bool tiny_scene = false;  ///< scene_size below 100 epsilon: epsilon cannot resolve the scene
    /// "budget spent on 40.0% of the pixels (20480 of 51200); 0 hits coarser than 1% ..." (one
    /// line).
    std::string summary() const;
    /// What to do about it, one line ("" when nothing is wrong).
    std::string hint() const;
    bool ok() const { return hint().empty(); }
};

/// The size a scene is seen at: the camera's distance to its target (scene units).
float scene_size(const Camera& camera);
/// Epsilon for a scene of that size: 1e-4 for scenes seen from 10 to 1000 units (the classic
/// scene's), in proportion to the size outside (1e-5 of it), so that a tiny scene is resolved
/// and a far one stays above float resolution. For the labs that do not teach epsilon.
float scene_epsilon(const Camera& camera);

/// The two scenes where a plain epsilon or budget gives a wrong picture, as the tracing labs'
/// reports and tests show them: `scene` with its camera and light scaled by `factor` (the
/// classic scene x 1e-4 is the size of the default epsilon), and the floor y = 0 seen from 0.05
/// above it, 0.5 degrees down, fov 2 (the rays graze it and spend the budget).
Scene scaled_scene(Scene scene, float factor);
Scene grazing_floor(int width, int height);

/// Counts a frame (it needs the reason image: TraceSettings::diagnostics, the default) traced
/// with `settings` by `camera`. Throws std::invalid_argument when the images are missing.
TraceHealth trace_health(const TraceImages& frame, const TraceSettings& settings,
                         const Camera& camera);

/// Traces `scene` from its camera with `settings` (shading off: only the counts are wanted) and
/// counts the frame.
TraceHealth trace_health(const Scene& scene, TraceSettings settings);

}  // namespace kit
