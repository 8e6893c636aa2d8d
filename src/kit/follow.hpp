// A window that follows its files: the --scene file a lecturer edits in class, and the lab
// program itself, rebuilt by `./labkit watch LAB --window` after each save of the student's
// file. When one changes, the window checks the change (a scene that does not parse, a file
// that did not compile: it says so and keeps what it shows), then runs the program again in
// its place, with the events the window has had so far (--replay), so the view, the step, the
// camera and Y/D are where they were. (WindowOptions::follow; run_window does the rest.)
//
// A new process, not new code loaded into the old one: the student's code of the last build
// may still be running on a worker thread (a loop that never ends), and nothing of it, its
// statics included, can leak into what the new code shows.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace kit {

/// Polls files for changes (a stat() each: cheap enough for every frame or a timer). A file
/// that appears, disappears, or is written or replaced (editors save by renaming) changes.
class FileFollower {
public:
    explicit FileFollower(std::vector<std::string> paths);
    bool empty() const { return files_.empty(); }
    /// The files that changed since the last call (or since construction).
    std::vector<std::string> changed();

private:
    struct File {
        std::string path;
        std::uint64_t stamp;
    };
    std::vector<File> files_;
};

/// The command line the program was started with (run_lab_main keeps it), for restart_program.
void set_program_arguments(int argc, char** argv);
/// Runs this program again in this process (exec), with its command line less any --replay,
/// --window and --start and their values (the replayed events hold --start's), plus `extra`.
/// Returns only when that failed, with why.
std::string restart_program(const std::vector<std::string>& extra);

}  // namespace kit
