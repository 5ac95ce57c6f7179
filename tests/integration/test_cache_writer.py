"""The cache's writer thread and bounds over real HTTP (see conftest.py):
a full queue drops writes but answers, SIGTERM commits the queue, the byte
bound keeps the newest rows within --cache-mb, and a version-1 file is
upgraded in place with its rows still hitting.  (kill -9 under write load
is test_kill9_keeps_cache in test_http.py.)

The writer is held up by another connection holding the write lock
(BEGIN IMMEDIATE) for less than the writer's 5 s busy timeout.
"""

import concurrent.futures
import itertools
import json
import signal
import sqlite3
import time

from conftest import check_json

_unique = itertools.count(1)


def body_of(k, history=None):
    b = {"model": "first_order", "params": {"m": 20 + k * 1e-4, "v": 1.1, "e": 0.01}}
    if history is not None:
        b["options"] = {"history": history}
    return b


def value(db, sql, args=()):
    con = sqlite3.connect(db)
    try:
        return con.execute(sql, args).fetchone()[0]
    finally:
        con.close()


def wait_value(db, sql, pred, timeout=10.0):
    deadline = time.monotonic() + timeout
    while True:
        v = value(db, sql)
        if pred(v) or time.monotonic() > deadline:
            return v
        time.sleep(0.01)


def hold_write_lock(db):
    """A connection holding the file's write lock (readers still read)."""
    con = sqlite3.connect(db, isolation_level=None)
    con.execute("BEGIN IMMEDIATE")
    return con


def solve_lines(s, since):
    return [l for l in s.log_lines(since) if " /v1/solve 200 " in l]


def test_full_queue_drops_but_answers(make_server, tmp_path):
    db = str(tmp_path / "full.db")
    s = make_server(["--cache-queue", "4", "--threads", "2"], db=db)
    holder = hold_write_lock(db)
    mark = s.mark()
    bodies = [body_of(next(_unique), history=0) for _ in range(12)]
    try:
        for b in bodies:
            t0 = time.monotonic()
            r = s.solve(b, timeout=10)
            assert r.status == 200 and r.header("X-Cache") == "miss", r
            assert time.monotonic() - t0 < 2, "a solve waited for the held-up writer"
        lines = s.wait_lines(lambda l: " /v1/solve 200 " in l, 12, since=mark)
        assert [l.split(" ")[7] for l in lines] == ["miss"] * 4 + ["miss(write-failed)"] * 8, lines
        full = [l for l in s.log_lines(mark) if "writer queue full" in l]
        assert len(full) == 1 and "1 dropped so far" in full[0], s.log_lines(mark)
        # The 4 queued answers hit while SQLite cannot have them yet.
        for b in bodies[:4]:
            assert s.solve(b).header("X-Cache") == "hit"
        assert value(db, "SELECT count(*) FROM results") == 0
    finally:
        holder.execute("COMMIT")
        holder.close()
    assert wait_value(db, "SELECT count(*) FROM results", lambda v: v == 4) == 4
    # A dropped answer was not stored; asked again it is computed and, the
    # queue having room now, stored.
    r = s.solve(bodies[4])
    assert r.header("X-Cache") == "miss"
    assert wait_value(db, "SELECT count(*) FROM results", lambda v: v == 5) == 5
    assert s.solve(bodies[4]).header("X-Cache") == "hit"
    s.stop_and_check()
    assert "8 dropped (queue full)" in s.stderr_text()


def test_sigterm_drains_queue(make_server, tmp_path):
    """A burst of distinct default-history solves answered while the writer
    is held up, SIGTERM right after the last answer: the server waits for
    the lock, commits every acknowledged answer and exits 0."""
    db = str(tmp_path / "drain.db")
    s = make_server(["--threads", "2"], db=db)
    holder = hold_write_lock(db)
    bodies = [body_of(next(_unique)) for _ in range(40)]
    try:
        with concurrent.futures.ThreadPoolExecutor(max_workers=4) as pool:
            replies = list(pool.map(lambda b: s.solve(b, timeout=20), bodies))
        assert all(r.status == 200 and r.header("X-Cache") == "miss" for r in replies)
        assert len(replies[0].body) > 20000, "not a default-history answer"
        s.send_signal(signal.SIGTERM)
        time.sleep(0.5)
        assert s.proc.poll() is None, "exited with 40 answers queued and the lock held"
        assert value(db, "SELECT count(*) FROM results") == 0
    finally:
        holder.execute("COMMIT")
        holder.close()
    s.stop_and_check()
    assert "committing 40 queued answers before exit" in s.stderr_text()
    assert value(db, "SELECT count(*) FROM results") == 40
    con = sqlite3.connect(db)
    try:
        assert con.execute("PRAGMA integrity_check").fetchall() == [("ok",)]
    finally:
        con.close()


def test_byte_bound_keeps_newest(make_server, tmp_path):
    """--cache-mb 1 with about 3 MB of compressed answers: the stored bytes
    (keys + stored bodies) end within 1 MiB, at least 90% of it less one
    row, the newest rows kept.  The bound holds after every commit, so no
    slack is allowed."""
    db = str(tmp_path / "bytes.db")
    s = make_server(["--cache-mb", "1", "--threads", "2"], db=db)
    bodies = [body_of(next(_unique)) for _ in range(150)]
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        replies = list(pool.map(lambda b: s.solve(b, timeout=30), bodies))
    assert all(r.status == 200 for r in replies)
    assert wait_value(db, "SELECT max(id) FROM results", lambda v: v == 150) == 150
    stored = value(db, "SELECT sum(length(CAST(key AS BLOB)) + length(body)) FROM results")
    row = value(db, "SELECT max(length(CAST(key AS BLOB)) + length(body)) FROM results")
    mib = 1024 * 1024
    assert stored <= mib, "%d bytes stored, bound %d" % (stored, mib)
    assert stored >= 0.9 * mib - row, "evicted too much: %d bytes left" % stored
    assert value(db, "SELECT CAST(value AS INTEGER) FROM meta WHERE name = 'stored_bytes'") == stored
    lo, n = value(db, "SELECT min(id) FROM results"), value(db, "SELECT count(*) FROM results")
    assert n == 150 - lo + 1, "the rows kept are not the newest (ids %d..150, %d rows)" % (lo, n)
    assert n < 150 / 2, "only %d of 150 rows evicted" % (150 - n)
    # The first answers (the lowest ids, 2 clients) were evicted.
    assert s.solve(bodies[0]).header("X-Cache") == "miss"
    s.stop_and_check()


def test_v1_file_upgraded_rows_hit(make_server, tmp_path):
    """A version-1 file made by SQL with a real answer under its real key:
    the new server upgrades it in place and answers from it."""
    db2 = str(tmp_path / "new.db")
    body = body_of(next(_unique), history=30)
    s = make_server(db=db2)
    miss = s.solve(body)
    assert miss.status == 200 and miss.header("X-Cache") == "miss"
    s.stop_and_check()
    key = value(db2, "SELECT key FROM results")

    db1 = str(tmp_path / "v1.db")
    con = sqlite3.connect(db1)
    with con:
        con.execute("PRAGMA journal_mode=WAL")
        con.execute("CREATE TABLE results(id INTEGER PRIMARY KEY, key TEXT NOT NULL UNIQUE,"
                    " body BLOB NOT NULL, created INTEGER NOT NULL)")
        con.execute("CREATE TABLE meta(name TEXT PRIMARY KEY, value TEXT NOT NULL)")
        con.execute("INSERT INTO meta VALUES ('schema_version', '1')")
        con.execute("INSERT INTO results(key, body, created) VALUES (?, ?, 0)", (key, miss.body))
        con.execute("INSERT INTO results(key, body, created) VALUES ('other', x'7b7d', 0)")
    con.close()

    s = make_server(db=db1)
    assert "corrupt" not in s.stderr_text()
    hit = s.solve(body)
    assert hit.status == 200 and hit.header("X-Cache") == "hit", hit.header("X-Cache")
    assert hit.body == miss.body.replace(b'"cached":false', b'"cached":true')
    assert check_json(hit)["cached"] is True
    s.stop_and_check()
    assert value(db1, "SELECT value FROM meta WHERE name = 'schema_version'") == "2"
    assert value(db1, "SELECT count(*) FROM results WHERE enc = 0") == 2
    con = sqlite3.connect(db1)
    try:
        assert con.execute("PRAGMA integrity_check").fetchall() == [("ok",)]
    finally:
        con.close()


def test_cache_flags_checked():
    """--cache-mb and --cache-queue take a whole number >= 1 (exit 2
    otherwise, the flag, the value and the range named); serve --help
    documents both."""
    import subprocess

    from conftest import BIN

    for args in (["--cache-mb", "0"], ["--cache-mb", "1.5"], ["--cache-queue", "0"], ["--cache-queue", "x"]):
        r = subprocess.run([BIN, "serve", "--port", "0"] + args, capture_output=True, timeout=10)
        assert r.returncode == 2, (args, r.returncode)
        assert (args[0] + " " + args[1]).encode() in r.stderr and b"whole number" in r.stderr
    usage = subprocess.run([BIN, "serve", "--help"], capture_output=True, timeout=10).stdout.decode()
    assert "--cache-mb N" in usage and "--cache-queue N" in usage and "default 512" in usage
