// Drawing through Cairo: shapes, arrows, text readable on a projector, images, colorbars;
// written as PNG or SVG. The window, the figures and the plots all draw through a Canvas.
#pragma once

#include "kit/colormap.hpp"
#include "kit/image.hpp"

#include <array>
#include <string>
#include <vector>

typedef struct _cairo cairo_t;
typedef struct _cairo_surface cairo_surface_t;

namespace kit {

/// Sizes of text, in pixels at a 1280x720 frame: readable from the back of a lecture hall.
namespace text_size {
inline constexpr double small = 18, body = 22, title = 30;
}

/// A drawing surface: an ARGB32 image surface (for PNG and the window) or an SVG surface.
/// Coordinates are pixels, origin top-left, y down. Colours are sRGB in [0, 1].
class Canvas {
public:
    Canvas(int width, int height);  ///< image surface, painted white
    /// Vector output, painted white; creates the file's directory, throws naming the file.
    static Canvas svg(const std::string& path, int width, int height);
    ~Canvas();
    Canvas(Canvas&&) noexcept;
    Canvas& operator=(Canvas&&) noexcept;
    Canvas(const Canvas&) = delete;
    Canvas& operator=(const Canvas&) = delete;

    int width() const { return width_; }
    int height() const { return height_; }
    cairo_t* cr() const { return cr_; }  ///< for drawing the kit does not wrap
    /// The window's text scale (Theme::scale), set on the window's canvas: colorbars and plots
    /// grow their text with it and keep it at 18 px or more. 0 (figures): their own sizes.
    void set_ui_scale(double scale) { ui_scale_ = scale; }
    double ui_scale() const { return ui_scale_; }
    /// The smallest text drawn so far, in pixels of the image (0: none): write_png writes it
    /// into the file (kit/animation.hpp, min_text_key), for the slide check.
    double smallest_text() const { return smallest_text_; }
    cairo_surface_t* surface() const { return surface_; }

    void clear(vec3 colour);
    void line(vec2 a, vec2 b, vec3 colour, double width = 2);
    void polyline(const std::vector<vec2>& points, vec3 colour, double width = 2,
                  bool closed = false);
    void circle(vec2 centre, double radius, vec3 colour, double width = 2);  ///< outline
    void disc(vec2 centre, double radius, vec3 colour, double alpha = 1);    ///< filled
    void rect(vec2 corner, vec2 size, vec3 colour, double width = 2);
    void fill_rect(vec2 corner, vec2 size, vec3 colour, double alpha = 1);
    void arrow(vec2 from, vec2 to, vec3 colour, double width = 2.5);  ///< head scales with width
    enum class Align { left, centre, right };
    /// Text with its baseline at `at`; returns its width. Uses a sans font, `size` in pixels.
    /// Every text the kit draws comes through here or code(): both know the box it must stay
    /// in (the innermost TextBox, within Cairo's clip and the canvas), and the text check
    /// (text_check_on()) records any text whose ink leaves it.
    double text(vec2 at, const std::string& s, double size = text_size::body,
                vec3 colour = vec3(0.0f), Align align = Align::left, bool bold = false);
    double text_width(const std::string& s, double size = text_size::body, bool bold = false) const;
    /// Text in a monospaced font (pseudo-code, values that line up); as text().
    double code(vec2 at, const std::string& s, double size = text_size::body,
                vec3 colour = vec3(0.0f), bool bold = false);
    double code_width(const std::string& s, double size = text_size::body, bool bold = false) const;
    /// `s` at `size`, or smaller (never below `min_size`) so it is at most `width` wide: the
    /// size to draw it at. Text that does not fit even at min_size is the layout's bug, and
    /// the text check says so when it is drawn.
    double fit_size(const std::string& s, double size, double min_size, double width,
                    bool bold = false) const;
    /// Text on a translucent dark box, for HUDs and labels over images.
    void label(vec2 at, const std::string& s, double size = text_size::body);
    /// Draws an RGB(A) float image (sRGB values) with its top-left at `at`, scaled to `size`
    /// (nearest-neighbour when enlarging, so pixels stay visible).
    void image(const Image& img, vec2 at, vec2 size);
    /// A vertical colorbar in the rectangle, with about `ticks` labelled ticks on its right
    /// and its top end labelled with scale.hi (3 significant digits) where no tick falls, a
    /// title above, and, if `no_value_label` is not empty, a swatch of no_value_colour below.
    void colorbar(vec2 corner, vec2 size, const ColorScale& scale, const std::string& title,
                  int ticks = 5, const std::string& no_value_label = "");
    /// "NOT IMPLEMENTED <task>" pattern (grey stripes and the task ID) over a rectangle.
    void not_implemented(vec2 corner, vec2 size, const std::string& task);

    /// Flushes and writes the surface as PNG (image canvases), creating the file's directory.
    /// Throws std::runtime_error naming the file.
    void write_png(const std::string& path) const;
    /// Finishes an SVG canvas (also done by the destructor).
    void finish();
    /// The pixels as an RGB Image (image canvases only).
    Image to_image() const;

    /// The box text must stay inside from now on (canvas pixels), within the box before it;
    /// pop_text_box() returns to that. Use the TextBox scope rather than these two.
    void push_text_box(vec2 at, vec2 size);
    void pop_text_box();

private:
    Canvas() = default;
    void check_text(const std::string& s, double x, double y) const;  ///< font already set
    int width_ = 0, height_ = 0;
    cairo_surface_t* surface_ = nullptr;
    cairo_t* cr_ = nullptr;
    std::string path_;  ///< SVG file, for error messages
    double ui_scale_ = 0;
    std::vector<std::array<double, 4>> boxes_;  ///< text boxes, device pixels: x0 y0 x1 y1
    double smallest_text_ = 0;
    void count_text(double size);
};

/// A panel's, a title's or a bar's box for the text drawn while it lives (see Canvas::text).
class TextBox {
public:
    TextBox(Canvas& c, vec2 at, vec2 size) : c_(c) { c_.push_text_box(at, size); }
    ~TextBox() { c_.pop_text_box(); }
    TextBox(const TextBox&) = delete;
    TextBox& operator=(const TextBox&) = delete;

private:
    Canvas& c_;
};

/// The text check, a debug aid that tests turn on: when on, every text drawn past its box
/// (or past Cairo's clip, or the canvas) is recorded. On when LABKIT_TEXT_CHECK is set (not
/// "0") or after set_text_check(true). Thread-safe.
bool text_check_on();
void set_text_check(bool on);
/// The clipped texts recorded since the last call, one line each ("'step 12 / 449' at 22 px:
/// 14 px past its box on the right, box x 0..1280 y 620..660"), each once.
std::vector<std::string> take_clipped_texts();

/// Axis ticks, shared by colorbar() and the plots: values, their labels, and unlabelled minors.
struct Ticks {
    std::vector<double> major;
    std::vector<std::string> labels;  ///< one per major tick
    std::vector<double> minor;
};
/// About `count` round ticks (1, 2 or 5 times a power of ten) inside [lo, hi], %g-like labels.
Ticks linear_ticks(double lo, double hi, int count);
/// Ticks for a log axis over [lo, hi], lo > 0: decades (labelled 0.1, 1, 10 or 1e-3, 1e-2)
/// with minors at 2..9 when at least two decades fit, otherwise 1-2-5 or linear ticks.
Ticks log_ticks(double lo, double hi, int count);
/// A tick value as short text: %g-like, rounding noise below `step` removed, "1e-05" as "1e-5".
std::string tick_label(double v, double step);

}  // namespace kit
