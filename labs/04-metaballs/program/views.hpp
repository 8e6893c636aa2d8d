// Lab 04 — the program's pieces (views.cpp): the field being contoured, marching squares run
// cell by cell with your functions (or the engine's), and the figures the window shows.
#pragma once

#include "lab04.hpp"

#include "kit/canvas.hpp"
#include "kit/contour.hpp"
#include "kit/metaballs.hpp"

#include <string>
#include <vector>

namespace lab04 {

enum class Method { blocky, midpoint, interpolated };
inline const char* method_name(Method m) {
    return m == Method::blocky ? "blocky" : m == Method::midpoint ? "midpoint" : "interpolated";
}

/// What is contoured: a cells x cells grid over [lo, hi] of metaballs or of a loaded field.
struct Setup {
    std::vector<kit::Ball> balls;  ///< the metaballs (empty for a loaded field)
    kit::Grid2 file;               ///< a loaded field (raw grid or image), when not empty
    std::string source = "trio";   ///< ball set name or file name
    int cells = 16;
    double iso = 1.0;
    dvec2 lo{0.0}, hi{1.0};
    double h() const { return (hi.x - lo.x) / cells; }
    double field(dvec2 p) const;     ///< the true field (bilinear for a loaded one)
    kit::Grid2 corners(int n = 0) const;  ///< its values at the (cells + 1)^2 corners (or (n + 1)^2)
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
};
/// Cell (ix, iy) with your functions (t2 for blocky; t3, t4, t5) or with the engine's.
CellView run_cell(const Setup& s, const kit::Grid2& corners, int ix, int iy, Method m, bool yours);
/// The whole contour, cell by cell in row order, with your functions or the engine's; blocky
/// outlines the cells your t2 marks inside.
std::vector<Segment> run_contour(const Setup& s, const kit::Grid2& corners, Method m, bool yours);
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

}  // namespace lab04
