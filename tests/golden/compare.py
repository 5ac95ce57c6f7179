#!/usr/bin/env python3
"""Compare two builds' answers, value by value.

    compare.py batch OLD.jsonl NEW.jsonl      answers of `colimpact batch`, line by line
    compare.py suite OLD.jsonl NEW.jsonl      exchanges recorded by the integration
                                              suite (COLIMPACT_RECORD=FILE)
    compare.py record OLD.jsonl NEW.jsonl     two recordings of record.py
    ... --ignore KEY[,KEY...]                 (anywhere, repeatable) leave out the
                                              members named KEY at any depth, in
                                              both answers: for a change that adds
                                              a member on purpose

Answers are parsed and compared bit for bit (Python reads a JSON number to
the nearest double, so equal doubles are equal floats; -0.0 and 0.0 are told
apart).  What measures the run, not the answer, is left out: cost.compute_ms,
and the whole of answers whose request the suite sends to time or load the
server.  Prints how many answers were byte-identical, value-identical, and
lists the first differences; exits 1 on any value difference.
"""
import json
import math
import re
import sys

SKIP_KEYS = {"compute_ms"}
IGNORE = set()  # --ignore: members left out of both sides, present or not
TIMING = re.compile(r'"compute_ms":[-+0-9.eE]*')


def same(a, b, path, out):
    if isinstance(a, float) or isinstance(b, float):
        if not isinstance(a, (int, float)) or not isinstance(b, (int, float)):
            out.append("%s: %r != %r" % (path, a, b))
        elif float(a) != float(b) or math.copysign(1, float(a)) != math.copysign(1, float(b)):
            out.append("%s: %r != %r" % (path, a, b))
        return
    if type(a) is not type(b):
        out.append("%s: %r != %r" % (path, a, b))
    elif isinstance(a, dict):
        ka = [k for k in a if k not in IGNORE]
        kb = [k for k in b if k not in IGNORE]
        if ka != kb:
            out.append("%s: keys %s != %s" % (path, ka, kb))
        for k in ka:
            if k in b and k not in SKIP_KEYS:
                same(a[k], b[k], path + "." + k, out)
    elif isinstance(a, list):
        if len(a) != len(b):
            out.append("%s: length %d != %d" % (path, len(a), len(b)))
        for i, (x, y) in enumerate(zip(a, b)):
            same(x, y, "%s[%d]" % (path, i), out)
    elif a != b:
        out.append("%s: %r != %r" % (path, a, b))


def parse(text):
    try:
        return json.loads(text)
    except ValueError:
        pass
    try:  # JSON lines (batch): a list of their values
        return [json.loads(line) for line in text.splitlines()]
    except ValueError:
        return text  # SVG, CSV or plain text: compared as text


def compare(pairs):
    byte = value = 0
    diffs = []
    for label, old, new in pairs:
        if isinstance(old, tuple):  # (status, answer)
            if old[0] != new[0]:
                diffs.append((label, ["status %s != %s" % (old[0], new[0])]))
                continue
            old, new = old[1], new[1]
        if TIMING.sub("", old) == TIMING.sub("", new):
            byte += 1
            value += 1
            continue
        out = []
        same(parse(old), parse(new), "", out)
        if out:
            diffs.append((label, out[:5]))
        else:
            value += 1
    return byte, value, diffs


def main():
    args = sys.argv[1:]
    while "--ignore" in args:
        i = args.index("--ignore")
        if i + 1 >= len(args):
            print("--ignore needs a key")
            return 2
        IGNORE.update(k for k in args[i + 1].split(",") if k)
        del args[i:i + 2]
    mode, old_path, new_path = args[0:3]
    old = open(old_path).read().splitlines()
    new = open(new_path).read().splitlines()
    if mode == "batch":
        if len(old) != len(new):
            print("line counts differ: %d != %d" % (len(old), len(new)))
            return 1
        pairs = [("line %d" % (i + 1), a, b) for i, (a, b) in enumerate(zip(old, new))]
    elif mode == "record":
        a = [json.loads(x) for x in old]
        b = [json.loads(x) for x in new]
        if [x["label"] for x in a] != [x["label"] for x in b]:
            print("the recordings hold different requests: record both with the same COUNT and SEED")
            return 1
        pairs = [(x["label"][:100], (x["status"], x["answer"]), (y["status"], y["answer"]))
                 for x, y in zip(a, b)]
    else:
        # Pair the suite's exchanges by request (method, path, body) in order of
        # occurrence; a request answered differently on purpose (timing, load)
        # shows up as a difference to read, not to hide.
        def index(lines):
            d = {}
            for line in lines:
                x = json.loads(line)
                d.setdefault((x["method"], x["path"], x["body"]), []).append(
                    (x["status"], x["answer"]))
            return d
        a, b = index(old), index(new)
        pairs = []
        for k in a:
            for i, (x, y) in enumerate(zip(a[k], b.get(k, []))):
                pairs.append(("%s %s %s #%d" % (k[0], k[1], k[2][:80], i), x, y))
        missing = sum(len(v) for k, v in a.items()) - len(pairs)
        print("exchanges: %d old, %d new, %d paired" %
              (sum(map(len, a.values())), sum(map(len, b.values())), len(pairs)))
        if missing:
            print("%d old exchanges have no new counterpart (requests made anew each run):" % missing)
            shown = [k for k in a if len(a[k]) > len(b.get(k, []))]
            for k in shown[:10]:
                print("   ", k[0], k[1], k[2][:100])
            if len(shown) > 10:
                print("    ... and %d more" % (len(shown) - 10))
    byte, value, diffs = compare(pairs)
    if IGNORE:
        print("ignoring members: %s" % ", ".join(sorted(IGNORE)))
    print("%d answers: %d byte-identical, %d value-identical, %d differ" %
          (len(pairs), byte, value, len(diffs)))
    for label, out in diffs[:20]:
        print("--", label)
        for o in out:
            print("   ", o[:300])
    return 1 if diffs else 0


if __name__ == "__main__":
    sys.exit(main())
