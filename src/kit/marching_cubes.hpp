// The engine's marching cubes: a 3D field on a grid to an indexed, watertight triangle mesh (each
// edge crossing computed once and shared; z-slabs on all cores); the per-cube steps the lab's
// tasks mirror; sampling fields on grids (SDF scenes, the peers' metaballs); mesh error.
//
// Index: settings and policy · per-cube steps · the fast mesher · grids and fields · error ·
//        the single-cube figure
#pragma once

#include "kit/canvas.hpp"
#include "kit/grid.hpp"
#include "kit/mc_tables.hpp"
#include "kit/mesh.hpp"

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

namespace kit {

// --- settings and the policy for awkward values ----------------------------------------------
/// Which side of the iso level is outside: normals point out. SDFs: values above iso
/// (f > 0) are outside; metaballs (f = sum r^2 / d^2, iso 1): values below iso are outside.
enum class Outside { above, below };

/// The policy, the same everywhere in the kit:
/// - a corner is *below* when value < iso; a value exactly equal to iso counts as above, so
///   every corner has one side and neighbouring cubes agree: no holes;
/// - a crossing at t = (iso - va) / (vb - va) is clamped to [0, 1]; a NaN t (inf - inf) is 0.5;
/// - a crossing that lands on a grid corner (t = 0 or 1, or rounding to the corner's position)
///   becomes that corner's one vertex, and triangles that collapse are dropped: no degenerate
///   triangles;
/// - two welded triangles on the same corners, wound opposite ways, are both dropped (the
///   plateau rule, marching squares' ridge in 3D): a layer exactly at iso between two inside
///   regions would otherwise be a zero-width wall of two sheets, edges shared by four
///   triangles; so the mesh stays manifold and watertight on plateaus and integer grids;
/// - a cube with a NaN corner makes no triangles (the data is missing there, and the mesh
///   shows an open boundary instead of an invented surface); McStats counts them.
struct McSettings {
    float iso = 0.0f;
    Outside outside = Outside::above;
    vec3 origin{0.0f};   ///< position of grid point (0, 0, 0)
    vec3 spacing{1.0f};  ///< distance between grid points, per axis
    int threads = 0;     ///< 0: all cores
};

struct McStats {
    long cubes = 0;              ///< cells of the grid
    long nan_cubes = 0;          ///< cubes skipped for a NaN corner
    long corner_vertices = 0;    ///< crossings that landed on a corner (welded)
    long dropped_triangles = 0;  ///< collapsed by welding
    long plateau_triangles = 0;  ///< dropped in coincident, opposite pairs (the plateau rule)
};

// --- the per-cube steps (the engine's versions of the lab's tasks) ----------------------------
/// Bit i set when corner i (mc::corner_offset) is below iso; NaN is not below.
int cube_case(const std::array<float, 8>& v, float iso);
/// Where on an edge from value va (t = 0) to vb (t = 1) the field crosses iso, by the policy.
float crossing_t(float va, float vb, float iso);
/// The crossing point pa + t (pb - pa); va == vb gives the midpoint.
vec3 edge_crossing(vec3 pa, vec3 pb, float va, float vb, float iso);
/// The triangles of a case as edge triples, wound so normals point to the outside.
std::vector<std::array<int, 3>> cube_triangle_edges(int case_index,
                                                    Outside outside = Outside::above);

// --- the fast mesher ---------------------------------------------------------------------------
/// Marching cubes over nx x ny x nz values (x fastest). Output is the same for any number of
/// threads. Throws std::invalid_argument for a size below 2, non-positive spacing or a
/// non-finite iso.
Mesh marching_cubes(const float* values, ivec3 size, const McSettings& settings,
                    McStats* stats = nullptr);
Mesh marching_cubes(const Grid3& grid, const McSettings& settings, McStats* stats = nullptr);

// --- grids and fields --------------------------------------------------------------------------
/// Samples f at the n.x x n.y x n.z corners from lo to hi (both included), on all cores.
Grid3 sample_grid(const std::function<float(vec3)>& f, vec3 lo, vec3 hi, ivec3 n);
/// The spacing of such a grid: (hi - lo) / (n - 1).
vec3 grid_spacing(vec3 lo, vec3 hi, ivec3 n);

struct Ball3 {
    dvec3 centre;
    double r;
};
/// The peers' 3D metaballs (shared/peers mc3d.py): splitmix64(seed), per ball cx, cy, cz =
/// 0.25 + 0.5u, then r = 0.05 + 0.07u. Seed 6 gives four closed surfaces (Euler 8).
std::vector<Ball3> peers_balls3d(int count = 8, std::uint64_t seed = 6);
/// f(p) = sum r^2 / max(|p - c|^2, 1e-12), in double, and its gradient.
double metaball_field(const std::vector<Ball3>& balls, dvec3 p, dvec3* grad = nullptr);
/// The field on the n^3 corners (ix, iy, iz) / (n - 1), computed in double and rounded to
/// float exactly as mc3d.py does (its metaballs3d_N.f32 files have these values).
Grid3 sample_metaballs3d(const std::vector<Ball3>& balls, int n);
/// Distance from p to {f = iso} by Newton steps along grad f (8 steps, as the peers do).
double metaball_distance(const std::vector<Ball3>& balls, dvec3 p, double iso = 1.0);

// --- error against a true surface --------------------------------------------------------------
struct MeshError {
    double vertex_max = 0, vertex_mean = 0, centroid_max = 0, centroid_mean = 0;
    std::vector<float> triangle;  ///< per triangle: the largest of its vertices' and centroid's
};
/// Distances of the vertices and triangle centroids to the true surface, `distance` giving the
/// unsigned distance of a point (on all cores).
MeshError mesh_error(const Mesh& mesh, const std::function<double(dvec3)>& distance);

// --- the single-cube figure --------------------------------------------------------------------
/// One cube as the lab's step-by-step view draws it: corner values, which corners are below (the
/// bits of case_index, so a wrong case shows), the crossings, the triangles, and how far the
/// steps have got.
struct CubeView {
    std::array<float, 8> values{};
    float iso = 0.0f;
    int case_index = -1;                         ///< -1: unknown (the case task is unfinished)
    std::array<vec3, 12> crossing{};             ///< in the unit cube, for edges of the case
    std::vector<std::array<vec3, 3>> triangles;  ///< in the unit cube
    int step = 0;  ///< 0..cube_view_steps(): corners, crossings, triangles
    float yaw_deg = 35.0f, pitch_deg = 25.0f;
    std::string unfinished;  ///< what cannot be shown yet ("lab05.t2 not implemented")
};
/// Steps of the view: 8 corners, one per crossing, one per triangle.
int cube_view_steps(const CubeView& view);
/// Draws the cube into the rectangle (painter's order, Cairo) with a legend.
void draw_cube_view(Canvas& canvas, vec2 corner, vec2 size, const CubeView& view);

}  // namespace kit
