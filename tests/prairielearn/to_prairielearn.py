#!/usr/bin/env python3
"""Gradescope's results.json (what tests/grading/grade.py writes) in PrairieLearn's external
grading format: score 0-1 (the score as shown, over the required maximum, at most 1), message,
output, and tests with points and max_points (an optional task's test has max_points 0).

    to_prairielearn.py RESULTS.json          the graded submission
    to_prairielearn.py --error LOG           nothing could be graded: gradable false, the log
"""
import json
import sys


def main(argv):
    if argv[1] == "--error":
        try:
            tail = open(argv[2], encoding="utf-8", errors="replace").read()[-4000:]
        except OSError:
            tail = ""
        print(json.dumps({"gradable": False, "score": 0,
                          "message": "The autograder could not grade this submission (not your "
                                     "fault if your files are named labNN.cpp; tell your "
                                     "instructor).",
                          "format_errors": ["no graded result"], "output": tail}))
        return 0
    res = json.load(open(argv[1], encoding="utf-8"))
    x = res.get("extra_data", {})
    top = float(x.get("required_max") or 0)
    shown = float(res.get("score", 0))
    tests = [{"name": t.get("name", ""), "points": t.get("score", 0),
              "max_points": t.get("max_score", 0), "message": t.get("status", ""),
              "output": t.get("output", "")} for t in res.get("tests", [])]
    print(json.dumps({"gradable": True, "score": min(1.0, shown / top) if top > 0 else 0.0,
                      "message": res.get("output", ""), "output": res.get("output", ""),
                      "tests": tests}))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
