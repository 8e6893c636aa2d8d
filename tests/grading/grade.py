#!/usr/bin/env python3
"""Grades the labs: the engine behind `./labkit grade` and Gradescope's run_autograder. Each
graded test runs in a process of its own and reports over a channel only the grader holds;
the points come from the instructor's table. The design: tests/grading/README.md.

Sections: arguments; the instructor's table; the tree to grade (a copy without solutions/);
build (the include rule, compile errors); run (one process per test, time limits, causes);
results.json, scores.md, scores.tsv and the terminal.
"""
import concurrent.futures
import fcntl
import hashlib
import json
import os
import re
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time

import late

USAGE = """\
Usage: ./labkit grade [options] [LAB...]          (tests/grading/grade.py)

Builds the labs from the student files, runs each graded test in a process of its own and writes
  OUT/scores.md      the table (lab, task, test, points, status), then every failing test:
                     what it checked, expected and actual values, where to read about it
  OUT/results.json   the same for Gradescope (name, score, max_score, status, output)
then prints both to the terminal, ending with "Score: X / Y".

LAB is lab01, 01 or 1 (default: every lab; with --submission, every lab found in it).

Options
  --task TASK        only the tests of one task: t2, x1 or lab01.t2 (one lab)
  --class DIR        a whole class: one folder per submission in DIR (Gradescope's export, or
                     any folder of folders), one build, graded in parallel into out/class/:
                     grades.csv, summary.md (+ .png); --export-similarity OUT for MOSS and
                     JPlag (tests/grading/grade_class.py --help)
  --submission DIR   grade the labNN.cpp files found in DIR (at any depth) instead of your
                     working copy. They are compiled in a copy of the kit without solutions/
                     (WORK/source), so your own files are never touched.
  --out DIR          where scores.md and results.json go (default: out/grade)
  --work DIR         scratch space: the copy, its build, the logs (default: build/grade)
  --timeout SECONDS  the time of all tests of one lab together (default 300, $LABKIT_TIMEOUT)
  --test-timeout S   one test's limit when its tags name none (default 10; a test may carry
                     [timeout=30])
  --jobs N           parallel compile jobs (default 2, or $LABKIT_JOBS)
  --test-jobs N      graded tests run at once, each in its own process and folder (default:
                     2 for your own files, 1 for a --submission, whose time limits stay fair)
  --build-dir DIR    the build folder (default: build/student, or WORK/build for a submission)
  --as-user USER     run the tests as USER (Gradescope: "student", not root)
  --prebuilt BDIR    use the kit already built in BDIR (./labkit grade --class): the student's
                     file is compiled with BDIR's flags and linked with its link line into
                     WORK; BDIR is only read, so several graders can share it
  --metadata FILE    Gradescope's submission_metadata.json, for the late rule (policy.txt)
  --build-only       configure and build the labs' tests, grade nothing (used by setup.sh)
  --quiet            print only the score line
  -h, --help         this text

The rules: a student file may include its own lab header (labNN.hpp), the kit's headers
(src/kit/*.hpp) and the standard library; anything else is refused before compiling. A crash,
exit(), abort(), a stack overflow or a hang fails that one test, with the cause. Optional tasks
(xK) are extra credit: the required tasks (tK) alone give full marks, and the score is the
required score; extra credit is shown beside it (tests/grading/policy.txt can add it instead).
A task whose compiled code calls the engine's own answer (src/kit/reference/), starts a
program or a process, loads code, opens a socket or a file scores 0, with the call named.

Exit status: 0 graded (whatever the score); 3 graded, but a lab file did not compile (its tests
score 0; results.json is written all the same); 1 could not grade (the kit itself did not
configure or build); 2 bad arguments (a lab or task that does not exist, a folder without lab
files).
"""

HERE = os.path.dirname(os.path.abspath(__file__))
KIT = os.path.dirname(os.path.dirname(HERE))
STARTED = time.monotonic()
OUTPUT_LIMIT_KIB = 8192  # what one test may print (stdout and stderr), in KiB


def seconds():
    """Whole seconds since the grader started (as bash's SECONDS)."""
    return int(time.monotonic() - STARTED)


class Stop(Exception):
    """Ends the grader with an exit status (its message is already printed)."""

    def __init__(self, status):
        super().__init__(status)
        self.status = status


def die(text):
    print(f"grade: {text}", file=sys.stderr)
    raise Stop(2)


def fail(text):
    print(f"grade: {text}", file=sys.stderr)
    raise Stop(1)


# --- text as the shell tools treat it ----------------------------------------------------------
# Files are read and written with surrogateescape, so a test's bytes that are not UTF-8 reach
# the notes unchanged and are dropped only where results.json needs valid UTF-8.
def read_text(path, limit=None):
    try:
        with open(path, "rb") as f:
            data = f.read() if limit is None else f.read(limit)
    except OSError:
        return ""
    return data.decode("utf-8", "surrogateescape")


def write_text(path, text):
    with open(path, "w", encoding="utf-8", errors="surrogateescape") as f:
        f.write(text)


def lines_of(text):
    """The lines of text, as awk and sed see them (a last line without its newline counts)."""
    parts = text.split("\n")
    if parts and parts[-1] == "":
        parts.pop()
    return parts


def indent(text):
    """Every line two spaces in (sed 's/^/  /')."""
    return "".join("  " + ln + "\n" for ln in lines_of(text))


def indented(lines):
    """LINES two spaces in, one a line, with no newline after the last."""
    return "\n".join("  " + ln for ln in lines)


def valid_utf8(text):
    """Only the characters that are valid UTF-8 (iconv -c)."""
    return re.sub("[\udc80-\udcff]", "", text)


def json_string(text):
    """TEXT as a JSON string: valid UTF-8, no control characters but tabs, \\n line ends."""
    text = valid_utf8(text)
    text = re.sub("[\x00-\x08\x0b\x0c\x0e-\x1f]", "", text)
    if text.endswith("\n"):
        text = text[:-1]
    return json.dumps(text.replace("\r", ""), ensure_ascii=False)


def num(text):
    try:
        return float(text)
    except ValueError:
        return 0.0


def awk_num(x):
    """A number as awk prints it: an integer plainly, anything else to 6 digits."""
    return str(int(x)) if x == int(x) and abs(x) < 2**53 else "%.6g" % x


def g(x):
    return "%g" % x


# --- arguments -------------------------------------------------------------------------------
class Options:
    submission = out = work = build_dir = as_user = task = prebuilt = metadata = ""
    in_place = build_only = quiet = False
    test_jobs = 0

    def __init__(self):
        self.lab_budget = env_int("LABKIT_TIMEOUT", 300)
        self.test_timeout = 10
        self.jobs = env_int("LABKIT_JOBS", 2)
        self.labs = []


def env_int(name, default):
    value = os.environ.get(name, "")
    return int(value) if value.isdigit() else default


def parse(argv):
    o = Options()
    args = list(argv)
    while args:
        a = args.pop(0)

        def value(what, pattern=None, positive=False):
            if not args or (pattern and not re.fullmatch(pattern, args[0])) or \
               (positive and int(args[0]) <= 0):
                die(f"{a} needs {what}")
            return args.pop(0)

        if a in ("-h", "--help"):
            sys.stdout.write(USAGE)
            raise Stop(0)
        elif a == "--submission":
            o.submission = value("a folder")
        elif a == "--task":
            o.task = value("a task (t1, x1 or lab01.t1)")
        elif a == "--out":
            o.out = value("a folder")
        elif a == "--work":
            o.work = value("a folder")
        elif a == "--timeout":
            o.lab_budget = int(value("seconds", r"[0-9]+", positive=True))
        elif a == "--test-timeout":
            o.test_timeout = int(value("seconds", r"[0-9]+", positive=True))
        elif a == "--jobs":
            o.jobs = int(value("a number", r"[0-9]+"))
        elif a == "--test-jobs":
            o.test_jobs = int(value("a number (1 or more)", r"[1-9][0-9]*"))
        elif a == "--build-dir":
            o.build_dir = value("a folder")
        elif a == "--as-user":
            o.as_user = value("a user name")
        elif a == "--prebuilt":
            if not args or not os.path.isfile(os.path.join(args[0], "compile_commands.json")):
                die("--prebuilt needs a built kit (a folder with compile_commands.json)")
            o.prebuilt = os.path.abspath(args.pop(0))
        elif a == "--metadata":
            o.metadata = value("a file")
        elif a == "--in-place":
            o.in_place = True
        elif a == "--build-only":
            o.build_only = True
        elif a == "--quiet":
            o.quiet = True
        elif a.startswith("-"):
            die(f"unknown option {a} (see --help)")
        else:
            o.labs.append(a)
    return o


def lab_id(arg):
    """lab01, 01, 1 or 01-sdf-modeling -> lab01 (None when it names no lab number)."""
    digits = arg[3:] if arg.startswith("lab") else arg
    digits = digits.split("-", 1)[0]
    return "lab%02d" % int(digits) if re.fullmatch(r"[0-9]{1,2}", digits) else None


def abspath(path):
    os.makedirs(path, exist_ok=True)
    return os.path.abspath(path)


def inside(path, folders):
    return any((path + "/").startswith(f + "/") for f in folders)


def lock(path, what):
    """One grader at a time on PATH (an open file the grader keeps until it ends)."""
    f = open(path, "w")
    try:
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        print(f"grade: waiting for the other grader {what}", file=sys.stderr)
        fcntl.flock(f, fcntl.LOCK_EX)
    return f


# --- the course's rules ------------------------------------------------------------------------
POLICY = {"EXTRA_CREDIT": "separate", "LATE_PERCENT_PER_DAY": "0", "LATE_DAYS_ALLOWED": "7",
          "LATE_GRACE_MINUTES": "5"}


def read_policy(path):
    """tests/grading/policy.txt: NAME=VALUE lines and # comments; every name has a default."""
    policy = dict(POLICY)
    if not os.path.isfile(path):
        return policy
    for n, line in enumerate(open(path, encoding="utf-8"), 1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        m = re.fullmatch(r"([A-Z_]+)\s*=\s*(\S*)", line)
        if not m or m.group(1) not in POLICY:
            fail(f"{path}:{n}: expected NAME=VALUE with NAME one of {', '.join(POLICY)}, "
                 f"not '{line}'")
        name, value = m.groups()
        if name == "EXTRA_CREDIT" and value not in ("separate", "add"):
            fail(f"{path}:{n}: EXTRA_CREDIT is separate or add, not '{value}'")
        if name != "EXTRA_CREDIT" and not re.fullmatch(r"[0-9]+(\.[0-9]+)?", value):
            fail(f"{path}:{n}: {name} is a number (0 or more), not '{value}'")
        policy[name] = value
    return policy


# --- the grader ------------------------------------------------------------------------------
class Grader:
    def __init__(self, o):
        self.o = o
        self.records = []          # [lab, task, name, score, max, status, visibility, kind, file]
        self.note_n, self.note_lock = 0, threading.Lock()
        self.zero_reason = {}      # task (or lab) -> the reasons it scores 0
        self.not_compiled = []
        self.locks = []

    def say(self, text):
        if not self.o.quiet:
            print(text, flush=True)

    def run(self, cmd, log=None, **kw):
        """Runs CMD; with LOG, its output (both streams) goes there. Returns the exit status."""
        if log is None:
            return subprocess.call(cmd, **kw)
        with open(log, "w") as f:
            return subprocess.call(cmd, stdout=f, stderr=subprocess.STDOUT, **kw)

    def helper(self, script, *args, log=None):
        return self.run([sys.executable, os.path.join(self.tree, "tests", "grading", script),
                         *args], log=log)

    # The labs of this kit: lab01 -> labs/01-sdf-modeling, with tests/lab01_test.cpp.
    def find_labs(self):
        self.lab_dir = {}
        labs = os.path.join(KIT, "labs")
        for d in sorted(os.listdir(labs)) if os.path.isdir(labs) else []:
            if not re.fullmatch(r"[0-9]{2}-.*", d):
                continue
            for f in sorted(os.listdir(os.path.join(labs, d))):
                if re.fullmatch(r"lab[0-9]{2}\.cpp", f) and \
                   os.path.isfile(os.path.join(labs, d, f)) and \
                   os.path.isfile(os.path.join(KIT, "tests", f[:-4] + "_test.cpp")):
                    self.lab_dir[f[:-4]] = "labs/" + d
        self.kit_labs = list(self.lab_dir)
        if not self.kit_labs:
            fail("this kit has no labs with graded tests")

    def check_arguments(self):
        o, known = self.o, " ".join(self.kit_labs)
        self.named = []
        for a in o.labs:
            n = lab_id(a)
            if n not in self.lab_dir:
                die(f"there is no lab '{a}' (the labs: {known})")
            self.named.append(n)
        if o.task:
            m = re.fullmatch(r"(lab[0-9]{2})\.([tx][0-9]+)", o.task)
            if m:
                if m.group(1) not in self.lab_dir:
                    die(f"there is no lab '{m.group(1)}' (the labs: {known})")
                if self.named and m.group(1) not in self.named:
                    die(f"--task {o.task} is not in {' '.join(self.named)}")
                self.named, o.task = [m.group(1)], m.group(2)
            elif re.fullmatch(r"[tx][0-9]+", o.task):
                if len(self.named) != 1:
                    die(f"--task {o.task} needs one lab: ./labkit grade lab01 --task {o.task}")
            else:
                die(f"'{o.task}' is not a task (write t2, x1 or lab01.t2)")
        if o.in_place and not os.environ.get("LABKIT_AUTOGRADER"):
            die("--in-place copies a submission over this kit's own lab files; only "
                "run_autograder uses it")
        if o.submission:
            if not os.path.isdir(o.submission):
                die(f"the submission folder '{o.submission}' does not exist")
            o.submission = os.path.abspath(o.submission)
            if o.submission == KIT:
                die("--submission names this kit itself; to grade your own files, leave it out")
        self.out = abspath(o.out or os.path.join(KIT, "out", "grade"))
        self.work = abspath(o.work or os.path.join(KIT, "build", "grade"))
        sources = [os.path.join(KIT, d) for d in ("labs", "src", "tests", "solutions")]
        if inside(KIT, [self.work]):
            die(f"--work {self.work} holds the kit: pick an empty folder")
        if inside(self.work, sources):
            die("--work must not be inside the kit's sources")
        marker = os.path.join(self.work, ".labkit-grade")
        if os.listdir(self.work) and not os.path.isfile(marker):
            die(f"--work {self.work} is not empty and not a grading folder")
        if o.build_dir and inside(os.path.realpath(o.build_dir), sources):
            die("--build-dir must not be inside the kit's sources")
        # One grader at a time in a work folder (its copy, its logs).
        self.locks.append(lock(marker, f"using {self.work}"))
        self.logs = os.path.join(self.work, "logs")
        shutil.rmtree(self.logs, ignore_errors=True)
        os.makedirs(self.logs)

    # --- the tree to grade -------------------------------------------------------------------
    def choose_tree(self):
        o = self.o
        self.tree, self.found = KIT, {}
        if o.submission:
            # labNN.cpp at any depth of the submission; the shallowest copy wins.
            files = []
            for root, dirs, names in os.walk(o.submission):
                depth = root[len(o.submission):].count(os.sep)
                for f in names:
                    path = os.path.join(root, f)
                    if re.fullmatch(r"lab[0-9]{2}\.cpp", f) and "/__MACOSX/" not in path and \
                       os.path.isfile(path) and not os.path.islink(path):
                        files.append((depth + 1, path))
            for _, path in sorted(files):
                self.found.setdefault(os.path.basename(path)[:-4], path)
            if o.prebuilt:
                # The kit's sources are the prebuilt build's; the student's files go into WORK/src.
                self.tree = self.cache_value(o.prebuilt, "CMAKE_HOME_DIRECTORY") or ""
                if not os.path.isdir(os.path.join(self.tree, "tests", "grading")):
                    die(f"--prebuilt {o.prebuilt}: its source folder '{self.tree}' is gone")
            elif not o.in_place:
                # A fresh copy of the kit without solutions/ (tar keeps the times, so the build in
                # WORK/build recompiles only what changed). Nothing the last submission left stays.
                source = os.path.join(self.work, "source")
                os.makedirs(source, exist_ok=True)
                for f in os.listdir(source):
                    if f != "build":
                        path = os.path.join(source, f)
                        if os.path.isdir(path) and not os.path.islink(path):
                            shutil.rmtree(path)
                        else:
                            os.remove(path)
                pack = subprocess.Popen(
                    ["tar", "-C", KIT, "--exclude=./build", "--exclude=./out", "--exclude=./.git",
                     "--exclude=./solutions", "--exclude=./node_modules", "-cf", "-", "."],
                    stdout=subprocess.PIPE)
                unpack = subprocess.call(["tar", "-C", source, "-xf", "-"], stdin=pack.stdout)
                pack.stdout.close()
                if pack.wait() != 0 or unpack != 0:
                    fail(f"could not copy the kit into {source}")
                self.tree = source
        if self.named:
            self.labs = self.named
        elif o.submission and not o.build_only:
            self.labs = [n for n in self.kit_labs if n in self.found]
            if not self.labs:
                print(f"grade: no lab file (lab01.cpp, lab02.cpp, ...) in {o.submission}; it "
                      "holds:", file=sys.stderr)
                listing = subprocess.run(["find", ".", "-type", "f"], cwd=o.submission,
                                         capture_output=True, text=True).stdout
                for line in lines_of(listing)[:10]:
                    print("  " + line[2:] if line.startswith("./") else line, file=sys.stderr)
                raise Stop(2)
        else:
            self.labs = list(self.kit_labs)

        if o.prebuilt:
            self.bdir = o.prebuilt
        elif o.build_dir:
            self.bdir = abspath(o.build_dir)
        elif o.submission and not o.in_place:
            self.bdir = os.path.join(self.work, "source", "build", "student")  # ccache hits
        else:
            self.bdir = os.path.join(self.tree, "build", "student")
        os.makedirs(self.bdir, exist_ok=True)
        # ... and in a build folder (./labkit watch and grade share build/student). A prebuilt
        # build is only read: any number of graders share it.
        if not o.prebuilt:
            self.locks.append(lock(os.path.join(self.bdir, ".labkit-grade.lock"),
                                   f"building in {self.bdir}"))

    def cache_value(self, bdir, name):
        """NAME's value in BDIR's CMakeCache.txt (None when it has none)."""
        for line in read_text(os.path.join(bdir, "CMakeCache.txt")).splitlines():
            m = re.match(re.escape(name) + r":[A-Z]*=(.*)$", line)
            if m:
                return m.group(1)
        return None

    # --- build -------------------------------------------------------------------------------
    # Configured once: a build already configured from this tree, for the student files, with
    # the tests, is not configured again (its own build step re-runs CMake when a CMake file
    # changes). What CMake decides from files that exist (a hidden test,
    # tests/hidden/labNN_test.cpp, joins its lab's program) is stamped, so a hidden test added
    # since is configured in.
    def configure_stamp(self):
        hidden = os.path.join(self.tree, "tests", "hidden")
        names = sorted(f for f in os.listdir(hidden) if not f.startswith(".")) \
            if os.path.isdir(hidden) else []
        return "\n".join([self.tree] + names)

    def configured(self):
        cache = os.path.join(self.bdir, "CMakeCache.txt")
        if not os.path.isfile(cache) or \
           not os.path.isfile(os.path.join(self.bdir, "compile_commands.json")):
            return False
        stamp = read_text(os.path.join(self.bdir, ".labkit-configured")).rstrip("\n")
        if stamp != self.configure_stamp():
            return False
        lines = set(read_text(cache).splitlines())
        return all(want in lines for want in (
            f"CMAKE_HOME_DIRECTORY:INTERNAL={self.tree}", "LABKIT_SOLUTIONS:BOOL=OFF",
            "LABKIT_TESTS:BOOL=ON", f"CMAKE_BUILD_TYPE:STRING={self.build_type}"))

    def kit_failed(self):
        """The kit's own targets do not build: nothing can be graded."""
        text = read_text(os.path.join(self.logs, "configure.log")) + \
            read_text(os.path.join(self.logs, "kit.log"))
        if text:
            sys.stderr.write("\n".join(lines_of(text)[-40:]) + "\n")
        fail(f"the kit itself did not configure or build (logs in {self.logs}); nothing was "
             "graded")

    # (The kit's own targets are built with the first lab's test program; kit_built checks
    # them apart only when that build fails, to tell the kit's failure from the student's.)
    def kit_built(self):
        return self.run(["cmake", "--build", self.bdir, "-j", str(self.o.jobs), "--target",
                         "labkit_kit", "labkit_grading"],
                        log=os.path.join(self.logs, "kit.log")) == 0

    def configure(self):
        o = self.o
        if o.prebuilt:
            self.say(f"grade: using the kit built in {o.prebuilt}")
        else:
            shown = self.bdir[len(KIT) + 1:] if self.bdir.startswith(KIT + "/") else self.bdir
            self.say(f"grade: configuring and building the kit ({shown})")
        self.build_type = os.environ.get("LABKIT_BUILD_TYPE") or "RelWithDebInfo"
        log = os.path.join(self.logs, "configure.log")
        open(log, "w").close()
        if not o.prebuilt and not self.configured() and self.run(
                ["cmake", "-S", self.tree, "-B", self.bdir, "-DLABKIT_SOLUTIONS=OFF",
                 "-DLABKIT_TESTS=ON", "-DCMAKE_EXPORT_COMPILE_COMMANDS=ON",
                 f"-DCMAKE_BUILD_TYPE={self.build_type}"], log=log) != 0:
            self.kit_failed()
        if not o.prebuilt:
            write_text(os.path.join(self.bdir, ".labkit-configured"), self.configure_stamp() + "\n")

    def bin_of(self, lab):
        """The test program of LAB (a prebuilt build's are in WORK, the build's own in BDIR/bin)."""
        return os.path.join(self.work if self.o.prebuilt else self.bdir, "bin", lab + "_test")

    # --- the instructor's table --------------------------------------------------------------
    # One row per graded test: lab, task, name, points, timeout, visibility, kind (required |
    # extra). It is read from the test program itself, linked from the kit's tests with no lab
    # code at all before any student file is copied in (LABKIT_TABLE_OUT: tests/grading/table.cpp
    # lists every test case the program holds), so a name split over string literals or made by
    # a macro is in it as the program runs it. Only tests declared in tests/labNN_test.cpp or
    # tests/hidden/labNN_test.cpp count. The table is kept in the build (BDIR/table/), stamped
    # with the tests' sources.
    def table_rows(self, lab, listing):
        rows = []
        own = re.compile(r"(^|/)tests/(hidden/)?" + re.escape(lab) + r"_test\.cpp$")
        for line in lines_of(read_text(listing)):
            parts = line.split("\t", 2)
            if len(parts) < 3 or not own.search(parts[2]):
                continue
            name, tags = parts[0], parts[1].lower()
            t = re.search(r"\[([tx][0-9]+)\]", tags)
            p = re.search(r"\[points=([0-9.]+)\]", tags)
            if not t or not p:
                continue
            s = re.search(r"\[timeout=([0-9]+)\]", tags)
            rows.append({"lab": lab, "task": f"{lab}.{t.group(1)}", "name": name,
                         "points": p.group(1), "timeout": int(s.group(1)) if s else 0,
                         "visibility": "after_due_date" if "[hidden]" in tags else "visible",
                         "kind": "extra" if t.group(1).startswith("x") else "required"})
        return rows

    def table_stamp(self, lab):
        h = hashlib.sha256()
        for f in (f"tests/{lab}_test.cpp", f"tests/hidden/{lab}_test.cpp",
                  "tests/grading/table.cpp"):
            path = os.path.join(self.tree, f)
            if os.path.isfile(path):
                with open(path, "rb") as fh:
                    h.update(fh.read())
        return h.hexdigest()

    def ensure_table(self, lab):
        """LAB's rows, from its test program linked with no lab code (prebuilt.py table): the
        tests' sources alone decide it, whatever the lab file holds, even one that does not
        compile."""
        o, stamp = self.o, self.table_stamp(lab)
        cache = os.path.join(self.bdir, "table", lab + ".listing")
        if not os.path.isfile(cache) or read_text(cache + ".stamp").strip() != stamp:
            if o.prebuilt:
                cache = os.path.join(self.work, "table", lab + ".listing")  # (only read)
            os.makedirs(os.path.dirname(cache), exist_ok=True)
            logs = [os.path.join(self.logs, f"{lab}.table-{k}.log") for k in ("build", "link",
                                                                             "list")]
            if not o.prebuilt:
                # The test's own object (make -k: also when the lab file does not compile).
                ninja = (self.cache_value(self.bdir, "CMAKE_GENERATOR") or "").startswith("Ninja")
                self.run(["cmake", "--build", self.bdir, "-j", str(o.jobs), "--target",
                          lab + "_test", "--", "-k"] + (["0"] if ninja else []), log=logs[0])
            lister = cache[:-len(".listing")] + ".bin"
            for f in (lister, cache):
                if os.path.exists(f):
                    os.remove(f)
            env = dict(os.environ, LABKIT_TABLE_OUT=cache, SDL_VIDEODRIVER="dummy")
            if self.helper("prebuilt.py", "table", self.bdir, lab, lister, log=logs[1]) != 0 or \
               self.run(["timeout", "60", lister], log=logs[2], cwd=os.path.dirname(cache),
                        env=env) != 0:
                if not o.prebuilt and not self.kit_built():
                    self.kit_failed()
                text = "".join(read_text(f) for f in logs)
                if text:
                    sys.stderr.write("\n".join(lines_of(text)[-30:]) + "\n")
                fail(f"could not list the tests of {lab} from its test program (logs in "
                     f"{self.logs}); nothing was graded")
            os.remove(lister)
            write_text(cache + ".stamp", stamp + "\n")
        return self.table_rows(lab, cache)

    def read_table(self):
        self.table = []
        for lab in self.labs:
            self.table += self.ensure_table(lab)
        write_text(os.path.join(self.work, "table.tsv"), "".join(
            "\t".join([r["lab"], r["task"], r["name"], r["points"], str(r["timeout"]),
                       r["visibility"], r["kind"]]) + "\n" for r in self.table))
        for lab in self.labs:
            if not any(r["lab"] == lab for r in self.table):
                fail(f"{lab}'s test program has no graded tests ([tK] or [xK] with [points=N])")
        if self.o.task:
            lab = self.named[0]
            tasks = sorted({r["task"].split(".", 1)[1] for r in self.table if r["lab"] == lab})
            if self.o.task not in tasks:
                die(f"{lab} has no task {self.o.task} (its tasks: {' '.join(tasks)})")
            self.o.task = f"{lab}.{self.o.task}"

    # --- the records of the results ----------------------------------------------------------
    # One per test or note: lab, task, name, score, max, status, visibility, kind (required |
    # extra | note), the file with the output (WORK/notes/N.txt).
    def record(self, lab, task, name, score, mx, status, visibility, kind, text, into=None):
        with self.note_lock:
            self.note_n += 1
            f = os.path.join(self.notes, f"{self.note_n}.txt")
        write_text(f, text + "\n")
        (self.records if into is None else into).append(
            [lab, task, name, score, mx, status, visibility, kind, f])

    def tests_of(self, lab):
        return [(i, r) for i, r in enumerate(self.table) if r["lab"] == lab and
                (not self.o.task or r["task"] == self.o.task)]

    def fail_all(self, lab, text):
        """Every test of LAB in the table (of --task's task) failed with TEXT."""
        for _, r in self.tests_of(lab):
            self.record(lab, r["task"], r["name"], "0", r["points"], "failed", r["visibility"],
                        r["kind"], text)

    def lab_max(self, lab):
        return awk_num(sum(num(r["points"]) for _, r in self.tests_of(lab)
                           if r["kind"] == "required"))

    # --- the include rule --------------------------------------------------------------------
    def student_flags(self, source):
        """The compiler's flags for SOURCE, from the build's compile_commands.json."""
        command = None
        for line in read_text(os.path.join(self.bdir, "compile_commands.json")).splitlines():
            if '"command":' in line:
                command = line
            if '"file":' in line and f'"{source}"' in line:
                break
        else:
            return []
        flags = []
        for f in re.findall(r"(?:-I|-isystem |-D|-std=)[^ ]+", command or ""):
            f = f.replace('\\"', '"')
            # (-isystem DIR arrives as one word "-isystem DIR": split it.)
            flags += ["-isystem", f[len("-isystem "):]] if f.startswith("-isystem ") else [f]
        return flags

    def check_includes(self, lab, src, build_source):
        """The includes refused: only the lab's own header, src/kit/*.hpp and the standard
        library, read from the compiler's own include tree (-H), so a macro or a path trick
        cannot hide one."""
        cxx = self.cache_value(self.bdir, "CMAKE_CXX_COMPILER") or "c++"
        own = os.path.realpath(os.path.join(self.tree, self.lab_dir[lab], lab + ".hpp"))
        kitdir = os.path.realpath(os.path.join(self.tree, "src", "kit"))
        log = os.path.join(self.logs, f"{lab}.includes.log")
        with open(log, "w") as f:
            subprocess.call([cxx] + self.student_flags(build_source) +
                            ["-E", "-H", src, "-o", "/dev/null"], stdout=subprocess.DEVNULL,
                            stderr=f)
        refused = []
        text = read_text(log)
        for line in lines_of(text):
            if not line.startswith(". "):
                continue
            path = line[2:]
            real = os.path.realpath(path)
            if real == own or (os.path.dirname(real) == kitdir and real.endswith(".hpp")):
                continue
            if re.match(r"^/usr/include/c\+\+/[0-9]+/", real) or \
               re.match(r"^/usr/include/[a-z0-9_-]+-linux-gnu/c\+\+/[0-9]+/", real) or \
               re.match(r"^/usr/lib/gcc/[^/]+/[0-9]+/include/", real) or \
               re.fullmatch(r"/usr/include/(assert|complex|ctype|errno|fenv|float|inttypes|"
                            r"iso646|limits|locale|math|setjmp|signal|stdalign|stdarg|stdbool|"
                            r"stddef|stdint|stdio|stdlib|string|tgmath|time|uchar|wchar|"
                            r"wctype)\.h", real):
                continue
            refused.append(path)
        # A missing file is refused as well (fatal error: ...: No such file or directory).
        for line in lines_of(text):
            m = re.match(r"^.*fatal error: ([^:]*): No such file or directory$", line)
            if m:
                refused.append(m.group(1) + " (not found)")
        return refused

    # --- build one lab -----------------------------------------------------------------------
    def copy_in(self, lab):
        """The submission's file over the tree's (a copy, or Gradescope's source)."""
        dst = os.path.join(self.tree, self.lab_dir[lab], lab + ".cpp")
        if self.o.prebuilt:
            # (into WORK/src, laid out as the kit, so a relative include finds nothing there)
            shutil.rmtree(os.path.join(self.work, "src"), ignore_errors=True)
            dst = os.path.join(self.work, "src", self.lab_dir[lab], lab + ".cpp")
            os.makedirs(os.path.dirname(dst))
        shutil.copyfile(self.found[lab], dst)

    def build_lab(self, lab, src, log):
        """LAB's test program, from the build's own commands."""
        if not self.o.prebuilt:
            return self.run(["cmake", "--build", self.bdir, "-j", str(self.o.jobs), "--target",
                             lab + "_test"], log=log) == 0
        obj = os.path.join(self.work, "obj", lab + ".o")
        os.makedirs(os.path.dirname(obj), exist_ok=True)
        os.makedirs(os.path.join(self.work, "bin"), exist_ok=True)
        with open(log, "w") as f:
            for args in (("compile", self.bdir, lab, src, obj),
                         ("link", self.bdir, lab, obj, self.bin_of(lab))):
                f.flush()
                if subprocess.call([sys.executable, os.path.join(
                        self.tree, "tests", "grading", "prebuilt.py"), *args],
                        stdout=f, stderr=subprocess.STDOUT) != 0:
                    return False
        return True

    def object_of(self, lab):
        if self.o.prebuilt:
            return os.path.join(self.work, "obj", lab + ".o")
        return subprocess.run([sys.executable, os.path.join(self.tree, "tests", "grading",
                                                            "prebuilt.py"),
                               "object", self.bdir, lab], capture_output=True,
                              text=True).stdout.strip()

    def reference_lib(self, lab):
        """The engine's reference library the test program links (the kit's build, or the
        student kit's prebuilt one): every function it defines is an engine answer, but
        engine_allowed.txt."""
        link = read_text(os.path.join(self.bdir, "CMakeFiles", lab + "_test.dir", "link.txt"))
        for a in link.split():
            if re.search(r"labkit_reference.*\.a$", a):
                return a if a.startswith("/") else os.path.join(self.bdir, a)
        return ""

    def check_symbols(self, lab):
        """What a task may not call, read from the compiled object: each finding zeroes its
        task (or the lab, for code outside every task's function), with the call named."""
        obj, ref = self.object_of(lab), self.reference_lib(lab)
        cmd = [sys.executable, os.path.join(self.tree, "tests", "grading", "symbols.py"),
               "--lab", lab, "--object", obj, "--header",
               os.path.join(self.tree, self.lab_dir[lab], lab + ".hpp")]
        if ref:
            cmd += ["--reference", ref, "--reference-cache",
                    os.path.join(self.work, "reference.symbols")]
        cmd += ["--allowed", os.path.join(self.tree, "tests", "grading", "engine_allowed.txt")]
        log = os.path.join(self.logs, f"{lab}.symbols.log")
        with open(log, "w") as f:
            p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=f, text=True)
        if p.returncode != 0:
            print(f"grade: {lab}: could not read the symbols of {obj} (see {log})",
                  file=sys.stderr)
            return
        findings = [ln.split("\t", 2) for ln in lines_of(p.stdout) if ln]
        if not findings:
            return
        every = ""
        for finding in findings:
            t, sym, kind = (finding + ["", ""])[:3]
            if kind == "engine":
                why = (f"{t} calls {sym}, the engine's answer: the task must compute its result "
                       "itself")
            elif kind == "system":
                why = (f"{t} calls {sym}, which a graded task may not: no programs or processes "
                       "started, no code loaded or compiled at run time, no system calls by "
                       "number, no sockets, no files opened")
            else:
                why = (f"{lab}.cpp has code that runs before the grader's guard is in place (a "
                       f"constructor with a priority, section {sym})")
            if t == lab and kind != "startup":
                why = (f"{lab}.cpp: code outside every task's function (run at start-up or "
                       f"through a table of functions) calls {sym}; it counts against every "
                       f"task of {lab}")
            self.zero_reason[t] = self.zero_reason.get(t, "") + why + "\n"
            every += f"  {why}\n"
        self.record(lab, lab, f"{lab}: calls the grader does not allow", "0", "0", "failed",
                    "visible", "note",
                    f"The compiled {lab}.cpp calls what a graded task may not; each such task "
                    "scores 0 (tests/grading/README.md, \"Answers from the engine score "
                    f"nothing\"):\n{every}")
        self.say(f"grade: {lab}: calls not allowed: " +
                 "".join(f"{f[0]}:{(f + [''])[1]} " for f in findings))

    def build_only(self):
        status = 0
        for lab in self.labs:
            self.say(f"grade: building {lab}_test")
            log = os.path.join(self.logs, f"{lab}.build.log")
            if self.run(["cmake", "--build", self.bdir, "-j", str(self.o.jobs), "--target",
                         lab + "_test"], log=log) != 0:
                sys.stderr.write("\n".join(lines_of(read_text(log))[-20:]) + "\n")
                status = 1
        raise Stop(status)

    # Build every lab before any student code runs: code run by one lab's tests cannot change
    # what another lab is built from. A failed build never leaves a binary that could run.
    def build(self):
        o = self.o
        self.built = set()
        for lab in self.labs:
            d = self.lab_dir[lab]
            src = os.path.join(self.tree, d, lab + ".cpp")
            mx = self.lab_max(lab)
            if o.submission:
                if lab not in self.found:
                    self.fail_all(lab, f"{lab}.cpp was not in the submission, so this test could "
                                  f"not run. Hand in your file {d}/{lab}.cpp; its name must "
                                  f"stay {lab}.cpp.")
                    self.say(f"grade: {lab}: {lab}.cpp is not in the submission")
                    continue
                self.copy_in(lab)
                self.say(f"grade: {lab}: grading {self.found[lab][len(o.submission) + 1:]}")
            binary = self.bin_of(lab)
            if os.path.exists(binary):
                os.remove(binary)
            if o.prebuilt and o.submission:
                src = os.path.join(self.work, "src", d, lab + ".cpp")
            refused = self.check_includes(lab, src, os.path.join(self.tree, d, lab + ".cpp"))
            if refused:
                msg = (f"{lab}.cpp was not compiled: it includes what a lab file may not.\n" +
                       "".join(f"  #include {r}\n" for r in refused) +
                       f"A lab file may include its own header ({lab}.hpp), the kit's headers "
                       "(kit/*.hpp) and the standard library.")
                self.fail_all(lab, msg)
                self.record(lab, lab, f"{lab}: includes refused", "0", "0", "failed", "visible",
                            "note", msg)
                self.say(f"grade: {lab}: refused: " + "".join(r + " " for r in refused))
                self.not_compiled.append(lab)
                continue
            self.say(f"grade: {lab}: building {lab}_test")
            log = os.path.join(self.logs, f"{lab}.build.log")
            if not self.build_lab(lab, src, log):
                if os.path.exists(binary):
                    os.remove(binary)
                if not o.prebuilt and not self.kit_built():
                    self.kit_failed()
                msg = (f"Compilation failed: {lab}.cpp did not compile, so no test of {lab} "
                       f"could run (0 of {mx} points).\n\n" + self.diagnostics(log))
                self.fail_all(lab, f"Compilation failed (see \"{lab}: Compilation failed\").")
                self.record(lab, lab, f"{lab}: Compilation failed", "0", "0", "failed",
                            "visible", "note", msg)
                self.say(f"grade: {lab}: Compilation failed")
                self.not_compiled.append(lab)
                continue
            self.check_symbols(lab)
            self.built.add(lab)

    def diagnostics(self, log):
        """The compiler's diagnostics in full (file:line:col, caret, notes), without make's
        lines, the paths relative to the kit."""
        noise = re.compile(r"^(\[ *[0-9]+%\]|g?make(\[[0-9]+\])?:|Consolidate compiler)|"
                           r"Built target|Scanning dependencies")
        kept = []
        for line in lines_of(read_text(log)):
            if noise.search(line):
                continue
            line = line.replace(os.path.join(self.work, "src") + "/", "")
            line = line.replace(self.tree + "/", "")
            kept.append(re.sub(r"(^|[ ‘'])(\.\./)+(labs|src|tests)/", r"\1\3/", line))
            if len(kept) == 300:
                break
        return "\n".join(kept).rstrip("\n")

    # --- run: one process per test -----------------------------------------------------------
    def scratch_of(self, what):
        """Each test runs in a scratch folder of its own, the only one it may write."""
        d = os.path.join(self.rundir, f"scratch.{what}")
        os.makedirs(d, exist_ok=True)
        if self.o.as_user:
            shutil.chown(d, self.o.as_user)
        return d

    def limited(self, cmd, scratch, stdout, stderr, verdict_fd=None):
        """CMD as every run of the student's code: as the test user, in its scratch folder,
        with limits on its output, core files and memory. Returns the exit status as a shell
        gives it (128 + N for a signal N)."""

        def limits():
            for r, v in ((resource.RLIMIT_FSIZE, OUTPUT_LIMIT_KIB * 1024),
                         (resource.RLIMIT_CORE, 0), (resource.RLIMIT_AS, 8 * 1024**3)):
                resource.setrlimit(r, (v, v))
            if verdict_fd is not None:  # (the grader's channel is descriptor 3)
                os.dup2(verdict_fd, 3)
                os.set_inheritable(3, True)

        p = subprocess.run(self.runner + cmd, cwd=scratch, stdout=stdout, stderr=stderr,
                           preexec_fn=limits, close_fds=verdict_fd is None)
        return 128 - p.returncode if p.returncode < 0 else p.returncode

    def run_one(self, i, limit, why_limit, into):
        """Runs test I of the table: its record into INTO, and what zeroes its task."""
        r = self.table[i]
        lab, name = r["lab"], r["name"]
        key = os.urandom(16).hex()
        vfile = os.path.join(self.rundir, f"verdict.{i}")
        log = os.path.join(self.logs, f"{lab}.t{i}.log")
        scratch = self.scratch_of(i)
        # The Catch test spec that names exactly NAME (\ before Catch's special characters).
        spec = re.sub(r'([]\\",[*~])', r"\\\1", name)
        vfd = os.open(vfile, os.O_WRONLY | os.O_CREAT | os.O_TRUNC | os.O_APPEND, 0o600)
        try:
            with open(log, "wb") as out:
                # (env after runuser and timeout: runuser sets HOME for its user)
                rc = self.limited(["timeout", "-k", "2", str(limit), "env",
                                   f"LABKIT_VERDICT_KEY={key}", f"LABKIT_GUARD={self.guard}",
                                   "LABKIT_VERDICT_FD=3", "SDL_VIDEODRIVER=dummy",
                                   f"HOME={scratch}", f"TMPDIR={scratch}", r["binary"], spec,
                                   "-r", "verdict"], scratch, out, subprocess.STDOUT,
                                  verdict_fd=vfd)
        finally:
            os.close(vfd)
        # The verdict: the lines that carry this run's key. Anything else is not the harness's.
        with open(vfile, "rb") as f:
            lines = lines_of(f.read().decode("utf-8", "surrogateescape"))
        k = key + " "
        heads = [ln for ln in lines if ln.startswith(k + "passed ") or ln.startswith(k + "failed ")]
        # (Lines outside the harness's block, from "KEY passed|failed" to "KEY end", and not keyed.)
        ignored, block = 0, False
        for ln in lines:
            if ln.startswith(k):
                block = ln.startswith(k + "passed ") or ln.startswith(k + "failed ")
            elif not block:
                ignored += 1
        status, text = "", ""
        if len(heads) == 1 and sum(ln == key + " end" for ln in lines) == 1:
            parts = heads[0].split(" ", 2)
            status = parts[1] if parts[2:] == [name] else "wrong"
            shown, on = [], False
            for ln in lines:
                if ln.startswith(key + " end"):
                    break
                if on:
                    shown.append(ln)
                if ln.startswith(k + "passed ") or ln.startswith(k + "failed "):
                    on = True
            data = "".join(s + "\n" for s in shown).encode("utf-8", "surrogateescape")[:65536]
            text = data.decode("utf-8", "surrogateescape").replace("\0", "").rstrip("\n")
        forged = ""
        if len(heads) > 1:
            forged = (f"the test program reported {len(heads)} verdicts for one test (only the "
                      "harness writes one): none counts")
        if status == "wrong":
            forged, status = "the verdict named another test: it does not count", ""
        # The cause, in words, when the test did not end by itself.
        cause, zero = "", None
        log_text = read_text(log, 1 << 20)
        if rc in (124, 137):
            cause = f"timed out after {limit} s ({why_limit}): look for a loop that never ends"
            status = ""
        elif rc == 153 or os.path.getsize(log) >= OUTPUT_LIMIT_KIB * 1024:
            cause = (f"printed more than {OUTPUT_LIMIT_KIB // 1024} MB (the limit for one test), "
                     "so it was stopped")
            status = ""
        elif not status and rc == 128 + 31:
            cause = ("stopped by the grader's guard (SIGSYS): the code tried to start a program "
                     "or a process, open a socket or trace a process, which a graded test may "
                     f"not do; {r['task']} scores 0")
            zero = (r["task"], f"{r['task']}: a test was stopped by the grader's guard (SIGSYS: "
                    "a program, a process, a socket or ptrace)")
        elif not status and rc == 97 and re.search(r"^labkit guard: not installed", log_text,
                                                   re.M):
            why = re.search(r"^labkit guard: not installed: (.*)$", log_text, re.M)
            cause = ("the grader's guard could not be installed here "
                     f"({why.group(1) if why else ''}); nothing is graded without it. This is "
                     "not your fault: tell your instructor")
        elif not status and rc > 128:
            cause = f"crashed ({signal_name(rc - 128)})"
            if rc == 134:
                cause = "abort() was called (SIGABRT)"
        elif not status and any(ln.startswith(k + "started ") for ln in lines):
            cause = (f"called exit({rc}) in {name}: the test program ended inside the test, "
                     "before the test did")
        elif not status:
            cause = (f"the test program ended (exit code {rc}) before this test began: look at "
                     "global variables and what runs before main")
        if forged:
            cause, status = forged, ""
        if status == "passed" and not cause:
            self.record(lab, r["task"], name, r["points"], r["points"], "passed",
                        r["visibility"], r["kind"], text, into)
            return zero
        msg = text or cause
        if cause and text:
            msg = f"{cause}\n{text}"
        if os.path.getsize(log):
            with open(log, "rb") as f:
                f.seek(max(0, os.path.getsize(log) - 3000))
                end = valid_utf8(f.read().decode("utf-8", "surrogateescape"))
            msg += "\n\nprinted by the test (the end):\n" + indented(lines_of(end)[-30:])
        if ignored:
            msg += (f"\n({ignored} lines on the grader's channel did not carry this run's key "
                    "and were ignored.)")
        self.record(lab, r["task"], name, "0", r["points"], "failed", r["visibility"],
                    r["kind"], msg, into)
        return zero

    def kit_sums(self):
        """The kit's sources (and the copy's), to tell whether the tests' code changed any."""
        sums = {}
        for d in sorted({KIT, self.tree}):
            for top in ("src", "tests", "cmake", "CMakeLists.txt", "labs"):
                path = os.path.join(d, top)
                files = [path] if os.path.isfile(path) else []
                for root, _, names in os.walk(path):
                    files += [os.path.join(root, f) for f in names]
                for f in files:
                    if os.path.isfile(f) and not os.path.islink(f):
                        try:
                            with open(f, "rb") as fh:
                                sums[f] = hashlib.sha256(fh.read()).hexdigest()
                        except OSError:
                            pass
        return sums

    def run_tests(self):
        o = self.o
        self.rundir = tempfile.mkdtemp(prefix="labkit-grade.",
                                       dir=os.environ.get("TMPDIR") or "/tmp")
        os.chmod(self.rundir, 0o700)
        # Tests at once: for a student's own files, as many as the machine's cores (up to 2);
        # for a submission one, so that each test has the machine to itself and its time limit
        # means the same.
        test_jobs = o.test_jobs
        if not test_jobs:
            test_jobs = 1
            if not o.submission and not os.environ.get("LABKIT_AUTOGRADER"):
                test_jobs = 2 if (os.cpu_count() or 1) >= 2 else 1
        self.runner = ["runuser", "-u", o.as_user, "--"] if o.as_user else []
        # The guard (tests/grading/guard.cpp): required when grading a submission, best effort
        # when a student grades their own files.
        self.guard = "required" if o.submission or os.environ.get("LABKIT_AUTOGRADER") else "1"
        sums = self.kit_sums()
        for lab in self.labs:
            if lab not in self.built:
                continue
            binary = self.bin_of(lab)
            # The tests the program holds that are not in the table are not graded; say so.
            scratch = self.scratch_of("list")
            listed = os.path.join(self.work, f"{lab}.listed")
            with open(listed + ".all", "wb") as f:
                self.limited(["timeout", "-k", "2", "10", "env", "SDL_VIDEODRIVER=dummy",
                              f"LABKIT_GUARD={self.guard}", "LABKIT_TABLE_OUT=-", binary],
                             scratch, f, subprocess.DEVNULL)
            names = [ln.split("\t", 1)[0] for ln in lines_of(read_text(listed + ".all"))]
            os.remove(listed + ".all")
            write_text(listed, "".join(n + "\n" for n in names))
            table_names = {r["name"] for r in self.table if r["lab"] == lab}
            extra = [n for n in names if n not in table_names][:20]
            if extra:
                self.record(lab, lab, f"{lab}: tests not in the instructor's table", "0", "0",
                            "failed", "visible", "note",
                            "The test program lists tests the instructor's table does not have; "
                            "they were not run and count nothing:\n" + indented(extra))
            self.say(f"grade: {lab}: running the graded tests (one process each, {test_jobs} at "
                     f"once; {o.lab_budget} s for all)")
            lab_started = seconds()
            ran, zeros = [], []
            with concurrent.futures.ThreadPoolExecutor(max_workers=test_jobs) as pool:
                running = set()
                for i, r in self.tests_of(lab):
                    if test_jobs > 1 and len(running) >= test_jobs:
                        _, running = concurrent.futures.wait(
                            running, return_when=concurrent.futures.FIRST_COMPLETED)
                    left = o.lab_budget - (seconds() - lab_started)
                    if left <= 0:
                        self.record(lab, r["task"], r["name"], "0", r["points"], "failed",
                                    r["visibility"], r["kind"],
                                    f"not run: the tests of {lab} had used up their "
                                    f"{o.lab_budget} s (the slow ones are marked \"timed out\")")
                        continue
                    limit = r["timeout"] if r["timeout"] > 0 else o.test_timeout
                    why = "the limit for this test"
                    if limit > left:
                        limit = left
                        why = f"what was left of the {o.lab_budget} s for all tests of {lab}"
                    r["binary"] = binary
                    if test_jobs <= 1:
                        zeros.append(self.run_one(i, limit, why, None))
                        continue
                    into = []
                    ran.append(into)
                    running.add(pool.submit(self.run_one, i, limit, why, into))
                for future in running:
                    zeros.append(future.result())
            # (the records of the tests run at once, in the table's order; a guard's stop
            # zeroes the task)
            for into in ran:
                self.records += into
            for zero in zeros:
                if zero:
                    self.zero_reason[zero[0]] = self.zero_reason.get(zero[0], "") + zero[1] + "\n"
            now = self.kit_sums()
            changed = sorted({f for f in set(sums) | set(now) if sums.get(f) != now.get(f)})[:20]
            if changed:
                self.record(lab, lab, f"{lab}: the tests' code changed the kit's files", "0",
                            "0", "failed", "visible", "note",
                            f"While the tests of {lab} ran, files of the kit changed. Everything "
                            "was compiled before any test ran, so this run's score does not "
                            "depend on them; restore them before grading again (git checkout, "
                            "or a fresh copy of the kit):\n" + indented(changed))
                sums = now

    # --- a task that calls what it may not scores 0 ------------------------------------------
    # (found in its compiled object, or a test of it stopped by the guard): every test of the
    # task, or of the lab for code outside the tasks' functions, fails with the reason first.
    def zero_tasks(self):
        for rec in self.records:
            why = self.zero_reason.get(rec[1], "") + self.zero_reason.get(rec[0], "")
            if rec[7] != "note" and why:
                passed = "(The test itself passed.)\n" if rec[5] == "passed" else ""
                write_text(rec[8], f"Scores 0: {why}\n{passed}" + read_text(rec[8]))
                rec[3], rec[5] = "0", "failed"

    # --- results.json, scores.md, scores.tsv, the terminal -----------------------------------
    def readme_sections(self):
        """The README section of each task: the heading that names it, as GitHub anchors it."""
        self.where = {}
        for lab in self.labs:
            readme = f"{self.lab_dir[lab]}/README.md"
            text = read_text(os.path.join(self.tree, readme))
            for t in sorted({r["task"] for r in self.table if r["lab"] == lab}):
                heading = re.search(r"^#+ .*\b" + re.escape(t) + r"\b.*$", text, re.M)
                anchor = ""
                if heading:
                    anchor = re.sub(r"^#+ +", "", heading.group(0))
                    anchor = re.sub(r"[A-Z]", lambda m: m.group(0).lower(), anchor)
                    anchor = re.sub(r"[^a-z0-9 _-]", "", anchor).replace(" ", "-")
                self.where[t] = readme + (f"#{anchor}" if anchor else "")

    def totals(self):
        t = {"got": {}, "max": {}, "xg": {}, "xm": {}, "order": []}
        for rec in self.records:
            lab = rec[0]
            if lab not in t["order"]:
                t["order"].append(lab)
            for key in ("got", "max", "xg", "xm"):
                t[key].setdefault(lab, 0.0)
            if rec[7] == "required":
                t["got"][lab] += num(rec[3])
                t["max"][lab] += num(rec[4])
            if rec[7] == "extra":
                t["xg"][lab] += num(rec[3])
                t["xm"][lab] += num(rec[4])
        for key in ("got", "max", "xg", "xm"):
            t[key.upper()] = sum(t[key].values())
        return t

    def score_line(self):
        t = self.totals()
        if self.extra_rule == "add":
            line = f"Score: {g((t['GOT'] + t['XG']) * self.late_factor)} / {g(t['MAX'])}"
            if t["XM"] > 0:
                line += f" (with extra credit +{g(t['XG'])} of {g(t['XM'])} added)"
        else:
            line = f"Score: {g(t['GOT'] * self.late_factor)} / {g(t['MAX'])}"
            if t["XM"] > 0:
                line += f" (extra credit beside it: +{g(t['XG'])} of {g(t['XM'])})"
        if self.late_why:
            line += f" (late: {self.late_why})"
        return line + "\n"

    def lab_lines(self):
        t, out = self.totals(), ""
        for lab in t["order"]:
            out += f"{lab}: {g(t['got'][lab])} / {g(t['max'][lab])} points"
            if t["xm"][lab] > 0:
                out += f", extra credit +{g(t['xg'][lab])} of {g(t['xm'][lab])}"
            out += "\n"
        return out

    def table_text(self, markdown):
        """The score table: Markdown, or the terminal's (columns two spaces apart, a rule
        under the heading)."""
        t = self.totals()
        bold = (lambda s: f"**{s}**") if markdown else (lambda s: s)

        def pts(s, m, k):
            if k == "note":
                return "-"
            return f"+{g(num(s))} of {g(num(m))}" if k == "extra" else f"{g(num(s))} / {g(num(m))}"

        rows = [("lab", "task", "test", "points", "status"), ("", "", "", "", "")]
        for lab in t["order"]:
            for rec in (r for r in self.records if r[0] == lab):
                name = rec[2].replace("|", "\\|") if markdown else rec[2]
                st = rec[5]
                if rec[6] == "after_due_date":
                    st += " (shown after the due date)"
                if rec[7] == "extra":
                    st += ", extra credit"
                rows.append((lab, "-" if rec[7] == "note" else rec[1], name,
                             pts(rec[3], rec[4], rec[7]), st))
            total = bold(f"{g(t['got'][lab])} / {g(t['max'][lab])}")
            if t["xm"][lab] > 0:
                total += f" +{g(t['xg'][lab])} extra"
            rows.append((bold(lab), "", bold("total"), total, ""))
        total = bold(f"{g(t['GOT'])} / {g(t['MAX'])}")
        if t["XM"] > 0:
            total += f" +{g(t['XG'])} extra"
        rows.append((bold("all"), "", bold("total"), total, ""))
        w = [max(len(row[c]) for row in rows) for c in range(5)]
        out = ""
        for n, (a, b, c, d, e) in enumerate(rows):
            if n == 1 and markdown:
                out += "|" + "|".join("-" * (x + 2) for x in w) + "|\n"
            elif n == 1:
                out += "-" * (sum(w) + 8) + "\n"
            elif markdown:
                out += f"| {a:<{w[0]}} | {b:<{w[1]}} | {c:<{w[2]}} | {d:>{w[3]}} | {e:<{w[4]}} |\n"
            else:
                out += f"{a:<{w[0]}}  {b:<{w[1]}}  {c:<{w[2]}}  {d:>{w[3]}}  {e}\n"
        return out

    def details(self, markdown):
        """Every failing test: what it checked, expected against actual, where to read."""
        def body(f):
            text = read_text(f)
            return f"```\n{text}```\n" if markdown else indent(text)

        out, seen = "", set()
        heading = "### " if markdown else ""
        for lab, t, name, _, mx, st, _, k, f in self.records:
            if st != "failed":
                continue
            if k == "note":
                out += f"\n{heading}{name}\n" + body(f)
                continue
            # One line for a whole lab that could not run; the note above says why.
            text = read_text(f)
            missing = text.encode("utf-8", "surrogateescape")[:40].decode(
                "utf-8", "surrogateescape").startswith(f"{lab}.cpp was not in the submission")
            if missing or re.search(r"^(Compilation failed|" + re.escape(lab) +
                                    r"\.cpp was not compiled)", text, re.M):
                if lab in seen:
                    continue
                seen.add(lab)
                if missing:
                    out += f"\n{heading}{lab}\n" + body(f)
                continue
            read_at = self.where.get(t, f"{self.lab_dir[lab]}/README.md")
            extra = ", extra credit" if k == "extra" else ""
            if markdown:
                out += f"\n### {name} (0 of {mx} points{extra})\n\n" + body(f)
                out += f"\nRead: [{read_at}]({self.rel_kit}/{read_at})\n"
            else:
                out += f"\n{name}  (0 of {mx} points{extra})\n" + body(f)
                out += f"  Read: {read_at}\n"
        return out

    def course_order(self):
        """The records in the course's order: each lab's notes, then t1, t2, ..., then x1, ..."""
        def key(n_rec):
            n, rec = n_rec
            group = 0 if rec[7] == "note" else 2 if rec[7] == "extra" else 1
            m = re.match(r"^.*\.[tx](.*)$", rec[1])
            return (rec[0], group, num(m.group(1)) if group and m else 0.0, n)

        self.records = [rec for _, rec in sorted(enumerate(self.records), key=key)]

    def apply_policy(self):
        """The course's rules (policy.txt): extra credit beside the score or added to it; the
        late rule."""
        o = self.o
        policy = read_policy(os.path.join(self.tree, "tests", "grading", "policy.txt"))
        self.extra_rule = policy["EXTRA_CREDIT"]
        self.late_factor_text, self.late_why = "1", ""
        metadata = o.metadata
        guess = os.path.join(o.submission, "..", "submission_metadata.json") if o.submission else ""
        if not metadata and guess and os.path.isfile(guess):
            metadata = guess
        if metadata and os.path.isfile(metadata):
            try:
                self.late_factor_text, self.late_why = late.rule(
                    metadata, float(policy["LATE_PERCENT_PER_DAY"]),
                    float(policy["LATE_DAYS_ALLOWED"]), float(policy["LATE_GRACE_MINUTES"]))
            except Exception:  # (metadata it cannot read: on time)
                self.late_factor_text, self.late_why = "1", ""
        self.late_factor = num(self.late_factor_text)

    def write_results(self):
        t = self.totals()
        req_got, req_max = awk_num(t["GOT"]), awk_num(t["MAX"])
        x_got, x_max = awk_num(t["XG"]), awk_num(t["XM"])
        shown = num(req_got) + (num(x_got) if self.extra_rule == "add" else 0)
        shown = g(num(awk_num(shown)) * self.late_factor)
        output = self.lab_lines()
        if self.late_why:
            output += f"Late: {self.late_why} (score {shown}).\n"
        tests = []
        for lab, task, name, s, m, st, vis, k, f in self.records:
            # Extra credit: max_score 0, so the required tests alone make Gradescope's total;
            # its points are in the score only when the course adds them (EXTRA_CREDIT=add).
            gm = m if k == "required" else "0"
            gs = "0" if k == "extra" and self.extra_rule != "add" else s
            text = read_text(f)
            if k == "extra":
                text = (f"Extra credit: {s} of {m} points, added to the score.\n"
                        if self.extra_rule == "add" else
                        f"Extra credit: {s} of {m} points, shown beside the score (not in it).\n"
                        ) + text
            tags = [lab, task] + (["extra credit"] if k == "extra" else [])
            tests.append(test_json(name, gs, gm, st, vis, tags, text))
        if num(x_max) > 0:
            tests.append(test_json(
                f"Extra credit: +{x_got} of {x_max} points", "0", "0", "passed", "visible",
                ["extra credit"],
                f"The optional tasks earned {x_got} of {x_max} points, added to the score "
                f"({req_got} of {req_max} required).\n" if self.extra_rule == "add" else
                f"The optional tasks earned {x_got} of {x_max} points. They are shown here, "
                f"beside the score of {req_got} of {req_max} required points, not added to it.\n"))
        if self.late_why:
            tests.append(test_json("Late submission", "0", "0", "failed", "visible", ["late"],
                                   f"{self.late_why}: the score is {shown} (before the rule: "
                                   f"{req_got}).\n"))
        extra_data = (f'{{"required": {req_got}, "required_max": {req_max}, "extra_credit": '
                      f'{x_got}, "extra_credit_max": {x_max}, "extra_credit_rule": '
                      f'"{self.extra_rule}", "late_factor": {self.late_factor_text}}}')
        write_text(os.path.join(self.out, "results.json"),
                   f'{{\n  "score": {shown},\n  "execution_time": {seconds()},\n'
                   f'  "output": {json_string(output)},\n  "extra_data": {extra_data},\n'
                   '  "tests": [\n' + ",\n".join("    " + s for s in tests) + "\n  ]\n}\n")
        failed = any(rec[5] == "failed" for rec in self.records)
        write_text(os.path.join(self.out, "scores.md"),
                   "# Scores\n\n" + self.table_text(True) + "\n" + self.score_line() +
                   ("\n## What failed\n" + self.details(True) if failed else ""))
        # (for ./labkit watch: the last field is the output file)
        write_text(os.path.join(self.out, "scores.tsv"),
                   "".join("\t".join(rec) + "\n" for rec in self.records))
        if self.o.quiet:
            sys.stdout.write(self.score_line())
        else:
            sys.stdout.write("\n" + self.table_text(False) +
                             ("\nWhat failed:\n" + self.details(False) if failed else "") +
                             "\n" + self.score_line())
            pwd = os.environ.get("PWD") or os.getcwd()
            shown_out = self.out[len(pwd) + 1:] if self.out.startswith(pwd + "/") else self.out
            print(f"grade: wrote {shown_out}/scores.md and results.json")
        sys.stdout.flush()

    def grade(self):
        o = self.o
        self.find_labs()
        self.check_arguments()
        self.choose_tree()
        self.configure()
        self.read_table()
        self.notes = os.path.join(self.work, "notes")
        shutil.rmtree(self.notes, ignore_errors=True)
        os.makedirs(self.notes)
        if o.build_only:
            self.build_only()
        self.build()
        try:
            self.run_tests()
        finally:
            shutil.rmtree(self.rundir, ignore_errors=True)
        self.zero_tasks()
        self.readme_sections()
        # (scores.md's links to the lab READMEs)
        self.rel_kit = os.path.relpath(os.path.realpath(KIT), os.path.realpath(self.out))
        self.apply_policy()
        self.course_order()
        self.write_results()
        if self.not_compiled:
            print(f"grade: {' '.join(self.not_compiled)}: not compiled, so every test of it "
                  f"scored 0 (the reason is above, under \"{self.not_compiled[0]}: ...\")",
                  file=sys.stderr)
            return 3
        return 0


def signal_name(n):
    try:
        return signal.Signals(n).name[3:]
    except ValueError:
        return f"signal {n}"


def test_json(name, score, max_score, status, visibility, tags, output):
    """One test of results.json on one line, in Gradescope's order of keys."""
    return (f'{{"name": {json_string(name)}, "score": {score}, "max_score": {max_score}, '
            f'"status": "{status}", "visibility": "{visibility}", "tags": '
            f'{json.dumps(tags, ensure_ascii=False)}, "output": {json_string(output)}}}')


def main(argv):
    # A whole class: tests/grading/grade_class.py (one build, every submission through this one).
    if "--class" in argv:
        script = os.path.join(HERE, "grade_class.py")
        os.execv(sys.executable, [sys.executable, script] + argv)
    # (SIGTERM ends the grader as Ctrl-C does: its scratch folders are removed)
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(128 + signal.SIGTERM))
    try:
        return Grader(parse(argv)).grade()
    except Stop as stop:
        return stop.status


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
