// Tests for kit/plot: files are written, series land where their data says, and bad input
// (empty, NaN, a single point, equal values, non-positive values on log axes) never throws.
#include "kit/plot.hpp"

#include <cairo.h>
#include "grading/catch.hpp"
#include "test_dir.hpp"

#include <filesystem>
#include <fstream>

using namespace kit;
namespace fs = std::filesystem;

namespace {

bool starts_with_xml(const fs::path& p) {
    std::ifstream in(p);
    std::string head(5, '\0');
    in.read(head.data(), 5);
    return head == "<?xml";
}

/// Pixels close to `colour` (within 0.1 per channel: anti-aliased edges are excluded).
long count_colour(const Image& img, vec3 colour) {
    long n = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const vec3 d = abs(img.rgb(x, y) - colour);
            n += max_component(d) < 0.1f;
        }
    return n;
}

const vec3 first_series_colour{0.000f, 0.447f, 0.698f};  // Okabe-Ito blue

}  // namespace

TEST_CASE("plot log-log plot of y = x^2 writes a PNG and an SVG", "[kit][plot]") {
    PlotSpec spec{.title = "y = x^2", .x_label = "x", .y_label = "y"};
    Series s{.name = "x^2"};
    for (int i = 1; i <= 50; ++i) s.x.push_back(0.1 * i), s.y.push_back(0.01 * i * i);
    spec.series = {s};
    const fs::path stem = test_dir() / "plot_square";
    fs::remove(stem.string() + ".png"), fs::remove(stem.string() + ".svg");
    write_plot(stem.string(), spec, 640, 480);

    cairo_surface_t* png = cairo_image_surface_create_from_png((stem.string() + ".png").c_str());
    REQUIRE(cairo_surface_status(png) == CAIRO_STATUS_SUCCESS);
    CHECK(cairo_image_surface_get_width(png) == 640);
    CHECK(cairo_image_surface_get_height(png) == 480);
    cairo_surface_destroy(png);
    const fs::path svg = stem.string() + ".svg";
    REQUIRE(fs::exists(svg));
    CHECK(fs::file_size(svg) > 1000);
    CHECK(starts_with_xml(svg));
}

TEST_CASE("plot a log-log power law is drawn as a straight line", "[kit][plot]") {
    // On log-log axes y = x^2 is straight: the curve's pixels in the left, middle and right
    // thirds of the axes must lie on one line through their centroids (within 3 px).
    PlotSpec spec;
    Series s{"", {}, {}, false, true};
    for (int i = 0; i <= 40; ++i) {
        const double x = std::pow(10.0, -2 + i * 0.1);
        s.x.push_back(x), s.y.push_back(x * x);
    }
    spec.series = {s};
    Canvas c(600, 400);
    draw_plot(c, {0, 0}, {600, 400}, spec);
    const Image img = c.to_image();
    REQUIRE(count_colour(img, first_series_colour) > 300);
    auto centroid = [&](int x0, int x1) {
        double sx = 0, sy = 0, n = 0;
        for (int y = 0; y < img.height; ++y)
            for (int x = x0; x < x1; ++x)
                if (max_component(abs(img.rgb(x, y) - first_series_colour)) < 0.1f)
                    sx += x, sy += y, ++n;
        return dvec2(sx / n, sy / n);
    };
    const dvec2 a = centroid(150, 200), b = centroid(300, 350), e = centroid(450, 500);
    CAPTURE(a.x, a.y, b.x, b.y, e.x, e.y);
    CHECK(a.y > b.y);  // y grows upwards
    CHECK(b.y > e.y);
    const double predicted = a.y + (e.y - a.y) * (b.x - a.x) / (e.x - a.x);
    CHECK(std::abs(b.y - predicted) < 3.0);
}

TEST_CASE("plot empty, NaN-only, single-point and flat series do not throw", "[kit][plot]") {
    std::vector<PlotSpec> specs(6);
    specs[0].title = "no series";
    specs[1].series = {Series{.name = "empty"}};
    specs[2].series = {Series{"nan", {NAN, 1.0, INFINITY}, {1.0, NAN, 2.0}}};
    specs[3].series = {Series{"one point", {0.5}, {2.0}}};
    specs[4].series = {Series{"flat", {1, 2, 3}, {5, 5, 5}}};
    specs[4].log_x = specs[4].log_y = false;
    specs[5].series = {Series{"non-positive on log axes", {-1, 0, 1}, {0, -2, -3}}};
    for (size_t i = 0; i < specs.size(); ++i) {
        CAPTURE(i);
        const std::string stem = (test_dir() / ("plot_degenerate_" + std::to_string(i))).string();
        CHECK_NOTHROW(write_plot(stem, specs[i], 320, 240));
        CHECK(fs::exists(stem + ".png"));
        CHECK(fs::exists(stem + ".svg"));
    }
    Canvas tiny(30, 20);  // a rectangle too small for the margins still draws
    CHECK_NOTHROW(draw_plot(tiny, {0, 0}, {30, 20}, specs[3]));
}

TEST_CASE("plot draws each series in its own colour and skips invalid points", "[kit][plot]") {
    PlotSpec spec;
    spec.log_x = spec.log_y = false;
    spec.series = {Series{"a", {0, 1}, {0, 1}}, Series{"b", {0, 1}, {1, 0}}};
    Canvas c(400, 300);
    draw_plot(c, {0, 0}, {400, 300}, spec);
    const Image img = c.to_image();
    CHECK(count_colour(img, first_series_colour) > 100);
    CHECK(count_colour(img, {0.835f, 0.369f, 0.000f}) > 100);  // Okabe-Ito vermillion

    // Mismatched lengths use the shorter one; huge ranges and a 1e300 span must not hang.
    spec.series = {Series{"odd", {1, 2, 3}, {1, 2}},
                   Series{"wide", {1e-300, 1e300}, {1e-300, 1e300}}};
    spec.log_x = spec.log_y = true;
    CHECK_NOTHROW(draw_plot(c, {0, 0}, {400, 300}, spec));
}

TEST_CASE("plot point labels are drawn beside their points, never over each other", "[kit][plot]") {
    PlotSpec spec;
    spec.log_x = spec.log_y = false;
    Series s{"a", {0, 1, 2}, {0, 2, 1}};
    spec.series = {s};
    Canvas plain(400, 300);
    draw_plot(plain, {0, 0}, {400, 300}, spec);
    auto dark_pixels = [](const Image& img) {
        long n = 0;
        for (float v : img.pixels) n += v < 0.45f;
        return n;
    };
    const long without = dark_pixels(plain.to_image());
    spec.series[0].labels = {"depth 0", "depth 1", "depth 2"};
    Canvas labelled(400, 300);
    draw_plot(labelled, {0, 0}, {400, 300}, spec);
    const long with = dark_pixels(labelled.to_image());
    CHECK(with > without + 100);  // three labels' worth of text
    // Two labels for one spot: the second goes beside the first, not over it, so it adds as
    // much ink as the first did (text drawn over text would add almost none).
    spec.series = {Series{"b", {0, 1, 1, 2}, {0, 1, 1, 2}}};
    Canvas none(400, 300), one(400, 300), two(400, 300);
    draw_plot(none, {0, 0}, {400, 300}, spec);
    spec.series[0].labels = {"", "here", "", ""};
    draw_plot(one, {0, 0}, {400, 300}, spec);
    spec.series[0].labels = {"", "here", "here", ""};
    draw_plot(two, {0, 0}, {400, 300}, spec);
    const long first = dark_pixels(one.to_image()) - dark_pixels(none.to_image());
    const long second = dark_pixels(two.to_image()) - dark_pixels(one.to_image());
    CAPTURE(first, second);
    CHECK(first > 30);
    CHECK(second > first * 3 / 4);
    // Fewer labels than points is fine.
    spec.series[0].labels = {"only the first"};
    CHECK_NOTHROW(draw_plot(two, {0, 0}, {400, 300}, spec));
}
