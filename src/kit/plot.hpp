// Line plots with axes, ticks, a legend and labels, linear or log-log: the "error against run
// time" figure of every lab. Drawn on a Canvas, so written as PNG and SVG alike.
#pragma once

#include "kit/canvas.hpp"

#include <string>
#include <vector>

namespace kit {

/// One curve of a plot. Members default to {} so `Series{"name"}` is quiet under -Wextra.
struct Series {
    std::string name;              ///< legend entry
    std::vector<double> x{}, y{};  ///< non-finite or (on log axes) non-positive points are skipped
    bool markers = true;
    bool line = true;
    /// Optional, one per point ("" for none): text beside its marker, e.g. the value swept.
    /// Placed where it covers no other label, marker or the legend (and no line, if it can); a
    /// label that fits nowhere is left out, not drawn over another. Last, so that positional
    /// initializers such as Series{"", {}, {}, false, true} keep their meaning.
    std::vector<std::string> labels{};
};

struct PlotSpec {
    std::string title, x_label, y_label;
    bool log_x = true, log_y = true;
    std::vector<Series> series{};
};

/// Draws the plot into the rectangle of the canvas.
void draw_plot(Canvas& canvas, vec2 corner, vec2 size, const PlotSpec& spec);
/// Writes `stem`.png and `stem`.svg (width x height pixels).
void write_plot(const std::string& stem, const PlotSpec& spec, int width = 960, int height = 640);

}  // namespace kit
