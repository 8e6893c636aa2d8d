// Lab 01 — the program's pictures (views.cpp): the student's functions mixed with the engine's
// where a task is not done, the lab's scene for each task, and the render, slice and gradient
// figures.
#pragma once

#include "kit/canvas.hpp"
#include "kit/scene.hpp"

#include <string>
#include <vector>

namespace lab01 {

/// The functions of lab01.cpp in the form the engine's tree evaluator calls: yours where the
/// function is done, the engine's where it still throws kit::NotImplemented (each function is
/// probed once). So a finished task shows even when the others are not done.
struct Mix {
    kit::SdfOps ops;
    std::vector<bool> yours;  ///< per function, in the order of function_names()
};
const Mix& student_mix();
/// sdSphere, sdBox, ..., opSmoothUnion: the eleven functions of lab01.cpp, in task order.
const std::vector<std::string>& function_names();

/// What a scene takes from the engine: "" when it uses only your functions, else the tasks
/// (or single functions) filled in, e.g. "engine: lab01.t2, sdBox (lab01.t1)".
std::string engine_label(const kit::Node& root, const Mix& mix);

/// Which of the functions (in the order of function_names()) a scene calls; their tasks.
std::vector<bool> used_functions(const kit::Node& root);
const std::string& function_task(size_t i);
/// Whose a figure of the scene is: "yours", "yours + engine: sdBox (lab01.t1)", or, when it
/// calls none of your functions, "engine — lab01.t2 is not done yet".
std::string panel_owner(const kit::Node& root, const Mix& mix);

/// The lab's own scenes, one per task ("t1-primitives" ... "t4-smooth"), and their figure names.
std::vector<std::string> task_scene_names();
/// A task scene, or else any kit scene name or file (kit::resolve_scene).
kit::Scene lab_scene(const std::string& name);

enum class View { render, slice, gradient };
/// One figure: the scene sphere traced with your functions beside the engine's and their
/// difference; or a slice of both fields at z; or | |grad f| - 1 | of both on that slice.
kit::Canvas figure(const kit::Scene& scene, View view, float slice_z);
/// A task scene's figure: the render above, and below the slice z = 0 of your field beside the
/// engine's with |your f - engine f|, so a wrong distance inside a shape shows too.
kit::Canvas task_figure(const kit::Scene& scene);

}  // namespace lab01
