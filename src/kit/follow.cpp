// Files a window follows, and the restart in place (kit/follow.hpp).
#include "kit/follow.hpp"

#include <cerrno>
#include <cstring>
#include <sys/stat.h>
#include <unistd.h>

namespace kit {

namespace {

std::uint64_t stamp_of(const std::string& path) {
    struct stat st;
    if (::stat(path.c_str(), &st) != 0) return 0;  // missing: 0, so appearing is a change
    const std::uint64_t ns = std::uint64_t(st.st_mtim.tv_sec) * 1000000000u + st.st_mtim.tv_nsec;
    return ns ^ (std::uint64_t(st.st_ino) << 32) ^ std::uint64_t(st.st_size) ^ 1;
}

std::vector<std::string>& program_arguments() {
    static std::vector<std::string> args;
    return args;
}
/// The program's file, by name: after a rebuild it is the new program (/proc/self/exe would
/// still be the old one, deleted).
std::string& program_file() {
    static std::string path;
    return path;
}

}  // namespace

FileFollower::FileFollower(std::vector<std::string> paths) {
    for (std::string& p : paths)
        if (!p.empty())
            files_.push_back({std::move(p), 0}), files_.back().stamp = stamp_of(files_.back().path);
}

std::vector<std::string> FileFollower::changed() {
    std::vector<std::string> out;
    for (File& f : files_) {
        const std::uint64_t now = stamp_of(f.path);
        if (now != f.stamp) f.stamp = now, out.push_back(f.path);
    }
    return out;
}

void set_program_arguments(int argc, char** argv) {
    program_arguments().assign(argv, argv + argc);
    char buf[4096];
    const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
    program_file() = n > 0 ? std::string(buf, size_t(n)) : std::string(argv[0]);
}

std::string restart_program(const std::vector<std::string>& extra) {
    const std::vector<std::string>& was = program_arguments();
    if (was.empty()) return "the program's command line is not known (set_program_arguments)";
    std::vector<std::string> args{was[0]};
    for (size_t i = 1; i < was.size(); ++i) {
        if (was[i] == "--replay" || was[i] == "--window" || was[i] == "--start") {
            ++i;  // and its value
            continue;
        }
        args.push_back(was[i]);
    }
    args.insert(args.end(), extra.begin(), extra.end());
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(program_file().c_str(), argv.data());
    return std::string("could not run the program again: ") + std::strerror(errno);
}

}  // namespace kit
