// The folder the kit's tests write their files in (the system's temporary folder/labkit-tests).
#pragma once

#include <filesystem>

inline std::filesystem::path test_dir() {
    const std::filesystem::path d = std::filesystem::temp_directory_path() / "labkit-tests";
    std::filesystem::create_directories(d);
    return d;
}
