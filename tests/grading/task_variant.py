#!/usr/bin/env python3
"""A variant of a lab's student file, for tests/grading/task_figures.sh and task_messages.sh.

Usage: task_variant.py STUB SOLUTION NN VARIANT [BUGS_FILE]     (prints the variant)
       task_variant.py --list BUGS_FILE                          (prints the bug variant names)

  stub        the student file as committed (every task a stub)
  solution    the reference solution
  only-tK     the solution's tK, every other task a stub (the engine fills in the rest)
  bug-tK      the solution with the first deliberate bug listed for tK; bug-tK.2 the second, ...
  uses-tA-tB  the solution whose task B calls task A's function (a "tB uses tA" line), with
              A's first bug (uses-tA.2-tB: its second): B's tests must send the student to A

The bugs file (solutions/NN-name/task_bugs.txt), one line each, # for comments:
  tK @@ text in the solution @@ what it becomes          a bug of task tK (several lines: several)
  tB uses tA @@ text in the solution @@ what it becomes  task B calling task A's function
  tB uses tA.2 @@ ...                                    the same, planting A's second bug
"""
import difflib, re, sys


def read_bugs(path):
    bugs, uses = [], []
    if path:
        for line in open(path):
            line = line.rstrip("\n")
            if not line.strip() or line.startswith("#"):
                continue
            head, old, new = line.split(" @@ ", 2)
            m = re.fullmatch(r"([tx]\d+) uses ([tx]\d+(?:\.\d+)?)", head.strip())
            if m:
                uses.append((m.group(1), m.group(2), old, new))
            elif re.fullmatch(r"[tx]\d+", head.strip()):
                bugs.append((head.strip(), old, new))
            else:
                sys.exit("task_variant: %s: a line must start with 'tK @@' or 'tB uses tA @@': %r"
                         % (path, line))
    return bugs, uses


def names(bugs, uses):
    out, seen = [], {}
    for task, _, _ in bugs:
        seen[task] = seen.get(task, 0) + 1
        out.append("bug-%s" % task + ("" if seen[task] == 1 else ".%d" % seen[task]))
    out += ["uses-%s-%s" % (a, b) for b, a, _, _ in uses]
    return out


def replace_once(text, old, new, what, path):
    if text.count(old) != 1:
        sys.exit("task_variant: %s: %r is not once in %s" % (what, old, path))
    return text.replace(old, new)


def main():
    if sys.argv[1] == "--list":
        print("\n".join(names(*read_bugs(sys.argv[2]))))
        return
    stub_path, sol_path, nn, variant = sys.argv[1:5]
    bugs, uses = read_bugs(sys.argv[5] if len(sys.argv) > 5 else None)
    stub, sol = open(stub_path).read().splitlines(True), open(sol_path).read().splitlines(True)
    if variant == "stub":
        out = "".join(stub)
    elif variant == "solution":
        out = "".join(sol)
    elif variant.startswith("only-"):
        task, parts = variant[5:], []
        for op, i1, i2, j1, j2 in difflib.SequenceMatcher(None, stub, sol, autojunk=False).get_opcodes():
            ids = set(re.findall(r"lab%s\.([tx]\d+)" % nn, "".join(stub[i1:i2])))
            parts += sol[j1:j2] if op != "equal" and ids == {task} else stub[i1:i2]
        out = "".join(parts)
    elif variant.startswith("bug-"):
        task, _, k = variant[4:].partition(".")
        mine = [(o, n) for t, o, n in bugs if t == task]
        if len(mine) < int(k or 1):
            sys.exit("task_variant: no bug %s listed for %s" % (k or 1, task))
        old, new = mine[int(k or 1) - 1]
        out = replace_once("".join(sol), old, new, "the bug " + variant, sol_path)
    elif variant.startswith("uses-"):
        a, b = variant[5:].split("-")
        task, _, k = a.partition(".")
        use = [(o, n) for tb, ta, o, n in uses if (ta, tb) == (a, b)]
        bug = [(o, n) for t, o, n in bugs if t == task]
        if not use or len(bug) < int(k or 1):
            sys.exit("task_variant: %s needs a '%s uses %s' line and bug %s of %s" % (variant, b, a, k or 1, task))
        out = replace_once("".join(sol), *use[0], "'%s uses %s'" % (b, a), sol_path)
        out = replace_once(out, *bug[int(k or 1) - 1], "the bug of " + a, sol_path)
    else:
        sys.exit("task_variant: unknown variant %r" % variant)
    sys.stdout.write(out)


main()
