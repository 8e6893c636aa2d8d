// Lab 05 — the program's meshing (views.cpp): the inputs (an SDF scene, the peers' metaballs, a
// raw grid) as a sampled field, and marching cubes built from your lab05.cpp functions.
#pragma once

#include "kit/marching_cubes.hpp"

#include <functional>
#include <string>

namespace lab05 {

/// A field sampled on a grid, how to mesh it, and (when known) the distance to its true surface.
struct Field {
    std::string name;
    kit::Grid3 grid;
    kit::McSettings settings;
    std::function<double(kit::dvec3)> distance;  ///< empty for a raw grid (no truth known)
};

/// The input of --scene: "metaballs" (the peers' 8 balls, seed 6), a .f32/.f64 raw grid, or an
/// SDF scene (built-in name or file) sampled on n points per axis. Files are read as they are.
Field make_field(const std::string& input, int n);

/// Your marching cubes: lab05.t1, t2, t3 over every cube; with lab05.x1 an indexed mesh, without
/// it a triangle soup (three vertices per triangle). Throws kit::NotImplemented for an
/// unfinished task. `soup` says which one was built.
kit::Mesh student_marching_cubes(const Field& f, bool* soup = nullptr);
/// The same loop with the engine's per-cube functions, as a soup in the same triangle order (to
/// compare triangle by triangle with a soup of yours).
kit::Mesh engine_soup(const Field& f);

/// The cube of a case (corner values chosen so crossings are not midpoints), run through your
/// lab05.t1..t3 for the step-by-step view; what is unfinished is named in `unfinished`.
kit::CubeView cube_view(int case_index, int step, float yaw_deg, float pitch_deg);

/// The field and both meshes (the engine's and yours), made once per input and grid size.
struct Meshes {
    Field field;
    kit::Mesh engine, yours;
    std::string unfinished;  ///< a task ID when your mesh could not be made
    bool soup = false;       ///< yours is a triangle soup (lab05.x1 unfinished)
};
Meshes make_meshes(const std::string& input, int n);
/// "who: V .. F .. Euler .. open edges ..", for captions.
std::string checks(const char* who, const kit::Mesh& m, bool soup);

}  // namespace lab05
