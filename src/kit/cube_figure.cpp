// The single-cube figure of Lab 05 (draw_cube_view): one cube of marching cubes, its corners,
// crossed edges and triangles, turned in 3D and drawn with Cairo, a step at a time.
#include "kit/marching_cubes.hpp"

#include "kit/canvas.hpp"
#include "kit/mc_tables.hpp"

#include <algorithm>
#include <bit>
#include <cairo.h>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace kit {

int cube_view_steps(const CubeView& v) {
    if (v.case_index < 0) return 8;
    return 8 + std::popcount(unsigned(mc::edge_table[size_t(v.case_index)])) +
           int(v.triangles.size());
}

void draw_cube_view(Canvas& cv, vec2 corner, vec2 size, const CubeView& v) {
    cairo_t* cr = cv.cr();
    const float yaw = radians(v.yaw_deg), pitch = radians(v.pitch_deg);
    const mat3 ry(std::cos(yaw), 0, -std::sin(yaw), 0, 1, 0, std::sin(yaw), 0, std::cos(yaw));
    const mat3 rx(1, 0, 0, 0, std::cos(pitch), std::sin(pitch), 0, -std::sin(pitch),
                  std::cos(pitch));
    const float scale = 0.54f * std::min(size.x, size.y - 140.0f);
    const vec2 centre = corner + vec2(0.5f * size.x, 60.0f + 0.5f * (size.y - 140.0f));
    // Cube coordinates (x right, y depth, z up) into view space (x right, y up, z toward us).
    auto view = [&](vec3 p) {
        vec3 q = p - vec3(0.5f);
        return rx * (ry * vec3(q.x, q.z, -q.y));
    };
    auto screen = [&](vec3 p) {
        vec3 q = view(p);
        float k = 1.0f / (1.0f - 0.25f * q.z);
        return centre + scale * k * vec2(q.x, -q.y);
    };
    const int corners_shown = std::min(v.step, 8);
    const int ncross =
        v.case_index < 0 ? 0 : std::popcount(unsigned(mc::edge_table[size_t(v.case_index)]));
    const int cross_shown = std::clamp(v.step - 8, 0, ncross);
    const int tris_shown = std::clamp(v.step - 8 - ncross, 0, int(v.triangles.size()));
    // Edges of the cube.
    for (int e = 0; e < 12; ++e) {
        vec3 a(mc::corner_offset[size_t(mc::edge_corners[size_t(e)][0])]),
            b(mc::corner_offset[size_t(mc::edge_corners[size_t(e)][1])]);
        float depth = view(0.5f * (a + b)).z;
        cv.line(screen(a), screen(b), depth < -0.1f ? vec3(0.7f) : vec3(0.35f),
                depth < -0.1f ? 1.5 : 2.5);
    }
    // Triangles, back to front.
    std::vector<std::pair<float, int>> order;
    for (int t = 0; t < tris_shown; ++t) {
        const auto& tri = v.triangles[size_t(t)];
        order.push_back({view((tri[0] + tri[1] + tri[2]) / 3.0f).z, t});
    }
    std::sort(order.begin(), order.end());
    for (auto [depth, t] : order) {
        const auto& tri = v.triangles[size_t(t)];
        vec3 n = cross(view(tri[1]) - view(tri[0]), view(tri[2]) - view(tri[0]));
        bool front = n.z > 0;
        float shade = 0.55f + 0.45f * std::abs(n.z) / std::max(length(n), 1e-9f);
        vec3 c = (front ? vec3(0.95f, 0.62f, 0.2f) : vec3(0.35f, 0.55f, 0.85f)) * shade;
        vec2 a = screen(tri[0]), b = screen(tri[1]), d = screen(tri[2]);
        cairo_move_to(cr, a.x, a.y), cairo_line_to(cr, b.x, b.y), cairo_line_to(cr, d.x, d.y),
            cairo_close_path(cr);
        cairo_set_source_rgba(cr, c.x, c.y, c.z, 0.82);
        cairo_fill_preserve(cr);
        cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
        cairo_set_line_width(cr, 1.5);
        cairo_stroke(cr);
    }
    // Crossings, in edge order.
    int shown = 0;
    for (int e = 0; e < 12 && v.case_index >= 0; ++e) {
        if (!(mc::edge_table[size_t(v.case_index)] >> e & 1)) continue;
        if (shown++ >= cross_shown) break;
        vec2 p = screen(v.crossing[size_t(e)]);
        cv.disc(p, 7, vec3(0.85f, 0.1f, 0.1f));
        char label[8];  // (not "e" + std::to_string(e): GCC 12 warns falsely there, -Wrestrict)
        std::snprintf(label, sizeof label, "e%d", e);
        cv.text(p + vec2(9, -6), label, text_size::small, vec3(0.6f, 0.05f, 0.05f));
    }
    // Corners: filled = below iso (bit set), hollow = above.
    int bits = 0;
    for (int i = 0; i < 8; ++i) {
        vec2 p = screen(vec3(mc::corner_offset[size_t(i)]));
        bool below = v.case_index >= 0 && (v.case_index >> i & 1);  // as the case index says
        if (v.case_index < 0) {  // the case task is unfinished: no sides to show
            cv.circle(p, 9, vec3(0.6f), 2);
        } else if (i < corners_shown) {
            if (below) bits |= 1 << i;
            cv.disc(p, 11, below ? vec3(0.1f, 0.25f, 0.7f) : vec3(1.0f));
            cv.circle(p, 11, vec3(0.1f, 0.25f, 0.7f), 2.5);
            char buf[48];
            std::snprintf(buf, sizeof buf, "%d: %.2f", i, double(v.values[size_t(i)]));
            cv.text(p + vec2(14, 20), buf, text_size::small, vec3(0.1f));
        } else {
            cv.circle(p, 6, vec3(0.6f), 1.5);
        }
    }
    std::string binary;
    for (int i = 7; i >= 0; --i)
        binary += v.case_index < 0 ? '?' : i < corners_shown ? char('0' + (bits >> i & 1)) : '.';
    std::string line =
        "case " + binary + " = " +
        (corners_shown == 8 && v.case_index >= 0 ? std::to_string(bits) : std::string("?"));
    if (!v.unfinished.empty()) line += "   (" + v.unfinished + ")";
    else if (v.case_index >= 0)
        line += "   crossings " + std::to_string(cross_shown) + "/" + std::to_string(ncross) +
                "   triangles " + std::to_string(tris_shown) + "/" +
                std::to_string(v.triangles.size());
    cv.text(corner + vec2(16, size.y - 34), line, text_size::body, vec3(0.1f), Canvas::Align::left,
            true);
    cv.text(corner + vec2(16, size.y - 8),
            "filled corner: below iso (bit set) \u00b7 red: crossings \u00b7 orange: front faces, "
            "blue: back",
            text_size::small, vec3(0.3f));
}

}  // namespace kit
