// Image files through OpenImageIO: PNG 8-bit, EXR float with zip. (Apart from image.cpp, so that
// a program that never reads or writes an image, a lab's test program, does not load OIIO.)
#include "kit/image.hpp"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <stdexcept>

namespace kit {

namespace {

std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    return ext;
}

std::string size_text(const Image& img) {
    return std::to_string(img.width) + "x" + std::to_string(img.height) + "x" +
           std::to_string(img.channels);
}

/// OIIO keeps a per-thread error string; take it (so it does not leak into the next message).
std::string oiio_reason(const std::string& from_object) {
    std::string reason = from_object.empty() ? OIIO::geterror() : from_object;
    return reason.empty() ? "unknown OpenImageIO error" : reason;
}

}  // namespace

void write_image(const std::string& path, const Image& img) {
    const std::string ext = lower_extension(path);
    const bool png = ext == ".png";
    if (!png && ext != ".exr")
        throw std::runtime_error("cannot write '" + path + "': expected a .png or .exr file name");
    if (img.empty() || img.pixels.size() != size_t(img.width) * img.height * img.channels)
        throw std::runtime_error("cannot write '" + path +
                                 "': the image is empty or its pixels do "
                                 "not match its size " +
                                 size_text(img));
    if (png && img.channels > 4)
        throw std::runtime_error("cannot write '" + path +
                                 "': a PNG holds 1 to 4 channels, the "
                                 "image has " +
                                 std::to_string(img.channels));

    auto out = OIIO::ImageOutput::create(path);
    if (!out) throw std::runtime_error("cannot write '" + path + "': " + oiio_reason(""));
    OIIO::ImageSpec spec(img.width, img.height, img.channels,
                         png ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
    spec.attribute("Software", "labkit");
    spec.attribute("oiio:UnassociatedAlpha", 1);  // our alpha is straight, as PNG stores it
    if (!png) spec.attribute("compression", "zip");

    bool ok = out->open(path, spec);
    if (ok && png) {
        std::vector<std::uint8_t> bytes(img.pixels.size());
        for (size_t i = 0; i < bytes.size(); ++i) {
            float v = img.pixels[i];
            v = std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 1.0f);
            bytes[i] = std::uint8_t(std::lround(v * 255.0f));
        }
        ok = out->write_image(OIIO::TypeDesc::UINT8, bytes.data());
    } else if (ok) {
        ok = out->write_image(OIIO::TypeDesc::FLOAT, img.pixels.data());
    }
    ok = ok && out->close();
    if (!ok) {
        const auto folder = std::filesystem::path(path).parent_path();
        const bool missing = !folder.empty() && !std::filesystem::is_directory(folder);
        throw std::runtime_error(
            "cannot write '" + path + "': " + oiio_reason(out->geterror()) +
            (missing ? " (the folder '" + folder.string() + "' does not exist)" : ""));
    }
}

Image read_image(const std::string& path) {
    if (!std::filesystem::exists(path))
        throw std::runtime_error("cannot read '" + path + "': no such file");
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);  // keep PNG alpha straight, as written
    auto in = OIIO::ImageInput::open(path, &config);
    if (!in) throw std::runtime_error("cannot read '" + path + "': " + oiio_reason(""));
    const OIIO::ImageSpec& spec = in->spec();
    Image img(spec.width, spec.height, spec.nchannels);
    bool ok = in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, img.pixels.data());
    ok = in->close() && ok;
    if (!ok) throw std::runtime_error("cannot read '" + path + "': " + oiio_reason(in->geterror()));
    return img;
}

}  // namespace kit
