#!/usr/bin/env python3
"""./labkit grade --class DIR: a whole class with one build of the kit.

    ./labkit grade --class DIR [--out out/class] [--work build/class] [--jobs N]
                   [--timeout S] [--test-timeout S] [--export-similarity OUT] [LAB...]

DIR holds one folder per submission: Gradescope's export (each folder with its files and
submission_metadata.json; the folder's name is the id), or any folder of folders. The kit is
built once (WORK/kit, without solutions/); then every submission is graded by grade.py
--prebuilt against that build, as many at once as there are cores, each in a folder of its own
(its copy of the lab files, its objects and test programs, its scratch folder, its processes),
into OUT/ID/ (results.json, scores.md, scores.tsv, terminal.log). Then:

  OUT/grades.csv    one row per submission: id, total (the score as shown: policy.txt), the
                    required points and their maximum, extra credit, the late factor, each
                    lab's and each task's points, and the cause of every task at 0
  OUT/summary.md    the class at a glance: the distribution, the tests failed most with their
                    most common message, the time taken; OUT/summary.png its figure
  --export-similarity OUT: each lab's files laid out for MOSS and JPlag (OUT/README.md)

LAB (lab01, 01 or 1): the labs to grade; default: every lab any submission holds. A named lab
a submission lacks scores 0 there. Exit 0 when every submission was graded (whatever the
scores), 1 when the kit did not build, 2 on bad arguments.
"""
import argparse
import collections
import concurrent.futures
import csv
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import time

KIT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
GRADE = os.path.join(KIT, "tests", "grading", "grade.py")


def lab_name(arg):
    m = re.match(r"^(?:lab)?0?([0-9]{1,2})(?:-.*)?$", arg)
    return "lab%02d" % int(m.group(1)) if m else None


def kit_labs():
    found = {}
    labs = os.path.join(KIT, "labs")
    for d in sorted(os.listdir(labs)):
        m = re.match(r"^([0-9]{2})-", d)
        if m and os.path.isfile(os.path.join(KIT, "tests", "lab%s_test.cpp" % m.group(1))):
            found["lab" + m.group(1)] = "labs/" + d
    return found


def lab_files(folder):
    """{labNN: path} of the labNN.cpp files in a submission (the shallowest copy wins)."""
    found = {}
    for root, dirs, files in os.walk(folder):
        dirs[:] = sorted(d for d in dirs if d != "__MACOSX")
        depth = root[len(folder):].count(os.sep)
        for f in files:
            if re.match(r"^lab[0-9]{2}\.cpp$", f):
                lab = f[:-4]
                if lab not in found or depth < found[lab][0]:
                    found[lab] = (depth, os.path.join(root, f))
    return {lab: p for lab, (_, p) in found.items()}


def submissions(class_dir):
    subs = []
    for name in sorted(os.listdir(class_dir)):
        path = os.path.join(class_dir, name)
        if os.path.isdir(path) and not name.startswith("."):
            subs.append((re.sub(r"[^A-Za-z0-9_.@-]", "_", name), path))
    return subs


def main():
    ap = argparse.ArgumentParser(prog="./labkit grade --class", add_help=True,
                                 description=__doc__.split("\n\n")[0])
    ap.add_argument("--class", dest="class_dir", required=True)
    ap.add_argument("--out", default=os.path.join(KIT, "out", "class"))
    ap.add_argument("--work", default=os.path.join(KIT, "build", "class"))
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--timeout", type=int, default=None)
    ap.add_argument("--test-timeout", type=int, default=None)
    ap.add_argument("--export-similarity", default=None)
    ap.add_argument("labs", nargs="*")
    a = ap.parse_args()

    if not os.path.isdir(a.class_dir):
        print(f"grade --class: '{a.class_dir}' is not a folder", file=sys.stderr)
        return 2
    known = kit_labs()
    named = []
    for arg in a.labs:
        lab = lab_name(arg)
        if lab not in known:
            print(f"grade --class: there is no lab '{arg}' (the labs: {' '.join(known)})",
                  file=sys.stderr)
            return 2
        named.append(lab)
    subs = submissions(os.path.abspath(a.class_dir))
    if not subs:
        print(f"grade --class: {a.class_dir} holds no submission folders", file=sys.stderr)
        return 2
    files = {sid: lab_files(path) for sid, path in subs}
    labs = named or sorted({lab for f in files.values() for lab in f if lab in known})
    if not labs:
        print(f"grade --class: no labNN.cpp in any folder of {a.class_dir}", file=sys.stderr)
        return 2
    out, work = os.path.abspath(a.out), os.path.abspath(a.work)
    os.makedirs(out, exist_ok=True)
    os.makedirs(work, exist_ok=True)

    # --- one build -------------------------------------------------------------------------
    started = time.time()
    kitwork = os.path.join(work, "kit")
    empty = os.path.join(work, "empty")
    os.makedirs(empty, exist_ok=True)
    print(f"grade --class: {len(subs)} submissions, labs {' '.join(labs)}; building the kit once "
          f"({kitwork})", flush=True)
    build_log = os.path.join(out, "build.log")
    with open(build_log, "w") as log:
        rc = subprocess.call([sys.executable, GRADE, "--build-only", "--submission", empty,
                              "--work", kitwork, "--jobs", str(max(1, a.jobs))] + labs,
                             stdout=log, stderr=subprocess.STDOUT)
    bdir = os.path.join(kitwork, "source", "build", "student")
    if rc == 0:
        with open(build_log, "a") as log:
            rc = subprocess.call(["cmake", "--build", bdir, "--target", "class_plot"],
                                 stdout=log, stderr=subprocess.STDOUT)
    if rc != 0:
        print(open(build_log).read()[-3000:], file=sys.stderr)
        print(f"grade --class: the kit did not build (log: {build_log}); nothing was graded",
              file=sys.stderr)
        return 1
    build_s = time.time() - started
    print(f"grade --class: built in {build_s:.0f} s; grading, {a.jobs} at a time", flush=True)

    # --- every submission, in parallel, each isolated ----------------------------------------
    def grade(sub):
        sid, path = sub
        sout, swork = os.path.join(out, sid), os.path.join(work, "subs", sid)
        shutil.rmtree(sout, ignore_errors=True)
        os.makedirs(sout)
        os.makedirs(swork, exist_ok=True)
        cmd = [sys.executable, GRADE, "--prebuilt", bdir, "--submission", path, "--work", swork,
               "--out", sout, "--jobs", "1"]
        if a.timeout:
            cmd += ["--timeout", str(a.timeout)]
        if a.test_timeout:
            cmd += ["--test-timeout", str(a.test_timeout)]
        meta = os.path.join(path, "submission_metadata.json")
        if os.path.isfile(meta):
            cmd += ["--metadata", meta]
        t0 = time.time()
        if not files[sid]:
            with open(os.path.join(sout, "terminal.log"), "w") as log:
                log.write("no labNN.cpp in this submission\n")
            return sid, 2, time.time() - t0
        with open(os.path.join(sout, "terminal.log"), "w") as log:
            p = subprocess.Popen(cmd + labs, stdout=log, stderr=subprocess.STDOUT)
            # (wait4: this grader's own CPU time, its test processes included)
            _, status, usage = os.wait4(p.pid, 0)
            p.returncode = rc = os.waitstatus_to_exitcode(status)
        cpu[sid] = usage.ru_utime + usage.ru_stime
        return sid, rc, time.time() - t0

    t_grade = time.time()
    took, status, cpu = {}, {}, {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        for n, (sid, rc, secs) in enumerate(pool.map(grade, subs), 1):
            took[sid], status[sid] = secs, rc
            print(f"  [{n}/{len(subs)}] {sid}: {secs:.1f} s"
                  f"{'' if rc == 0 else ' (a lab did not compile)' if rc == 3 else f' (grade.py exit {rc}: see {sid}/terminal.log)'}",
                  flush=True)
    grade_s = time.time() - t_grade

    # --- grades.csv ------------------------------------------------------------------------
    rows, task_cols = [], []
    failed_tests = collections.Counter()
    messages = collections.defaultdict(collections.Counter)
    test_lab = {}
    for sid, _ in subs:
        sout = os.path.join(out, sid)
        row = {"id": sid}
        try:
            with open(os.path.join(sout, "results.json"), encoding="utf-8") as f:
                res = json.load(f)
            x = res.get("extra_data", {})
            row.update(total=res.get("score", 0), required=x.get("required", ""),
                       required_max=x.get("required_max", ""),
                       extra_credit=x.get("extra_credit", ""), late_factor=x.get("late_factor", 1))
        except (OSError, ValueError):
            row.update(total=0, required=0, required_max="", extra_credit=0, late_factor=1,
                       causes="not graded: see %s/terminal.log" % sid)
            rows.append(row)
            continue
        got, maxed, causes = collections.OrderedDict(), {}, []
        try:
            tsv = open(os.path.join(sout, "scores.tsv"), encoding="utf-8").read().splitlines()
        except OSError:
            tsv = []
        first_cause = {}
        for line in tsv:
            f = line.split("\t")
            if len(f) < 9 or f[7] == "note":
                continue
            lab, task, name, score, mx, st = f[0], f[1], f[2], float(f[3]), float(f[4]), f[5]
            got[task] = got.get(task, 0) + score
            maxed[task] = maxed.get(task, 0) + mx
            got.setdefault(lab, 0)
            if f[7] == "required":
                got[lab] = got.get(lab, 0) + score
            if st == "failed":
                failed_tests[name] += 1
                test_lab[name] = lab
                try:
                    text = open(f[8], encoding="utf-8", errors="replace").read()
                except OSError:
                    text = ""
                # (the note file is WORK/notes/N.txt; grade.py copies none of them to OUT)
                first = next((ln.strip() for ln in text.splitlines() if ln.strip()), "")
                messages[name][first[:160]] += 1
                first_cause.setdefault(task, first)
        for task, score in got.items():
            if "." in task:
                row[task] = "%g" % score
                if task not in task_cols:
                    task_cols.append(task)
                if score == 0 and maxed.get(task, 0) > 0:
                    causes.append(f"{task}: {first_cause.get(task, '')[:120]}")
            else:
                row[task] = "%g" % score
                if task not in task_cols:
                    task_cols.append(task)
        row["causes"] = " | ".join(causes)
        rows.append(row)

    def col_key(c):
        m = re.match(r"^(lab[0-9]+)(?:\.([tx])([0-9]+))?$", c)
        return (m.group(1), 0 if not m.group(2) else 1 if m.group(2) == "t" else 2,
                int(m.group(3) or 0)) if m else (c, 9, 0)

    task_cols.sort(key=col_key)
    fields = ["id", "total", "required", "required_max", "extra_credit", "late_factor"] + \
        task_cols + ["causes"]
    with open(os.path.join(out, "grades.csv"), "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        for row in rows:
            w.writerow(row)

    # --- summary.md and its figure ---------------------------------------------------------
    totals = [float(r.get("required") or 0) for r in rows]
    mx = max([float(r.get("required_max") or 0) for r in rows] + [0])
    most = failed_tests.most_common(12)
    data = os.path.join(work, "summary.tsv")
    with open(data, "w", encoding="utf-8") as f:
        f.write(f"max\t{mx:g}\nclass\t{len(rows)}\n")
        for t in totals:
            f.write(f"score\t{t:g}\n")
        for name, n in most:
            f.write(f"failed\t{n}\t{name}\n")
    png = os.path.join(out, "summary.png")
    subprocess.call([os.path.join(bdir, "bin", "class_plot"), data, png],
                    env=dict(os.environ, SDL_VIDEODRIVER="dummy"))
    lab_count = len(subs) * len(labs)
    cpu_total = sum(cpu.values())
    wall_per_lab = grade_s / lab_count
    cpu_per_lab = cpu_total / lab_count
    with open(os.path.join(out, "summary.md"), "w", encoding="utf-8") as f:
        f.write(f"# Class summary: {len(rows)} submissions, {' '.join(labs)}\n\n")
        if totals:
            f.write(f"Required points (of {mx:g}): mean {statistics.mean(totals):.1f}, median "
                    f"{statistics.median(totals):g}, lowest {min(totals):g}, highest "
                    f"{max(totals):g}; full marks: {sum(t >= mx for t in totals)}; at 0: "
                    f"{sum(t == 0 for t in totals)}.\n\n")
        f.write("![the score distribution and the tests failed most](summary.png)\n\n")
        f.write("## The tests failed most\n\n| test | failed by | most common message |\n"
                "|---|---|---|\n")
        for name, n in most:
            msg, k = messages[name].most_common(1)[0]
            f.write(f"| {name.replace('|', '/')} | {n} of {len(rows)} | "
                    f"{msg.replace('|', '/')} ({k}) |\n")
        zeroed = [r for r in rows if r.get("causes")]
        f.write(f"\n## Tasks at 0, and why\n\n{len(zeroed)} submissions have a task at 0; "
                "the causes are in grades.csv (column causes).\n\n")
        load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
        f.write("## Time\n\n"
                f"One build of the kit: {build_s:.0f} s. Grading: {grade_s:.0f} s of wall time "
                f"for {len(subs)} submissions of {len(labs)} labs, {a.jobs} at a time on "
                f"{os.cpu_count()} cores: **{wall_per_lab:.1f} s per submission per lab** "
                f"(wall), {cpu_per_lab:.1f} s of CPU per submission per lab (the graders and "
                f"their test processes); load average {load:.1f} at the end.\n")
    print(f"grade --class: wrote {out}/grades.csv and summary.md; grading took {grade_s:.0f} s: "
          f"{wall_per_lab:.1f} s per submission per lab (wall, {a.jobs} at a time), "
          f"{cpu_per_lab:.1f} s of CPU per submission per lab")

    if a.export_similarity:
        export_similarity(os.path.abspath(a.export_similarity), labs, files, known)
    return 0


def export_similarity(dest, labs, files, known):
    """Each lab's files as MOSS and JPlag take them, the skeleton as the base file."""
    os.makedirs(dest, exist_ok=True)
    for lab in labs:
        base = os.path.join(dest, "base", lab)
        os.makedirs(base, exist_ok=True)
        skeleton = os.path.join(KIT, known[lab], lab + ".cpp")
        try:  # the committed skeleton when the kit is a git clone, else the kit's file
            text = subprocess.run(["git", "-C", KIT, "show", f"HEAD:{known[lab]}/{lab}.cpp"],
                                  capture_output=True, check=True).stdout
            open(os.path.join(base, lab + ".cpp"), "wb").write(text)
        except (OSError, subprocess.CalledProcessError):
            shutil.copy(skeleton, os.path.join(base, lab + ".cpp"))
        n = 0
        for sid, f in sorted(files.items()):
            if lab in f:
                d = os.path.join(dest, lab, sid)
                os.makedirs(d, exist_ok=True)
                shutil.copy(f[lab], os.path.join(d, lab + ".cpp"))
                n += 1
        print(f"grade --class: {dest}/{lab}: {n} files (base: base/{lab}/{lab}.cpp)")
    with open(os.path.join(dest, "README.md"), "w", encoding="utf-8") as f:
        f.write(f"""# Similarity check export

One folder per lab, one folder per submission inside it (named by the submission's id), each
with the student's file; `base/labNN/labNN.cpp` is the skeleton every student started from,
so neither tool counts it as copied.

MOSS (the `moss` script from theory.stanford.edu/~aiken/moss/), one lab at a time:

    moss -l cc -d -b base/lab01/lab01.cpp lab01/*/lab01.cpp

JPlag (github.com/jplag/JPlag, v4 or later):

    java -jar jplag.jar -l cpp --base-code base/lab01 lab01

Labs: {' '.join(labs)}.
""")


if __name__ == "__main__":
    sys.exit(main())
