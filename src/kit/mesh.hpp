// An indexed triangle mesh: its checks (watertight, manifold, oriented, Euler characteristic,
// degenerate triangles, area), PLY and OBJ files, and a shaded preview drawn by the kit.
#pragma once

#include "kit/camera.hpp"
#include "kit/image.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace kit {

/// Triangles index `positions`; counter-clockwise seen from outside (normal cross(b-a, c-a)).
struct Mesh {
    std::vector<vec3> positions;
    std::vector<std::array<std::uint32_t, 3>> triangles;
    std::vector<vec3> triangle_colours;  ///< optional, one sRGB colour per triangle
};

/// What check_mesh measures. A closed, oriented surface has boundary_edges = nonmanifold_edges
/// = misoriented_edges = 0, and euler = 2 (1 - genus) per connected piece.
struct MeshCheck {
    long vertices = 0, triangles = 0, edges = 0;
    long boundary_edges = 0;        ///< edges of exactly one triangle (holes, cracks)
    long nonmanifold_edges = 0;     ///< edges of three or more triangles
    long misoriented_edges = 0;     ///< two-triangle edges traversed the same way by both
    long degenerate_triangles = 0;  ///< zero area, or a repeated index
    long unreferenced_vertices = 0;
    long bad_indices = 0;  ///< indices past the end of positions (then nothing else is checked)
    long non_finite_vertices = 0;
    long euler = 0;  ///< V - E + F, V counting referenced vertices
    double area = 0;
    /// Every edge shared by exactly two triangles, traversed once each way.
    bool watertight() const {
        return bad_indices == 0 && boundary_edges == 0 && nonmanifold_edges == 0 &&
               misoriented_edges == 0;
    }
};
MeshCheck check_mesh(const Mesh& mesh);

/// Merges vertices at identical positions (for a triangle soup), drops triangles that collapse.
Mesh weld_vertices(const Mesh& soup);
/// Twice the area vector of triangle t (its normal times twice its area), in double.
dvec3 triangle_area_vector(const Mesh& mesh, size_t t);
/// The lowest and highest corner of the positions (both 0 for an empty mesh).
std::array<vec3, 2> mesh_bounds(const Mesh& mesh);

/// PLY (binary little-endian, or ASCII), with per-face colours when the mesh has them; and
/// Wavefront OBJ. Both open in MeshLab and Blender. Throw std::runtime_error naming the file.
void write_ply(const std::string& path, const Mesh& mesh, bool binary = true);
void write_obj(const std::string& path, const Mesh& mesh);

/// How render_mesh draws: flat Lambert shading plus ambient, head-light by default. Back faces
/// (seen from behind: a wrong orientation, or a hole one looks through) are drawn in
/// back_colour so they stand out.
struct MeshRender {
    vec3 colour{0.85f, 0.78f, 0.62f};  ///< when the mesh has no triangle_colours
    vec3 back_colour{0.85f, 0.25f, 0.25f};
    vec3 background{1.0f};
    vec3 light_dir{0.0f};    ///< towards the light, world space; 0: from the camera
    bool wireframe = false;  ///< dark triangle edges (for small meshes)
};
/// A z-buffered software rasterizer: the mesh seen by `camera`, RGB, camera.width x height.
Image render_mesh(const Mesh& mesh, const Camera& camera, const MeshRender& settings = {});
/// A camera looking at the mesh's bounding box from direction `from` (yaw/pitch in degrees).
Camera camera_for_bounds(std::array<vec3, 2> bounds, float yaw_deg, float pitch_deg, int width,
                         int height);

}  // namespace kit
