// Built-in named scenes (the classic sphere-box-torus scene of the peer benchmarks among them),
// and the one place a program turns a --scene argument into a Scene: a name or a file.
#pragma once

#include "kit/scene.hpp"

#include <string>
#include <vector>

namespace kit {

/// The names of the built-in scenes, in the order --help lists them.
std::vector<std::string> builtin_scene_names();
/// The built-in scenes a lab window cycles through with Space: all but the many-primitive ones,
/// which take seconds a frame through a student's node-by-node evaluator.
std::vector<std::string> window_scene_names();
/// One line about a built-in scene, for --help.
std::string builtin_scene_description(const std::string& name);
/// A built-in scene by name; throws std::invalid_argument listing the names.
Scene builtin_scene(const std::string& name);
/// A built-in name, or else a scene file path; the error lists both options.
Scene resolve_scene(const std::string& name_or_path);

}  // namespace kit
