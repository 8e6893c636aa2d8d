#!/usr/bin/env python3
"""./labkit test's check of the instructor's table against the test program: the tests a
lab's skeleton-built program holds (listed by tests/grading/table.cpp) must be exactly the
graded tests grade.py will grade and the skeleton check checked.

    table_check.py LAB LISTING SKELETON_RESULT

LISTING: the program's list (LABKIT_TABLE_OUT); SKELETON_RESULT: the skeleton check's counts
("ok N", "bad M"). Fails (exit 1, a line per fault) when a test has a task tag without points or
points without a task tag, when two tests share a name (grade.py runs a test by its name), or
when the number of graded tests differs from the number the skeleton check saw. Prints
"LAB: N graded tests, P points (Q extra)" otherwise.
"""
import collections
import re
import sys


def main(argv):
    lab, listing, result = argv[1], argv[2], argv[3]
    faults, graded, points, extra = [], 0, 0.0, 0.0
    names = collections.Counter()
    for line in open(listing, encoding="utf-8", errors="replace"):
        name, tags, file = (line.rstrip("\n").split("\t") + ["", ""])[:3]
        names[name] += 1
        tags = tags.lower()
        task = re.search(r"\[([tx][0-9]+)\]", tags)
        pts = re.search(r"\[points=([0-9.]+)\]", tags)
        ours = re.search(r"(^|/)tests/(hidden/)?" + re.escape(lab) + r"_test\.cpp$", file)
        if (task is None) != (pts is None):
            faults.append(f'"{name}": {"a task tag but no [points=N]" if task else "[points=N] but no task tag"}: '
                          "grade.py would not grade it")
        if task and pts:
            if not ours:
                faults.append(f'"{name}" is declared in {file}, not in tests/{lab}_test.cpp or tests/hidden/')
            graded += 1
            if task.group(1).startswith("x"):
                extra += float(pts.group(1))
            else:
                points += float(pts.group(1))
    for name, n in names.items():
        if n > 1:
            faults.append(f'"{name}" is the name of {n} tests: grade.py runs a test by its name')
    counts = dict(line.split() for line in open(result) if len(line.split()) == 2)
    seen = int(counts.get("ok", 0)) + int(counts.get("bad", 0))
    if seen != graded:
        faults.append(f"the skeleton check saw {seen} graded tests, the table has {graded}")
    for f in faults:
        print(f"   {lab}: table: {f}")
    if not faults:
        print(f"   {lab}: table: {graded} graded tests, {points:g} points (+{extra:g} extra), "
              "as the program runs them")
    return 1 if faults else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
