// Tests for kit/canvas: pixels land where they are drawn, images upload faithfully, PNG and SVG
// files are written and readable, and the tick helpers give round, tidy labels.
#include "kit/canvas.hpp"

#include <cairo.h>
#include "grading/catch.hpp"
#include "test_dir.hpp"

#include <filesystem>
#include <fstream>

using namespace kit;
namespace fs = std::filesystem;

namespace {

/// Colours compare to 1/255 + a hair: the surface stores 8 bits per channel.
void check_colour(vec3 got, vec3 want, float tol = 1.5f / 255.0f) {
    CAPTURE(got, want, tol);
    CHECK(std::abs(got.x - want.x) <= tol);
    CHECK(std::abs(got.y - want.y) <= tol);
    CHECK(std::abs(got.z - want.z) <= tol);
}

long count_pixels(const Image& img, vec2 lo, vec2 hi, bool (*pred)(vec3)) {
    long n = 0;
    for (int y = int(lo.y); y < int(hi.y); ++y)
        for (int x = int(lo.x); x < int(hi.x); ++x) n += pred(img.rgb(x, y));
    return n;
}

}  // namespace

TEST_CASE("canvas starts white and fill_rect colours exactly its pixels", "[kit][canvas]") {
    Canvas c(64, 48);
    c.fill_rect({10, 10}, {20, 10}, {1.0f, 0.0f, 0.0f});
    const Image img = c.to_image();
    REQUIRE(img.width == 64);
    REQUIRE(img.height == 48);
    REQUIRE(img.channels == 3);
    check_colour(img.rgb(0, 0), vec3(1.0f));
    check_colour(img.rgb(10, 10), {1.0f, 0.0f, 0.0f});
    check_colour(img.rgb(29, 19), {1.0f, 0.0f, 0.0f});
    check_colour(img.rgb(30, 19), vec3(1.0f));
    check_colour(img.rgb(29, 20), vec3(1.0f));
}

TEST_CASE("canvas translucent drawing reads back un-premultiplied over the background",
          "[kit][canvas]") {
    Canvas c(16, 16);
    c.clear({0.0f, 0.0f, 1.0f});
    c.fill_rect({0, 0}, {16, 16}, {1.0f, 0.0f, 0.0f}, 0.5);
    check_colour(c.to_image().rgb(8, 8), {0.5f, 0.0f, 0.5f}, 2.0f / 255.0f);
}

TEST_CASE("canvas disc, line and arrow put ink where they are drawn", "[kit][canvas]") {
    Canvas c(100, 100);
    c.disc({25, 25}, 10, {0.0f, 0.0f, 1.0f});
    c.line({50, 80}, {95, 80}, {0.0f, 1.0f, 0.0f}, 4);
    c.arrow({50, 50}, {90, 50}, vec3(0.0f), 3);
    const Image img = c.to_image();
    check_colour(img.rgb(25, 25), {0.0f, 0.0f, 1.0f});
    check_colour(img.rgb(25, 40), vec3(1.0f));  // outside the disc
    check_colour(img.rgb(70, 80), {0.0f, 1.0f, 0.0f});
    check_colour(img.rgb(60, 50), vec3(0.0f));  // shaft
    check_colour(img.rgb(86, 50), vec3(0.0f));  // head
}

TEST_CASE("canvas image() scales with nearest-neighbour and shows NaN as no_value_colour",
          "[kit][canvas]") {
    Image img(2, 2, 3);
    img.set_rgb(0, 0, {1.0f, 0.0f, 0.0f});
    img.set_rgb(1, 0, {0.0f, 1.0f, 0.0f});
    img.set_rgb(0, 1, {0.0f, 0.0f, 1.0f});
    img.set_rgb(1, 1, {NAN, 0.0f, 0.0f});
    Canvas c(60, 60);
    c.image(img, {10, 10}, {40, 40});
    const Image out = c.to_image();
    // Sharp edges: the pixels either side of the middle seam are the two source colours.
    check_colour(out.rgb(29, 12), {1.0f, 0.0f, 0.0f});
    check_colour(out.rgb(30, 12), {0.0f, 1.0f, 0.0f});
    check_colour(out.rgb(12, 30), {0.0f, 0.0f, 1.0f});
    check_colour(out.rgb(45, 45), no_value_colour);
    check_colour(out.rgb(5, 5), vec3(1.0f));

    Image grey(1, 1, 1, 0.25f);
    c.image(grey, {0, 0}, {4, 4});
    check_colour(c.to_image().rgb(1, 1), vec3(64.0f / 255.0f));  // 0.25 * 255 = 63.75 -> 64
}

TEST_CASE("canvas text draws dark ink near its baseline and text_width grows", "[kit][canvas]") {
    Canvas c(300, 60);
    const double w = c.text({10, 40}, "Hello", text_size::body);
    CHECK(w == Approx(c.text_width("Hello")));
    CHECK(w > 30);
    CHECK(c.text_width("Hello, lecture hall") > w);
    const Image img = c.to_image();
    auto dark = [](vec3 v) { return v.x < 0.5f; };
    CHECK(count_pixels(img, {10, 20}, {10 + float(w), 41}, dark) > 50);
    CHECK(count_pixels(img, {float(w) + 20, 0}, {300, 60}, dark) == 0);
    const double r = c.text({290, 40}, "R", text_size::body, vec3(0.0f), Canvas::Align::right);
    CHECK(r > 0);
}

TEST_CASE("canvas colorbar shows the map top to bottom and the no-value swatch", "[kit][canvas]") {
    Canvas c(200, 300);
    const ColorScale scale{0.0f, 10.0f, Colormap::viridis};
    c.colorbar({40, 40}, {24, 200}, scale, "steps", 5, "no hit");
    const Image img = c.to_image();
    // Pixel centre y + 0.5 sits at t = (240 - y - 0.5) / 200 on the bar (t = 1 at the top).
    // 4/255 tolerance: the gradient interpolates between 64 stops, the table has 256 entries.
    for (int y : {41, 100, 140, 238}) {
        CAPTURE(y);
        check_colour(img.rgb(52, y), colormap(Colormap::viridis, (240 - y - 0.5f) / 200),
                     4.0f / 255.0f);
    }
    check_colour(img.rgb(52, 266), no_value_colour);  // swatch below the bar
    auto dark = [](vec3 v) { return v.x < 0.5f && v.y < 0.5f; };
    CHECK(count_pixels(img, {70, 30}, {200, 250}, dark) > 100);  // tick labels on the right
}

TEST_CASE("canvas colorbar labels its top value, clear of the next tick label", "[kit][canvas]") {
    // Bar from y = 40 (top) to 240, labels from x = 76. The ticks of [0, 137] end at 120: the top
    // gets "137" (centred on y = 40, rows about 34 to 46).
    auto dark = [](vec3 v) { return v.x < 0.5f && v.y < 0.5f; };
    Canvas c(200, 300);
    c.colorbar({40, 40}, {24, 200}, ColorScale{0.0f, 137.0f, Colormap::viridis}, "", 5);
    CHECK(count_pixels(c.to_image(), {74, 33}, {200, 47}, dark) > 20);
    // [0, 125]: the 120 tick is 8 px below the top, too close for its label (rows 42 to 54):
    // its mark stays, its text goes, so rows 49 to 56 stay clear.
    Canvas d(200, 300);
    d.colorbar({40, 40}, {24, 200}, ColorScale{0.0f, 125.0f, Colormap::viridis}, "", 5);
    const Image img = d.to_image();
    CHECK(count_pixels(img, {74, 33}, {200, 47}, dark) > 20);  // "125"
    CHECK(count_pixels(img, {74, 49}, {200, 57}, dark) == 0);  // no "120"
    CHECK(count_pixels(img, {65, 47}, {72, 50}, dark) > 3);    // the 120 tick mark
}

TEST_CASE("canvas not_implemented shows stripes and dark headline text", "[kit][canvas]") {
    Canvas c(640, 360);
    c.not_implemented({0, 0}, {640, 360}, "lab02.t3");
    const Image img = c.to_image();
    auto stripe = [](vec3 v) { return std::abs(v.x - 0.74f) < 0.02f; };
    auto light = [](vec3 v) { return std::abs(v.x - 0.86f) < 0.02f; };
    auto ink = [](vec3 v) { return v.x < 0.3f; };
    CHECK(count_pixels(img, {0, 0}, {640, 60}, stripe) > 1000);
    CHECK(count_pixels(img, {0, 0}, {640, 60}, light) > 1000);
    CHECK(count_pixels(img, {100, 120}, {540, 240}, ink) > 2000);
}

TEST_CASE("canvas write_png writes a file cairo reads back with the same pixels", "[kit][canvas]") {
    const std::string path = (test_dir() / "canvas_write.png").string();
    fs::remove(path);
    Canvas c(50, 30);
    c.fill_rect({0, 0}, {25, 30}, {0.0f, 0.0f, 1.0f});
    c.write_png(path);
    cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
    REQUIRE(cairo_surface_status(s) == CAIRO_STATUS_SUCCESS);
    CHECK(cairo_image_surface_get_width(s) == 50);
    CHECK(cairo_image_surface_get_height(s) == 30);
    const unsigned char* data = cairo_image_surface_get_data(s);
    const int stride = cairo_image_surface_get_stride(s);
    const auto pixel = [&](int x, int y) {
        return *reinterpret_cast<const uint32_t*>(data + y * stride + 4 * x);
    };
    CHECK((pixel(5, 5) & 0xffffffu) == 0x0000ffu);
    CHECK((pixel(40, 5) & 0xffffffu) == 0xffffffu);
    cairo_surface_destroy(s);
}

TEST_CASE("canvas write_png throws naming the path it could not write", "[kit][canvas]") {
    const fs::path file = test_dir() / "not_a_directory.txt";
    std::ofstream(file) << "x";
    const std::string bad = (file / "out.png").string();
    Canvas c(8, 8);
    CHECK_THROWS_WITH(c.write_png(bad), Catch::Matchers::ContainsSubstring(bad));
}

TEST_CASE("canvas svg writes an XML file that is not empty", "[kit][canvas]") {
    const fs::path path = test_dir() / "canvas.svg";
    fs::remove(path);
    {
        Canvas c = Canvas::svg(path.string(), 200, 100);
        c.disc({50, 50}, 20, {1.0f, 0.0f, 0.0f});
        c.text({90, 60}, "svg", text_size::body);
        CHECK_THROWS_AS(c.to_image(), std::logic_error);
        c.finish();
    }
    REQUIRE(fs::exists(path));
    CHECK(fs::file_size(path) > 100);
    std::ifstream in(path);
    std::string head(5, '\0');
    in.read(head.data(), 5);
    CHECK(head == "<?xml");
}

TEST_CASE("canvas survives moves", "[kit][canvas]") {
    Canvas a(10, 10);
    a.fill_rect({0, 0}, {10, 10}, vec3(0.0f));
    Canvas b = std::move(a);
    Canvas c(2, 2);
    c = std::move(b);
    CHECK(c.width() == 10);
    check_colour(c.to_image().rgb(5, 5), vec3(0.0f));
}

TEST_CASE("canvas linear_ticks are round and tick_label removes rounding noise", "[kit][canvas]") {
    const Ticks t = linear_ticks(0.0, 1.0, 5);
    REQUIRE(t.major.size() == 6);
    CHECK(t.labels[0] == "0");
    CHECK(t.labels[3] == "0.6");
    CHECK(t.labels[5] == "1");
    CHECK(tick_label(0.1 + 0.2, 0.1) == "0.3");
    CHECK(tick_label(100, 50) == "100");
    CHECK(tick_label(1e-5, 1e-5) == "1e-5");
    CHECK(tick_label(1.5e6, 5e5) == "1.5e6");
    CHECK(tick_label(-2.5, 0.5) == "-2.5");
    CHECK(linear_ticks(3, 3, 5).major.size() == 1);  // empty range: one tick, no hang
    CHECK(linear_ticks(0, INFINITY, 5).major.empty());
}

TEST_CASE("canvas log_ticks put labelled ticks at decades and minors at 2..9", "[kit][canvas]") {
    const Ticks t = log_ticks(1e-4, 1.0, 5);
    REQUIRE(t.major.size() == 5);
    CHECK(t.labels.front() == "1e-4");
    CHECK(t.labels.back() == "1e0");
    CHECK(t.minor.size() == 4 * 8);
    const Ticks plain = log_ticks(0.01, 100, 5);
    CHECK(plain.labels.front() == "0.01");
    CHECK(plain.labels.back() == "100");
    CHECK(log_ticks(1e-300, 1e300, 5).major.size() <= 9);  // wide range: every n-th decade
    CHECK(log_ticks(3, 8, 5).major.size() >= 2);           // under a decade: still ticks
    CHECK(log_ticks(0, 1, 5).major.empty());
    const Ticks floats =
        log_ticks(1e-7f, 1e-2f, 5);  // a colorbar's float range keeps its end decades
    CHECK(floats.labels.front() == "1e-7");
    CHECK(floats.labels.back() == "1e-2");
}

TEST_CASE("the text check records text drawn past its box, the clip or the canvas, once",
          "[kit][canvas]") {
    const bool was = text_check_on();
    set_text_check(true);
    take_clipped_texts();
    Canvas c(400, 200);
    c.text({10, 40}, "fits", 22);
    {
        TextBox box(c, {0, 0}, {200, 100});
        c.text({10, 40}, "inside its box", 22);
        c.text({150, 40}, "runs past the box's right edge", 22);
        c.code({10, 98}, "gjpqy", 22);  // descenders below the box's bottom
    }
    c.text({390, 150}, "past the canvas", 22);
    c.text({390, 150}, "past the canvas", 22);  // once, however often it is drawn
    cairo_save(c.cr());
    cairo_rectangle(c.cr(), 0, 0, 100, 200);
    cairo_clip(c.cr());
    c.text({60, 150}, "cut by the clip", 22);
    cairo_restore(c.cr());
    const auto clipped = take_clipped_texts();
    set_text_check(was);
    CAPTURE(clipped);
    REQUIRE(clipped.size() == 4);
    CHECK(clipped[0].find("'runs past the box's right edge'") == 0);
    CHECK(clipped[0].find("on the right, box x 0..200 y 0..100") != std::string::npos);
    CHECK(clipped[1].find("'gjpqy'") == 0);
    CHECK(clipped[1].find("on the bottom") != std::string::npos);
    CHECK(clipped[2].find("'past the canvas'") == 0);
    CHECK(clipped[3].find("'cut by the clip'") == 0);
}

TEST_CASE("fit_size shrinks text to its width, never below the smallest size", "[kit][canvas]") {
    Canvas c(400, 200);
    const std::string s = "a title rather longer than its box";
    CHECK(c.fit_size("short", 22, 18, 300) == 22);
    const double fitted = c.fit_size(s, 22, 10, 200);
    CHECK(fitted < 22);
    CHECK(c.text_width(s, fitted) <= 200.5);
    CHECK(c.fit_size(s, 22, 18, 50) == 18);
}
