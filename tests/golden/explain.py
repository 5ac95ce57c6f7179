#!/usr/bin/env python3
"""Sort the differences of two suite recordings (compare.py suite) by kind.

    explain.py OLD.jsonl NEW.jsonl

The integration suite runs servers whose answers depend on timing (whether
the cache writer has committed when a request repeats, when a deadline
stops a computation) and on temporary paths; this prints how many
differing answers fall in each kind, with one request of each, so that a
refactoring's check can tell those from a real change (any other kind).
"""
import json
import sys

import compare


def index(path):
    d = {}
    for line in open(path).read().splitlines():
        x = json.loads(line)
        d.setdefault((x["method"], x["path"], x["body"]), []).append((x["status"], x["answer"]))
    return d


def kind_of(out):
    first = out[0]
    if "pytest-of-" in first:
        return "temporary path"
    if "cancelled after" in first or "deadline" in first:
        return "where a deadline stopped the run"
    if first.startswith(".cached:"):
        return "cached flag (the writer's commit timing)"
    if first.startswith(": keys") and "cache_reason" in first:
        return "cache off/on at the probe (timing)"
    return "OTHER: " + first[:120]


def main():
    a, b = index(sys.argv[1]), index(sys.argv[2])
    kinds = {}
    for k in a:
        for x, y in zip(a[k], b.get(k, [])):
            if x[0] != y[0]:
                kinds.setdefault("OTHER: status %s -> %s" % (x[0], y[0]), []).append(k)
                continue
            if compare.TIMING.sub("", x[1]) == compare.TIMING.sub("", y[1]):
                continue
            out = []
            compare.same(compare.parse(x[1]), compare.parse(y[1]), "", out)
            if out:
                kinds.setdefault(kind_of(out), []).append(k)
    other = 0
    for kind, reqs in sorted(kinds.items()):
        print("%5d  %s   e.g. %s %s %s" % (len(reqs), kind, reqs[0][0], reqs[0][1], reqs[0][2][:80]))
        other += len(reqs) if kind.startswith("OTHER") else 0
    print("%d differences not explained by timing or paths" % other)
    return 1 if other else 0


if __name__ == "__main__":
    sys.exit(main())
