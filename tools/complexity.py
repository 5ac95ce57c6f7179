#!/usr/bin/env python3
"""Functions of core/, server/ and figures/ over the size and complexity limits.

    complexity.py [--write]

Runs clang-tidy's readability-function-cognitive-complexity (threshold 40)
and readability-function-size (100 lines, 7 parameters) over every C file
of core/, server/ and figures/, and compares what it finds with
tools/complexity_allow.txt, one `file function  # reason` per line: a
function over a limit and not listed fails (exit 1); a listed one that is
now within the limits is reported so that its line can go.  --write
rewrites the list with what is found now (keeping the reasons given).
"""
import os
import re
import subprocess
import sys

TOP = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ALLOW = os.path.join(TOP, "tools", "complexity_allow.txt")
CONFIG = ("{CheckOptions: ["
          "{key: readability-function-cognitive-complexity.Threshold, value: 40},"
          "{key: readability-function-cognitive-complexity.DescribeBasicIncrements, value: false},"
          "{key: readability-function-size.LineThreshold, value: 100},"
          "{key: readability-function-size.ParameterThreshold, value: 7}]}")
WARN = re.compile(r"^(.*?):(\d+):\d+: warning: function '([^']+)' (.*) \[(readability-[a-z-]+)\]")
NOTE = re.compile(r"^(.*?):(\d+):\d+: note: (\d+) (lines including|parameters)")


def scan():
    files = sorted(os.path.join(d, f) for d in ("core", "server", "figures")
                   for f in os.listdir(os.path.join(TOP, d)) if f.endswith(".c"))
    cmd = ["clang-tidy", "-quiet", "--checks=-*,readability-function-cognitive-complexity,"
           "readability-function-size", "--config=" + CONFIG] + files + \
          ["--", "-std=c11", "-D_POSIX_C_SOURCE=200809L", "-Iinclude", "-Icore", "-Iserver"]
    out = subprocess.run(cmd, cwd=TOP, capture_output=True, text=True).stdout
    found = {}
    last = None
    for line in out.splitlines():
        m = WARN.match(line)
        if m:
            path = os.path.relpath(m.group(1), TOP)
            last = (path, m.group(3))
            what = found.setdefault(last, [])
            c = re.search(r"cognitive complexity of (\d+)", m.group(4))
            if c:
                what.append("complexity %s" % c.group(1))
            continue
        n = NOTE.match(line)
        if n and last:
            found[last].append("%s %s" % (n.group(3), "lines" if n.group(4) == "lines including"
                                          else "parameters"))
    return found


def read_allow():
    allow = {}
    if os.path.exists(ALLOW):
        for line in open(ALLOW):
            body, _, reason = line.partition("#")
            parts = body.split()
            if len(parts) == 2:
                allow[(parts[0], parts[1])] = reason.strip()
    return allow


def main():
    found, allow = scan(), read_allow()
    if "--write" in sys.argv:
        with open(ALLOW, "w") as f:
            f.write("# Functions over the limits of tools/complexity.py (cognitive complexity 40,\n"
                    "# 100 lines, 7 parameters), each with why it stays; any other fails CI.\n")
            for k in sorted(found):
                f.write("%s %s  # %s%s\n" % (k[0], k[1], ", ".join(found[k]),
                                              ("; " + allow[k].split("; ", 1)[1])
                                              if "; " in allow.get(k, "") else ""))
    new = [k for k in sorted(found) if k not in allow]
    gone = [k for k in sorted(allow) if k not in found]
    for k in sorted(found):
        print("%s %-28s %s%s" % (k[0], k[1], ", ".join(found[k]), "" if k in allow else "   NEW"))
    for k in gone:
        print("%s %-28s within the limits now: drop its line from %s" % (k[0], k[1], ALLOW))
    print("%d functions over the limits, %d of them not in the list" % (len(found), len(new)))
    return 1 if new else 0


if __name__ == "__main__":
    sys.exit(main())
