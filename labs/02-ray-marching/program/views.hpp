// Lab 02 — the program's pictures (views.cpp): the fields it traces, per-pixel images of any
// marcher, the step-count heatmaps, the stop-reason image, and the 2D step-by-step view of a ray.
#pragma once

#include "lab02.hpp"

#include "kit/canvas.hpp"
#include "kit/plot.hpp"
#include "kit/scene.hpp"
#include "kit/slice.hpp"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace lab02 {

/// What the program traces: a kit scene (compiled, with exact intersections when it has them)
/// or one of the lab's fields that are not distances ("stretched", "metaballs").
struct Field {
    std::string name;
    Sdf sdf;
    std::optional<kit::Program> program;  ///< for the engine's packet tracer
    std::optional<kit::Node> root;        ///< for t_true (kit::intersect_node), when supported
    vec3 squash{1.0f};                    ///< "stretched": f(p) = scene(p / squash)
    float lipschitz = 1.0f;               ///< a factor that makes sphere tracing safe on it
    std::string bounds;  ///< a scene's nodes a tracer cannot step by as they are (scene_bounds)
    kit::Camera camera;
    vec3 light{4.0f, 8.0f, 6.0f};
};
/// The lab's own field names (beside the kit's built-in scenes).
std::vector<std::string> lab_field_names();
/// A kit scene name or file, or a lab field; `w`, `h` > 0 resize the camera.
Field make_field(const std::string& name, int w = 0, int h = 0);
/// The exact first hit of a camera ray (double), or kit::no_hit; NaN when the field has none.
double t_true(const Field& f, const Ray& ray);

/// Per-pixel results of one marcher over the field's camera.
struct Frame {
    kit::Image t, steps, reason;  ///< 1 channel each; reason = int(StopReason)
    long evaluations = 0;
    std::string unfinished;  ///< the task ID when the marcher is not implemented yet
    bool engine = false;     ///< the engine's marcher stood in for an unfinished task
};
using Marcher = std::function<RayResult(const Sdf&, const Ray&)>;
Frame trace_frame(const Field& f, const Marcher& march, int threads = 0);
/// The engine's fixed steps (lab02.t1) or sphere tracing (lab02.t2) with the same settings.
Marcher engine_marcher(bool sphere, const MarchSettings& s);
/// Your fixed steps and sphere tracing over the field. When one of the two tasks is not done
/// and the other is, the engine's marcher stands in for it (Frame::engine), so each task shows
/// on its own; when neither is done, both frames say so (Frame::unfinished).
void trace_both(const Field& f, const MarchSettings& s, Frame* fixed, Frame* sphere);
/// "yours: " or "engine: ", for a panel title.
std::string who(const Frame& f);

/// The colour of each stop reason (budget spent: kit::no_value_colour, the reserved grey).
vec3 reason_colour(StopReason r);
kit::Image reason_image(const kit::Image& reason);
/// Steps coloured on one log scale from 1 to `max_steps`; budget-spent pixels reserved grey.
kit::Image steps_image(const Frame& f, float max_steps);

/// The 2D step-by-step view of one ray through a slice of the field that contains the ray.
struct RayView {
    Ray ray;
    bool sphere = true;  ///< sphere tracing, or fixed steps
    int step = 1;        ///< how many evaluations are shown
    MarchSettings settings;
};
struct Sample {
    float t, d;
};
/// The samples the student's marcher evaluates along the ray (the engine's when it is not
/// implemented: `engine_used` says so), and its result.
std::vector<Sample> record_march(const Field& f, const RayView& v, RayResult* result,
                                 bool* engine_used);
/// The recorded samples up to `shown` on a slice of the ray: a dot each (the current one red
/// and larger) and, for sphere tracing, the circle of radius |d| about it (nothing is closer).
/// `to_px(t)` is the canvas point at t along the ray, `px` the slice's world size of a pixel;
/// `line` and `scale` size the strokes and dots (2 and 1 on a 1280 x 720 figure).
void draw_samples(kit::Canvas& c, const std::vector<Sample>& samples, int shown, bool sphere,
                  const std::function<vec2(float)>& to_px, float px, double line, double scale,
                  vec3 dot_colour = vec3(0.1f));
/// The plot of |d| at each sample (`unit`: "step" or "evaluation"): every sample as a line, the
/// first `shown` as dots.
kit::PlotSpec d_plot(const std::vector<Sample>& samples, int shown, const std::string& unit);
/// Where draw_ray_view puts the slice on its 1280 x 720 canvas.
inline const vec2 kSliceAt{20.0f, 64.0f}, kSliceSize{820.0f, 560.0f};
/// Draws the slice, the samples up to v.step, the safe circles, the HUD text, and a plot of
/// d against the step number, into the canvas. Returns the slice's plane (for the mouse).
kit::SlicePlane draw_ray_view(kit::Canvas& c, const Field& f, const RayView& v);

}  // namespace lab02
