#!/usr/bin/env python3
"""Record one build's answers for the before/after check of a refactoring.

    record.py BIN OUT.jsonl [COUNT] [SEED]

Runs BIN's command line on: every request in api/examples/ (solve, sweep,
regions, batch by file name), COUNT random solve requests (gen_requests.py,
one `batch` run), and COUNT/4 random sweep and COUNT/4 random region-map
requests (small grids and sub-boxes, so a map takes milliseconds, not
seconds), each through its own command.  Writes one JSON line per answer:
{"label", "status" (exit code), "answer"}.  Compare two recordings with
`compare.py record OLD.jsonl NEW.jsonl`.  Deterministic for a seed.
"""
import json
import os
import random
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
TOP = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import gen_requests  # noqa: E402


def sweep_request(rng):
    vary = rng.choice(["m", "v"])
    fixed = {"e": rng.choice([0, 0.001, 0.01, 0.05]), "alpha": rng.choice([0, 0, 0.02, 0.05])}
    if vary == "m":
        fixed["v"] = round(10 ** rng.uniform(-1, 0.8), 3)
        lo, hi = sorted([round(10 ** rng.uniform(-0.5, 2.5), 3) for _ in range(2)])
    else:
        fixed["m"] = round(10 ** rng.uniform(-0.5, 2.5), 3)
        lo, hi = sorted([round(10 ** rng.uniform(-1.2, 0.9), 3) for _ in range(2)])
    if lo == hi:
        hi = lo * 2
    if rng.random() < 0.5:
        values = {"from": lo, "to": hi, "points": rng.choice([3, 5, 8]), "log": rng.random() < 0.5}
    else:
        values = sorted({round(rng.uniform(lo, hi), 4) for _ in range(rng.choice([2, 4, 6]))})
    r = {"vary": vary, "values": values, "fixed": fixed,
         "model": rng.choice(["first_order", "first_order", "linear", "auto"])}
    if rng.random() < 0.1:
        r["fixed"]["e"] = -200  # out of range: an error answer
    return r


def regions_request(rng):
    m_lo = round(10 ** rng.uniform(-1, 1.5), 3)
    v_lo = round(10 ** rng.uniform(-1.3, 0.5), 3)
    r = {"e": rng.choice([0, 0.001, 0.01, 0.05]), "alpha": rng.choice([0, 0, 0.02]),
         "m_range": [m_lo, round(m_lo * 10 ** rng.uniform(0.5, 1.5), 3)],
         "v_range": [v_lo, round(v_lo * 10 ** rng.uniform(0.3, 1.0), 3)],
         "grid": [rng.choice([4, 6, 8]), rng.choice([4, 6, 8])],
         "tol_m": rng.choice([1e-3, 1e-2])}
    if rng.random() < 0.1:
        r["format"] = "svg"
    if rng.random() < 0.05:
        r["grid"] = [2, 2]  # out of range: an error answer
    return r


def run(bin_path, cmd, text):
    p = subprocess.run([bin_path, cmd, "-"], input=text.encode(), capture_output=True, timeout=600)
    return p.returncode, p.stdout.decode()


def main():
    bin_path, out_path = sys.argv[1], sys.argv[2]
    count = int(sys.argv[3]) if len(sys.argv) > 3 else 400
    seed = int(sys.argv[4]) if len(sys.argv) > 4 else 12
    rng = random.Random(seed)
    rows = []
    ex = os.path.join(TOP, "api", "examples")
    for name in sorted(os.listdir(ex)):
        cmd = next((c for c in ("sweep", "regions", "batch", "boundary", "design") if name.startswith(c)),
                   "solve")
        text = open(os.path.join(ex, name)).read()
        if name.endswith(".jsonl") or (cmd == "batch" and not name.endswith(".jsonl")):
            if name.endswith(".json"):
                continue  # batch.json is the HTTP form: the suite records it
        status, answer = run(bin_path, cmd, text)
        rows.append(("example " + name, status, answer))
    solves = "".join(json.dumps(gen_requests.request(rng)) + "\n" for _ in range(count))
    status, answer = run(bin_path, "batch", solves)
    for i, line in enumerate(answer.splitlines()):
        rows.append(("solve %d" % i, status, line))
    for i in range(count // 4):
        text = json.dumps(sweep_request(rng))
        status, answer = run(bin_path, "sweep", text)
        rows.append(("sweep %d %s" % (i, text), status, answer))
    for i in range(count // 4):
        text = json.dumps(regions_request(rng))
        status, answer = run(bin_path, "regions", text)
        rows.append(("regions %d %s" % (i, text), status, answer))
    with open(out_path, "w") as f:
        for label, status, answer in rows:
            f.write(json.dumps({"label": label, "status": status, "answer": answer}) + "\n")
    print("%d answers recorded in %s" % (len(rows), out_path))


if __name__ == "__main__":
    main()
