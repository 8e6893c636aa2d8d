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
    Image image;              ///< RGB (sRGB) pixels; ignored when `unfinished` is set
    std::string unfinished;   ///< task ID: draw the not-implemented pattern instead
    std::optional<ColorScale> scale;  ///< draws a colorbar right of the panel
    std::string scale_title, no_value_label;
};

/// Panels in a row, each image scaled to `size`, titles above, an optional caption line below.
Canvas draw_panels(const std::vector<Panel>& panels, ivec2 size, const std::string& caption = "");

/// |a - b| (largest channel difference) times `gain`, coloured with magma.
Image difference_heatmap(const Image& a, const Image& b, float gain, ColorScale* scale_out = nullptr);

}  // namespace kit
