#!/usr/bin/env python3
"""Checks late.py's rule on Gradescope's dates: offsets other than UTC, fractions of 0, 6 and 9
digits, unreadable dates. Exits 1 naming each case that gives the wrong factor.

    late_check.py
"""
import json
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import late  # noqa: E402

DUE = "2026-12-20T23:59:00.000000-07:00"  # 2026-12-21 06:59 UTC
CASES = [  # (created_at, due_date, factor at 10 % a day, 3 days allowed, 15 minutes' grace)
    ("2026-12-21T05:00:00.123456Z", DUE, "1"),  # before the due date in UTC
    ("2026-12-21T07:10:00Z", DUE, "1"),  # 11 minutes late: the grace
    ("2026-12-21T07:30:00.123456789+00:00", DUE, "0.9"),  # 31 minutes: a day
    ("2026-12-22T07:30:00.5-07:00", DUE, "0.8"),  # 1 day 7 h 31 min: two days
    ("2026-12-27T00:00:00Z", DUE, "0"),  # six days: more than allowed
    ("yesterday", DUE, "1"),  # unreadable: said on stderr, on time
]


def main():
    faults = []
    with tempfile.TemporaryDirectory() as work:
        path = os.path.join(work, "submission_metadata.json")
        for created, due, want in CASES:
            with open(path, "w", encoding="utf-8") as f:
                json.dump({"created_at": created, "assignment": {"due_date": due}}, f)
            got, why = late.rule(path, 10, 3, 15)
            if got != want:
                faults.append(f"submitted {created}, due {due}: factor {got} ({why or 'on time'}), "
                              f"expected {want}")
        got, _ = late.rule(os.path.join(work, "none.json"), 10, 3, 15)
        if got != "1":
            faults.append(f"no metadata: factor {got}, expected 1")
    for f in faults:
        print(f"late_check: {f}")
    print(f"late_check: {len(CASES) + 1 - len(faults)} of {len(CASES) + 1} cases right")
    return 1 if faults else 0


if __name__ == "__main__":
    sys.exit(main())
