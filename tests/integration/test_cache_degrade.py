"""A cache that degrades instead of stopping, over real HTTP.

At start, an unusable database turns the cache off: the server starts,
answers every solve (200, no X-Cache header, never a hit), logs a warning
and says "cache":"off" with the reason in /healthz.  While running, a file
deleted is recreated, a file replaced by garbage or found corrupt is moved
aside to <db>.corrupt, and the answers hit again in the new file; a full
disk while running turns the cache off.  When the path becomes usable again
the cache comes back (/healthz exactly {"status":"ok"} again).

How the paths are made unusable.  The tests run as root, where chmod 555
does not stop a write, so:
  - a read-only directory: a tmpfs mounted read-only (mount -t tmpfs -o ro);
  - a read-only db file: a valid cache file bind-mounted read-only onto itself
    (mount --bind, then remount,bind,ro): the directory stays writable;
  - a full disk: a tmpfs of size=1M filled with a file until ENOSPC;
  - without mounting (always run): a db path whose parent is a regular file
    (ENOTDIR for root too), and a directory at the db path.
Where mount is not permitted (not root, no CAP_SYS_ADMIN, a container), those
three tests are skipped with the mount error as the reason, never passed.
"""

import contextlib
import itertools
import json
import os
import sqlite3
import subprocess
import time

import pytest

from conftest import check_json

_unique = itertools.count(1)


def body_of(k=None, history=0):
    k = next(_unique) if k is None else k
    b = {"model": "first_order", "params": {"m": 7 + k * 1e-3, "v": 0.9, "e": 0.01}}
    if history is not None:  # None: the default history (400 samples)
        b["options"] = {"history": history}
    return b


def documented_healthz(contract):
    return contract.response_schema("/healthz", "get", 200)


def healthz(s, contract):
    r = s.request("GET", "/healthz")
    assert r.status == 200, r
    doc = check_json(r)
    assert contract.errors(documented_healthz(contract), doc) == [], doc
    return doc


def expect_off(s, contract, reason_part=None):
    """/healthz says off (with a reason), and solves are answered without it."""
    doc = healthz(s, contract)
    assert doc.get("status") == "ok" and doc.get("cache") == "off", doc
    assert isinstance(doc.get("cache_reason"), str) and doc["cache_reason"], doc
    if reason_part:
        assert reason_part.lower() in doc["cache_reason"].lower(), doc
    b = body_of()
    for _ in range(2):  # the same request twice: never a hit
        r = s.solve(b)
        assert r.status == 200, r
        assert r.header("X-Cache") is None, "X-Cache %r while the cache is off" % r.header("X-Cache")
        assert b'"cached":false' in r.body and b'"cached":true' not in r.body
    head = s.stderr_text().split("listening on")[0]
    return doc, head


def expect_on(s, contract):
    assert healthz(s, contract) == {"status": "ok"}


def wait_on(s, contract, timeout=40.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if healthz(s, contract) == {"status": "ok"}:
            return True
        time.sleep(0.2)
    return False


def expect_miss_then_hit(s, b):
    miss = s.solve(b)
    assert miss.status == 200 and miss.header("X-Cache") == "miss", miss
    hit = s.solve(b)
    assert hit.status == 200 and hit.header("X-Cache") == "hit", hit
    assert hit.body == miss.body.replace(b'"cached":false', b'"cached":true')


def rows(db):
    con = sqlite3.connect(db)
    try:
        return con.execute("SELECT count(*) FROM results").fetchone()[0]
    finally:
        con.close()


def wait_rows(db, want, timeout=10.0):
    deadline = time.monotonic() + timeout
    while True:
        n = rows(db)
        if n >= want or time.monotonic() > deadline:
            return n
        time.sleep(0.02)


def integrity_ok(db):
    con = sqlite3.connect(db)
    try:
        return con.execute("PRAGMA integrity_check").fetchall() == [("ok",)]
    finally:
        con.close()


# ---------------------------------------------------------------------------
# Mounts (root only; skipped with the reason where not permitted)


def run_mount(args):
    try:
        r = subprocess.run(["mount"] + args, capture_output=True, text=True)
    except OSError as e:  # no mount(8) at all
        pytest.skip("cannot run mount: %s" % e)
    if r.returncode != 0:
        pytest.skip("mount %s not permitted here: %s" % (" ".join(args), (r.stderr or r.stdout).strip()))


def umount(path):
    r = subprocess.run(["umount", path], capture_output=True, text=True)
    if r.returncode != 0:  # busy: detach it anyway
        subprocess.run(["umount", "-l", path], capture_output=True, text=True)


@contextlib.contextmanager
def tmpfs(path, options):
    os.makedirs(path, exist_ok=True)
    run_mount(["-t", "tmpfs", "-o", options, "tmpfs", path])
    try:
        yield path
    finally:
        umount(path)


@contextlib.contextmanager
def readonly_bind(path):
    run_mount(["--bind", path, path])
    try:
        r = subprocess.run(["mount", "-o", "remount,bind,ro", path], capture_output=True, text=True)
        if r.returncode != 0:
            pytest.skip("read-only remount not permitted here: %s" % r.stderr.strip())
        yield path
    finally:
        umount(path)


def fill(directory):
    """Writes a file in directory until the file system is full."""
    chunk = b"\0" * 65536
    with open(os.path.join(directory, "filler"), "wb", buffering=0) as f:
        try:
            while True:
                f.write(chunk)
        except OSError:
            pass
        try:
            while True:
                f.write(b"\0" * 512)
        except OSError:
            pass


# ---------------------------------------------------------------------------
# Unusable at start


def test_readonly_directory(make_server, tmp_path, contract):
    with tmpfs(str(tmp_path / "ro"), "ro,size=1M") as d:
        db = os.path.join(d, "cache.db")
        s = make_server(db=db)
        _, head = expect_off(s, contract, "read-only")
        assert "warning: cache off" in head, head
        assert not os.path.exists(db)
        s.stop_and_check()


def test_readonly_db_file(make_server, tmp_path, contract):
    db = str(tmp_path / "ro.db")
    s = make_server(db=db)
    b = body_of()
    expect_miss_then_hit(s, b)
    s.stop_and_check()
    with open(db, "rb") as f:
        before = f.read()
    with readonly_bind(db):
        assert not os.access(db, os.W_OK), "the bind mount did not make the file read-only"
        s2 = make_server(db=db)
        _, head = expect_off(s2, contract, "read-only")
        assert "warning: cache off" in head, head
        r = s2.solve(b)  # in the file, but the cache is off: computed
        assert r.status == 200 and r.header("X-Cache") is None and b'"cached":false' in r.body
        s2.stop_and_check()
        with open(db, "rb") as f:
            assert f.read() == before, "the read-only file changed"
    assert not os.path.exists(db + ".corrupt"), "a healthy read-only file was moved aside"
    assert rows(db) == 1


def test_full_disk_at_start_then_space(make_server, tmp_path, contract):
    with tmpfs(str(tmp_path / "full"), "size=1M") as d:
        fill(d)
        db = os.path.join(d, "cache.db")
        s = make_server(db=db)
        _, head = expect_off(s, contract, "full")
        assert "warning: cache off" in head, head
        # Space again: the writer's next try turns the cache on.
        os.remove(os.path.join(d, "filler"))
        assert wait_on(s, contract), "the cache did not come back; stderr:\n" + s.stderr_text()
        assert any("cache on again" in l for l in s.log_lines()), s.stderr_text()
        expect_miss_then_hit(s, body_of())
        s.stop_and_check()
        assert integrity_ok(db) and rows(db) == 1


def test_full_disk_while_running(make_server, tmp_path, contract):
    with tmpfs(str(tmp_path / "fills"), "size=1M") as d:
        db = os.path.join(d, "cache.db")
        s = make_server(db=db)
        expect_miss_then_hit(s, body_of())
        fill(d)
        mark = s.mark()
        # Default-history answers (about 20 KB stored each) until a write fails.
        deadline = time.monotonic() + 20
        off = False
        while time.monotonic() < deadline and not off:
            r = s.solve(body_of(history=None))
            assert r.status == 200, r
            off = healthz(s, contract).get("cache") == "off"
        assert off, "the cache stayed on with the disk full; stderr:\n" + s.stderr_text()
        doc, _ = expect_off(s, contract)
        assert "full" in doc["cache_reason"].lower(), doc
        assert any("warning: cache off" in l for l in s.log_lines(mark)), s.log_lines(mark)
        os.remove(os.path.join(d, "filler"))
        assert wait_on(s, contract), "the cache did not come back; stderr:\n" + s.stderr_text()
        expect_miss_then_hit(s, body_of())
        s.stop_and_check()


def test_parent_is_a_regular_file(make_server, tmp_path, contract):
    parent = tmp_path / "plain"
    parent.write_bytes(b"a file, not a directory\n")
    s = make_server(db=str(parent / "cache.db"))
    _, head = expect_off(s, contract, "not a directory")
    assert "warning: cache off" in head, head
    assert parent.read_bytes() == b"a file, not a directory\n"
    s.stop_and_check()


def test_directory_at_db_path_then_usable(make_server, tmp_path, contract):
    db = tmp_path / "dir.db"
    db.mkdir()
    s = make_server(db=str(db))
    expect_off(s, contract, "not a regular file")
    db.rmdir()
    assert wait_on(s, contract), "the cache did not come back; stderr:\n" + s.stderr_text()
    expect_miss_then_hit(s, body_of())
    s.stop_and_check()
    assert rows(str(db)) == 1


# ---------------------------------------------------------------------------
# While running


def test_deleted_while_running(make_server, tmp_path, contract):
    db = str(tmp_path / "del.db")
    s = make_server(db=db)
    b = body_of()
    expect_miss_then_hit(s, b)
    assert wait_rows(db, 1) == 1
    mark = s.mark()
    os.remove(db)
    got = s.wait_lines(lambda l: "was deleted" in l, 1, since=mark)
    assert got, "the delete was not noticed; stderr:\n" + s.stderr_text()
    assert os.path.exists(db), "no new database at the path"
    expect_on(s, contract)
    expect_miss_then_hit(s, b)  # the new file does not have it, then does
    s.stop_and_check()
    assert integrity_ok(db) and rows(db) == 1


def test_replaced_by_garbage_while_running(make_server, tmp_path, contract):
    db = str(tmp_path / "rep.db")
    s = make_server(db=db)
    b = body_of()
    expect_miss_then_hit(s, b)
    assert wait_rows(db, 1) == 1
    garbage = b"this is not an SQLite database\n" * 500
    with open(db + ".new", "wb") as f:
        f.write(garbage)
    mark = s.mark()
    os.replace(db + ".new", db)
    got = s.wait_lines(lambda l: "was replaced" in l, 1, since=mark)
    assert got, "the replacement was not noticed; stderr:\n" + s.stderr_text()
    assert "corrupt" in got[0], got
    with open(db + ".corrupt", "rb") as f:
        assert f.read() == garbage, "<db>.corrupt is not the garbage"
    expect_on(s, contract)
    expect_miss_then_hit(s, b)
    s.stop_and_check()
    assert integrity_ok(db) and rows(db) == 1


def test_truncated_while_running(make_server, tmp_path, contract):
    db = str(tmp_path / "trunc.db")
    s = make_server(db=db)
    b = body_of()
    expect_miss_then_hit(s, b)
    assert wait_rows(db, 1) == 1
    assert os.path.getsize(db) > 0
    mark = s.mark()
    os.truncate(db, 0)
    got = s.wait_lines(lambda l: "was truncated" in l, 1, since=mark)
    assert got, "the truncation was not noticed; stderr:\n" + s.stderr_text()
    assert os.path.exists(db + ".corrupt")
    expect_on(s, contract)
    expect_miss_then_hit(s, b)
    s.stop_and_check()
    assert integrity_ok(db) and rows(db) == 1


def test_corruption_found_by_a_get(make_server, tmp_path, contract):
    """Pages overwritten in place (same file, same size): the file check sees
    nothing; the next lookup fails with SQLITE_CORRUPT and the file is moved
    aside."""
    db = str(tmp_path / "cor.db")
    s = make_server(db=db)
    bodies = [body_of(history=None) for _ in range(12)]
    for b in bodies:
        assert s.solve(b).header("X-Cache") == "miss"
    s.stop_and_check()  # checkpointed: every row in the main file
    assert rows(db) == 12 and integrity_ok(db)
    s2 = make_server(db=db)
    page = 4096
    size = os.path.getsize(db)
    assert size >= 4 * page, size
    with open(db, "r+b") as f:  # keep page 1 (the schema), garble the rest
        f.seek(page)
        f.write(b"\xa5" * (size - page))
    mark = s2.mark()
    r = s2.solve(bodies[0])  # the lookup fails: answered, not from the cache
    assert r.status == 200 and r.header("X-Cache") == "miss", r
    got = s2.wait_lines(lambda l: "is corrupt" in l, 1, since=mark)
    assert got, "the corruption was not acted on; stderr:\n" + s2.stderr_text()
    assert os.path.exists(db + ".corrupt")
    expect_on(s2, contract)
    expect_miss_then_hit(s2, bodies[1])
    s2.stop_and_check()
    assert integrity_ok(db)
