// Lab 05 — the program's meshing (views.cpp): the inputs (an SDF scene, the peers' metaballs, a
// raw grid) as a sampled field, and marching cubes built from your lab05.cpp functions.
#pragma once

#include "lab05.hpp"

#include "kit/marching_cubes.hpp"

#include <functional>
#include <optional>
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
/// `iso` (--iso) in place of the input's own: 1 for the peers' metaballs (recognised by their
/// values, whatever the file is called), 0 for any other grid and for scenes (distances).
Field make_field(const std::string& input, int n, std::optional<float> iso = {});
/// Why a mesh of `f` is empty, in numbers ("no surface: the values lie in [0.07, 684], iso 0"),
/// or "" when the field crosses its iso.
std::string no_surface(const Field& f);

/// The per-cube steps a mesh is made with (lab05.t1, t2, t3, x1): yours, or the engine's in
/// place of a task that is not done yet, and a line saying which is which.
struct Steps {
    int (*cube_case)(const Corners&, float);
    kit::vec3 (*edge_crossing)(kit::vec3, kit::vec3, float, float, float);
    std::vector<Triangle> (*cube_triangles)(int, const std::array<kit::vec3, 12>&);
    std::int64_t (*edge_key)(kit::ivec3, int, kit::ivec3);  ///< nullptr: no keys (see weld)
    bool weld = false;  ///< no keys: the engine welds the soup (else it stays a soup)
    bool any_yours = false;
    std::string label;  ///< "t1 case index: yours   t2 crossings: engine   ..."
    std::string brief;  ///< "yours: t1 t3, engine: t2 x1"; empty when all (or none) are yours
};
/// Yours only: an unfinished t1..t3 throws kit::NotImplemented when used; without lab05.x1 a
/// triangle soup (three vertices per triangle). For the --report, which measures your code.
Steps your_steps();
/// Yours where done, the engine's for the rest (its welding for lab05.x1), labelled; when no
/// task is done, your_steps() (so the figures say "not implemented").
Steps mixed_steps();

/// Marching cubes over every cube of the field with `steps`. `soup` says whether the mesh is a
/// triangle soup. Throws std::runtime_error naming the cube when cube_case gives a case outside
/// 0..255 (the tables have no row for it).
kit::Mesh march_mesh(const Field& f, const Steps& steps, bool* soup = nullptr);
/// The engine's per-cube steps (welding its soup), for what is compared with yours.
Steps engine_steps();

/// One cube of the march as the window steps it: its cell (the lowest corner's grid index), the
/// corner values, the case (-1: a corner is NaN, skipped), the crossings (world positions, for
/// the edges of the case) and the triangles the steps gave.
struct CubeStep {
    kit::ivec3 cell{0};
    Corners values{};
    int case_index = 0;
    std::array<kit::vec3, 12> crossing{};
    std::vector<Triangle> triangles;
};
/// Every cube of the field, in the loop's order (x fastest, then y, then z), through `steps`.
/// Calls kit::cancel_point() once a row (it runs as a background job); throws as march_mesh.
std::vector<CubeStep> record_march(const Field& f, const Steps& steps);

/// The same loop with the engine's per-cube steps, as a soup in the same triangle order (to
/// compare triangle by triangle with a soup of yours).
kit::Mesh engine_soup(const Field& f);

/// The cube of a case (corner values chosen so crossings are not midpoints), run through
/// `steps` for the step-by-step view; what is unfinished is named in `unfinished`.
kit::CubeView cube_view(int case_index, int step, float yaw_deg, float pitch_deg,
                        const Steps& steps);

/// The field and both meshes (the engine's and yours), made once per input and grid size.
struct Meshes {
    Field field;
    kit::Mesh engine, yours;
    Steps steps;             ///< what yours was made with (mixed_steps())
    std::string unfinished;  ///< a task ID when your mesh could not be made
    bool soup = false;       ///< yours is a triangle soup
    std::string empty;       ///< no_surface(field) when the engine's mesh is empty, else ""
};
Meshes make_meshes(const std::string& input, int n, std::optional<float> iso = {});
/// "who: V .. F .. Euler .. open edges ..", for captions.
std::string checks(const char* who, const kit::Mesh& m, bool soup);

}  // namespace lab05
