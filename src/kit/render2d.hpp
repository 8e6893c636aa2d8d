// A 2D renderer of implicit functions f(x, y) (expression programs, such as a .vm file's): the
// image is split into tiles, 4 x 4 at a time (2 x 2 once at the top when the sizes need it),
// down to 16 x 16 pixels (1024 -> 256 -> 64 -> 16); over each tile the interval range of f
// (kit/interval) says "all inside", "all outside" or "cannot tell", the sixteen children of a
// split in one interval pass (kit/prune.hpp's prune_boxes). A tile that cannot tell gets the
// program shortened to what can still win in it (min/max branches decided by the pruning rule of
// kit/prune.hpp) and is split again, down to leaves of 16 x 16 pixels evaluated in SIMD batches,
// on all threads. The shortened program gives the same float as the whole one at every pixel of
// its tile (a min or max is replaced by the operand it returns there, nothing else changes).
// quadtree2d draws the same decisions level by level, 2 x 2 at a time, for figures.
#pragma once

#include "kit/image.hpp"
#include "kit/prune.hpp"
#include "kit/scene.hpp"

#include <cstdint>
#include <vector>

namespace kit {

/// An expression program in the renderer's compact form: instruction k writes value k and reads
/// earlier values only (static single assignment); the last instruction is f.
struct ExprTape {
    using Instr = ExprInstr;  ///< op, the values a and b it reads, constant c (kit/prune.hpp)
    std::vector<Instr> code;
    int size() const { return int(code.size()); }
    /// The value at (x, y, z), instruction by instruction (the scalar reference).
    float eval(float x, float y, float z = 0.0f) const;
    /// The program of an expression scene (an expression node, possibly inside unions or
    /// intersections of expressions: min and max), in the program's order: throws
    /// std::invalid_argument naming the first instruction it cannot take (a primitive, a
    /// transform).
    static ExprTape of(const Program& program);
    static ExprTape of(const Expression& e) { return of(Program(expression(e))); }
};

/// The same program (the same operations on the same values, so the same floats), its
/// instructions reordered where their inputs allow into runs of one operation, the result last:
/// every pass over a tape branches on the operation, and runs are what a branch predictor
/// foresees. render2d prunes the grouped tape (Prospero: 7,866 instructions in 37 runs).
ExprTape grouped_by_operation(const ExprTape& tape);

/// The pixels of the renderer: N x N, x = linspace(-1, 1, N) along a row and y = -x down the
/// rows (row 0 is y = 1), as numpy.linspace computes them (in double, rounded to float).
std::vector<float> pixel_axis(int n);

/// What pruning decided over one tile of one level of the quadtree (quadtree2d).
struct Tile2D {
    int x0, y0, x1, y1;  ///< pixels [x0, x1) x [y0, y1)
    int level;           ///< 0: the whole image
    int length;          ///< instructions of the program shortened over the tile
    enum State : unsigned char { inside, outside, ambiguous } state;
};

struct Render2DSettings {
    int size = 1024;     ///< N: the image is N x N pixels
    int threads = 0;     ///< 0: all cores
    bool prune = true;   ///< false: the whole program at every pixel (SIMD batches still)
    bool field = false;  ///< also the value of f at every pixel (no tile is filled)
    float z = 0.0f;      ///< the value of var-z
    /// Tiles of this many pixels (a power of 2, >= 16) get their last interval pass and are then
    /// evaluated in batches of 16 x 16 pixels: below it, an interval pass costs more than the
    /// instructions it leaves out (measured on Prospero).
    int leaf = 16;
    /// The pruning rules for min and max (Lab 06 plugs in the student's); empty: the engine's.
    /// Only rules.min and rules.max are used (an expression has no primitives).
    const PruneRules* rules = nullptr;
    /// Only the sign of f is drawn (f < 0), so the engine's pruning also decides a min or max by
    /// the signs its operands can have (kit/prune.hpp's prune_boxes): a tile's tape then gives a
    /// value of f's sign at each of its pixels, not f's float. Off (and with `field` or `rules`):
    /// the shortened tapes give f's float, bit for bit.
    bool signs = true;
};

struct Render2D {
    int size = 0;
    std::vector<std::uint8_t> inside;  ///< per pixel, row-major: 1 where f < 0
    std::vector<float> field;          ///< per pixel when settings.field (else empty)
    long inside_count = 0;             ///< pixels with f < 0
    long pixel_instructions = 0;       ///< instructions evaluated at pixels (sum over pixels)
    long interval_instructions = 0;    ///< instructions evaluated over tiles (interval pass)
    long tiles = 0, leaves = 0;        ///< interval evaluations; leaves evaluated per pixel
    long filled_pixels = 0;            ///< pixels decided by a tile's range (never evaluated)
    long peak_tape_instructions = 0;   ///< largest sum of stored shortened programs at once
    /// inside as a black-on-white picture (white outside, as the peers' PNGs are black outside:
    /// here 1 = inside is black text on white paper).
    Image inside_image() const;
    /// The field's colour map (kit/slice's colouring: blue inside, orange outside, the zero
    /// line white); needs settings.field.
    Image field_image() const;
};

/// Renders f < 0 on N x N pixels; throws std::invalid_argument for N < 1 or N > 16384.
Render2D render2d(const ExprTape& tape, const Render2DSettings& settings);

/// The quadtree of the renderer, level by level down to `levels` (level 0: the whole image),
/// each tile with its state and the length of its shortened program: what render2d decides,
/// for figures. Tiles inside or outside are not split further.
std::vector<Tile2D> quadtree2d(const ExprTape& tape, int size, int levels,
                               const PruneRules* rules = nullptr, float z = 0.0f);

/// The tape shortened over the box [x.lo, x.hi] x [y.lo, y.hi] (z a point): the same float at
/// every point of the box. `range` receives f's range over it. For tests and figures.
ExprTape prune_expr(const ExprTape& tape, Interval x, Interval y, Interval z,
                    const PruneRules* rules = nullptr, Interval* range = nullptr);

}  // namespace kit
