// Lab figures: images side by side with titles, an optional colorbar, and the "not implemented"
// pattern in place of a student's panel whose task is unfinished. Drawn on a Canvas.
#pragma once

#include "kit/canvas.hpp"
#include "kit/window.hpp"

#include <optional>
#include <string>
#include <vector>

namespace kit {

struct Panel {
    std::string title;
    Image image;                      ///< RGB (sRGB) pixels; ignored when `unfinished` is set
    std::string unfinished;           ///< task ID: draw the not-implemented pattern instead
    std::optional<ColorScale> scale;  ///< draws a colorbar right of the panel
    std::string scale_title, no_value_label;
};

/// Figures for slides (the lab programs' --slides): draw_panels leaves out its caption line,
/// which the slide says in its own words. Off by default; set once, at start-up.
void set_slide_figures(bool on);

/// Panels in a row, each image scaled to `size`, titles above, an optional caption line below.
Canvas draw_panels(const std::vector<Panel>& panels, ivec2 size, const std::string& caption = "");

/// Where draw_panels puts each panel's image in the figure: top-left corner, size `size`.
std::vector<vec2> panel_origins(const std::vector<Panel>& panels, ivec2 size);

/// A panel's image pixel under a point of the figure (panel index, pixel), if over one.
struct PanelPixel {
    int panel = 0;
    ivec2 pixel{0};
};
std::optional<PanelPixel> panel_pixel(const std::vector<Panel>& panels, ivec2 size,
                                      vec2 figure_point);

/// Where a figure sits in the window: its top-left corner and its scale.
struct FigureFit {
    vec2 at{0.0f};
    float scale = 1.0f;
    /// The figure point under a window point (mouse positions are window pixels).
    vec2 to_figure(vec2 window) const { return (window - at) / scale; }
    vec2 to_window(vec2 figure) const { return at + figure * scale; }
};
/// Draws `figure` into the window's canvas as large as fits above the HUD bar, top left.
FigureFit draw_fitted(Canvas& window, const Canvas& figure);
/// Draws `figure` as large as fits in the stage, centred.
FigureFit draw_fitted(Canvas& window, const Canvas& figure, const Stage& stage);

/// A rectangle of the canvas.
struct Box {
    vec2 at{0.0f}, size{0.0f};
    bool contains(vec2 p) const {
        return p.x >= at.x && p.y >= at.y && p.x < at.x + size.x && p.y < at.y + size.y;
    }
};
/// The largest box with the aspect of `content` inside (at, size), centred.
Box fit_box(vec2 content, vec2 at, vec2 size);

/// Caption lines at the foot of the stage, in the theme's small muted text: `parts` joined
/// (three spaces apart) while they fit the stage's width less `pad` each side, the rest on
/// lines above.
void caption_lines(Canvas& canvas, const Stage& stage, float pad,
                   const std::vector<std::string>& parts);

/// A panel's title over its box, bold in the theme's body size, smaller (never below small())
/// when wider than the box, and clipped to it.
void panel_title(Canvas& canvas, const Box& box, const std::string& title, const Theme& theme);

/// Canvas::colorbar on the window: its text follows the window's scale (set by the window);
/// in high contrast it gets white paper under it, since its ink is dark.
void themed_colorbar(Canvas& canvas, vec2 at, vec2 size, const ColorScale& scale,
                     const std::string& title, int ticks, const Theme& theme);

/// A picture still being computed: a grey box with what is being done, in place of it.
void draw_waiting(Canvas& canvas, vec2 at, vec2 size, const std::string& what, const Theme& theme);

/// |a - b| (largest channel difference) times `gain`, coloured with magma.
Image difference_heatmap(const Image& a, const Image& b, float gain,
                         ColorScale* scale_out = nullptr);

}  // namespace kit
