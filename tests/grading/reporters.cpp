// Grading support linked into every test binary: the "verdict" and "skeleton-check"
// reporters, and a listener that prints floats with enough digits to see 1e-7.
//
// Contents
//   1. Tags of a graded test     [lab01][t1][points=2][hidden] -> task "lab01.t1", 2 points
//   2. Text helpers              short paths, JSON strings (valid UTF-8), not-implemented messages
//   3. FailureCollector          the failures of one test case, shared by both reporters
//   4. Listener                  StringMaker<float>::precision = 9, <double> = 17
//   5. "verdict"                 -r verdict: one test's verdict, over the grader's channel
//                                (tests/grading/grade.py; the design: tests/grading/README.md)
//   6. "skeleton-check"          -r skeleton-check: every graded test fails only with its own
//                                "not implemented" error; exit 0 all ok, 1 some bad, 2 none found
//
// Catch2 2.13 and 3.x: v2 documents no reporter API (this follows catch.hpp, v2.13.10, and links
// against Debian's prebuilt Catch2WithMain); v3 documents one (docs/reporters.md) that differs
// in names and signatures. grading/catch_reporting.hpp maps the two, so the reporters below are
// written once.
// Why a reporter and not a listener: it cannot be switched off by accident.
#include "grading/catch_reporting.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace {
using namespace kit_catch;

// --- 1. Tags of a graded test ---------------------------------------------------------------

struct Grading {
    std::string lab;    // "lab01" from [lab01]
    std::string task;   // "lab01.t1" from [lab01][t1] (or [x1] for an optional task)
    double points = 0;  // from [points=N]
    bool has_points = false;
    bool hidden = false;  // [hidden]: Gradescope shows it after the due date
    bool graded() const { return has_points || !task.empty(); }
};

Grading grading_of(const Catch::TestCaseInfo& info) {
    static const std::regex lab_tag("lab[0-9]+"), task_tag("[tx][0-9]+");
    Grading g;
    std::string task_part;
    for (const std::string& tag : lower_tags(info)) {
        if (std::regex_match(tag, lab_tag)) g.lab = tag;
        else if (std::regex_match(tag, task_tag)) task_part = tag;
        else if (tag == "hidden") g.hidden = true;
        else if (tag.rfind("points=", 0) == 0) {
            const char* start = tag.c_str() + 7;
            char* end = nullptr;
            double value = std::strtod(start, &end);
            if (end != start && *end == '\0' && value >= 0) {
                g.points = value;
                g.has_points = true;
            }
        }
    }
    if (!g.lab.empty() && !task_part.empty()) g.task = g.lab + "." + task_part;
    return g;
}

// --- 2. Text helpers ------------------------------------------------------------------------

/// "/autograder/source/tests/lab01_test.cpp" -> "tests/lab01_test.cpp": short, and the same
/// on every machine.
std::string short_path(const std::string& file) {
    for (const char* root : {"/tests/", "/labs/", "/solutions/", "/src/"}) {
        auto at = file.rfind(root);
        if (at != std::string::npos) return file.substr(at + 1);
    }
    return file;
}

std::string location(const Catch::SourceLineInfo& where) {
    return short_path(where.file) + ":" + std::to_string(where.line);
}

/// A duration in seconds, to the millisecond: "0.012".
std::string seconds_text(double s) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f", s);
    return buf;
}

/// The task named by a kit::NotImplemented message ("lab01.t2 is not implemented yet (...)"),
/// or "" when the message is something else.
std::string not_implemented_task(const std::string& message) {
    static const std::regex pattern("(lab[0-9]+\\.[tx][0-9]+) is not implemented yet");
    std::smatch m;
    return std::regex_search(message, m, pattern) ? m[1].str() : std::string();
}

std::string indent(const std::string& text, const std::string& pad) {
    std::string out = pad;
    for (char c : text) {
        out += c;
        if (c == '\n') out += pad;
    }
    return out;
}

/// The text on one line: each line break and the indentation after it become one space.
std::string one_line(const std::string& text) {
    std::string out;
    for (std::size_t i = 0; i < text.size(); ++i) {
        if (text[i] != '\n') {
            out += text[i];
            continue;
        }
        while (i + 1 < text.size() && text[i + 1] == ' ') ++i;
        out += ' ';
    }
    return out;
}

// --- 3. FailureCollector --------------------------------------------------------------------

struct Failure {
    std::string text;     // what a student reads: location, check, expansion, messages
    std::string message;  // the exception's what() or FAIL() message ("" for a false check)
    bool exception = false;
    bool crash = false;  // a signal (SIGSEGV, SIGTERM from a timeout, ...)
};

/// Collects the failed assertions of the current test case, in words a student can act on.
/// The reporter's own hook after each assertion is Derived::after_assertion (none by default).
template <class Derived> struct FailureCollector : StreamingBase<Derived> {
    using Base = StreamingBase<Derived>;
    // By value: v2 hands the config by reference, v3 by rvalue (it owns the output stream).
    explicit FailureCollector(Catch::ReporterConfig config) : Base(std::move(config)) {
        this->KIT_REPORTER_PREFS.shouldRedirectStdOut = true;  // per-test std::cout -> stats.stdOut
#if LABKIT_CATCH2_MAJOR >= 3
        this->KIT_REPORTER_PREFS.shouldReportAllAssertions = true;  // v2 always does
#endif
    }
    std::ostream& out() { return this->KIT_REPORTER_STREAM; }

    void testCaseStarting(const Catch::TestCaseInfo& info) override {
        failures_.clear();
        warnings_.clear();
        test_started_ = std::chrono::steady_clock::now();
        seen_.insert(info.name);
        Base::testCaseStarting(info);
    }
    void assertionStarting(const Catch::AssertionInfo&) override {}

    AssertionEndedResult assertionEnded(const Catch::AssertionStats& stats) override {
        collect(stats);
        static_cast<Derived*>(this)->after_assertion(stats);
        return AssertionEndedResult(true);
    }
    void after_assertion(const Catch::AssertionStats&) {}

    void collect(const Catch::AssertionStats& stats) {
        const Catch::AssertionResult& r = stats.assertionResult;
        if (r.getResultType() == Catch::ResultWas::Warning) {
            warnings_.push_back(location(r.getSourceInfo()) + ": warning: " + r.getMessage());
            return;
        }
        if (r.isOk()) return;

        Failure f;
        std::ostringstream text;
        text << location(r.getSourceInfo()) << ": ";
        switch (r.getResultType()) {
        case Catch::ResultWas::ThrewException:
            f.exception = true;
            f.message = std::string(r.getMessage());  // a StringRef in v3
            if (!not_implemented_task(f.message).empty()) text << f.message;
            else text << "threw an exception: " << f.message;
            if (r.hasExpression() &&
                r.getExpressionInMacro().find("{Unknown expression") == std::string::npos)
                text << "\n  while evaluating " << r.getExpressionInMacro();
            break;
        case Catch::ResultWas::FatalErrorCondition:
            // A signal. (Catch's listener multiplexer does not pass on fatalErrorEncountered,
            // so the crash is noticed here.)
            f.crash = true;
            f.message = std::string(r.getMessage());  // a StringRef in v3
            crash_message_ = f.message;
            crashed_in_ = this->currentTestCaseInfo ? this->currentTestCaseInfo->name
                                                    : std::string("(unknown test)");
            if (f.message.find("SIGTERM") != std::string::npos)
                text << "the test program was stopped (" << f.message
                     << "): usually the time limit; look for a loop that never ends";
            else if (f.message.find("SIGABRT") != std::string::npos)
                text << "abort() was called (SIGABRT): by your code, a failed assert(), or "
                        "std::terminate (an exception thrown where none may be)";
            else if (f.message.find("SIGSEGV") != std::string::npos)
                text << "the test program crashed: SIGSEGV, a bad memory access (a null or "
                        "dangling pointer, an index out of range, or a stack overflow)";
            else if (f.message.find("SIGFPE") != std::string::npos)
                text << "the test program crashed: SIGFPE, an arithmetic error (an integer "
                        "division by zero)";
            else text << "the test program crashed: " << f.message;
            break;
        case Catch::ResultWas::ExplicitFailure:
            f.message = std::string(r.getMessage());  // a StringRef in v3
            text << f.message;
            break;
        case Catch::ResultWas::DidntThrowException:
            text << r.getExpressionInMacro() << "\n  did not throw";
            break;
        default:
            if (r.hasExpression()) {
                text << r.getExpressionInMacro();
                if (r.hasExpandedExpression())
                    text << "\n  with expansion:\n" << indent(r.getExpandedExpression(), "    ");
            }
            if (r.hasMessage()) text << "\n  " << r.getMessage();
            break;
        }
        // INFO / CAPTURE messages in scope when the check failed.
        bool first = true;
        for (const Catch::MessageInfo& m : stats.infoMessages) {
            if (m.type != Catch::ResultWas::Info) continue;
            text << (first ? "\n  with messages:" : "") << "\n    " << m.message;
            first = false;
        }
        if (this->m_sectionStack.size() > 1) {
            text << "\n  in section:";
            for (std::size_t i = 1; i < this->m_sectionStack.size(); ++i)
                text << (i > 1 ? " /" : "") << " " << this->m_sectionStack[i].name;
        }
        f.text = text.str();
        failures_.push_back(std::move(f));
    }

    double test_seconds() const {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - test_started_)
            .count();
    }

    /// Tests the run would have reached but did not, because the program crashed first.
    std::vector<const Catch::TestCaseInfo*> not_reached() const {
        std::vector<const Catch::TestCaseInfo*> out;
        if (crashed_in_.empty()) return out;
        const Catch::IConfig& config = *this->m_config;
        for (const auto& tc :
             Catch::filterTests(Catch::getAllTestCasesSorted(config), config.testSpec(), config))
            if (!seen_.count(tc.getTestCaseInfo().name)) out.push_back(&tc.getTestCaseInfo());
        return out;
    }

    std::vector<Failure> failures_;
    std::vector<std::string> warnings_;
    std::set<std::string> seen_;
    std::string crashed_in_, crash_message_;
    std::chrono::steady_clock::time_point test_started_;
};

// --- 4. Listener ----------------------------------------------------------------------------

/// Failure messages show enough digits to see 1e-7 (the default precision of 5 prints 0.0f).
struct PrecisionListener : ListenerBase {
    using ListenerBase::ListenerBase;
    void testRunStarting(const Catch::TestRunInfo& info) override {
        Catch::StringMaker<float>::precision = 9;
        Catch::StringMaker<double>::precision = 17;
        ListenerBase::testRunStarting(info);
    }
};

// --- 5. "verdict" ---------------------------------------------------------------------------

/// The grader's channel (tests/grading/README.md): grade.py runs one test case per process and
/// passes a fresh random key in LABKIT_VERDICT_KEY and an open file descriptor in
/// LABKIT_VERDICT_FD. Both are taken out of the environment before any other static
/// initialiser of the program runs (the student's included), so the student's code finds
/// neither in getenv() nor in /proc/self/environ; the verdict carries the key, and a line
/// without it is ignored by the grader. Points are not reported at all: they come from the
/// instructor's table, which the grader reads from the kit's test source before compiling.
struct VerdictChannel {
    std::string key;
    int fd = -1;
};
VerdictChannel& verdict_channel() {
    static VerdictChannel channel;
    return channel;
}
void take_from_environment(const char* name, std::string& into) {
    if (char* value = std::getenv(name)) {
        into = value;
        std::memset(value, 'x', std::strlen(value));  // the original in /proc/self/environ too
        unsetenv(name);
    }
}
__attribute__((constructor(101))) void take_verdict_channel() {
    VerdictChannel& c = verdict_channel();
    std::string fd;
    take_from_environment("LABKIT_VERDICT_KEY", c.key);
    take_from_environment("LABKIT_VERDICT_FD", fd);
    if (!fd.empty()) c.fd = std::atoi(fd.c_str());
}
void write_all(int fd, const std::string& text) {
    const char* p = text.data();
    std::size_t left = text.size();
    while (left > 0) {
        ssize_t n = ::write(fd, p, left);
        if (n <= 0) return;
        p += n;
        left -= std::size_t(n);
    }
}

/// "stack overflow" when the crash came with the stack grown to its limit, else "".
std::string stack_overflow_note() {
    rlimit limit{};
    if (getrlimit(RLIMIT_STACK, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) return "";
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line))
        if (line.rfind("VmStk:", 0) == 0) {
            double kib = std::strtod(line.c_str() + 6, nullptr);
            if (kib * 1024 > 0.9 * double(limit.rlim_cur)) return "stack overflow";
        }
    return "";
}

/// -r verdict: for the one test case of this process, writes to the grader's descriptor
///   KEY started NAME          when the test begins (so an exit() inside it is told apart)
///   KEY passed|failed NAME    when it ends, then the failures in words, then "KEY end".
/// What the test prints goes to the program's own stdout and stderr (the grader keeps it).
struct VerdictReporter : FailureCollector<VerdictReporter> {
    static constexpr std::size_t max_failures_shown = 10;

    explicit VerdictReporter(Catch::ReporterConfig config) : FailureCollector(std::move(config)) {
        this->KIT_REPORTER_PREFS.shouldRedirectStdOut = false;
    }
    static std::string getDescription() {
        return "one test's verdict for tests/grading/grade.py (LABKIT_VERDICT_KEY/_FD)";
    }

    void testCaseStarting(const Catch::TestCaseInfo& info) override {
        send(" started " + one_line(info.name) + "\n");
        FailureCollector::testCaseStarting(info);
    }

    void after_assertion(const Catch::AssertionStats& stats) {
        if (stats.assertionResult.getResultType() == Catch::ResultWas::FatalErrorCondition &&
            std::string(stats.assertionResult.getMessage()).find("SIGSEGV") != std::string::npos) {
            std::string note = stack_overflow_note();
            if (!note.empty() && !failures_.empty())
                failures_.back().text = location(stats.assertionResult.getSourceInfo()) +
                                        ": the test program crashed: " + note +
                                        " (SIGSEGV): the stack reached its limit; look for a "
                                        "recursion that never stops";
        }
    }

    void testCaseEnded(const Catch::TestCaseStats& stats) override {
        const Catch::TestCaseInfo& info = info_of(stats.testInfo);
        bool passed = stats.totals.assertions.failed == 0 && stats.totals.testCases.failed == 0;
        std::ostringstream out;
        if (passed) {
            std::size_t n = stats.totals.assertions.passed;
            out << "passed (" << n << (n == 1 ? " check, " : " checks, ")
                << seconds_text(test_seconds()) << " s)";
        } else {
            for (std::size_t i = 0; i < failures_.size() && i < max_failures_shown; ++i)
                out << (i ? "\n" : "") << failures_[i].text;
            if (failures_.size() > max_failures_shown)
                out << "\n... and " << failures_.size() - max_failures_shown
                    << " more failed checks";
            if (failures_.empty()) out << "failed";
        }
        for (const std::string& w : warnings_) out << "\n" << w;
        send(std::string(" ") + (passed ? "passed " : "failed ") + one_line(info.name) + "\n" +
             out.str() + "\n" + verdict_channel().key + " end\n");
        FailureCollector::testCaseEnded(stats);
    }

private:
    void send(const std::string& text) {
        const VerdictChannel& c = verdict_channel();
        if (c.fd < 0 || c.key.empty()) {
            out() << text.substr(1);
            out().flush();
            return;
        }
        write_all(c.fd, c.key + text);
    }
};

// --- 6. "skeleton-check" --------------------------------------------------------------------

/// The skeleton rule: on the untouched student files every graded test fails, and only with
/// kit::NotImplemented of its own task. A test that passes there cannot grade anything; one
/// that fails for another reason would punish a student for something they have not done.
struct SkeletonCheckReporter : FailureCollector<SkeletonCheckReporter> {
    explicit SkeletonCheckReporter(Catch::ReporterConfig config)
        : FailureCollector(std::move(config)) {}
    static std::string getDescription() {
        return "checks that every graded test fails on the skeleton, only with its own task's "
               "not-implemented error (exit 0 all ok, 1 some bad; LABKIT_SKELETON_RESULT=FILE)";
    }

    void testCaseEnded(const Catch::TestCaseStats& stats) override {
        const Catch::TestCaseInfo& info = info_of(stats.testInfo);
        Grading g = grading_of(info);
        bool passed = stats.totals.assertions.failed == 0 && stats.totals.testCases.failed == 0;
        if (!g.graded()) {
            out() << "  --  " << info.name
                  << "  (no [points=N] or task tag: not graded, not "
                     "checked)\n";
        } else if (g.task.empty()) {
            bad(info, "no task in its tags: a graded test needs [labNN][tK] (or [xK])");
        } else if (passed) {
            bad(info, "passed on the skeleton: it cannot grade anything");
        } else {
            std::string reason;
            for (const Failure& f : failures_) {
                std::string task = not_implemented_task(f.message);
                if (f.exception && task == g.task) continue;
                if (f.exception && !task.empty())
                    reason = "failed with " + task + "'s error, not its own";
                else if (f.crash) reason = "crashed on the skeleton: " + f.message;
                else
                    reason = "failed with something other than " + g.task +
                             "'s not-implemented error: " + one_line(f.text);
                break;
            }
            if (failures_.empty()) reason = "failed without a reported failure";
            if (reason.empty()) {
                ++ok_;
                out() << "  ok  " << info.name << "  (fails: " << g.task << " not implemented)\n";
            } else {
                bad(info, reason);
            }
        }
        out().flush();
        FailureCollector::testCaseEnded(stats);
    }

    void testRunEnded(const Catch::TestRunStats& stats) override {
        for (const Catch::TestCaseInfo* info : not_reached())
            if (grading_of(*info).graded())
                bad(*info, "not run: the test program crashed in \"" + crashed_in_ + "\" first");
        out() << "skeleton check: " << ok_ << " ok, " << bad_ << " bad\n";
        if (ok_ + bad_ == 0) out() << "skeleton check: no graded tests found\n";
        out().flush();
        if (const char* path = std::getenv("LABKIT_SKELETON_RESULT"); path && *path) {
            std::ofstream file(path);
            file << "ok " << ok_ << "\nbad " << bad_ << "\n";
        }
        FailureCollector::testRunEnded(stats);
        // After a crash Catch re-raises the signal: the process dies with it, which is non-zero.
        if (!crashed_in_.empty()) return;
        // Otherwise the exit code is the check's verdict, not Catch's count of failed checks
        // (which is never 0 on a skeleton): 0 all ok, 1 some bad, 2 no graded tests.
        std::fflush(nullptr);
        std::exit(bad_ > 0 ? 1 : ok_ == 0 ? 2 : 0);
    }

private:
    void bad(const Catch::TestCaseInfo& info, const std::string& why) {
        ++bad_;
        out() << "  BAD " << info.name << "  (" << why << ")\n";
    }
    int ok_ = 0, bad_ = 0;
};

}  // namespace

CATCH_REGISTER_LISTENER(PrecisionListener)
CATCH_REGISTER_REPORTER("verdict", VerdictReporter)
CATCH_REGISTER_REPORTER("skeleton-check", SkeletonCheckReporter)
