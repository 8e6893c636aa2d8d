// Marching squares, the engine's: the case table, one cell at a time (for the step-by-step view)
// and the fast pass over a whole grid on all cores; joined polylines; CSV and SVG writers.
//
// Conventions (the lab's, the slides', the tests'):
//   corners of cell (ix, iy), counter-clockwise from bottom-left:
//     0 = (ix, iy)   1 = (ix+1, iy)   2 = (ix+1, iy+1)   3 = (ix, iy+1)
//   edge k joins corner k and corner k+1 (mod 4): 0 bottom, 1 right, 2 top, 3 left.
//   A corner is inside when f >= iso (metaballs are large inside); bit k of the case index is
//   corner k. Saddles (cases 5 and 10): the mean of the four corners (the bilinear value at
//   the centre) decides; mean >= iso joins the inside corners.
//   Segments are oriented with the inside on their left (inside blobs run counter-clockwise).
//
// The policy for corner values exactly equal to iso (engine and solution alike): such a corner
// is inside, and its crossing points are the corner itself (t = 0 or 1 exactly). Segments of
// zero length are dropped, and a segment lying along a grid edge that the cell on the other
// side emits too (a zero-width ridge at exactly iso) is dropped from both: no zero-length or
// duplicate segments, and every contour that does not reach the grid border stays closed.
// Cells with a NaN or Inf corner are skipped and counted; the contour is left open there.
#pragma once

#include "kit/grid.hpp"
#include "kit/math.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace kit {

// --- 1. One cell ---------------------------------------------------------------------------

/// The marching-squares case (0..15): bit k set when corner k is inside (f[k] >= iso).
int ms_case_index(const std::array<double, 4>& f, double iso);
/// Saddle rule: true when the mean of the corners is >= iso (the inside corners connect).
bool ms_centre_inside(const std::array<double, 4>& f, double iso);
/// A segment of a cell, from a crossing on edge `from` to one on edge `to` (inside on the left).
struct EdgePair {
    int from = 0, to = 0;
};
/// The table entry of a case: 0, 1 or 2 oriented edge pairs. `centre_inside` matters only for
/// the saddles 5 and 10. Throws std::invalid_argument for a case outside 0..15.
std::vector<EdgePair> ms_case_edges(int case_index, bool centre_inside);
/// The corners (0..3) an edge (0..3) joins, in counter-clockwise order.
std::array<int, 2> ms_edge_corners(int edge);
/// Linear interpolation of the iso crossing on the edge from a (value fa) to b (value fb):
/// a + t (b - a), t = (iso - fa) / (fb - fa); exactly a when fa == iso, exactly b when fb == iso.
dvec2 ms_edge_crossing(dvec2 a, dvec2 b, double fa, double fb, double iso);

// --- 2. Whole grids ------------------------------------------------------------------------

enum class ContourMethod { blocky, midpoint, interpolated };
const char* contour_method_name(ContourMethod m);

struct ContourOptions {
    double iso = 1.0;
    dvec2 origin{0.0};   ///< position of corner (0, 0)
    dvec2 spacing{1.0};  ///< distance between corners along x and y (index units by default)
    /// interpolated (linear) or midpoint crossings; blocky is contour_blocky()'s job.
    ContourMethod method = ContourMethod::interpolated;
    int threads = 0;  ///< 0: all cores
};

/// A contour: each crossing point once, segments as oriented pairs of point indices.
struct Contour {
    std::vector<dvec2> points;
    std::vector<std::array<int, 2>> segments;
    /// The identity of each point: an edge (>= 0) or a grid corner (< 0); equal keys, equal points.
    std::vector<std::int64_t> keys;
    long cells = 0;             ///< cells in the grid
    long crossed_cells = 0;     ///< cells that were not uniform (the only ones looked at closely)
    long skipped_cells = 0;     ///< cells with a NaN or Inf corner, left out
    long dropped_segments = 0;  ///< zero-length or ridge segments removed by the policy
};

/// The fast marching squares of a whole grid: rows classified 64 corners at a time, only the
/// cells the contour crosses are visited, each crossing computed once and shared by both cells
/// (neighbours get bit-identical points), rows split over the cores (the output does not depend
/// on the thread count). Throws std::invalid_argument for a grid with fewer than 2 x 2 corners,
/// values not matching nx * ny, a non-finite iso or a non-positive spacing.
Contour contour_grid(const Grid2& g, const ContourOptions& options = {});

/// The blocky contour: the outline of the cells marked inside (cells_x * cells_y flags, row
/// by row from the bottom), along cell sides, points at grid corners; not closed along the
/// grid border (like marching squares). Cell (i, j) spans corners (i, j) .. (i+1, j+1).
Contour contour_blocky(const std::vector<std::uint8_t>& inside, int cells_x, int cells_y,
                       dvec2 origin = dvec2(0.0), dvec2 spacing = dvec2(1.0));

// --- 3. Polylines, length, files -------------------------------------------------------------

struct Polyline {
    std::vector<dvec2> points;  ///< a closed one repeats its first point at the end
    bool closed = false;
};
/// Joins the segments into polylines by point identity (keys): closed loops and, where the
/// contour leaves the grid or meets a skipped cell, open ones. Every segment is used once.
std::vector<Polyline> join_segments(const Contour& c);
/// The summed length of the segments.
double contour_length(const Contour& c);
/// Every segment's endpoints and every segment midpoint, for error measures.
std::vector<dvec2> segment_midpoints(const Contour& c);

/// segment,x0,y0,x1,y1 (one row per segment). Throws std::runtime_error naming the file.
void write_segments_csv(const std::string& path, const Contour& c);
/// polyline,closed,point,x,y (one row per point). Throws std::runtime_error naming the file.
void write_polylines_csv(const std::string& path, const std::vector<Polyline>& lines);
/// The polylines as SVG paths over the domain [lo, hi] (y up), `size` pixels on the long side.
void write_polylines_svg(const std::string& path, const std::vector<Polyline>& lines, dvec2 lo,
                         dvec2 hi, int size = 800);

}  // namespace kit
