// Lab figures: images side by side with titles, an optional colorbar, and the "not implemented"
// pattern in place of a student's panel whose task is unfinished. Drawn on a Canvas.
#pragma once

#include "kit/canvas.hpp"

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

/// Where a figure sits in the window: drawn at the top left, scaled to fit above the HUD bar.
struct FigureFit {
    float scale = 1.0f;
    /// The figure point under a window point (mouse positions are window pixels).
    vec2 to_figure(vec2 window) const { return window / scale; }
};
/// Draws `figure` into the window's canvas as large as fits above the HUD bar.
FigureFit draw_fitted(Canvas& window, const Canvas& figure);

/// |a - b| (largest channel difference) times `gain`, coloured with magma.
Image difference_heatmap(const Image& a, const Image& b, float gain,
                         ColorScale* scale_out = nullptr);

}  // namespace kit
