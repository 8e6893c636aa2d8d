// The .vm format of the Prospero challenge (and of Fidget, MPR's benchmarks and many published
// renderers): one instruction a line, `name opcode args...`, each arg the name of an earlier
// line, '#' comments. Opcodes: var-x var-y var-z, const VALUE, add sub mul min max (2 args),
// neg square sqrt (1 arg). The last instruction is the function's value.
//   _0 var-x
//   _1 const 0.5
//   _2 square _0
//   _3 sub _2 _1
// Errors name the file and line (SceneError, kit/scene_file.hpp).
#pragma once

#include "kit/scene.hpp"

#include <string>

namespace kit {

/// Parses .vm text; `file` names it in errors (an unknown opcode, a name used before its
/// line, a wrong number of arguments, a name given twice, a bad constant, no instructions).
Expression parse_vm(const std::string& text, const std::string& file = "<vm>");
/// Reads and parses a .vm file.
Expression load_vm(const std::string& path);
/// The expression as .vm text (parse_vm gives it back, the same instructions and floats).
std::string vm_to_text(const Expression& e);

/// A .vm file as a scene: its function of x and y (z is free, so in 3D it is the text drawn
/// as a slab: the expression intersected with |z| <= 0.1), seen from the front.
Scene vm_scene(const std::string& path);
/// Whether a path names a .vm file (by its extension).
bool is_vm_path(const std::string& path);

}  // namespace kit
