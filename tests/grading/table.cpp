// The instructor's table, from the test program itself: with LABKIT_TABLE_OUT=FILE set, a test
// program writes every test case it holds (its name, its tags, the file it is declared in) to
// FILE ("-": standard output), one line each, tab-separated, and exits 0 before any test runs.
// grade.py builds each lab's test program with the skeleton and reads this list before any
// submission is compiled, so a test whose name is split over two string literals, or built by a
// macro, is in the table as the program runs it. (tests/grading/README.md, "How a grade is made".)
//
// Catch2: the registry (getAllTestCasesSorted) and TestCaseInfo's name, tagsAsString() and
// lineInfo exist in v2.13 and v3.x alike; the listener's base class and the headers come from
// grading/catch_reporting.hpp.
#include "grading/catch_reporting.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {

std::string one_field(std::string s) {
    for (char& c : s)
        if (c == '\t' || c == '\n' || c == '\r') c = ' ';
    return s;
}

struct TableListener : kit_catch::ListenerBase {
    using Base = kit_catch::ListenerBase;
    using Base::Base;
    void testRunStarting(const Catch::TestRunInfo& info) override {
        const char* path = std::getenv("LABKIT_TABLE_OUT");
        if (path && *path) {
            const bool to_stdout = std::strcmp(path, "-") == 0;
            std::FILE* out = to_stdout ? stdout : std::fopen(path, "w");
            if (!out) std::_Exit(3);
            for (const auto& tc : Catch::getAllTestCasesSorted(*m_config)) {
                const auto& ti = tc.getTestCaseInfo();
                std::fprintf(out, "%s\t%s\t%s\n", one_field(ti.name).c_str(),
                             one_field(ti.tagsAsString()).c_str(),
                             one_field(std::string(ti.lineInfo.file)).c_str());
            }
            bool ok = std::fflush(out) == 0;
            if (!to_stdout) ok = std::fclose(out) == 0 && ok;
            std::fflush(nullptr);
            std::_Exit(ok ? 0 : 3);
        }
        Base::testRunStarting(info);
    }
};

}  // namespace

CATCH_REGISTER_LISTENER(TableListener)
