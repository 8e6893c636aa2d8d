// Lab 04 — the program's pieces (views.cpp): the field being contoured, marching squares run
// cell by cell with your functions (or the engine's), and the figures the window shows.
#pragma once

#include "lab04.hpp"

#include "kit/canvas.hpp"
#include "kit/contour.hpp"
#include "kit/figure.hpp"
#include "kit/metaballs.hpp"
#include "kit/window.hpp"

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace lab04 {

enum class Method { blocky, midpoint, interpolated };
inline const char* method_name(Method m) {
    return m == Method::blocky ? "blocky" : m == Method::midpoint ? "midpoint" : "interpolated";
}

/// Which of the pieces run your lab04.cpp: "" for your function, else why the engine's stands
/// in ("lab04.t3 not done", or "engine" for the reference run). A task not done yet is filled
/// in by the engine, so each done task shows on its own, and every figure says whose is whose.
struct Parts {
    std::string field, blocky, case_index, midpoint, crossing, segments, polylines;
};
/// Your functions where they are done (each task probed once, on its own).
const Parts& your_parts();
/// The engine's throughout: the reference every figure compares with.
Parts engine_parts();
/// What feeds method m's contour (and the case index, which the step view shows, when
/// `with_case`), as two lines: "yours: field (t1), ..." and "engine ...: ...".
std::array<std::string, 2> parts_lines(Method m, const Parts& p, bool with_case = false);
/// True when none of the pieces of method m is yours (the panel shows NOT IMPLEMENTED).
bool none_yours(Method m, const Parts& p);

/// What is contoured: a cells x cells grid over [lo, hi] of metaballs or of a loaded field.
struct Setup {
    std::vector<kit::Ball> balls;  ///< the metaballs (empty for a loaded field)
    kit::Grid2 file;               ///< a loaded field (raw grid or image), when not empty
    std::string source = "trio";   ///< ball set name or file name
    int cells = 16;
    double iso = 1.0;
    dvec2 lo{0.0}, hi{1.0};
    double h() const { return (hi.x - lo.x) / cells; }
    /// The field: your metaball (lab04.t1) when p.field is "", else the engine's (bilinear for
    /// a loaded one, which lab04.t1 does not compute).
    double field(dvec2 q, const Parts& p) const;
    kit::Grid2
    corners(const Parts& p,
            int n = 0) const;  ///< its values at the (cells + 1)^2 corners (or (n + 1)^2)
    vec2 corner(int ix, int iy) const { return vec2(lo + h() * dvec2(ix, iy)); }
};
/// A Setup of a built-in ball set, or of a raw .f32/.f64 grid or an image (`file`).
Setup make_setup(const std::string& balls, const std::string& file, double iso, int cells);

/// One cell as the step view shows it.
struct CellView {
    int ix = 0, iy = 0;
    std::array<float, 4> f{};
    int case_index = 0;
    bool centre_inside = false;
    std::vector<EdgePair> edges;
    std::vector<Segment> segments;
    bool inside_centre = false;  ///< blocky: the cell's centre value >= iso
    double centre_f = 0;         ///< blocky: f at the cell's centre
    int dropped = 0;  ///< answers that cannot be drawn (an edge outside 0..3, a case outside 0..15)
};
/// Cell (ix, iy) of the corner grid g, each piece from your function or the engine's (p).
CellView run_cell(const Setup& s, const kit::Grid2& g, int ix, int iy, Method m, const Parts& p);
/// The whole contour, cell by cell in row order; blocky outlines the cells marked inside.
/// `dropped` counts the answers that could not be drawn (and flags missing or extra, blocky).
std::vector<Segment> run_contour(const Setup& s, const kit::Grid2& g, Method m, const Parts& p,
                                 int* dropped = nullptr);
/// The first unfinished task a method needs ("" when all are done).
std::string unfinished(Method m);

/// The step-by-step view: the grid after `step` cells, the current cell explained.
struct StepView {
    Setup setup;
    Method method = Method::interpolated;
    int step = 0;  ///< cells done (0 .. cells^2)
};
kit::Canvas draw_step_view(const StepView& v, ivec2 size);
/// Blocky, midpoint and interpolated side by side, the true iso-line in grey.
kit::Canvas draw_methods(const Setup& s, ivec2 size);
/// The 16 cases and both saddle resolutions, from your t3 and t5.
kit::Canvas draw_cases(ivec2 size);
/// Your field (lab04.t1) beside the engine's, and their relative difference; panels of
/// size.y - 120 pixels, the width as they need.
kit::Canvas draw_field(const Setup& s, ivec2 size);

/// Where the grid panel of draw_step_view maps the domain, for mouse picking.
struct PanelMap {
    vec2 origin{0.0f};  ///< pixel of lo (bottom-left)
    float scale = 1;    ///< pixels per domain unit
    dvec2 lo{0.0};
    vec2 to_px(dvec2 p) const {
        return {origin.x + float(p.x - lo.x) * scale, origin.y - float(p.y - lo.y) * scale};
    }
    dvec2 to_domain(vec2 px) const {
        return lo + dvec2((px.x - origin.x) / scale, (origin.y - px.y) / scale);
    }
};
PanelMap step_view_map(const Setup& s, ivec2 size);

// --- the window: marching squares off its thread (kit::Background), drawn into the stage --

/// Every cell of one method, with your pieces (where done) and with the engine's.
struct Marched {
    long serial = 0;  ///< a new number for every result
    Setup setup;      ///< what was marched (the balls where they were then)
    Method method = Method::interpolated;
    int cells = 0;
    Parts parts;                          ///< whose pieces ran (yours where done)
    kit::Grid2 g, ge;                     ///< corner values: yours (t1), the engine's
    std::vector<CellView> yours, engine;  ///< per cell, row by row from the bottom
    std::vector<char> crossed;            ///< per cell: the engine's iso-line crosses it
    std::vector<char> differ;             ///< per cell: yours and the engine's disagree
    int differing = 0, dropped = 0;
    std::vector<Segment> iso;  ///< the engine's true iso-line (256 cells)
    bool any_yours = false;    ///< any piece of the method is yours
    std::string missing;       ///< the first task of the method not done ("" all done)
    const std::vector<CellView>& shown(kit::Compare c) const {
        return c == kit::Compare::reference || !any_yours ? engine : yours;
    }
};
/// Runs marching squares over every cell (your lab04.cpp where done).
Marched march(const Setup& s, Method m);

/// The field over a window [lo, hi] of the domain, yours (t1) and the engine's.
struct FieldPictures {
    dvec2 lo{0.0}, hi{1.0};
    std::shared_ptr<kit::Canvas> yours, engine;  ///< the pictures, ready to draw
    kit::Image yours_f, engine_f;                ///< the values (1 channel), for the inspector
    bool yours_done = false;
};
FieldPictures field_pictures(const Setup& s, dvec2 lo, dvec2 hi, ivec2 px);

/// Where the window's grid is: zoom (1: the whole domain) about a centre.
struct GridView {
    dvec2 centre{0.5};
    double zoom = 1;
};
struct GridLayout {
    kit::Box box;                  ///< the grid panel
    PanelMap map;                  ///< domain <-> pixels
    dvec2 lo, hi;                  ///< the domain window visible in the box
    float text_x = 0, text_y = 0;  ///< where the column of explanations starts
};
GridLayout grid_layout(const kit::Stage& st, const Setup& s, const GridView& view);

/// The pseudo-code of method m (code_title, code) into st.
void method_code(Method m, kit::Steps& st);
/// The timeline's state at step `at` (cells done).
kit::Steps grid_steps(const Marched& m, const Setup& s, int at, kit::Compare c);
/// Draws the grid view: the field, the grid, the contour of the first `at` cells, the current
/// cell and the balls' handles where they are now. `s` is m.setup; `blocky_outline`: the
/// blocky outline of the cells done (see below).
void draw_grid_view(kit::Canvas& cv, const kit::Stage& st, const Setup& s, const GridView& view,
                    const Marched& m, const FieldPictures* f, int at,
                    const std::vector<Segment>& blocky_outline,
                    const std::vector<kit::Ball>& handles, bool updating);
/// The blocky outline of the first `at` cells of m as the compare mode shows it.
std::vector<Segment> blocky_outline(const Marched& m, const Setup& s, int at, kit::Compare c);
std::optional<kit::Inspection> inspect_grid(const kit::Stage& st, const Setup& s,
                                            const GridView& view, const Marched* m,
                                            const FieldPictures* f, vec2 q);

}  // namespace lab04
