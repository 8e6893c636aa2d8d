#!/usr/bin/env python3
"""The late rule of tests/grading/policy.txt applied to a submission_metadata.json (Gradescope's:
created_at, assignment.due_date). Prints "FACTOR<TAB>WHY": the factor the score is multiplied by
(1 when on time, when the rule is off or the file says nothing), and why, in words. grade.py
calls rule() itself.

    late.py METADATA PERCENT_PER_DAY DAYS_ALLOWED GRACE_MINUTES
"""
import datetime
import json
import math
import re
import sys


def when(text):
    text = text.strip().replace("Z", "+00:00")
    # Python before 3.11 (Gradescope's 3.10) takes 0, 3 or 6 digits of fraction only: the
    # fraction, the digits straight after the point (not the offset's), padded or cut to 6.
    m = re.match(r"(.*?\.)(\d+)(.*)$", text)
    if m:
        text = m.group(1) + (m.group(2) + "000000")[:6] + m.group(3)
    return datetime.datetime.fromisoformat(text)


def rule(path, per_day, allowed, grace):
    """(FACTOR, WHY) for the submission_metadata.json at PATH: FACTOR as text, WHY "" on time.
    Dates that cannot be read are said on stderr and graded as on time."""
    if per_day <= 0:
        return "1", ""  # the rule is off
    try:
        meta = json.load(open(path, encoding="utf-8"))
        submitted = when(meta["created_at"])
        due = when(meta["assignment"]["due_date"])
        late_s = (submitted - due).total_seconds()
    except OSError:
        return "1", ""  # no metadata (a local run): on time
    except (ValueError, KeyError, TypeError) as e:
        print(f"late: {path}: the dates created_at and assignment.due_date could not be read "
              f"({type(e).__name__}: {e}); graded as on time", file=sys.stderr)
        return "1", ""
    if late_s <= grace * 60:
        return "1", ""
    days = math.ceil(late_s / 86400)
    if days > allowed:
        return "0", (f"submitted {days} days after the due date, more than the {allowed:g} "
                     "allowed: the score is 0")
    factor = max(0.0, 1 - per_day * days / 100)
    return f"{factor:g}", (f"submitted {days} day{'s' if days > 1 else ''} after the due date: "
                           f"{per_day * days:g}% off the score")


def main(argv):
    factor, why = rule(argv[1], float(argv[2]), float(argv[3]), float(argv[4]))
    print(f"{factor}\t{why}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
