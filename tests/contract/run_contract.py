#!/usr/bin/env python3
"""Portman contract and fuzz tests from api/openapi.yaml, run by newman
against the real server (`make contract`).

1. Starts `colimpact serve` on a free port with a temporary cache (and
   --cors-origin http://localhost:3000, the Origin of the preflights).
2. Writes the contract for Portman into tests/contract/portman/: the same
   document with OpenAPI 3.0's boolean exclusiveMinimum / exclusiveMaximum
   written also in the numeric form, since Portman validates answers as
   JSON Schema draft 7 (it skips a schema with the boolean form: "schema is
   invalid: exclusiveMaximum must be number"); `minimum` / `maximum` stay,
   so the numeric form adds nothing the boolean one did not say.
3. Generates the collection with portman (tests/contract/portman-config.json:
   for every operation the contract tests status, content type, JSON body,
   schema and headers; for every operation fuzz variations that drop each
   required member and set each number below its minimum and above its
   maximum, each expected to be a 400 matching the Error schema).
4. The job operations' example ids stand for jobs this script submits
   before newman runs: GET /v1/jobs/{id} and its /result a small sweep
   waited for until done, DELETE /v1/jobs/{id} a finite element sweep of
   about a minute, still running when newman cancels it.  Each example id
   in the collection is replaced by the real one, so those operations
   answer their 200.
5. Drops the requests tool-limitations.json names under "tool" (Portman's
   limits, each with why), runs newman, and fails on any failed assertion
   except those tool-limitations.json names under "server" (findings
   against the server not fixed yet, each with the failure it must show).

Prints "N passed, N failed" (assertions) and exits 1 on a failure.
"""

import http.client
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
TOP = os.path.dirname(os.path.dirname(HERE))
BIN = os.path.abspath(os.environ.get("COLIMPACT_BIN") or os.path.join(TOP, "build", "colimpact"))
NODE_BIN = os.path.join(HERE, "node_modules", ".bin")
OUT = os.path.join(HERE, "portman")


def numeric_exclusive(node):
    """A copy with exclusiveMinimum: true / exclusiveMaximum: true also as
    the bound itself (draft 7), and the false ones dropped."""
    if isinstance(node, list):
        return [numeric_exclusive(x) for x in node]
    if not isinstance(node, dict):
        return node
    out = {k: numeric_exclusive(v) for k, v in node.items()}
    for ex, bound in (("exclusiveMinimum", "minimum"), ("exclusiveMaximum", "maximum")):
        if out.get(ex) is True:
            out[ex] = out[bound]
        elif out.get(ex) is False:
            del out[ex]
    return out


def start_server(db):
    # --cors-origin: the contract's OPTIONS operations are preflights from
    # its Origin parameter's example, granted only to a listed origin
    proc = subprocess.Popen([BIN, "serve", "--bind", "127.0.0.1", "--port", "0", "--db", db,
                             "--cors-origin", "http://localhost:3000"],
                            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    lines, found = [], {}
    ready = threading.Event()

    def read():
        for raw in proc.stderr:
            line = raw.decode("utf-8", "replace")
            lines.append(line)
            m = re.search(r"listening on http://([0-9.]+):([0-9]+)", line)
            if m and not found:
                found["url"] = "http://%s:%s" % (m.group(1), m.group(2))
                ready.set()
        ready.set()

    threading.Thread(target=read, daemon=True).start()
    if not ready.wait(15) or "url" not in found:
        proc.kill()
        sys.exit("colimpact serve did not start:\n" + "".join(lines))
    return proc, found["url"], lines


# The example ids of api/openapi.yaml's job operations -> the job each is
# replaced by: a small sweep, finished (the GETs); ~200 finite element
# solves of ~0.3 s, running (the DELETE cancels it).
SMALL_SWEEP = {"vary": "m", "values": [2, 4], "fixed": {"v": 1, "e": 0.01}}
LONG_SWEEP = {"vary": "v", "model": "fe", "values": [0.5 + k / 100 for k in range(200)],
              "fixed": {"m": 100, "e": 0.01, "eps_E": 1e-4}, "options": {"fe_elements": 64}}
JOB_EXAMPLES = {"00000000000000000000000000000a01": (SMALL_SWEEP, "done"),
                "00000000000000000000000000000d01": (LONG_SWEEP, "running")}


def job_in_state(url, sweep, want):
    """The id of sweep submitted as a job, once it is in state want."""
    host, port = url[len("http://"):].split(":")
    conn = http.client.HTTPConnection(host, int(port), timeout=30)
    body = json.dumps(dict(sweep, **{"async": True}))
    conn.request("POST", "/v1/sweep", body, {"Content-Type": "application/json"})
    r = conn.getresponse()
    doc = json.loads(r.read())
    if r.status != 202:
        sys.exit("a job for the contract's examples was refused: %d %r" % (r.status, doc))
    for _ in range(600):
        conn.request("GET", "/v1/jobs/" + doc["id"])
        state = json.loads(conn.getresponse().read())["state"]
        if state == want:
            conn.close()
            return doc["id"]
        if state not in ("queued", "running"):
            sys.exit("the contract's example job ended %s, not %s" % (state, want))
        time.sleep(0.1)
    sys.exit("the contract's example job was not %s within 60 s" % want)


def requests_of(items):
    for it in items:
        if "item" in it:
            yield from requests_of(it["item"])
        else:
            yield it


def drop(items, names):
    kept = []
    for it in items:
        if "item" in it:
            it = dict(it, item=drop(it["item"], names))
            if it["item"]:
                kept.append(it)
        elif it["name"] not in names:
            kept.append(it)
    return kept


def main():
    for tool in ("portman", "newman"):
        if not os.access(os.path.join(NODE_BIN, tool), os.X_OK):
            sys.exit("%s is not installed: run make contract-deps (npm ci in tests/contract)" % tool)
    if not os.access(BIN, os.X_OK):
        sys.exit("no executable %s (make build/colimpact)" % BIN)
    with open(os.path.join(HERE, "tool-limitations.json"), encoding="utf-8") as f:
        limits = json.load(f)
    tool = {x["name"]: x["why"] for x in limits["tool"]}
    server_known = {x["name"]: x for x in limits["server"]}

    os.makedirs(OUT, exist_ok=True)
    with open(os.path.join(TOP, "api", "openapi.yaml"), encoding="utf-8") as f:
        spec = numeric_exclusive(yaml.safe_load(f))
    spec_path = os.path.join(OUT, "openapi.json")
    with open(spec_path, "w", encoding="utf-8") as f:
        json.dump(spec, f, indent=1)

    tmp = tempfile.mkdtemp(prefix="colimpact-contract-")
    proc, url, log = start_server(os.path.join(tmp, "cache.db"))
    try:
        collection = os.path.join(OUT, "collection.json")
        gen = subprocess.run([os.path.join(NODE_BIN, "portman"), "-l", spec_path,
                              "-c", os.path.join(HERE, "portman-config.json"),
                              "-s", os.path.join(HERE, "postman-config.json"),
                              "-b", url, "-o", collection],
                             cwd=HERE, capture_output=True, text=True, timeout=300)
        print(gen.stdout[-3000:], gen.stderr[-3000:], sep="")
        if gen.returncode != 0 or "skipped" in gen.stdout + gen.stderr:
            sys.exit("portman failed or skipped a schema (see above)")
        with open(collection, encoding="utf-8") as f:
            text = f.read()
        for example, (sweep, want) in JOB_EXAMPLES.items():
            if example not in text:
                sys.exit("the collection has no job example id %s any more" % example)
            text = text.replace(example, job_in_state(url, sweep, want))
        doc = json.loads(text)
        names = {it["name"] for it in requests_of(doc["item"])}
        stale = sorted(set(tool) - names) + sorted(set(server_known) - names)
        if stale:
            sys.exit("tool-limitations.json names requests Portman no longer makes: %s" % stale)
        doc["item"] = drop(doc["item"], set(tool))
        filtered = os.path.join(OUT, "collection.run.json")
        with open(filtered, "w", encoding="utf-8") as f:
            json.dump(doc, f, indent=1)
        print("%d requests generated, %d dropped as Portman's limits (tool-limitations.json)" % (
            len(names), len(tool)))

        report = os.path.join(OUT, "newman.json")
        if os.path.exists(report):
            os.remove(report)
        t0 = time.monotonic()
        nm = subprocess.run([os.path.join(NODE_BIN, "newman"), "run", filtered, "--reporters", "cli,json",
                             "--reporter-json-export", report, "--timeout-request", "120000",
                             "--disable-unicode", "--color", "off"], cwd=HERE, timeout=1800)
        took = time.monotonic() - t0
        if not os.path.exists(report):
            sys.exit("newman wrote no report (exit %d)" % nm.returncode)
    finally:
        proc.send_signal(signal.SIGTERM)
        try:
            rc = proc.wait(30)
        except subprocess.TimeoutExpired:
            proc.kill()
            rc = "killed"
    if rc != 0:
        sys.exit("colimpact serve exited %r:\n%s" % (rc, "".join(log[-30:])))

    with open(report, encoding="utf-8") as f:
        run = json.load(f)["run"]
    total = run["stats"]["assertions"]["total"]
    failures = [(x["source"]["name"], x["error"]["message"]) for x in run["failures"]]
    failed_names = {n for n, _ in failures}
    unexpected = []
    for name, msg in failures:
        known = server_known.get(name)
        if not known or (known.get("fails_with") and known["fails_with"] not in msg
                         and "Schema is valid" not in msg and "satisfy schema" not in msg):
            unexpected.append((name, msg))
    fixed = sorted(set(server_known) - failed_names)
    print("\nnewman: %d requests in %.1f s, %d assertions" % (run["stats"]["requests"]["total"], took, total))
    for name in sorted(server_known):
        if name in failed_names:
            print("known server finding (tool-limitations.json): %s: %s" % (name, server_known[name]["why"]))
    for name in fixed:
        print("FIXED, remove it from tool-limitations.json: %s" % name)
    for name, msg in unexpected:
        print("FAILED: %s: %s" % (name, msg.splitlines()[0] if msg else msg))
    known_failed = len(failures) - len(unexpected)
    if known_failed:
        print("%d assertions failed as tool-limitations.json's server findings say" % known_failed)
    print("%d passed, %d failed" % (total - len(failures), len(unexpected)))
    return 1 if unexpected else 0


if __name__ == "__main__":
    sys.exit(main())
