// Lab 03 — the program's figures (views.cpp): normal maps, shaded renders and angular-error
// heatmaps per method, and the 2D step-by-step view of one finite-difference normal.
#pragma once

#include "lab03.hpp"

#include "kit/canvas.hpp"
#include "kit/figure.hpp"
#include "kit/gradient.hpp"
#include "kit/scene.hpp"
#include "kit/slice.hpp"
#include "kit/window.hpp"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace lab03 {

using kit::FdMethod;
inline constexpr FdMethod kMethods[] = {FdMethod::central, FdMethod::forward,
                                        FdMethod::tetrahedron};

/// The task ID of a method ("lab03.t1") and the student's function for it.
const char* task_of(FdMethod m);
Normal student_normal(FdMethod m, const Sdf& f, vec3 p, float h);

/// The image views and the step view.
enum class View { normals, shaded, error, steps };
inline constexpr int kViewCount = 4;
const char* view_name(View v);

/// What a view is drawn from: the scene, the step h, and the step view's point, method and step.
struct FigureState {
    kit::Scene scene;
    View view = View::normals;
    int h_exponent = -3;  ///< h = 10^h_exponent, changed by +/- over decades
    FdMethod method = FdMethod::central;
    int point_index = 0;  ///< which preset point the step view looks at
    int step = 0;         ///< how many evaluations of the step view are shown
    float h() const;
};

/// The step view's preset points of a scene (surface points on the slice z = 0).
std::vector<vec3> step_points(const kit::Scene& scene);

/// The figure of a view at its scene camera's size (panels scaled to fit).
kit::Canvas draw_figure(const FigureState& s);

// --- the window: results computed off its thread (kit::Background), drawn into the stage -----

/// The image views' data: the engine's hits at one size and, per hit, the exact normal and
/// every method's normal, yours and the engine's. `unfinished[m]`: the task ID when yours of
/// method m is not done (its normals are then the engine's).
struct NormalData {
    long serial = 0;  ///< a new number for every result (keys the panels made from it)
    int w = 0, h = 0;
    float step = 0;  ///< h
    std::vector<char> hit;
    std::vector<vec3> p;  ///< the hit point per pixel
    std::vector<Normal> exact;
    std::array<std::vector<Normal>, 3> yours, engine;
    std::array<std::string, 3> unfinished;
};
/// Traces the scene at w x h and estimates every normal (runs your lab03.t1, t2, x1).
NormalData compute_normals(const kit::Scene& scene, float h, int w, int height);

/// The four panels of an image view for one compare mode, from `data`; every `stride`-th
/// pixel (1: all, 4: a quick coarse picture).
struct ImagePanels {
    long serial = 0;
    std::array<kit::Image, 4> image;                      ///< while being made
    std::array<std::shared_ptr<kit::Canvas>, 4> surface;  ///< the images, ready to draw
    std::array<std::string, 4> title;
    std::array<bool, 4> engine{};  ///< the panel shows the engine's (said in its title, in red)
    bool heatmap = false;          ///< panels 1..3 are degrees on kErrorScale
};
ImagePanels make_panels(const NormalData& d, const kit::Scene& scene, View v, kit::Compare c,
                        int stride = 1);
/// The colour scale of the error and difference heatmaps (degrees, log).
const kit::ColorScale& error_scale();

/// One evaluation of f that a normal made, and a recorded normal.
struct Eval {
    vec3 q;
    float v;
};
struct Run {
    std::string unfinished;
    std::vector<Eval> evals;
    Normal n;
};
/// The step view's data: both runs at one point, the exact normal and the field around p.
struct StepData {
    vec3 p{0.0f};
    float h = 0;
    FdMethod method = FdMethod::central;
    Run yours, engine;
    std::optional<vec3> exact;
    kit::SlicePlane plane;
    kit::Image values;  ///< f on the slice (1 channel), for the inspector
    kit::Image slice;   ///< RGB, the field with iso-lines every h
    /// The other difference method at the same point and h (central beside forward), stepped
    /// on the same timeline; null for the tetrahedron.
    std::shared_ptr<const StepData> beside;
    const Run& shown(kit::Compare c) const {  ///< the run the panel shows (yours if done)
        return c == kit::Compare::reference || !yours.unfinished.empty() ? engine : yours;
    }
};
/// Records your normal and the engine's at preset point `point` (runs your function).
StepData compute_steps(const kit::Scene& scene, int point, FdMethod m, float h, ivec2 px);
/// The code panel's title and lines of method m (also while its steps are being recorded).
void method_steps_code(FdMethod m, kit::Steps& s);
/// The timeline's state of the step view at step `at` of the run shown for compare mode c.
kit::Steps step_state(const StepData& d, int at, kit::Compare c);
/// Draws the step view into the stage; `at` evaluations shown.
void draw_steps(kit::Canvas& cv, const kit::Stage& st, const StepData& d, int at);
/// Where the step view's slice is in the stage; its pixel size is the slice's resolution.
kit::Box step_slice_box(const kit::Stage& st);
/// The values under a stage point of the step view.
std::optional<kit::Inspection> inspect_steps(const kit::Stage& st, const StepData& d, int at,
                                             vec2 q);

/// Where the four panels and the colorbar of an image view go in the stage.
struct ImageLayout {
    std::array<kit::Box, 4> panel;
    kit::Box bar;
    ivec2 pixels{1};   ///< a panel's size in pixels (the render's size)
    double title = 0;  ///< text size of the panel titles
};
ImageLayout image_layout(const kit::Stage& st);
void draw_images(kit::Canvas& cv, const kit::Stage& st, const ImagePanels& p);
std::optional<kit::Inspection> inspect_images(const kit::Stage& st, const NormalData& d, View v,
                                              vec2 q);

/// Headless data files: EXR of the exact and estimated normals (RGB in [-1, 1], 0 on misses)
/// and of the angular error (channel 0: degrees; channel 1: 0 miss, 1 a normal, 2 no direction).
void write_exr_files(const FigureState& s, const std::string& out);

}  // namespace lab03
