// The scene parser under libFuzzer, with AddressSanitizer and UBSan (clang-14; built and run by
// tests/fuzz/run.sh). Any crash, sanitizer report or broken invariant (fuzz_one_scene) is a find.
#include "scene_fuzz_one.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string problem =
        kit::fuzz_one_scene(std::string(reinterpret_cast<const char*>(data), size));
    if (!problem.empty()) {
        std::fprintf(stderr, "scene_fuzz: %s\n", problem.c_str());
        std::abort();
    }
    return 0;
}
