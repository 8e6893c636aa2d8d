// Lab 03 — the program's figures (views.cpp): normal maps, shaded renders and angular-error
// heatmaps per method, and the 2D step-by-step view of one finite-difference normal.
#pragma once

#include "lab03.hpp"

#include "kit/canvas.hpp"
#include "kit/gradient.hpp"
#include "kit/scene.hpp"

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

/// Headless data files: EXR of the exact and estimated normals (RGB in [-1, 1], 0 on misses)
/// and of the angular error (channel 0: degrees; channel 1: 0 miss, 1 a normal, 2 no direction).
void write_exr_files(const FigureState& s, const std::string& out);

}  // namespace lab03
