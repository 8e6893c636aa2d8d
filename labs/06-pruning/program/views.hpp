// Lab 06 — the quadtree of tiles over a slice: each tile's program pruned from its parent's,
// the slice evaluated with every tile's program and checked bit for bit, and its figures.
#pragma once

#include "kit/figure.hpp"
#include "kit/prune.hpp"
#include "kit/scene.hpp"
#include "kit/slice.hpp"

#include <string>
#include <vector>

namespace lab06 {

/// The rules of the student's pruning: t1's interval arithmetic (the interval pass), t2's
/// bounds and t3's rule, the engine's for each task not done yet; `note` (" (engine: t2)") and
/// `who` ("t1 t3 yours, t2 the engine's"; empty when all are yours) say which. `unfinished`
/// names the tasks when none is done (then nothing is yours).
struct StudentRules {
    kit::PruneRules rules;
    std::string unfinished, note, who;
};
StudentRules student_rules();
/// A deliberately wrong rule, for the report: it keeps the operand whose midpoint wins.
kit::PruneRules midpoint_rules();

/// The slice Lab 06 refines: horizontal (seen from above) at y = `height`, a square of
/// half-size `half` around (centre.x, centre.y) in x and z.
kit::SlicePlane top_slice(float height, float half, kit::vec2 centre = kit::vec2(0.0f));
/// The default slice of a scene: "field" just above its floor; any other scene through its
/// camera's target, over the square the scene covers there (found with interval bounds: every
/// shape the plane meets, with a band of 0.25 around it).
kit::SlicePlane default_slice(const kit::Scene& scene);

struct Tile {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< its pixels [x0, x1) x [y0, y1)
    kit::Tape tape;                      ///< the program pruned over the box of its samples
    kit::Interval range;                 ///< the range of the result over that box
};
/// One level of the quadtree: 2^depth x 2^depth tiles (row-major), and the interval work done.
struct Level {
    int depth = 0;
    std::vector<Tile> tiles;
    long interval_nodes = 0;  ///< instructions evaluated over intervals to prune this level
};
/// The quadtree of a slice of n x n samples, built level by level with one set of rules.
struct Quadtree {
    kit::Tape full;
    kit::SlicePlane plane;
    int n = 0;
    const kit::PruneRules* rules = nullptr;  ///< nullptr: the engine's
    std::vector<Level> levels;               ///< levels[0] is the whole slice
    int values = 1, points = 1;              ///< registers the program uses (for Program::run)
    static int max_depth(int n);             ///< tiles of at least one pixel
    Quadtree(const kit::Program& program, const kit::SlicePlane& plane, int n,
             const kit::PruneRules* rules);
    void refine();  ///< adds the next level, each tile pruned from its parent's program
};

/// The slice with every tile's program: values, the program length per pixel, the node
/// evaluations, and the pixels whose float differs (bitwise) from the whole program's.
struct SliceRun {
    kit::Image values, length, wrong;
    long node_evaluations = 0, wrong_pixels = 0;
    double mean_length = 0;
    int max_length = 0;
};
SliceRun run_level(const Quadtree& tree, int depth, const kit::Image& reference);
/// The whole program at every sample (what pruning must reproduce, bit for bit).
kit::Image reference_slice(const kit::Program& program, const kit::SlicePlane& plane, int n);

/// The program length coloured on `scale`, tile edges drawn (tiles of 6 pixels or more), and
/// every wrong pixel red.
kit::Image length_image(const Quadtree& tree, int depth, const SliceRun& run,
                        const kit::ColorScale& scale);
/// The scale every level shares: log, from 1 to the whole program's length.
kit::ColorScale length_scale(int full_length);

/// The figure of one level: the field's slice, your pruning, the engine's (program lengths);
/// `summary` (when given) receives a one-line account for the HUD.
kit::Canvas level_figure(const kit::Program& program, const Quadtree& engine, const Quadtree* yours,
                         const StudentRules& student, int depth, const kit::Image& reference,
                         const std::string& scene_name, std::string* summary = nullptr);
/// The 3D panel: the engine's tracer with pruning, shaded, program length and step count.
kit::Canvas trace_figure(const kit::Scene& scene);

/// lab06.t1 on boxes that straddle zero: tiles of [-1, 1]^2 and f(x, y) = x * y by your imul,
/// each tile coloured by what its range proves (< 0, > 0, either) and red where a value of
/// x * y inside the tile lies outside your range (a product from too few corners).
kit::Canvas product_figure();

/// The primitive instructions (sphere, box, torus, cylinder, plane) of a program.
int primitive_count(const std::vector<kit::Program::Instr>& code);

}  // namespace lab06
