// Canvas: Cairo drawing on an ARGB32 image surface or an SVG file, plus the tick helpers that
// colorbars and plots share. Every canvas starts with an opaque paint (no alpha reaches files).
// Sections: lifetime, shapes, text, images and colorbars, output, ticks.
#include "kit/canvas.hpp"

#include "kit/animation.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <set>
#include <stdexcept>
#include <utility>

namespace kit {
namespace {

const char* const font_family = "DejaVu Sans";
const char* const mono_family = "DejaVu Sans Mono";

void set_colour(cairo_t* cr, vec3 c, double alpha = 1) {
    cairo_set_source_rgba(cr, c.x, c.y, c.z, alpha);
}

void set_font(cairo_t* cr, double size, bool bold, const char* family = font_family) {
    cairo_select_font_face(cr, family, CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, size);
}

void make_parent_directory(const std::string& path) {
    std::error_code ec;  // a failure shows up as the write failing, with the path in the message
    const auto parent = std::filesystem::path(path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
}

uint8_t to_byte(float v) { return uint8_t(std::lround(clamp(v, 0.0f, 1.0f) * 255.0f)); }

/// An ARGB32 surface holding the image, NaN pixels as no_value_colour (caller destroys it).
cairo_surface_t* upload(const Image& img) {
    cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, img.width, img.height);
    if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) return s;
    cairo_surface_flush(s);
    unsigned char* data = cairo_image_surface_get_data(s);
    const int stride = cairo_image_surface_get_stride(s);
    const int c = img.channels;
    for (int y = 0; y < img.height; ++y) {
        auto* row = reinterpret_cast<uint32_t*>(data + size_t(y) * stride);
        for (int x = 0; x < img.width; ++x) {
            vec3 rgb = c >= 3 ? vec3(img.at(x, y, 0), img.at(x, y, 1), img.at(x, y, 2))
                              : vec3(img.at(x, y, 0));
            float a = c == 2 ? img.at(x, y, 1) : c >= 4 ? img.at(x, y, 3) : 1.0f;
            if (!all_finite(rgb) || !std::isfinite(a)) rgb = no_value_colour, a = 1.0f;
            const uint8_t A = to_byte(a);
            const auto pre = [&](float v) { return uint32_t(to_byte(v) * A + 127) / 255; };
            row[x] = uint32_t(A) << 24 | pre(rgb.x) << 16 | pre(rgb.y) << 8 | pre(rgb.z);
        }
    }
    cairo_surface_mark_dirty(s);
    return s;
}

/// The value at a colorbar's end, to 3 significant digits, in the style of its tick labels:
/// "3.2e-3" beside ticks written "1e-3", otherwise as tick_label writes it ("137", "0.785").
std::string end_label(double v, bool exponent) {
    if (v == 0) return "0";
    int e = int(std::floor(std::log10(std::abs(v))));
    if (!exponent) return tick_label(v, std::pow(10.0, e - 2));
    double m = std::round(v / std::pow(10.0, e) * 100) / 100;
    if (std::abs(m) >= 10) m /= 10, ++e;  // 9.996e-3 rounds to 1e-2
    return tick_label(m, 0.01) + "e" + std::to_string(e);
}

}  // namespace

// ---- lifetime ----

Canvas::Canvas(int width, int height) : width_(width), height_(height) {
    surface_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
    if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS)
        throw std::runtime_error(
            "Canvas: cannot create a " + std::to_string(width) + "x" + std::to_string(height) +
            " image: " + cairo_status_to_string(cairo_surface_status(surface_)));
    cr_ = cairo_create(surface_);
    clear(vec3(1.0f));
}

Canvas Canvas::svg(const std::string& path, int width, int height) {
    make_parent_directory(path);
    Canvas c;
    c.width_ = width, c.height_ = height, c.path_ = path;
    c.surface_ = cairo_svg_surface_create(path.c_str(), width, height);
    if (cairo_surface_status(c.surface_) != CAIRO_STATUS_SUCCESS)
        throw std::runtime_error("Canvas::svg: cannot write '" + path +
                                 "': " + cairo_status_to_string(cairo_surface_status(c.surface_)));
    c.cr_ = cairo_create(c.surface_);
    c.clear(vec3(1.0f));
    return c;
}

Canvas::~Canvas() {
    if (cr_) cairo_destroy(cr_);
    if (surface_) cairo_surface_destroy(surface_);
}

Canvas::Canvas(Canvas&& o) noexcept
    : width_(o.width_), height_(o.height_), surface_(std::exchange(o.surface_, nullptr)),
      cr_(std::exchange(o.cr_, nullptr)), path_(std::move(o.path_)), ui_scale_(o.ui_scale_),
      boxes_(std::move(o.boxes_)), smallest_text_(o.smallest_text_) {}

Canvas& Canvas::operator=(Canvas&& o) noexcept {
    std::swap(width_, o.width_), std::swap(height_, o.height_);
    std::swap(surface_, o.surface_), std::swap(cr_, o.cr_), std::swap(path_, o.path_);
    std::swap(ui_scale_, o.ui_scale_), std::swap(boxes_, o.boxes_);
    std::swap(smallest_text_, o.smallest_text_);
    return *this;
}

// ---- shapes ----

void Canvas::clear(vec3 colour) {
    cairo_save(cr_);
    cairo_set_operator(cr_, CAIRO_OPERATOR_SOURCE);
    set_colour(cr_, colour);
    cairo_paint(cr_);
    cairo_restore(cr_);
}

void Canvas::line(vec2 a, vec2 b, vec3 colour, double width) { polyline({a, b}, colour, width); }

void Canvas::polyline(const std::vector<vec2>& points, vec3 colour, double width, bool closed) {
    if (points.empty()) return;
    cairo_new_path(cr_);
    for (vec2 p : points) cairo_line_to(cr_, p.x, p.y);
    if (closed) cairo_close_path(cr_);
    cairo_set_line_width(cr_, width);
    cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
    set_colour(cr_, colour);
    cairo_stroke(cr_);
}

void Canvas::circle(vec2 centre, double radius, vec3 colour, double width) {
    cairo_new_path(cr_);
    cairo_arc(cr_, centre.x, centre.y, radius, 0, 2 * M_PI);
    cairo_set_line_width(cr_, width);
    set_colour(cr_, colour);
    cairo_stroke(cr_);
}

void Canvas::disc(vec2 centre, double radius, vec3 colour, double alpha) {
    cairo_new_path(cr_);
    cairo_arc(cr_, centre.x, centre.y, radius, 0, 2 * M_PI);
    set_colour(cr_, colour, alpha);
    cairo_fill(cr_);
}

void Canvas::rect(vec2 corner, vec2 size, vec3 colour, double width) {
    cairo_new_path(cr_);
    cairo_rectangle(cr_, corner.x, corner.y, size.x, size.y);
    cairo_set_line_width(cr_, width);
    cairo_set_line_join(cr_, CAIRO_LINE_JOIN_MITER);
    set_colour(cr_, colour);
    cairo_stroke(cr_);
}

void Canvas::fill_rect(vec2 corner, vec2 size, vec3 colour, double alpha) {
    cairo_new_path(cr_);
    cairo_rectangle(cr_, corner.x, corner.y, size.x, size.y);
    set_colour(cr_, colour, alpha);
    cairo_fill(cr_);
}

void Canvas::arrow(vec2 from, vec2 to, vec3 colour, double width) {
    const vec2 d = to - from;
    const float len = length(d);
    if (!(len > 0.0f)) return;
    const vec2 u = d / len, n{-u.y, u.x};
    const float head = std::min(float(3.5 * width + 6), len);
    const float half = float(1.8 * width + 3) * head / float(3.5 * width + 6);
    const vec2 base = to - u * head;
    line(from, base + u * 1.0f, colour, width);  // overlap the head by a pixel: no seam
    cairo_new_path(cr_);
    cairo_move_to(cr_, to.x, to.y);
    cairo_line_to(cr_, base.x + n.x * half, base.y + n.y * half);
    cairo_line_to(cr_, base.x - n.x * half, base.y - n.y * half);
    cairo_close_path(cr_);
    set_colour(cr_, colour);
    cairo_fill(cr_);
}

// ---- text ----

namespace {

struct TextCheck {
    std::mutex mutex;
    bool on = [] {
        const char* v = std::getenv("LABKIT_TEXT_CHECK");
        return v && *v && std::string(v) != "0";
    }();
    std::vector<std::string> clipped;
    std::set<std::string> seen;
    static TextCheck& get() {
        static TextCheck* check = new TextCheck;  // never destroyed: any thread may draw late
        return *check;
    }
};

/// The device-space bounding box of a user-space rectangle.
std::array<double, 4> device_box(cairo_t* cr, double x0, double y0, double x1, double y1) {
    std::array<double, 4> b{1e300, 1e300, -1e300, -1e300};
    for (double x : {x0, x1})
        for (double y : {y0, y1}) {
            double dx = x, dy = y;
            cairo_user_to_device(cr, &dx, &dy);
            b[0] = std::min(b[0], dx), b[1] = std::min(b[1], dy);
            b[2] = std::max(b[2], dx), b[3] = std::max(b[3], dy);
        }
    return b;
}

std::string px_text(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
}

}  // namespace

bool text_check_on() {
    TextCheck& t = TextCheck::get();
    std::lock_guard<std::mutex> lock(t.mutex);
    return t.on;
}

void set_text_check(bool on) {
    TextCheck& t = TextCheck::get();
    std::lock_guard<std::mutex> lock(t.mutex);
    t.on = on;
}

std::vector<std::string> take_clipped_texts() {
    TextCheck& t = TextCheck::get();
    std::lock_guard<std::mutex> lock(t.mutex);
    return std::exchange(t.clipped, {});
}

void Canvas::push_text_box(vec2 at, vec2 size) {
    std::array<double, 4> b = device_box(cr_, at.x, at.y, at.x + size.x, at.y + size.y);
    if (!boxes_.empty()) {  // within the box before it
        const auto& o = boxes_.back();
        b = {std::max(b[0], o[0]), std::max(b[1], o[1]), std::min(b[2], o[2]),
             std::min(b[3], o[3])};
    }
    boxes_.push_back(b);
}

void Canvas::pop_text_box() {
    if (!boxes_.empty()) boxes_.pop_back();
}

void Canvas::check_text(const std::string& s, double x, double y) const {
    if (s.empty() || !text_check_on()) return;
    cairo_text_extents_t e;
    cairo_text_extents(cr_, s.c_str(), &e);
    if (e.width <= 0 || e.height <= 0) return;  // spaces only: no ink
    const auto ink = device_box(cr_, x + e.x_bearing, y + e.y_bearing, x + e.x_bearing + e.width,
                                y + e.y_bearing + e.height);
    double cx0, cy0, cx1, cy1;
    cairo_clip_extents(cr_, &cx0, &cy0, &cx1, &cy1);
    std::array<double, 4> box = device_box(cr_, cx0, cy0, cx1, cy1);
    box = {std::max(box[0], 0.0), std::max(box[1], 0.0), std::min(box[2], double(width_)),
           std::min(box[3], double(height_))};
    if (!boxes_.empty()) {
        const auto& b = boxes_.back();
        box = {std::max(box[0], b[0]), std::max(box[1], b[1]), std::min(box[2], b[2]),
               std::min(box[3], b[3])};
    }
    // Anti-aliasing may touch the pixel beyond the ink's extents: one pixel is allowed.
    const double tol = 1.0;
    const double over[4] = {box[0] - ink[0], box[1] - ink[1], ink[2] - box[2], ink[3] - box[3]};
    const char* side[4] = {"left", "top", "right", "bottom"};
    int worst = 0;
    for (int i = 1; i < 4; ++i)
        if (over[i] > over[worst]) worst = i;
    if (over[worst] <= tol) return;
    // Ink wholly outside its box is not shown at all (a label scrolled away, lines a caller
    // clips off on purpose): only text cut by its box's edge is clipped text.
    if (ink[2] <= box[0] || ink[0] >= box[2] || ink[3] <= box[1] || ink[1] >= box[3]) return;
    cairo_font_extents_t fe;
    cairo_font_extents(cr_, &fe);
    const std::string line = "'" + s + "' at " + px_text(fe.ascent + fe.descent) +
                             " px: " + px_text(over[worst]) + " px past its box on the " +
                             side[worst] + ", box x " + px_text(box[0]) + ".." + px_text(box[2]) +
                             " y " + px_text(box[1]) + ".." + px_text(box[3]) + " of " +
                             std::to_string(width_) + "x" + std::to_string(height_);
    TextCheck& t = TextCheck::get();
    std::lock_guard<std::mutex> lock(t.mutex);
    if (t.seen.insert(line).second) t.clipped.push_back(line);
}

double Canvas::fit_size(const std::string& s, double size, double min_size, double width,
                        bool bold) const {
    const double w = text_width(s, size, bold);
    if (w <= width || w <= 0) return size;
    // Widths are not quite proportional to the size (hinting): a few steps down to be sure.
    double fitted = size * width / w;
    for (int i = 0; i < 8 && fitted > min_size && text_width(s, fitted, bold) > width; ++i)
        fitted *= 0.98;
    return std::max(min_size, fitted);
}

void Canvas::count_text(double size) {
    double dx = size, dy = 0;  // the size in pixels of the image, through any transform
    cairo_user_to_device_distance(cr_, &dx, &dy);
    const double px = std::hypot(dx, dy);
    if (px > 0 && (smallest_text_ == 0 || px < smallest_text_)) smallest_text_ = px;
}

double Canvas::text_width(const std::string& s, double size, bool bold) const {
    cairo_save(cr_);
    set_font(cr_, size, bold);
    cairo_text_extents_t e;
    cairo_text_extents(cr_, s.c_str(), &e);
    cairo_restore(cr_);
    return e.x_advance;
}

double Canvas::text(vec2 at, const std::string& s, double size, vec3 colour, Align align,
                    bool bold) {
    const double w = text_width(s, size, bold);
    const double x = align == Align::left ? at.x : align == Align::centre ? at.x - w / 2 : at.x - w;
    cairo_save(cr_);
    set_font(cr_, size, bold);
    set_colour(cr_, colour);
    check_text(s, x, at.y);
    cairo_move_to(cr_, x, at.y);
    if (!s.empty()) count_text(size);
    cairo_show_text(cr_, s.c_str());
    cairo_new_path(cr_);
    cairo_restore(cr_);
    return w;
}

double Canvas::code_width(const std::string& s, double size, bool bold) const {
    cairo_save(cr_);
    set_font(cr_, size, bold, mono_family);
    cairo_text_extents_t e;
    cairo_text_extents(cr_, s.c_str(), &e);
    cairo_restore(cr_);
    return e.x_advance;
}

double Canvas::code(vec2 at, const std::string& s, double size, vec3 colour, bool bold) {
    cairo_save(cr_);
    set_font(cr_, size, bold, mono_family);
    set_colour(cr_, colour);
    check_text(s, at.x, at.y);
    cairo_move_to(cr_, at.x, at.y);
    if (!s.empty()) count_text(size);
    cairo_show_text(cr_, s.c_str());
    cairo_text_extents_t e;
    cairo_text_extents(cr_, s.c_str(), &e);
    cairo_new_path(cr_);
    cairo_restore(cr_);
    return e.x_advance;
}

void Canvas::label(vec2 at, const std::string& s, double size) {
    cairo_save(cr_);
    set_font(cr_, size, false);
    cairo_font_extents_t fe;
    cairo_font_extents(cr_, &fe);
    cairo_restore(cr_);
    const double pad = 0.35 * size, w = text_width(s, size);
    fill_rect({at.x - pad, at.y - fe.ascent - pad / 2}, {w + 2 * pad, fe.ascent + fe.descent + pad},
              vec3(0.0f), 0.62);
    text(at, s, size, vec3(1.0f));
}

// ---- images and colorbars ----

void Canvas::image(const Image& img, vec2 at, vec2 size) {
    if (img.empty() || img.channels < 1 || !(size.x > 0 && size.y > 0)) return;
    cairo_surface_t* s = upload(img);
    if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
        cairo_save(cr_);
        cairo_translate(cr_, at.x, at.y);
        cairo_scale(cr_, size.x / img.width, size.y / img.height);
        cairo_set_source_surface(cr_, s, 0, 0);
        cairo_pattern_set_filter(cairo_get_source(cr_), CAIRO_FILTER_NEAREST);
        cairo_pattern_set_extend(cairo_get_source(cr_), CAIRO_EXTEND_PAD);
        cairo_rectangle(cr_, 0, 0, img.width, img.height);
        cairo_fill(cr_);
        cairo_restore(cr_);
    }
    cairo_surface_destroy(s);
}

void Canvas::colorbar(vec2 corner, vec2 size, const ColorScale& scale, const std::string& title,
                      int ticks, const std::string& no_value_label) {
    const double x = corner.x, top = corner.y, w = size.x, h = size.y, bottom = top + h;
    const vec3 ink{0.15f, 0.15f, 0.15f};
    cairo_pattern_t* g = cairo_pattern_create_linear(0, bottom, 0, top);  // t = 0 at the bottom
    for (int i = 0; i < 64; ++i) {
        const float t = float(i) / 63.0f;
        const vec3 c = colormap(scale.map, t);
        cairo_pattern_add_color_stop_rgb(g, t, c.x, c.y, c.z);
    }
    cairo_new_path(cr_);
    cairo_rectangle(cr_, x, top, w, h);
    cairo_set_source(cr_, g);
    cairo_fill(cr_);
    cairo_pattern_destroy(g);
    rect(corner, size, ink, 1.5);

    const double lo = std::min(scale.lo, scale.hi), hi = std::max(scale.lo, scale.hi);
    const bool log_ok = !scale.log || lo > 0;
    if (log_ok && ticks > 0 && std::isfinite(lo) && std::isfinite(hi)) {
        const Ticks tk = scale.log ? log_ticks(lo, hi, ticks) : linear_ticks(lo, hi, ticks);
        const double fs = text_size::small * std::max(1.0, ui_scale_);
        for (double v : tk.minor) {
            const double y = bottom - scale.to_unit(float(v)) * h;
            line({x + w, y}, {x + w + 4, y}, ink, 1);
        }
        // The top end gets its value (scale.hi, which round ticks rarely hit) unless a
        // tick already sits there; a tick label too close to it loses its text, not its mark.
        bool top_labelled = false;
        for (double v : tk.major) top_labelled |= scale.to_unit(float(v)) * h > h - 1.5;
        const double crowded = 1.1 * fs;  // label rows closer than this overlap
        for (size_t i = 0; i < tk.major.size(); ++i) {
            const double y = bottom - scale.to_unit(float(tk.major[i])) * h;
            line({x + w, y}, {x + w + 8, y}, ink, 1.5);
            if (top_labelled || y - top >= crowded)
                text({x + w + 12, y + 0.36 * fs}, tk.labels[i], fs, ink);
        }
        if (!top_labelled) {
            const bool exponent =
                std::any_of(tk.labels.begin(), tk.labels.end(),
                            [](const std::string& l) { return l.find('e') != std::string::npos; });
            line({x + w, top}, {x + w + 8, top}, ink, 1.5);
            text({x + w + 12, top + 0.36 * fs}, end_label(scale.hi, exponent), fs, ink);
        }
    }
    // The title sits high enough that the top label's digits clear its descenders.
    const double k = std::max(1.0, ui_scale_);
    if (!title.empty())
        text({x, top - 0.85 * text_size::small * k}, title, text_size::body * k, ink);
    if (!no_value_label.empty()) {
        const double sw = std::clamp(w, 12.0, 28.0), y = bottom + 14;
        fill_rect({x, y}, {sw, sw}, no_value_colour);
        rect({x, y}, {sw, sw}, ink, 1.5);
        text({x + sw + 10, y + sw / 2 + 0.36 * text_size::small * k}, no_value_label,
             text_size::small * k, ink);
    }
}

void Canvas::not_implemented(vec2 corner, vec2 size, const std::string& task) {
    const vec3 ink{0.12f, 0.12f, 0.12f};
    cairo_save(cr_);
    cairo_rectangle(cr_, corner.x, corner.y, size.x, size.y);
    cairo_clip(cr_);
    fill_rect(corner, size, vec3(0.86f));
    const double gap = 36;
    for (double d = -size.y; d < size.x; d += gap)  // 45-degree stripes
        line({corner.x + d, corner.y + size.y}, {corner.x + d + size.y, corner.y}, vec3(0.74f),
             gap * 0.35);

    const std::string head = "NOT IMPLEMENTED";
    const double fit = 0.8 * size.x / std::max(1.0, text_width(head, 1.0, true));
    const double hs = std::min({1.6 * text_size::title, fit, 0.22 * size.y});
    const double ts = 0.6 * hs;
    const double block = task.empty() ? hs : hs + 0.5 * hs + ts;
    const vec2 c = corner + size * 0.5f;
    const double base = c.y - block / 2 + 0.75 * hs;  // baseline of the headline
    const double bw = std::max(text_width(head, hs, true), text_width(task, ts, true)) + hs;
    fill_rect({c.x - bw / 2, c.y - block / 2 - 0.4 * hs}, {bw, block + 0.8 * hs}, vec3(1.0f), 0.88);
    text({c.x, base}, head, hs, ink, Align::centre, true);
    if (!task.empty()) text({c.x, base + 0.5 * hs + ts}, task, ts, ink, Align::centre, true);
    cairo_restore(cr_);
    rect(corner, size, vec3(0.45f), 2);
}

// ---- output ----

void Canvas::write_png(const std::string& path) const {
    if (cairo_surface_get_type(surface_) != CAIRO_SURFACE_TYPE_IMAGE)
        throw std::runtime_error("Canvas::write_png: '" + path + "': not an image canvas");
    cairo_surface_flush(surface_);
    make_parent_directory(path);
    // Written beside it, then renamed into place: whoever watches the folder (a script waiting
    // for a screenshot, the slides' build) never sees a half-written file under the name.
    const std::string part = path + ".part";
    const cairo_status_t st = cairo_surface_write_to_png(surface_, part.c_str());
    if (st != CAIRO_STATUS_SUCCESS) {
        std::remove(part.c_str());
        throw std::runtime_error("Canvas::write_png: cannot write '" + path +
                                 "': " + cairo_status_to_string(st));
    }
    png_add_text(part, min_text_key, min_text_label(smallest_text_));
    std::error_code ec;
    std::filesystem::rename(part, path, ec);
    if (ec) {
        std::remove(part.c_str());
        throw std::runtime_error("Canvas::write_png: cannot write '" + path + "': " + ec.message());
    }
}

void Canvas::finish() {
    if (!surface_ || cairo_surface_get_type(surface_) == CAIRO_SURFACE_TYPE_IMAGE) return;
    cairo_surface_finish(surface_);
    if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS)
        throw std::runtime_error("Canvas::finish: cannot write '" + path_ +
                                 "': " + cairo_status_to_string(cairo_surface_status(surface_)));
}

Image Canvas::to_image() const {
    if (cairo_surface_get_type(surface_) != CAIRO_SURFACE_TYPE_IMAGE)
        throw std::logic_error("Canvas::to_image: not an image canvas");
    cairo_surface_flush(surface_);
    const unsigned char* data = cairo_image_surface_get_data(surface_);
    const int stride = cairo_image_surface_get_stride(surface_);
    Image out(width_, height_, 3);
    for (int y = 0; y < height_; ++y) {
        const auto* row = reinterpret_cast<const uint32_t*>(data + size_t(y) * stride);
        for (int x = 0; x < width_; ++x) {
            const uint32_t p = row[x], a = p >> 24;
            const auto un = [a](uint32_t v) {  // un-premultiply
                return a == 0 ? 0.0f : float(std::min(255u, (v * 255 + a / 2) / a)) / 255.0f;
            };
            out.set_rgb(x, y, {un(p >> 16 & 255), un(p >> 8 & 255), un(p & 255)});
        }
    }
    return out;
}

// ---- ticks ----

std::string tick_label(double v, double step) {
    if (!std::isfinite(v)) return v > 0 ? "inf" : v < 0 ? "-inf" : "nan";
    if (v == 0) return "0";
    if (std::isfinite(step) && step > 0) {
        if (std::abs(v) < 1e-6 * step) return "0";
        v = std::round(v / step) * step;
    }
    const double mag = std::abs(v);
    const int ev = int(std::floor(std::log10(mag))),
              es = step > 0 ? int(std::floor(std::log10(step))) : ev - 5;
    int digits = std::clamp(ev - es + 1, 1, 15);
    if (mag >= 1e-4 && mag < 1e6) digits = std::max(digits, ev + 1);  // 100, not 1e+02
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    std::string s = buf;
    const size_t e = s.find('e');
    if (e != std::string::npos) {  // 1e-05 -> 1e-5, 1.5e+06 -> 1.5e6
        std::string exp = s.substr(e + 1);
        const bool neg = exp[0] == '-';
        exp.erase(0, exp.find_first_not_of("+-0"));
        s = s.substr(0, e) + "e" + (neg ? "-" : "") + (exp.empty() ? "0" : exp);
    }
    return s;
}

Ticks linear_ticks(double lo, double hi, int count) {
    Ticks t;
    if (lo > hi) std::swap(lo, hi);
    const double range = hi - lo;
    if (!std::isfinite(range)) return t;
    if (!(range > 0)) {
        t.major = {lo}, t.labels = {tick_label(lo, 0)};
        return t;
    }
    const double raw = range / std::max(1, count);
    const double p = std::pow(10.0, std::floor(std::log10(raw))), m = raw / p;
    const double step = (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
    // 1e-6: ranges often arrive as floats (0.3f / 0.1 = 3.0000001 must still give the 0.3 tick)
    const double k0 = std::ceil(lo / step - 1e-6), k1 = std::floor(hi / step + 1e-6);
    if (!(step > 0) || !(k1 - k0 < 1000)) return t;
    for (double k = k0; k <= k1; ++k) {
        t.major.push_back(k * step);
        t.labels.push_back(tick_label(k * step, step));
    }
    return t;
}

Ticks log_ticks(double lo, double hi, int count) {
    if (lo > hi) std::swap(lo, hi);
    if (!(lo > 0) || !std::isfinite(hi)) return {};
    // 1e-6, as in linear_ticks: a colorbar's range arrives as floats (1e-2f is 0.0099999998 and
    // must still end on the 1e-2 tick).
    const double tol = 1e-6;
    const int k0 = int(std::ceil(std::log10(lo) - tol)), k1 = int(std::floor(std::log10(hi) + tol));
    const int n = k1 - k0 + 1;
    Ticks t;
    const bool plain = k0 >= -2 && k1 <= 3;  // 0.01 .. 1000 read better than 1e-2 .. 1e3
    const auto label = [plain](int m, int k) {
        return plain ? tick_label(m * std::pow(10.0, k), std::pow(10.0, k))
                     : std::to_string(m) + "e" + std::to_string(k);
    };
    if (n >= 2) {
        // Two decades alone leave the axis bare: then 2 and 5 get labels too.
        const int stride = std::max(1, int(std::ceil(double(n) / (std::max(1, count) + 3))));
        for (int k = k0 - 1; k <= k1; ++k)
            for (int m = 1; m <= 9; ++m) {
                const double v = m * std::pow(10.0, k);
                if (v < lo * (1 - tol) || v > hi * (1 + tol)) continue;
                if (m == 1 ? (k - k0) % stride == 0 : n == 2 && (m == 2 || m == 5))
                    t.major.push_back(v), t.labels.push_back(label(m, k));
                else if (m == 1 || stride == 1) t.minor.push_back(v);
            }
        return t;
    }
    for (int k = k0 - 1; k <= k1; ++k)  // within about one decade: 1, 2, 5 times a power of ten
        for (int m : {1, 2, 5}) {
            const double v = m * std::pow(10.0, k);
            if (v >= lo * (1 - tol) && v <= hi * (1 + tol))
                t.major.push_back(v), t.labels.push_back(label(m, k));
        }
    if (t.major.size() >= 2) return t;
    return linear_ticks(lo, hi, count);
}

}  // namespace kit
