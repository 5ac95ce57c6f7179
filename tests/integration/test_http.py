"""Integration tests of `colimpact serve` over real HTTP (see conftest.py).

What is checked, against api/openapi.yaml:
examples and the bad-request catalogue, 404/405/413/422/503 for real, the
SQLite cache (hits byte for byte, canonical keys, model-version change,
kill -9, corrupt file), parallel keep-alive clients against the command
line's answers, the request log, and a graceful SIGTERM / SIGINT.
"""

import collections
import concurrent.futures
import datetime
import glob
import itertools
import json
import math
import os
import re
import signal
import socket
import sqlite3
import subprocess
import threading
import time

import pytest

from conftest import BIN, TOP, check_json, cli_solve, send, top_path

SOLVE = "/v1/solve"
JSON_HEADERS = {"Content-Type": "application/json"}
MIB = 1024 * 1024

# Distinct parameters for every solve that must miss the cache.
_unique = itertools.count(1)


def uniq():
    return next(_unique)


# A solve that takes about 0.7 s alone on this VM (1.7 million adaptive steps
# to tau = 1e6); k makes it distinct (and so uncached).
def slow_body(k):
    return json.dumps(
        {
            "model": "first_order",
            "params": {"m": 30 + k * 1e-6, "v": 3, "e": 0.01},
            "options": {
                "integrator": "adaptive",
                "tolerance": 1e-12,
                "tau_end": 1000000,
                "max_steps": 20000000,
                "history": 0,
            },
        }
    )


def strip_volatile(doc):
    """A solve response without what may differ between two computations of
    the same request: cost.compute_ms and cached."""
    doc = json.loads(json.dumps(doc))
    doc.pop("cached", None)
    if isinstance(doc.get("cost"), dict):
        doc["cost"].pop("compute_ms", None)
    return doc


def expect_error(contract, reply, status, code=None, field=None, path=SOLVE, method="post"):
    """reply is a JSON error object with that status (and code, field),
    valid against the contract's schema for it (or, when the contract does
    not document that status for that path, e.g. an unknown path, against
    its Error schema)."""
    assert reply.status == status, "expected %d, got %r" % (status, reply)
    doc = check_json(reply)
    schema = contract.response_schema(path, method, status) or contract.schema_of("Error")
    errs = contract.errors(schema, doc)
    assert not errs, "%d answer does not match the contract: %s\n%s" % (status, errs, doc)
    err = doc["error"]
    if code is not None:
        assert err["code"] == code, "code %r, expected %r (%s)" % (err["code"], code, err["message"])
    if field is not None:
        assert err["field"] == field, "field %r, expected %r (%s)" % (
            err["field"],
            field,
            err["message"],
        )
    return err


def documented(contract, path, method, status):
    schema = contract.response_schema(path, method, status)
    assert schema, "api/openapi.yaml documents no JSON answer for %s %s %d" % (method, path, status)
    return schema


def expect_solved(contract, reply):
    assert reply.status == 200, reply
    doc = check_json(reply)
    errs = contract.errors(documented(contract, SOLVE, "post", 200), doc)
    assert not errs, "solve response does not match the contract: %s" % errs[:10]
    return doc


def assert_hit_of(miss, hit):
    """hit is the cache's answer to the request that miss computed: X-Cache
    headers, and the bodies identical byte for byte but for "cached"."""
    assert miss.status == 200 and hit.status == 200, (miss, hit)
    assert miss.header("X-Cache") == "miss", "first answer X-Cache %r" % miss.header("X-Cache")
    assert hit.header("X-Cache") == "hit", "repeated answer X-Cache %r" % hit.header("X-Cache")
    assert miss.body.count(b'"cached":false') == 1, miss.body[-200:]
    assert b'"cached":true' not in miss.body
    expected = miss.body.replace(b'"cached":false', b'"cached":true')
    assert hit.body == expected, "hit body differs from the miss body:\n%s\n%s" % (
        miss.body[:400],
        hit.body[:400],
    )


# ---------------------------------------------------------------------------
# Plain endpoints


def test_healthz(server, contract):
    r = server.request("GET", "/healthz")
    assert r.status == 200
    assert check_json(r) == {"status": "ok"}
    assert contract.errors(documented(contract, "/healthz", "get", 200), r.json()) == []
    assert r.version == 11


def test_version(server, contract):
    r = server.request("GET", "/v1/version")
    assert r.status == 200
    doc = check_json(r)
    assert contract.errors(documented(contract, "/v1/version", "get", 200), doc) == []
    out = subprocess.run([BIN, "--version"], capture_output=True, check=True, text=True).stdout
    m = re.fullmatch(r"colimpact (\S+) \(models (.*)\)\n", out)
    assert m, out
    assert doc["service"] == m.group(1)
    assert isinstance(doc["models"], dict)
    assert set(m.group(2).split(", ")) <= set(doc["models"].values()), doc


# ---------------------------------------------------------------------------
# The contract: examples and the bad-request catalogue

EXAMPLES = sorted(glob.glob(top_path("api", "examples", "solve_*.json")))


def test_examples_exist():
    assert len(EXAMPLES) >= 5, EXAMPLES


@pytest.mark.parametrize("path", EXAMPLES, ids=[os.path.basename(p) for p in EXAMPLES])
def test_example_solves(server, contract, path):
    with open(path, "rb") as f:
        body = f.read()
    r = server.request("POST", SOLVE, body, JSON_HEADERS)
    doc = expect_solved(contract, r)
    assert r.header("X-Cache") in ("hit", "miss")
    assert doc["cached"] is (r.header("X-Cache") == "hit")
    status, ref = cli_solve(body.decode("utf-8"))
    assert status == 0
    assert strip_volatile(doc) == strip_volatile(ref), "HTTP and command line differ for %s" % path


with open(top_path("tests", "data", "bad_requests.json"), encoding="utf-8") as _f:
    CATALOGUE = json.load(_f)


def test_catalogue_loaded():
    assert len(CATALOGUE) >= 35


@pytest.mark.parametrize("entry", CATALOGUE, ids=[e["name"] for e in CATALOGUE])
def test_bad_request(server, contract, entry):
    status = 413 if entry.get("code") == "too_large" else 400
    body = entry["request"].encode("utf-8")
    r = server.request("POST", SOLVE, body, JSON_HEADERS)
    expect_error(contract, r, status, entry.get("code"), entry["field"])


def test_unanswerable_is_422(server, contract):
    r = server.solve({"model": "fe", "params": {"m": 6, "v": 1, "e": 0.01, "alpha": 0.05,
                                                 "eps_E": 1e-3}, "options": {"fe_scene": 1}})
    expect_error(contract, r, 422, "not_implemented", "params.alpha")
    r = server.solve({"model": "first_order", "params": {"m": 6, "v": 1.25, "e": 0.01}, "options": {"step": 5}})
    expect_error(contract, r, 422, "unstable_step", "options.step")
    r = server.solve({"model": "first_order", "params": {"m": 6, "v": 1.5, "e": 0.01}, "options": {"max_steps": 10}})
    expect_error(contract, r, 422, "limit_exceeded", "options.max_steps")


def test_schema_translation_can_fail(server, contract):
    """The validator really checks: a mutilated answer is refused, and a
    null tau_deformation (nullable: true) is accepted."""
    r = server.solve({"model": "first_order", "params": {"m": 6, "v": 1, "e": 0.02}, "options": {"history": 0}})
    doc = expect_solved(contract, r)
    schema = documented(contract, SOLVE, "post", 200)
    ok = dict(doc, tau_deformation=None)
    assert contract.errors(schema, ok) == []
    for bad in (
        {k: v for k, v in doc.items() if k != "cr"},
        dict(doc, region="elastic"),
        dict(doc, cached="no"),
        dict(doc, contacts=[{"start": 0}]),
    ):
        assert contract.errors(schema, bad), "the schema accepted a broken answer"
    assert contract.errors(contract.schema_of("Error"), {"error": {"code": "bad_json"}})


# ---------------------------------------------------------------------------
# 404, 405, 413


@pytest.mark.parametrize(
    "method,path",
    [("GET", "/"), ("GET", "/nope"), ("POST", "/v1/nope"), ("GET", "/v1/solve/extra"), ("GET", "/healthz/x")],
)
def test_unknown_path_404(server, contract, method, path):
    body = b"{}" if method == "POST" else None
    r = server.request(method, path, body, JSON_HEADERS if body else None)
    expect_error(contract, r, 404, "not_found", path=path, method=method)


@pytest.mark.parametrize(
    "method,path,allowed",
    [
        ("GET", "/v1/solve", "POST"),
        ("PUT", "/v1/solve", "POST"),
        ("DELETE", "/v1/solve", "POST"),
        ("POST", "/healthz", "GET"),
        ("POST", "/v1/version", "GET"),
    ],
)
def test_wrong_method_405(server, contract, method, path, allowed):
    body = b"{}" if method in ("POST", "PUT") else None
    r = server.request(method, path, body, JSON_HEADERS if body else None)
    expect_error(contract, r, 405, "method_not_allowed", path=path, method=method)
    allow = r.header("Allow")
    assert allow, "405 without an Allow header"
    assert allowed in [a.strip() for a in allow.split(",")], "Allow: %s" % allow


def raw_exchange(server, head, body=b"", timeout=20):
    """Send head (+ body) on a raw socket and read the answer up to the end
    of its body (Content-Length) or the close.  Returns (status, headers
    dict with lower-case names, body bytes, seconds)."""
    t0 = time.monotonic()
    s = socket.create_connection((server.host, server.port), timeout=timeout)
    try:
        s.sendall(head)
        if body:
            try:
                s.sendall(body)
            except (BrokenPipeError, ConnectionResetError):
                pass  # the server answered early and closed: read what it said
        data = b""
        while b"\r\n\r\n" not in data:
            chunk = s.recv(65536)
            if not chunk:
                break
            data += chunk
        head_end = data.find(b"\r\n\r\n")
        assert head_end >= 0, "no complete answer: %r" % data[:300]
        lines = data[:head_end].decode("latin-1").split("\r\n")
        status = int(lines[0].split()[1])
        headers = {}
        for l in lines[1:]:
            k, _, v = l.partition(":")
            headers[k.strip().lower()] = v.strip()
        rest = data[head_end + 4 :]
        n = int(headers.get("content-length", "-1"))
        while n < 0 or len(rest) < n:
            chunk = s.recv(65536)
            if not chunk:
                break
            rest += chunk
        return status, headers, rest if n < 0 else rest[:n], time.monotonic() - t0
    finally:
        s.close()


class _Raw:
    """A raw answer dressed as a Reply for check_json / expect_error."""

    def __init__(self, status, headers, body):
        self.status, self.body = status, body
        self._h = headers

    def header(self, name):
        return self._h.get(name.lower())

    def json(self):
        return json.loads(self.body.decode("utf-8"))

    def __repr__(self):
        return "<Raw %s %r>" % (self.status, self.body[:300])


def test_too_large_refused_on_arrival(server, contract):
    """Content-Length above 1 MiB is refused without waiting for the body:
    the body is never sent, and the 413 must come anyway."""
    head = (
        "POST /v1/solve HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
        "Content-Length: %d\r\n\r\n" % (MIB + 1)
    ).encode()
    status, headers, body, secs = raw_exchange(server, head, timeout=20)
    expect_error(contract, _Raw(status, headers, body), 413, "too_large", "body")


def test_too_large_body_sent(server, contract):
    """1 MiB + 1 bytes actually sent: 413 (the connection may close)."""
    body = padded(MIB + 1)
    head = (
        "POST /v1/solve HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
        "Content-Length: %d\r\n\r\n" % len(body)
    ).encode()
    status, headers, rbody, _ = raw_exchange(server, head, body)
    expect_error(contract, _Raw(status, headers, rbody), 413, "too_large", "body")


def test_too_large_chunked(server, contract):
    """No Content-Length (chunked): the body counted as it arrives is
    refused past 1 MiB, in one chunk or in many; exactly 1 MiB passes."""
    head = (
        b"POST /v1/solve HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
        b"Transfer-Encoding: chunked\r\n\r\n"
    )

    def chunked(body, piece):
        out = [b"%x\r\n%s\r\n" % (len(body[i : i + piece]), body[i : i + piece]) for i in range(0, len(body), piece)]
        return b"".join(out) + b"0\r\n\r\n"

    for body, piece in ((padded(MIB + 1), MIB + 1), (padded(MIB + 1000), 4096)):
        status, headers, rbody, _ = raw_exchange(server, head, chunked(body, piece))
        expect_error(contract, _Raw(status, headers, rbody), 413, "too_large", "body")
    status, headers, rbody, _ = raw_exchange(server, head, chunked(padded(MIB, 6.0 + uniq() * 1e-9), 65536))
    assert status == 200, rbody[:300]


def padded(n, m=6.0625):
    req = b'{"model":"linear","params":{"m":%r,"v":1}}' % m
    return req + b" " * (n - len(req))


def test_exactly_one_mib_accepted(server, contract):
    r = server.request("POST", SOLVE, padded(MIB, 6.0 + uniq() * 1e-9), JSON_HEADERS)
    expect_solved(contract, r)


# ---------------------------------------------------------------------------
# 503


def start_request(s, body):
    """Send a solve on a new connection from a thread; returns (thread,
    result dict with 'reply' or 'error')."""
    out = {}

    def run():
        try:
            out["reply"] = s.request("POST", SOLVE, body, JSON_HEADERS)
        except Exception as e:  # reported by the caller
            out["error"] = e

    t = threading.Thread(target=run)
    t.start()
    return t, out


def test_overload_503(make_server, contract):
    """Two slow solves at once with one long-lane worker and no waiting
    place (--long-threads 1 --long-queue 0): the second is refused at once
    with 503 and Retry-After, while the first is answered.  A slow solve is
    long work (estimated above --short-lane-ms), so the cap that applies is
    the long lane's, wherever libmicrohttpd puts the connection."""
    s = make_server(["--threads", "2", "--long-threads", "1", "--long-queue", "0"])
    # The slow solve must really be slow, else the test proves nothing.
    t0 = time.monotonic()
    r = s.request("POST", SOLVE, slow_body(uniq()).encode(), JSON_HEADERS)
    alone = time.monotonic() - t0
    assert r.status == 200, r
    assert alone >= 0.3, "the slow solve took only %.3f s: make it slower" % alone

    t1, first = start_request(s, slow_body(uniq()).encode())
    time.sleep(0.15)
    assert t1.is_alive(), "the first slow solve is already done"
    t2, second = start_request(s, slow_body(uniq()).encode())
    t2.join(60)
    t1.join(60)
    assert "error" not in first and "error" not in second, (first, second)
    a, b = first["reply"], second["reply"]
    assert (a.status, b.status) == (200, 503), "two slow solves at once with --max-inflight 1 gave %d, %d" % (
        a.status,
        b.status,
    )
    expect_solved(contract, a)
    expect_error(contract, b, 503, "overloaded")
    ra = b.header("Retry-After")
    assert ra, "503 without Retry-After"
    # The contract: Retry-After is an integer (seconds).
    assert re.fullmatch(r"[0-9]+", ra.strip()), "Retry-After: %r" % ra
    # Overload passes: the server answers again, and solves.
    assert s.request("GET", "/healthz").status == 200
    assert s.solve({"params": {"m": 6.75, "v": 1}, "options": {"history": 0}}).status == 200


# ---------------------------------------------------------------------------
# The cache


def test_repeat_is_hit(server, contract):
    body = {"model": "first_order", "params": {"m": 5 + uniq() * 1e-3, "v": 1.1, "e": 0.01}}
    miss = server.solve(body)
    doc = expect_solved(contract, miss)
    assert doc["cached"] is False
    hit = server.solve(body)
    assert_hit_of(miss, hit)
    assert check_json(hit)["cached"] is True
    again = server.solve(body)
    assert again.body == hit.body and again.header("X-Cache") == "hit"


def test_canonical_variants_hit(make_server):
    s = make_server()
    # The brief's pair.
    a = s.solve('{"params":{"v":1,"m":6}}')
    b = s.solve('{"params":{"m":6.0,"v":1e0}}')
    assert_hit_of(a, b)
    # Key order, spacing, number spelling, defaults written out.
    base = s.solve('{"params":{"m":7.125,"v":1.5,"e":0.01}}')
    variants = [
        '{"params":{"v":1.5e0,"e":1e-2,"m":7.1250}}',
        ' {\n  "params" : { "e" : 0.010 , "m" : 712.5e-2 , "v" : 15E-1 }\n}\n',
        '{"options":{"history":400},"model":"auto",'
        '"params":{"e":0.01,"alpha":0,"N":1e0,"m":7.125,"v":1.5}}',
        '{"params":{"m":7.125,"v":1.5,"e":0.01,"alpha":0.0,"N":1.0,"eps_E":0}}',
    ]
    for v in variants:
        assert_hit_of(base, s.solve(v))
    # A different double (one ulp away) is a different question.
    other = s.solve('{"params":{"m":7.125000000000001,"v":1.5,"e":0.01}}')
    assert other.status == 200 and other.header("X-Cache") == "miss", other.header("X-Cache")
    # And so is a different option.
    other = s.solve('{"params":{"m":7.125,"v":1.5,"e":0.01},"options":{"history":399}}')
    assert other.status == 200 and other.header("X-Cache") == "miss"


def db_rows(path):
    """(key, stored body) of every row, oldest first (bodies may be zstd frames)."""
    con = sqlite3.connect(path)
    try:
        return con.execute("SELECT key, body FROM results ORDER BY id").fetchall()
    finally:
        con.close()


def db_value(path, sql, args=()):
    con = sqlite3.connect(path)
    try:
        return con.execute(sql, args).fetchone()[0]
    finally:
        con.close()


def wait_db(path, sql, pred, timeout=10.0):
    """Polls sql's one value until pred holds (the writer thread commits
    after the answer is sent); returns the last value."""
    deadline = time.monotonic() + timeout
    while True:
        v = db_value(path, sql)
        if pred(v) or time.monotonic() > deadline:
            return v
        time.sleep(0.01)


def test_model_version_change_misses(make_server, tmp_path):
    db = str(tmp_path / "versions.db")
    body = {"model": "first_order", "params": {"m": 6.5, "v": 0.9, "e": 0.01}, "options": {"history": 10}}

    s = make_server(db=db)
    miss = s.solve(body)
    assert_hit_of(miss, s.solve(body))
    s.stop_and_check()

    con = sqlite3.connect(db)
    cols = [(r[1], r[2].upper(), r[3], r[5]) for r in con.execute("PRAGMA table_info(results)")]
    con.close()
    # Schema version 2: the small columns first, then key and the stored body.
    assert cols == [
        ("id", "INTEGER", 0, 1),
        ("created", "INTEGER", 1, 0),
        ("size", "INTEGER", 1, 0),
        ("enc", "INTEGER", 1, 0),
        ("key", "TEXT", 1, 0),
        ("body", "BLOB", 1, 0),
    ], cols
    rows = db_rows(db)
    assert len(rows) == 1, rows
    key = rows[0][0]
    fo = miss.json()["versions"]["model"]
    assert fo.startswith("fo-") and fo in key, "the key does not carry the model version: %s" % key

    # Without a version change the restarted server hits.
    s = make_server(db=db)
    assert_hit_of(miss, s.solve(body))
    s.stop_and_check()

    # "New model version": the stored keys name fo-0; the request misses.
    con = sqlite3.connect(db)
    with con:
        n = con.execute("UPDATE results SET key = replace(key, ?, 'fo-0')", (fo,)).rowcount
    con.close()
    assert n == 1
    s = make_server(db=db)
    r = s.solve(body)
    assert r.status == 200 and r.header("X-Cache") == "miss", r.header("X-Cache")
    assert strip_volatile(r.json()) == strip_volatile(miss.json())
    assert s.solve(body).header("X-Cache") == "hit"
    s.stop_and_check()
    assert len(db_rows(db)) == 2


KILL_ROUNDS = 20
KILL_QUEUE = 64  # --cache-queue: what one kill -9 may lose, at most (plus drops)


def kill9_body(r, k):
    """Round r's k-th write: distinct everywhere; every 4th has the default
    400-sample history (a 47 KB answer), the others 20 samples."""
    b = {"params": {"m": 40 + r + k * 1e-3, "v": 0.7, "e": 0.02}}
    if k % 4:
        b["options"] = {"history": 20}
    return b


def kill9_load(s, r, seconds):
    """Two clients writing distinct solves until s is killed after `seconds`.
    Returns (acknowledged [(body, reply)], sent but unanswered [body])."""
    stop = threading.Event()
    lock = threading.Lock()
    acked, unanswered = [], []
    counter = itertools.count()

    def client():
        while not stop.is_set():
            k = next(counter)
            b = kill9_body(r, k)
            try:
                reply = s.solve(b, timeout=5)
            except Exception:
                with lock:
                    unanswered.append(b)
                return
            with lock:
                if reply.status == 200:
                    acked.append((b, reply))
                else:
                    unanswered.append(b)

    threads = [threading.Thread(target=client) for _ in range(2)]
    for t in threads:
        t.start()
    time.sleep(seconds)
    s.kill9()
    stop.set()
    for t in threads:
        t.join(10)
    return acked, unanswered


def test_kill9_keeps_cache(make_server, tmp_path):
    """Answers stored before a crash survive it; then KILL_ROUNDS rounds of
    write load, kill -9 and restart: after each kill the file passes
    integrity_check, every row in it is an answer that hits and equals the
    first answer and the command line's (but for cost.compute_ms and
    cached), and the acknowledged answers missing are at most what was
    queued (--cache-queue) plus the writes dropped (logged
    miss(write-failed)).  The writer commits asynchronously, so an answer
    acknowledged just before the kill may be missing: that is the bound."""
    db = str(tmp_path / "crash.db")
    bodies = [
        {"model": "first_order", "params": {"m": 3 + i * 0.25, "v": 1.2, "e": 0.01}, "options": {"history": 20}}
        for i in range(8)
    ]
    args = ["--cache-queue", str(KILL_QUEUE), "--threads", "2"]
    s = make_server(args, db=db)
    misses = []
    for b in bodies:
        m = s.solve(b)
        assert m.status == 200 and m.header("X-Cache") == "miss"
        misses.append(m)
    for m, b in zip(misses, bodies):  # stored: answered from the cache
        assert_hit_of(m, s.solve(b))
    assert wait_db(db, "SELECT count(*) FROM results", lambda v: v == len(bodies)) == len(bodies)

    everything = []  # (body, first reply) of every row found, for the reference check
    rows_before = len(bodies)
    for r in range(KILL_ROUNDS):
        mark = s.mark()
        acked, unanswered = kill9_load(s, r, 0.25 + 0.02 * (r % 5))
        dropped = sum(1 for l in s.log_lines(mark) if "/v1/solve 200" in l and "write-failed" in l)
        assert acked, "round %d: no answer before the kill" % r
        con = sqlite3.connect(db)
        try:
            assert con.execute("PRAGMA integrity_check").fetchall() == [("ok",)], "round %d" % r
            rows_after = con.execute("SELECT count(*) FROM results").fetchone()[0]
        finally:
            con.close()

        s = make_server(args, db=db)
        assert "corrupt" not in s.stderr_text(), s.stderr_text()
        found = missing = 0
        for b, first in acked:
            again = s.solve(b)
            assert again.status == 200
            if again.header("X-Cache") == "hit":
                assert_hit_of(first, again)
                everything.append((b, first))
                found += 1
            else:
                missing += 1
        # Unanswered requests may have been stored before the kill too.
        found_unanswered = sum(1 for b in unanswered if s.solve(b).header("X-Cache") == "hit")
        assert rows_after - rows_before == found + found_unanswered, (
            "round %d: %d new rows in the file, %d of them answers asked for"
            % (r, rows_after - rows_before, found + found_unanswered))
        print("kill -9 round %d: %d acknowledged, %d lost, %d dropped, %d unanswered (%d stored)"
              % (r, len(acked), missing, dropped, len(unanswered), found_unanswered))
        assert missing <= KILL_QUEUE + dropped, "round %d: %d acknowledged answers lost (queue %d, %d dropped)" % (
            r, missing, KILL_QUEUE, dropped)
        # The re-asked misses are stored now: wait for them before the next round.
        expect = rows_after + missing + (len(unanswered) - found_unanswered)
        rows_before = wait_db(db, "SELECT count(*) FROM results", lambda v: v == expect)
        assert rows_before == expect, "round %d: %d rows, expected %d" % (r, rows_before, expect)

    for m, b in zip(misses, bodies):
        assert_hit_of(m, s.solve(b))
    s.stop_and_check()
    # Every row found is the command line's answer (one batch run for all).
    lines = "\n".join(json.dumps(b) for b, _ in everything) + "\n"
    ref = subprocess.run([BIN, "batch"], input=lines.encode(), capture_output=True, cwd=TOP, timeout=300)
    assert ref.returncode == 0, ref.stderr[:300]
    refs = [json.loads(l) for l in ref.stdout.decode().splitlines()]
    assert len(refs) == len(everything)
    for (b, first), want in zip(everything, refs):
        assert strip_volatile(first.json()) == strip_volatile(want), b
    assert len(everything) >= KILL_ROUNDS, "only %d rows checked" % len(everything)


def test_cache_rows_bound(make_server, tmp_path):
    """--cache-rows 3: at most 3 rows, the oldest evicted."""
    db = str(tmp_path / "bounded.db")
    s = make_server(["--cache-rows", "3"], db=db)
    bodies = [{"params": {"m": 11 + i, "v": 1, "e": 0.01}, "options": {"history": 0}} for i in range(5)]
    for b in bodies:
        assert s.solve(b).header("X-Cache") == "miss"
    # Eviction happens when the writer commits: until then a queued answer
    # still hits.  Wait for the fifth row (ids count from 1 in a new file).
    assert wait_db(db, "SELECT max(id) FROM results", lambda v: v == 5) == 5
    assert s.solve(bodies[-1]).header("X-Cache") == "hit"
    assert s.solve(bodies[0]).header("X-Cache") == "miss", "the oldest row was not evicted"
    s.stop_and_check()
    assert len(db_rows(db)) <= 3


def make_corrupt_sqlite(path):
    """A real SQLite file with the results table, several pages overwritten."""
    con = sqlite3.connect(path)
    with con:
        con.execute(
            "CREATE TABLE results(id INTEGER PRIMARY KEY, key TEXT NOT NULL UNIQUE,"
            " body BLOB NOT NULL, created INTEGER NOT NULL)"
        )
        con.executemany(
            "INSERT INTO results(key, body, created) VALUES (?, ?, 0)",
            [("key%d" % i, b"x" * 1500) for i in range(300)],
        )
    con.close()
    page = 4096
    with open(path, "r+b") as f:
        f.seek(2 * page)
        f.write(b"\xa5" * (6 * page))
    con = sqlite3.connect(path)
    try:
        bad = con.execute("PRAGMA integrity_check").fetchall() != [("ok",)]
    except sqlite3.DatabaseError:
        bad = True
    finally:
        con.close()
    assert bad, "the test failed to corrupt its database"


@pytest.mark.parametrize("kind", ["garbage", "corrupt_sqlite", "empty_file"])
def test_bad_db_file_replaced(make_server, tmp_path, contract, kind):
    db = str(tmp_path / "bad.db")
    if kind == "garbage":
        with open(db, "wb") as f:
            f.write(b"this is not an SQLite database\n" * 500)
    elif kind == "corrupt_sqlite":
        make_corrupt_sqlite(db)
    else:
        open(db, "wb").close()
    with open(db, "rb") as f:
        original = f.read()

    s = make_server(db=db)
    if kind != "empty_file":  # an empty file is a valid empty database
        head = s.stderr_text().split("listening on")[0]
        assert re.search(r"corrupt|warn|not a database|malformed", head, re.I), (
            "no warning on stderr about the bad database: %r" % head
        )
        assert os.path.exists(db + ".corrupt"), "the bad file was not moved to <db>.corrupt"
        with open(db + ".corrupt", "rb") as f:
            assert f.read() == original, "<db>.corrupt is not the original file"
    body = {"params": {"m": 9.5, "v": 0.8, "e": 0.01}, "options": {"history": 0}}
    miss = s.solve(body)
    expect_solved(contract, miss)
    assert_hit_of(miss, s.solve(body))
    s.stop_and_check()
    con = sqlite3.connect(db)
    try:
        assert con.execute("PRAGMA integrity_check").fetchall() == [("ok",)]
        assert con.execute("SELECT count(*) FROM results").fetchone()[0] == 1
    finally:
        con.close()


# ---------------------------------------------------------------------------
# Parallel keep-alive clients


def parallel_body(c, j):
    i = c * 25 + j
    m = 2 + i * 0.05
    v = 0.5 + (j % 7) * 0.3
    kind = j % 5
    if kind == 0:
        return {"model": "linear", "params": {"m": m, "v": v}}
    if kind == 1:
        return {"model": "first_order", "params": {"m": m, "v": v, "e": 0.01}, "options": {"history": 0}}
    if kind == 2:  # default history: 400 samples, a larger body
        return {"params": {"m": m, "v": v, "e": -0.02}}
    if kind == 3:
        return {"model": "first_order", "params": {"m": m, "v": v, "e": 0.01, "alpha": 0.02}, "options": {"history": 50}}
    return {
        "physical": {"E": 7e10, "rho": 2700, "A": 1e-4, "r": 0.01, "L": 1, "mass": 2 + i * 0.1, "v0": 5, "imperfection": 1e-4},
        "options": {"history": 30},
    }


def test_parallel_keepalive_clients(make_server, contract):
    clients, per_client = 8, 25
    s = make_server(["--threads", "2"])
    results = {}
    failures = []

    def client(c):
        conn = s.connection(timeout=120)
        ports = set()
        try:
            for j in range(per_client):
                body = json.dumps(parallel_body(c, j)).encode()
                r = send(conn, "POST", SOLVE, body, JSON_HEADERS)
                ports.add(conn.sock.getsockname()[1] if conn.sock else None)
                results[(c, j)] = r
        except Exception as e:
            failures.append("client %d: %r" % (c, e))
        finally:
            conn.close()
        if len(ports) != 1 or None in ports:
            failures.append("client %d: keep-alive broken, local ports %s" % (c, sorted(map(str, ports))))

    threads = [threading.Thread(target=client, args=(c,)) for c in range(clients)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(120)
    assert not failures, failures
    assert len(results) == clients * per_client

    code_of = {0: 200, 2: 400, 1: 422}
    keys = sorted(results)
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        refs = dict(zip(keys, pool.map(lambda k: cli_solve(parallel_body(*k)), keys)))
    for (c, j), r in sorted(results.items()):
        status, ref = refs[(c, j)]
        assert r.version == 11
        assert (r.header("Connection") or "").lower() != "close"
        doc = check_json(r)
        assert r.status == code_of[status], "client %d request %d: HTTP %d, command line exit %d: %s" % (
            c, j, r.status, status, r.body[:300])
        if r.status == 200:
            assert r.header("X-Cache") == "miss"
            assert doc["cached"] is False
            assert strip_volatile(doc) == strip_volatile(ref), "client %d request %d differs from the command line" % (c, j)
        else:
            assert doc == ref
    solved = sum(1 for r in results.values() if r.status == 200)
    assert solved >= clients * per_client * 0.9, "only %d of the parallel requests solved" % solved


def test_keepalive_sequence(server):
    """One connection, several answers, one socket."""
    conn = server.connection()
    try:
        ports = set()
        for method, path, body in [
            ("GET", "/healthz", None),
            ("POST", SOLVE, json.dumps({"params": {"m": 4 + uniq() * 1e-3, "v": 1}}).encode()),
            ("GET", "/v1/version", None),
            ("POST", SOLVE, b'{"params":{"m":6,"v":1,"e":0.01},"options":{"history":0}}'),
            ("GET", "/healthz", None),
        ]:
            r = send(conn, method, path, body, JSON_HEADERS if body else None)
            assert r.status == 200 and r.version == 11, r
            ports.add(conn.sock.getsockname()[1] if conn.sock else None)
        assert len(ports) == 1 and None not in ports, "the connection was not kept alive"
    finally:
        conn.close()


def test_keepalive_after_errors(server):
    """Error answers do not close the connection either (413 may)."""
    conn = server.connection()
    try:
        ports = set()
        for method, path, body, status in [
            ("POST", SOLVE, b'{"params":{"m":0,"v":1}}', 400),
            ("GET", "/nope", None, 404),
            ("GET", SOLVE, None, 405),
            ("POST", "/v1/regions", b'{"grid":[1,1]}', 400),
            ("POST", SOLVE, b'{"model":"first_order","params":{"m":6,"v":1},"options":{"max_steps":5}}', 422),
            ("GET", "/healthz", None, 200),
        ]:
            r = send(conn, method, path, body, JSON_HEADERS if body else None)
            assert r.status == status, (method, path, r)
            check_json(r)
            ports.add(conn.sock.getsockname()[1] if conn.sock else None)
        assert len(ports) == 1 and None not in ports, "the connection was not kept alive"
    finally:
        conn.close()


# ---------------------------------------------------------------------------
# The request log

LOG_RE = re.compile(
    r"(?P<time>\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z) (?P<client>\S+) "
    r"(?P<method>[A-Z]+) (?P<path>/\S*) (?P<status>\d{3}) (?P<bytes>\d+) (?P<ms>\d+(?:\.\d+)?)ms "
    r"(?P<cache>hit|miss|-) (?P<model>\S+) (?P<id>[!-~]{1,128})"
)


def test_log_lines(make_server):
    s = make_server()
    since = s.mark()
    body = b'{"params":{"m":8.25,"v":1,"e":0.01},"options":{"history":0}}'
    s.request("GET", "/healthz")
    s.request("POST", SOLVE, body, JSON_HEADERS)
    s.request("POST", SOLVE, body, JSON_HEADERS)
    s.request("POST", SOLVE, b'{"params":{"m":0,"v":1}}', JSON_HEADERS)
    s.request("GET", "/nope")
    s.request("GET", SOLVE)
    expected = collections.Counter(
        [
            ("GET", "/healthz", "200", "-"),
            ("POST", SOLVE, "200", "miss"),
            ("POST", SOLVE, "200", "hit"),
            ("POST", SOLVE, "400", "-"),
            ("GET", "/nope", "404", "-"),
            ("GET", SOLVE, "405", "-"),
        ]
    )
    s.wait_lines(lambda l: True, len(expected), since)
    time.sleep(0.2)  # a stray extra line would show up now
    lines = s.log_lines(since)
    got = collections.Counter()
    before = datetime.datetime.now(datetime.timezone.utc) - datetime.timedelta(minutes=10)
    for line in lines:
        m = LOG_RE.fullmatch(line)
        assert m, ("log line not in the format '<ISO time> <client> <METHOD> <target> <status> "
                   "<bytes> <ms>ms <hit|miss|-> <model> <id>': %r" % line)
        t = datetime.datetime.fromisoformat(m.group("time").replace(",", ".").replace("Z", "+00:00"))
        if t.tzinfo is None:
            t = t.astimezone()  # local time
        assert before < t < datetime.datetime.now(datetime.timezone.utc) + datetime.timedelta(minutes=10), line
        assert float(m.group("ms")) >= 0
        got[(m.group("method"), m.group("path"), m.group("status"), m.group("cache"))] += 1
    assert got == expected, "log lines:\n%s" % "\n".join(lines)


# ---------------------------------------------------------------------------
# Graceful stop


def test_stop_closes_database(make_server, tmp_path):
    """SIGTERM on an idle server: exit 0 and the database closed (the last
    connection's close checkpoints the WAL and removes it)."""
    db = str(tmp_path / "close.db")
    s = make_server(db=db)
    assert s.solve({"params": {"m": 2.5, "v": 1}, "options": {"history": 0}}).status == 200
    idle = s.connection()  # an idle keep-alive connection must not hold the stop
    assert send(idle, "GET", "/healthz").status == 200
    s.stop_and_check()
    idle.close()
    assert not os.path.exists(db + "-wal") or os.path.getsize(db + "-wal") == 0, "WAL left behind"
    assert len(db_rows(db)) == 1


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT], ids=["SIGTERM", "SIGINT"])
def test_signal_lets_inflight_finish(make_server, contract, sig):
    s = make_server()
    t, out = start_request(s, slow_body(uniq()).encode())
    time.sleep(0.2)
    assert t.is_alive(), "the slow solve finished before the signal: make it slower"
    s.send_signal(sig)
    t.join(60)
    assert "error" not in out, "the in-flight request failed: %r" % out.get("error")
    expect_solved(contract, out["reply"])
    rc = s.stop(sig)
    assert rc == 0, "exit %r after the signal" % rc


def test_failed_cache_write_still_answers(make_server, tmp_path):
    """A cache that fails under the server (its table dropped by another
    process) costs the caching, never the answer.  The request thread only
    queues its answer, so its log line says "miss"; the writer thread logs
    the failed write.  (Before the writer thread, the request's own line said
    miss(write-failed).)"""
    db = str(tmp_path / "dropped.db")
    # One worker thread: its cache connection exists before the drop (a
    # thread opening one after it runs without a cache, logged "-").
    s = make_server(args=("--threads", "1"), db=db)
    first = s.solve({"params": {"m": 6.5, "v": 1, "e": 0.01}, "options": {"history": 0}})
    assert first.status == 200 and first.header("X-Cache") == "miss"
    assert wait_db(db, "SELECT count(*) FROM results", lambda v: v == 1) == 1
    con = sqlite3.connect(db)
    con.execute("DROP TABLE results")
    con.commit()
    con.close()
    mark = s.mark()
    body = {"params": {"m": 6.75, "v": 1, "e": 0.01}, "options": {"history": 0}}
    failed = lambda l: "cache: a write of" in l and "failed" in l
    for i in range(2):
        r = s.solve(body)
        assert r.status == 200, r.body[:300]
        doc = json.loads(r.body)
        assert doc["cached"] is False and 0 < doc["cr"] < 1
        if i == 0:  # the first put's failure, before asking again
            lines = s.wait_lines(failed, 1, since=mark)
            assert len(lines) == 1 and "no such table" in lines[0], s.log_lines(mark)
    lines = s.wait_lines(lambda l: "/v1/solve 200" in l, 2, since=mark)
    assert len(lines) == 2 and all(l.split(" ")[7] == "miss" for l in lines), lines


SWEEP = "/v1/sweep"
SWEEP_EXAMPLES = sorted(glob.glob(top_path("api", "examples", "sweep_*.json")))


@pytest.mark.parametrize("path", SWEEP_EXAMPLES, ids=[os.path.basename(p) for p in SWEEP_EXAMPLES])
def test_sweep_examples(server, contract, path):
    """Sweep examples answer 200 with the contract's shape and the command
    line's numbers (a picture example: the command line's picture, byte for
    byte)."""
    with open(path, "rb") as f:
        body = f.read()
    r = server.request("POST", SWEEP, body, JSON_HEADERS)
    assert r.status == 200, r.body[:300]
    if json.loads(body).get("format") == "svg":
        assert r.header("Content-Type").startswith("image/svg+xml"), r.header("Content-Type")
        ref = subprocess.run([BIN, "sweep"], input=body, capture_output=True, cwd=TOP, timeout=120)
        assert ref.returncode == 0 and ref.stdout.rstrip() == r.body.rstrip()  # the CLI adds a line end
        return
    doc = check_json(r)
    errs = contract.errors(documented(contract, SWEEP, "post", 200), doc)
    assert not errs, errs[:10]
    ref = subprocess.run([BIN, "sweep"], input=body, capture_output=True, cwd=TOP, timeout=120)
    assert ref.returncode == 0
    a, b = strip_volatile(doc), strip_volatile(json.loads(ref.stdout))
    a["cost"].pop("threads"), b["cost"].pop("threads")  # the CLI uses every core
    assert a == b
    assert len(doc["points"]) == json.loads(body)["values"]["points"]


def test_sweep_bad_request(server, contract):
    r = server.request("POST", SWEEP, b'{"vary":"m","values":[1,-1],"fixed":{"v":1}}', JSON_HEADERS)
    expect_error(contract, r, 400, field="values[1]", path=SWEEP)
    r = server.request("GET", SWEEP)
    expect_error(contract, r, 405, code="method_not_allowed", path=SWEEP, method="get")


REGIONS = "/v1/regions"


def test_regions_json_svg_and_cache(make_server, contract):
    """The Fig. 10 box: both curves and the Euler line, valid against the
    contract; the same request again is a cache hit; svg gives a picture."""
    s = make_server()
    with open(top_path("api", "examples", "regions_fig10.json"), "rb") as f:
        body = f.read()
    r = s.request("POST", REGIONS, body, JSON_HEADERS)
    assert r.status == 200, r.body[:300]
    assert r.header("X-Cache") == "miss"
    doc = check_json(r)
    errs = contract.errors(documented(contract, REGIONS, "post", 200), doc)
    assert not errs, errs[:10]
    assert doc["linear_transition"] and doc["transition_collapse"] and doc["euler"]
    assert doc["cached"] is False
    hit = s.request("POST", REGIONS, body, JSON_HEADERS)
    assert hit.header("X-Cache") == "hit"
    assert check_json(hit)["cached"] is True
    assert hit.body.replace(b'"cached":true', b'"cached":false') == r.body
    ref = subprocess.run([BIN, "regions"], input=body, capture_output=True, cwd=TOP, timeout=120)
    assert ref.returncode == 0
    a, b = strip_volatile(doc), strip_volatile(json.loads(ref.stdout))
    assert a == b
    svg = json.loads(body)
    svg["format"] = "svg"
    p = s.request("POST", REGIONS, json.dumps(svg).encode(), JSON_HEADERS)
    assert p.status == 200
    assert p.header("Content-Type").startswith("image/svg+xml")
    text = p.body.decode()
    assert text.startswith("<svg") and text.rstrip().endswith("</svg>")
    for word in ("linear", "transition", "collapse", "stroke-dasharray", "e = 0.01"):
        assert word in text, word


@pytest.mark.parametrize(
    "body,field",
    [
        ('{"m_range":[10,1]}', "m_range"),
        ('{"v_range":[0,1]}', "v_range"),
        ('{"grid":[3,20]}', "grid"),
        ('{"format":"png"}', "format"),
        ('{"N":0}', "N"),
        ('{"bogus":1}', "bogus"),
    ],
)
def test_regions_bad_request(server, contract, body, field):
    r = server.request("POST", REGIONS, body.encode(), JSON_HEADERS)
    expect_error(contract, r, 400, field=field, path=REGIONS)


def test_classify_agrees_with_direct_solves(make_server, contract):
    """GET /v1/classify answers from the cached boundaries (computing them
    on the first call) and agrees with direct solves on a random sample."""
    import random

    s = make_server()
    rnd = random.Random(20261213)
    first = None
    for alpha in (0.0, 0.05, 0.1):
        for i in range(30):
            m = 10 ** rnd.uniform(math.log10(max(0.01, 4 * alpha * alpha)), 3)
            v = 10 ** rnd.uniform(math.log10(0.03), math.log10(30))
            q = "/v1/classify?m=%.17g&v=%.17g&e=0.01&alpha=%g&N=1" % (m, v, alpha)
            r = s.request("GET", q)
            assert r.status == 200, r.body[:300]
            doc = check_json(r)
            errs = contract.errors(documented(contract, "/v1/classify", "get", 200), doc)
            assert not errs, errs
            # inside the box (its m starts at max(0.01, 4 alpha^2)): read off the map
            assert not doc["reason"].startswith("outside"), (m, v, alpha, doc)
            assert doc["defaults"] == [], doc
            if first is None:
                first = r.header("X-Cache")
            solve = s.solve({"model": "first_order", "params": {"m": m, "v": v, "e": 0.01,
                             "alpha": alpha}, "options": {"history": 0, "tolerance": 1e-6}})
            if solve.status != 200:  # the model's own limit (alpha f reaches 1)
                continue
            ref = json.loads(solve.body)["region"]
            assert doc["region"] == ref, (m, v, alpha, doc, ref)
            assert doc["method"] in ("boundaries", "solved")
    assert first == "miss"
    # the map is cached now: a later classify is a hit
    r = s.request("GET", "/v1/classify?m=6&v=1&e=0.01")
    assert r.header("X-Cache") == "hit" and check_json(r)["region"] == "transition"


def test_classify_in_si(server, contract):
    """The README's tube at 50 kg: the point in SI is the nondimensional
    point a solve derives (same m, v, e), classified alike; the regions on
    either side of the design's boundaries (0.0922 and 1.946 m/s)."""
    tube = "E=70e9&rho=2700&A=7.54e-5&r=8.49e-3&L=1&mass=50&imperfection=1e-3"
    regions = []
    for v0 in (0.05, 1, 3):
        r = server.request("GET", "/v1/classify?%s&v0=%g" % (tube, v0))
        doc = check_json(r)
        assert r.status == 200, doc
        assert not contract.errors(documented(contract, "/v1/classify", "get", 200), doc)
        solve = server.solve({"physical": {"E": 70e9, "rho": 2700, "A": 7.54e-5, "r": 8.49e-3,
                                           "L": 1, "mass": 50, "v0": v0, "imperfection": 1e-3},
                              "model": "first_order", "options": {"history": 0}})
        p = check_json(solve)["params"]
        assert (doc["m"], doc["v"], doc["e"]) == (p["m"], p["v"], p["e"]), (doc, p)
        assert doc["defaults"] == ["alpha", "N"], doc
        regions.append(doc["region"])
    assert regions == ["linear", "transition", "collapse"], regions
    for q, field in (("?%s&v0=1&m=3" % tube, "m"), ("?%s&v0=1&I=1e-8" % tube, "I"),
                     ("?%s&v0=-1" % tube, "v0"), ("?%s" % tube, "v0")):
        expect_error(contract, server.request("GET", "/v1/classify" + q), 400, field=field,
                     path="/v1/classify", method="get")


def test_classify_says_which_defaults_it_used(server, contract):
    """e, alpha and N left out are 0, 0 and 1, and the answer lists them:
    ?m=6&v=1 is a perfect column (e = 0), which never bends."""
    doc = check_json(server.request("GET", "/v1/classify?m=6&v=1"))
    assert doc["defaults"] == ["e", "alpha", "N"] and doc["e"] == 0 and doc["region"] == "linear"
    doc = check_json(server.request("GET", "/v1/classify?m=6&v=1&e=0.01"))
    assert doc["defaults"] == ["alpha", "N"] and doc["region"] == "transition"


def test_classify_bad_query(server, contract):
    for q, field in (("?v=1", "m"), ("?m=6", "v"), ("?m=abc&v=1", "m"), ("?m=6&v=-1", "v"),
                     ("?m=6&v=1&N=1.5", "N")):
        r = server.request("GET", "/v1/classify" + q)
        expect_error(contract, r, 400, field=field, path="/v1/classify", method="get")
