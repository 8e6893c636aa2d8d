// Animated PNG (APNG) of a recorded window run, for slides: --record FILE.png writes one file
// that browsers play, instead of one PNG per frame. Also the text size a PNG's figure was drawn
// with, written into the file (the slide check reads it to know the text size as projected).
#pragma once

#include <string>
#include <vector>

namespace kit {

class Canvas;

/// Writes an animated PNG, frame by frame (Cairo ARGB32 pixels of an opaque canvas). A frame
/// equal to the one before it adds its time to that one's; a changed frame stores only the
/// rectangle that changed. The file is written by finish(). The first frame is the picture
/// shown where animation is not supported.
class AnimationWriter {
public:
    /// `frame_s`: how long one added frame shows; `loop_pause_s`: the last frame's extra time.
    AnimationWriter(std::string path, double frame_s, double loop_pause_s = 1.5);
    void add(const unsigned char* argb, int width, int height, int stride);
    /// The canvas's picture as the next frame; the file's min_text_key follows its text.
    void add(const Canvas& canvas);
    /// A tEXt entry of the file ("labkit:min-text-px" = "18").
    void set_text(const std::string& key, const std::string& value);
    /// Writes the file; throws std::runtime_error naming it when it cannot. Returns the frames
    /// stored (after merging repeats).
    int finish();
    const std::string& path() const { return path_; }

private:
    struct Frame {
        int x, y, w, h;
        double seconds;
        std::vector<unsigned char> deflated;  ///< filtered, compressed rows of the rectangle
    };
    std::string path_;
    double frame_s_, loop_pause_s_;
    int width_ = 0, height_ = 0;
    std::vector<unsigned char> last_;  ///< the previous frame, RGB
    std::vector<Frame> frames_;
    std::vector<std::pair<std::string, std::string>> text_;
};

/// The key under which a PNG carries the smallest text size drawn into it, in pixels of the
/// image (or "none" when it has no text): written by Canvas::write_png and AnimationWriter.
inline constexpr const char* min_text_key = "labkit:min-text-px";
/// The value under min_text_key: "18", "17.5", or "none" for 0 (no text).
std::string min_text_label(double px);

/// True when a --record target names an animation (FILE.png) rather than a folder of frames.
bool records_animation(const std::string& record);

/// Adds a tEXt chunk to an existing PNG file (after its header); throws naming the file.
void png_add_text(const std::string& path, const std::string& key, const std::string& value);

}  // namespace kit
