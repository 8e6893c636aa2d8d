// Sampling a compiled scene on a grid for meshing (Lab 05) and contouring (Lab 04), pruned: the
// grid is cut into an octree of blocks, and a block an interval bound proves empty is skipped.
#pragma once

#include "kit/grid.hpp"
#include "kit/scene.hpp"

namespace kit {

struct SceneGridSettings {
    float iso = 0.0f;   ///< the level the grid will be meshed or contoured at
    bool prune = true;  ///< false: every corner with the whole program (the reference)
    int leaf = 4;       ///< corners per axis of the smallest block (4: fastest on "field")
    int threads = 0;    ///< 0: all cores
};

struct SceneGridStats {
    long corners = 0;                ///< corners of the grid
    long corners_skipped = 0;        ///< corners written from a bound, not evaluated
    long blocks = 0;                 ///< blocks pruned (every level of the octree)
    long blocks_skipped = 0;         ///< of them, proven to stay on one side of iso
    long node_evaluations = 0;       ///< instructions run at the corners evaluated
    long full_node_evaluations = 0;  ///< the whole program at every corner: corners * size
    long interval_evaluations = 0;   ///< instructions run over blocks (the pruning's own cost)
};

/// The scene at the n.x x n.y x n.z corners from lo to hi (both included), on all cores.
/// Corners are where sample_grid puts them, and every corner a cell with a crossing of iso
/// touches has exactly sample_grid's float, so marching cubes (or squares) of this grid gives
/// the same mesh, bit for bit. The other corners hold a bound of the right side instead: the
/// side of iso, and whether the value is finite, +inf or -inf (never NaN), are always kept.
/// Throws std::invalid_argument for a size below 1, a non-finite iso or a leaf below 2.
Grid3 sample_scene(const Program& program, vec3 lo, vec3 hi, ivec3 n,
                   SceneGridStats* stats = nullptr, const SceneGridSettings& settings = {});

/// Which coordinate a slice holds fixed: the grid's (u, v) are then (y, z), (x, z) or (x, y).
enum class SliceAxis { x, y, z };
/// An axis-aligned slice of the scene for contour_grid (Lab 04): n.x x n.y corners from lo to
/// hi in (u, v) at `at` along `axis`; corner positions and the guarantee as sample_scene's.
Grid2 sample_scene_slice(const Program& program, SliceAxis axis, float at, vec2 lo, vec2 hi,
                         ivec2 n, SceneGridStats* stats = nullptr,
                         const SceneGridSettings& settings = {});

}  // namespace kit
