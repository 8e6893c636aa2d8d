// The small text scene format: nested nodes in braces, one camera line, '#' comments.
//   camera eye 8 5 7 target 0 0 0 up 0 1 0 fov 23.4 size 640 360   # fov: vertical, degrees
//   union { translate -2 0 0 { sphere 1 }  box 0.75 0.75 0.75 }
// Errors name the file, line and column and say what was expected.
#pragma once

#include "kit/scene.hpp"

#include <stdexcept>
#include <string>

namespace kit {

/// A scene file error; what() reads "scenes/bad.scene:3:12: expected ..., found '{'".
class SceneError : public std::runtime_error {
public:
    SceneError(const std::string& file, int line, int column, const std::string& message);
    int line, column;
};

/// The deepest nesting a scene file may have (levels of braces). Everything that walks a tree
/// recursively (compiler, GLSL export, intervals, the writer) is safe at this depth.
inline constexpr int kMaxSceneDepth = 256;

/// Parses scene text; `file` names it in errors. Several top-level nodes are united.
Scene parse_scene(const std::string& text, const std::string& file = "<scene>");
/// Errors (SceneError, at file:line:col): unknown words, missing braces, nesting deeper than
/// kMaxSceneDepth, control bytes (NUL ...), numbers that overflow or underflow a float, bad
/// parameters, a degenerate camera. An empty scene parses (infinite distance everywhere).
/// Reads and parses a scene file (SceneError also when it cannot be read, and when the file
/// draws nothing: no shape in it).
Scene load_scene(const std::string& path);
/// The scene written back in the same format (parse_scene(to_text(s)) gives the same tree).
std::string scene_to_text(const Scene& scene);

}  // namespace kit
