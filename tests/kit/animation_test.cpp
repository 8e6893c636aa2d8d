// Tests for kit/animation: an animated PNG holds one frame per change (equal frames merged into
// a longer one), stores only the rectangle that changed, reads back as its first frame, and a
// PNG the kit writes says the smallest text it drew (the slide check reads that).
#include "kit/animation.hpp"
#include "kit/canvas.hpp"
#include "kit/image.hpp"

#include "grading/catch.hpp"
#include "test_dir.hpp"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

using namespace kit;
namespace fs = std::filesystem;

namespace {

struct Chunk {
    std::string type;
    std::vector<unsigned char> data;
};

uint32_t be32(const unsigned char* p) {
    return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | uint32_t(p[3]);
}

std::vector<Chunk> chunks(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::vector<unsigned char> b((std::istreambuf_iterator<char>(in)), {});
    std::vector<Chunk> out;
    REQUIRE(b.size() > 8);
    for (size_t at = 8; at + 12 <= b.size();) {
        const uint32_t n = be32(&b[at]);
        REQUIRE(at + 12 + n <= b.size());
        out.push_back({std::string(b.begin() + at + 4, b.begin() + at + 8),
                       std::vector<unsigned char>(b.begin() + at + 8, b.begin() + at + 8 + n)});
        at += 12 + n;
    }
    return out;
}

std::map<std::string, std::string> text_of(const std::vector<Chunk>& cs) {
    std::map<std::string, std::string> t;
    for (const Chunk& c : cs)
        if (c.type == "tEXt") {
            const std::string s(c.data.begin(), c.data.end());
            t[s.substr(0, s.find('\0'))] = s.substr(s.find('\0') + 1);
        }
    return t;
}

}  // namespace

TEST_CASE("kit animation: equal frames merge, a change stores its rectangle", "[kit][animation]") {
    const fs::path path = test_dir() / "animation.png";
    AnimationWriter w(path.string(), 0.5, 1.0);
    Canvas c(64, 32);
    c.clear(vec3(1.0f));
    c.text({4, 20}, "hi", 20, vec3(0.0f));
    w.add(c);
    w.add(c);                                      // the same picture: the first frame, longer
    c.fill_rect({40, 8}, {10, 6}, vec3(1, 0, 0));  // a change inside x 40..50, y 8..14
    w.add(c);
    REQUIRE(w.finish() == 2);

    const std::vector<Chunk> cs = chunks(path);
    REQUIRE(cs.front().type == "IHDR");
    CHECK(be32(&cs.front().data[0]) == 64);
    CHECK(be32(&cs.front().data[4]) == 32);
    std::vector<const Chunk*> fctl;
    int actl = 0, idat = 0, fdat = 0;
    for (const Chunk& k : cs) {
        if (k.type == "acTL") {
            ++actl;
            CHECK(be32(&k.data[0]) == 2);
        }
        if (k.type == "fcTL") fctl.push_back(&k);
        idat += k.type == "IDAT", fdat += k.type == "fdAT";
    }
    CHECK(actl == 1);
    CHECK(idat == 1);
    CHECK(fdat == 1);
    REQUIRE(fctl.size() == 2);
    auto delay_ms = [](const Chunk* k) { return (k->data[20] << 8 | k->data[21]); };
    CHECK(delay_ms(fctl[0]) == 1000);        // two frames of 0.5 s merged
    CHECK(delay_ms(fctl[1]) == 500 + 1000);  // the last, and the pause before the loop
    CHECK(be32(&fctl[1]->data[4]) == 10);    // width of the change
    CHECK(be32(&fctl[1]->data[8]) == 6);     // height
    CHECK(be32(&fctl[1]->data[12]) == 40);   // x
    CHECK(be32(&fctl[1]->data[16]) == 8);    // y
    CHECK(text_of(cs)[min_text_key] == "20");

    // A PNG reader that knows no APNG sees the first frame: white, no red yet.
    const Image first = read_image(path.string());
    REQUIRE(first.width == 64);
    CHECK(first.rgb(45, 10).x == Approx(1.0f));
    CHECK(first.rgb(45, 10).y == Approx(1.0f));
}

TEST_CASE("kit animation: a PNG says the smallest text drawn into it", "[kit][animation]") {
    const fs::path path = test_dir() / "text_size.png";
    Canvas c(200, 100);
    c.clear(vec3(1.0f));
    CHECK(c.smallest_text() == 0);
    c.write_png(path.string());
    CHECK(text_of(chunks(path))[min_text_key] == "none");
    c.text({10, 30}, "big", 30);
    c.code({10, 60}, "small", 18.5);
    c.text({10, 90}, "", 9);  // empty text draws nothing and does not count
    c.write_png(path.string());
    CHECK(text_of(chunks(path))[min_text_key] == "18.5");
    CHECK(read_image(path.string()).width == 200);  // still a PNG any reader reads
}

TEST_CASE("kit animation: a size change or no frame is an error naming the file",
          "[kit][animation]") {
    const std::string path = (test_dir() / "bad.png").string();
    AnimationWriter none(path, 0.1);
    CHECK_THROWS_WITH(none.finish(), Catch::Matchers::ContainsSubstring("bad.png") &&
                                         Catch::Matchers::ContainsSubstring("no frame"));
    AnimationWriter w(path, 0.1);
    w.add(Canvas(20, 10));
    CHECK_THROWS_WITH(w.add(Canvas(30, 10)), Catch::Matchers::ContainsSubstring("changed size"));
    CHECK(records_animation("out/march.png"));
    CHECK_FALSE(records_animation("out/frames"));
}
