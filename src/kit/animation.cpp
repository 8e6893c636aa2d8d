// Animated PNG (APNG): the chunks of the APNG specification (acTL, fcTL, fdAT) around the
// same filtered, deflated rows as a plain PNG, written with zlib.
#include "kit/animation.hpp"

#include "kit/canvas.hpp"

#include <cairo.h>

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <utility>

namespace kit {
namespace {

void put32(std::vector<unsigned char>& out, uint32_t v) {
    for (int shift = 24; shift >= 0; shift -= 8) out.push_back((unsigned char)(v >> shift));
}
void put16(std::vector<unsigned char>& out, uint16_t v) {
    out.push_back((unsigned char)(v >> 8));
    out.push_back((unsigned char)v);
}

/// One chunk: length, type, data, CRC of type and data.
void chunk(std::vector<unsigned char>& out, const char* type,
           const std::vector<unsigned char>& data) {
    put32(out, uint32_t(data.size()));
    const size_t start = out.size();
    out.insert(out.end(), type, type + 4);
    out.insert(out.end(), data.begin(), data.end());
    put32(out, uint32_t(crc32(0, out.data() + start, uInt(out.size() - start))));
}

std::vector<unsigned char> text_data(const std::string& key, const std::string& value) {
    std::vector<unsigned char> d(key.begin(), key.end());
    d.push_back(0);
    d.insert(d.end(), value.begin(), value.end());
    return d;
}

constexpr unsigned char png_signature[8] = {137, 80, 78, 71, 13, 10, 26, 10};

}  // namespace

AnimationWriter::AnimationWriter(std::string path, double frame_s, double loop_pause_s)
    : path_(std::move(path)), frame_s_(frame_s), loop_pause_s_(loop_pause_s) {}

void AnimationWriter::set_text(const std::string& key, const std::string& value) {
    for (auto& kv : text_)
        if (kv.first == key) return void(kv.second = value);
    text_.emplace_back(key, value);
}

void AnimationWriter::add(const unsigned char* argb, int width, int height, int stride) {
    if (frames_.empty()) {
        width_ = width, height_ = height;
    } else if (width != width_ || height != height_) {
        throw std::runtime_error("--record " + path_ + ": the window changed size from " +
                                 std::to_string(width_) + "x" + std::to_string(height_) + " to " +
                                 std::to_string(width) + "x" + std::to_string(height) +
                                 " during the animation");
    }
    std::vector<unsigned char> rgb(size_t(width) * height * 3);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            uint32_t px;  // Cairo ARGB32: one native-endian 0xAARRGGBB word (opaque here)
            std::memcpy(&px, argb + size_t(y) * stride + size_t(x) * 4, 4);
            unsigned char* o = &rgb[(size_t(y) * width + x) * 3];
            o[0] = (unsigned char)(px >> 16), o[1] = (unsigned char)(px >> 8),
            o[2] = (unsigned char)px;
        }
    // The rectangle that changed since the last frame (all of the first).
    int x0 = 0, y0 = 0, x1 = width, y1 = height;
    if (!frames_.empty()) {
        x0 = width, y0 = height, x1 = 0, y1 = 0;
        for (int y = 0; y < height; ++y) {
            const unsigned char* a = &rgb[size_t(y) * width * 3];
            const unsigned char* b = &last_[size_t(y) * width * 3];
            if (std::memcmp(a, b, size_t(width) * 3) == 0) continue;
            int l = 0, r = width - 1;
            while (std::memcmp(a + l * 3, b + l * 3, 3) == 0) ++l;
            while (std::memcmp(a + r * 3, b + r * 3, 3) == 0) --r;
            x0 = std::min(x0, l), x1 = std::max(x1, r + 1);
            y0 = std::min(y0, y), y1 = y + 1;
        }
        if (x1 <= x0) {  // the same picture: the last frame shows longer
            frames_.back().seconds += frame_s_;
            return;
        }
    }
    // Rows of the rectangle, each with PNG filter 1 (Sub: the difference to the pixel on its
    // left), which keeps the flat colours of a window small.
    const int w = x1 - x0, h = y1 - y0;
    std::vector<unsigned char> raw;
    raw.reserve(size_t(h) * (size_t(w) * 3 + 1));
    for (int y = y0; y < y1; ++y) {
        raw.push_back(1);
        const unsigned char* row = &rgb[(size_t(y) * width + x0) * 3];
        for (int i = 0; i < w * 3; ++i) raw.push_back(row[i] - (i >= 3 ? row[i - 3] : 0));
    }
    uLongf size = compressBound(uLong(raw.size()));
    Frame f{x0, y0, w, h, frame_s_, std::vector<unsigned char>(size)};
    if (compress2(f.deflated.data(), &size, raw.data(), uLong(raw.size()), 9) != Z_OK)
        throw std::runtime_error("--record " + path_ + ": zlib could not compress a frame");
    f.deflated.resize(size);
    frames_.push_back(std::move(f));
    last_ = std::move(rgb);
}

void AnimationWriter::add(const Canvas& canvas) {
    cairo_surface_t* s = canvas.surface();
    cairo_surface_flush(s);
    add(cairo_image_surface_get_data(s), canvas.width(), canvas.height(),
        cairo_image_surface_get_stride(s));
    set_text(min_text_key, min_text_label(canvas.smallest_text()));
}

int AnimationWriter::finish() {
    if (frames_.empty())
        throw std::runtime_error("--record " + path_ + ": no frame was drawn, nothing to write");
    std::vector<unsigned char> out(std::begin(png_signature), std::end(png_signature)), d;
    put32(d, uint32_t(width_)), put32(d, uint32_t(height_));
    d.insert(d.end(), {8, 2, 0, 0, 0});  // 8 bits, RGB, deflate, adaptive filters, no interlace
    chunk(out, "IHDR", d);
    d.clear();
    put32(d, uint32_t(frames_.size())), put32(d, 0);  // frames, plays (0: for ever)
    chunk(out, "acTL", d);
    for (const auto& kv : text_) chunk(out, "tEXt", text_data(kv.first, kv.second));
    uint32_t sequence = 0;
    for (size_t i = 0; i < frames_.size(); ++i) {
        const Frame& f = frames_[i];
        const double s = f.seconds + (i + 1 == frames_.size() ? loop_pause_s_ : 0.0);
        d.clear();
        put32(d, sequence++);
        put32(d, uint32_t(f.w)), put32(d, uint32_t(f.h)), put32(d, uint32_t(f.x)),
            put32(d, uint32_t(f.y));
        put16(d, uint16_t(std::min(65535.0, std::round(s * 1000)))), put16(d, 1000);
        d.push_back(0), d.push_back(0);  // dispose: none (keep), blend: source (replace)
        chunk(out, "fcTL", d);
        if (i == 0) {
            chunk(out, "IDAT", f.deflated);
        } else {
            d.clear();
            put32(d, sequence++);
            d.insert(d.end(), f.deflated.begin(), f.deflated.end());
            chunk(out, "fdAT", d);
        }
    }
    chunk(out, "IEND", {});
    std::ofstream file(path_, std::ios::binary);
    file.write(reinterpret_cast<const char*>(out.data()), std::streamsize(out.size()));
    if (!file.flush()) throw std::runtime_error("--record " + path_ + ": cannot write the file");
    return int(frames_.size());
}

std::string min_text_label(double px) {
    if (!(px > 0)) return "none";
    char s[32];
    std::snprintf(s, sizeof s, "%g", std::round(px * 10) / 10);
    return s;
}

bool records_animation(const std::string& record) {
    return record.size() > 4 && record.compare(record.size() - 4, 4, ".png") == 0;
}

void png_add_text(const std::string& path, const std::string& key, const std::string& value) {
    std::vector<unsigned char> png;
    {
        std::ifstream in(path, std::ios::binary);
        png.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    // The signature, then IHDR (13 bytes of data, 25 with length, type and CRC).
    if (png.size() < 33 || std::memcmp(png.data(), png_signature, 8) != 0 ||
        std::memcmp(png.data() + 12, "IHDR", 4) != 0)
        throw std::runtime_error("png_add_text: '" + path + "' is not a PNG file");
    std::vector<unsigned char> text;
    chunk(text, "tEXt", text_data(key, value));
    png.insert(png.begin() + 33, text.begin(), text.end());
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(png.data()), std::streamsize(png.size()));
    if (!out.flush()) throw std::runtime_error("png_add_text: cannot write '" + path + "'");
}

}  // namespace kit
