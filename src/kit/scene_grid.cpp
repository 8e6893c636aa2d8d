// Sampling a scene by blocks: each block of corners is pruned (from its parent's tape) over its
// box grown by one cell; proven one-sided, it is filled with the bound; else split or evaluated.
//
// Why the mesh cannot change: the cells touching a corner all lie in the box of the corners one
// step around it. A skipped block's grown box is proven to hold only values on one side of iso
// (not NaN), so every cell touching a skipped corner has all eight (or four) corners on that
// side: case 0 or 255 (0 or 15), no crossing, with the true values or with the bound alike. Any
// cell with a crossing therefore has no skipped corner, and its corners are evaluated with a
// pruned tape, which gives Program::eval's float bit for bit (kit/prune.hpp). Marching cubes and
// marching squares read corner values only through cases and crossings of such cells.
#include "kit/scene_grid.hpp"

#include "kit/marching_cubes.hpp"  // grid_spacing
#include "kit/prune.hpp"
#include "kit/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace kit {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

/// Corners [lo, hi) per axis.
struct Block {
    ivec3 lo, hi;
};

struct Counts {
    long corners_skipped = 0, blocks = 0, blocks_skipped = 0, nodes = 0, interval_nodes = 0;
};

/// Register counts of a tape for Program::run, as Tape::eval finds them (at every point).
void registers(const Tape& t, int& values, int& points) {
    values = 1, points = 1;
    for (const Program::Instr& in : t.code) {
        const bool point_op = in.op == Program::Op::translate || in.op == Program::Op::rotate ||
                              in.op == Program::Op::scale_point || in.op == Program::Op::repeat;
        (point_op ? points : values) = std::max(point_op ? points : values, in.dst + 1);
    }
}

class Sampler {
public:
    Sampler(Grid3& g, const std::vector<float> (&axis)[3], const SceneGridSettings& s)
        : g_(g), axis_(axis), s_(s) {}

    /// The corner positions of the block grown by one cell, clamped to the grid, as a box.
    IntervalBox grown_box(const Block& b) const {
        vec3 lo, hi;
        for (int a = 0; a < 3; ++a) {
            lo[a] = axis_[a][size_t(std::max(b.lo[a] - 1, 0))];
            hi[a] = axis_[a][size_t(std::min(b.hi[a], int(axis_[a].size()) - 1))];
        }
        return IntervalBox::of(lo, hi);
    }

    /// Prunes `parent` over the block; true (and the block filled) when it is proven one-sided.
    bool prune_block(const Block& b, const Tape& parent, Tape& out, Counts& c) {
        Interval r;
        out = prune(parent, grown_box(b), &r);
        ++c.blocks, c.interval_nodes += parent.size();
        // One side of iso, not NaN, and finite unless every value is that infinity: the bound
        // then keeps each corner's side and its kind (finite, +inf, -inf).
        float fill;
        if (r.maybe_nan) return false;
        if (r.lo > s_.iso && (r.hi < kInf || r.lo == kInf)) fill = r.lo;
        else if (r.hi < s_.iso && (r.lo > -kInf || r.hi == -kInf)) fill = r.hi;
        else return false;
        for (int z = b.lo.z; z < b.hi.z; ++z)
            for (int y = b.lo.y; y < b.hi.y; ++y)
                std::fill_n(&g_.values[index(b.lo.x, y, z)], b.hi.x - b.lo.x, fill);
        ++c.blocks_skipped,
            c.corners_skipped += long(b.hi.x - b.lo.x) * (b.hi.y - b.lo.y) * (b.hi.z - b.lo.z);
        return true;
    }

    /// The block's children: each axis longer than a leaf halved.
    std::vector<Block> split(const Block& b) const {
        std::vector<Block> out{b};
        for (int a = 0; a < 3; ++a) {
            if (b.hi[a] - b.lo[a] <= s_.leaf) continue;
            const int mid = b.lo[a] + (b.hi[a] - b.lo[a]) / 2;
            for (size_t i = 0, k = out.size(); i < k; ++i) {
                Block upper = out[i];
                out[i].hi[a] = mid, upper.lo[a] = mid;
                out.push_back(upper);
            }
        }
        return out;
    }
    bool is_leaf(const Block& b) const {
        return b.hi.x - b.lo.x <= s_.leaf && b.hi.y - b.lo.y <= s_.leaf &&
               b.hi.z - b.lo.z <= s_.leaf;
    }

    /// The block under `parent`'s tape: pruned, then skipped, evaluated or split.
    void visit(const Block& b, const Tape& parent, Counts& c) {
        Tape t;
        if (prune_block(b, parent, t, c)) return;
        if (!is_leaf(b)) {
            for (const Block& child : split(b)) visit(child, t, c);
            return;
        }
        evaluate(b, t, c);
    }

    void evaluate(const Block& b, const Tape& t, Counts& c) {
        int values, points;
        registers(t, values, points);
        for (int z = b.lo.z; z < b.hi.z; ++z)
            for (int y = b.lo.y; y < b.hi.y; ++y)
                for (int x = b.lo.x; x < b.hi.x; ++x)
                    g_.values[index(x, y, z)] =
                        t.result < 0 ? kInf
                                     : Program::run(t.code, t.result, values, points,
                                                    vec3(axis_[0][size_t(x)], axis_[1][size_t(y)],
                                                         axis_[2][size_t(z)]));
        c.nodes += long(t.size()) * (b.hi.x - b.lo.x) * (b.hi.y - b.lo.y) * (b.hi.z - b.lo.z);
    }

private:
    size_t index(int x, int y, int z) const {
        return (size_t(z) * g_.ny + size_t(y)) * g_.nx + size_t(x);
    }
    Grid3& g_;
    const std::vector<float> (&axis_)[3];
    const SceneGridSettings& s_;
};

}  // namespace

Grid3 sample_scene(const Program& program, vec3 lo, vec3 hi, ivec3 n, SceneGridStats* stats,
                   const SceneGridSettings& s) {
    if (n.x < 1 || n.y < 1 || n.z < 1)
        throw std::invalid_argument("sample_scene: the size must be positive per axis, not (" +
                                    std::to_string(n.x) + ", " + std::to_string(n.y) + ", " +
                                    std::to_string(n.z) + ")");
    if (!std::isfinite(s.iso))
        throw std::invalid_argument("sample_scene: iso must be a finite number");
    if (s.leaf < 2)
        throw std::invalid_argument(
            "sample_scene: the leaf block must be at least 2 corners a side");
    Grid3 g;
    g.nx = n.x, g.ny = n.y, g.nz = n.z;
    g.values.resize(size_t(n.x) * size_t(n.y) * size_t(n.z));
    // sample_grid's positions: lo + h * i in double, rounded to float once.
    const dvec3 h = dvec3(grid_spacing(lo, hi, n));
    std::vector<float> axis[3];
    for (int a = 0; a < 3; ++a) {
        axis[a].resize(size_t(n[a]));
        for (int i = 0; i < n[a]; ++i) axis[a][size_t(i)] = float(double(lo[a]) + h[a] * double(i));
    }
    SceneGridStats st;
    st.corners = long(g.values.size());
    st.full_node_evaluations = st.corners * program.size();
    Sampler sampler(g, axis, s);
    const Tape full = tape_of(program);
    // Jobs for the cores: blocks of about 4 leaves a side, reached by pruning from the root
    // down (each from its parent's tape), so the jobs start with short tapes already.
    struct Job {
        Block block;
        Tape tape;
    };
    std::vector<Job> jobs;
    Counts top;
    if (!s.prune) {
        for (int z = 0; z < n.z; ++z)
            jobs.push_back({{{0, 0, z}, {n.x, n.y, z + 1}}, {}});  // z-slabs, the whole tape
    } else {
        std::vector<Job> open{{{ivec3(0), n}, full}};
        const int job_side = 4 * s.leaf;
        while (!open.empty()) {
            Job j = std::move(open.back());
            open.pop_back();
            Tape t;
            if (sampler.prune_block(j.block, j.tape, t, top)) continue;
            const ivec3 side = j.block.hi - j.block.lo;
            if (side.x <= job_side && side.y <= job_side && side.z <= job_side) {
                jobs.push_back({j.block, std::move(t)});
                continue;
            }
            for (const Block& child : sampler.split(j.block)) open.push_back({child, t});
        }
    }
    std::atomic<long> skipped{top.corners_skipped}, blocks{top.blocks},
        blocks_skipped{top.blocks_skipped}, nodes{0}, interval_nodes{top.interval_nodes};
    parallel_tiles(int(jobs.size()), 1, 1, s.threads, [&](int j0, int, int j1, int) {
        for (int j = j0; j < j1; ++j) {
            Counts c;
            const Job& job = jobs[size_t(j)];
            if (!s.prune) sampler.evaluate(job.block, full, c);
            else if (sampler.is_leaf(job.block)) sampler.evaluate(job.block, job.tape, c);
            else
                for (const Block& child : sampler.split(job.block))
                    sampler.visit(child, job.tape, c);
            skipped += c.corners_skipped, blocks += c.blocks, blocks_skipped += c.blocks_skipped;
            nodes += c.nodes, interval_nodes += c.interval_nodes;
        }
    });
    st.corners_skipped = skipped, st.blocks = blocks, st.blocks_skipped = blocks_skipped;
    st.node_evaluations = nodes, st.interval_evaluations = interval_nodes;
    if (stats) *stats = st;
    return g;
}

Grid2 sample_scene_slice(const Program& program, SliceAxis axis, float at, vec2 lo, vec2 hi,
                         ivec2 n, SceneGridStats* stats, const SceneGridSettings& settings) {
    if (n.x < 1 || n.y < 1)
        throw std::invalid_argument(
            "sample_scene_slice: the size must be positive per axis, not (" + std::to_string(n.x) +
            ", " + std::to_string(n.y) + ")");
    // A grid one corner thick along the axis: its values are already in Grid2's order (u fastest).
    vec3 lo3, hi3;
    ivec3 n3;
    switch (axis) {
    case SliceAxis::x: lo3 = {at, lo.x, lo.y}, hi3 = {at, hi.x, hi.y}, n3 = {1, n.x, n.y}; break;
    case SliceAxis::y: lo3 = {lo.x, at, lo.y}, hi3 = {hi.x, at, hi.y}, n3 = {n.x, 1, n.y}; break;
    case SliceAxis::z: lo3 = {lo.x, lo.y, at}, hi3 = {hi.x, hi.y, at}, n3 = {n.x, n.y, 1}; break;
    }
    const Grid3 g3 = sample_scene(program, lo3, hi3, n3, stats, settings);
    Grid2 g;
    g.nx = n.x, g.ny = n.y;
    g.values.assign(g3.values.begin(), g3.values.end());
    return g;
}

}  // namespace kit
