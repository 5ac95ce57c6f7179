"""Slow clients cannot lock the door: a per-address connection
limit (`--max-connections-per-ip`, default 64), a total well above 1024
(`--max-connections`), and a deadline for a request's headers and body
(`--request-read-seconds`, default 10, counted from the connection's start
or its previous answer; the connection is closed after it).

The slow clients connect from 127.0.0.1 and the probes from 127.0.0.2 (the
server listens on 127.0.0.1; all of 127/8 is loopback on Linux), so that a
per-address limit can tell them apart.  Every probe is a NEW connection,
timed with time.monotonic() from before connect() to the last byte of the
answer (netload.py); the slow connections and the probes each run in one
selectors loop of their own, so the test process is not the bottleneck.

Before this work (a server without it, run with
COLIMPACT_BASELINE=1, which drops the new flags, see netload.py) these tests
fail: the flags are refused, or the 1,024-connection cap and the 30 s idle
timeout (reset by every header line) let the slow connections hold the
server (0 of 67 probes from 127.0.0.2 answered within 3 s).
"""

import http.client
import re
import resource
import select
import socket
import subprocess
import time

import pytest

from conftest import BIN
from netload import Prober, SlowClients, exchange, percentile, raw_request, serve_args, summary

SLOW = 2000
NOFILE_NEEDED = 2100  # the slow connections, the probes, pytest's own files


@pytest.fixture
def nofile():
    """RLIMIT_NOFILE raised to its hard limit for the test (the server it
    starts inherits it), restored afterwards."""
    soft, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
    want = hard if hard != resource.RLIM_INFINITY else max(soft, 65536)
    try:
        resource.setrlimit(resource.RLIMIT_NOFILE, (want, hard))
    except (ValueError, OSError) as e:
        pytest.skip("cannot raise RLIMIT_NOFILE to %r: %s" % (want, e))
    got = resource.getrlimit(resource.RLIMIT_NOFILE)[0]
    if got != resource.RLIM_INFINITY and got < NOFILE_NEEDED:
        resource.setrlimit(resource.RLIMIT_NOFILE, (soft, hard))
        pytest.skip("RLIMIT_NOFILE reaches only %d (hard limit %d), %d needed for %d connections"
                    % (got, hard, NOFILE_NEEDED, SLOW))
    yield got
    resource.setrlimit(resource.RLIMIT_NOFILE, (soft, hard))


def default_per_ip():
    """The per-address limit's default, as `colimpact serve --help` says it."""
    out = subprocess.run([BIN, "serve", "--help"], capture_output=True, text=True, timeout=10).stdout
    m = re.search(r"--max-connections-per-ip N\n.*\n.*; default ([0-9]+); env ", out)
    assert m, "serve --help does not say the default of --max-connections-per-ip:\n%s" % out
    return int(m.group(1))


def settled_open_count(slow, quiet=0.3, timeout=3.0):
    """The slow connections still open once no close was seen for `quiet` s."""
    deadline = time.monotonic() + timeout
    last, since = slow.open_count(), time.monotonic()
    while time.monotonic() < deadline:
        time.sleep(0.05)
        n = slow.open_count()
        if n != last:
            last, since = n, time.monotonic()
        elif time.monotonic() - since >= quiet:
            break
    return last


@pytest.mark.parametrize(
    "variant",
    [
        # Every slow connection admitted and kept (per-address limit and total
        # lifted, headers may take 30 s): 2,000 connections really open while
        # the probes run -- the done-when.
        "all_held",
        # The defaults: at most --max-connections-per-ip's default (as
        # serve --help says it) admitted from one address.
        "defaults",
    ],
)
def test_healthz_from_another_address_while_2000_slow_connections(make_server, nofile, variant):
    if variant == "all_held":
        args = serve_args("--threads", 2, "--max-connections", 4096, "--max-connections-per-ip", 4096,
                          "--request-read-seconds", 30)
    else:
        args = serve_args("--threads", 2)
    s = make_server(args)
    slow = SlowClients(s.host, s.port, SLOW, source="127.0.0.1", drip=3.0)
    slow.start()
    try:
        assert slow.started.wait(15), "the slow connections were not all set up in 15 s"
        assert slow.failure is None, slow.failure
        held = settled_open_count(slow)
        probe = Prober(s.host, s.port, lambda i: ("healthz", raw_request("GET", "/healthz")),
                       interval=0.15, duration=10.0, source="127.0.0.2", timeout=3.0)
        probe.start()
        probe.join(20)
        held_end = slow.open_count()
        early_answers = dict(slow.answered)
        # Each connection still open now ends its request: all must be answered.
        answered_200 = slow.finish() if variant == "all_held" else None
    finally:
        slow.stop()
    # The slow clients are gone: the server must be answering again at once.
    after = exchange(s.host, s.port, raw_request("GET", "/healthz"), "after", source="127.0.0.2", timeout=5)
    print("healthz after the slow clients closed:", after)
    assert probe.failure is None and slow.failure is None, (probe.failure, slow.failure)
    res = probe.results
    bad = [r for r in res if not r.ok or r.status != 200 or r.latency >= 0.100]
    if bad or not after.ok:
        # Failing anyway.  On main such a server then takes 30 s to exit
        # after SIGTERM (its in-flight wait), which would double this test's
        # time: it is killed instead.
        s.kill9()
    print("%s: %d slow connections established, %d failed to connect, %d open when the probes "
          "started, %d at the end; %d header lines dripped; %s of them answered 200 once they "
          "ended their requests"
          % (variant, slow.connected, slow.connect_failed, held, held_end, slow.lines_sent,
             answered_200 if answered_200 is not None else "(not asked)"))
    print("healthz from 127.0.0.2:", summary(res))

    assert len(res) >= 60, "only %d probes" % len(res)
    assert not bad, "%d of %d /healthz probes from 127.0.0.2 unanswered or over 100 ms (%s), " \
        "e.g. %r; %d slow connections open" % (len(bad), len(res), summary(res), bad[:5], held)
    assert slow.connected + slow.connect_failed == SLOW
    if variant == "all_held":
        assert slow.connected == SLOW and held == SLOW and held_end == SLOW, (
            "the server did not hold the %d slow connections: %d established, %d open at the start "
            "of the probes, %d at the end (closed after: %s)"
            % (SLOW, slow.connected, held, held_end, sorted(slow.closed.values())[:10]))
        assert not early_answers, "a slow client got an answer: %r" % list(early_answers.values())[:3]
        # (From the client's side a connection the server never accepted, in
        # the listen backlog, looks open too: their answers say it held them.)
        assert answered_200 == SLOW, (
            "%s of the %d slow connections answered 200 once they ended their requests (%d closed)"
            % (answered_200, SLOW, len(slow.closed)))
    else:
        limit = default_per_ip()
        assert limit < SLOW, "the default per-address limit %d does not limit %d connections" % (limit, SLOW)
        assert 1 <= held <= limit, ("%d connections from 127.0.0.1 open with the default per-address "
                                    "limit (%d)" % (held, limit))
    assert after.ok and after.status == 200, "no answer once the slow clients left: %r" % after


def drip_until_closed(sock, lines, every, timeout):
    """Send the `lines` one by one, `every` s apart (then nothing), until the
    server closes the connection: (seconds to the close or None, bytes it
    sent)."""
    t0 = time.monotonic()
    got = b""
    nxt = t0
    i = 0
    while time.monotonic() - t0 < timeout:
        now = time.monotonic()
        if i < len(lines) and now >= nxt:
            try:
                sock.sendall(lines[i])
            except (BrokenPipeError, ConnectionResetError):
                return time.monotonic() - t0, got
            i += 1
            nxt = now + every
        r, _, _ = select.select([sock], [], [], 0.02)
        if r:
            try:
                chunk = sock.recv(4096)
            except ConnectionResetError:
                return time.monotonic() - t0, got
            if not chunk:
                return time.monotonic() - t0, got
            got += chunk
    return None, got


def check_closed_by_deadline(took, got, what):
    print("%s: closed after %s s, answer %r" % (what, "%.2f" % took if took is not None else "never", got[:120]))
    assert took is not None, "%s: still open after 5 s (--request-read-seconds 2); sent %r" % (what, got[:200])
    assert b" 200 " not in got.split(b"\r\n", 1)[0], "%s was answered 200: %r" % (what, got[:200])
    assert 1.5 <= took <= 3.0, "%s: closed after %.2f s, not at the 2 s deadline" % (what, took)


def test_slow_headers_closed_at_the_read_deadline(make_server):
    s = make_server(serve_args("--request-read-seconds", 2))
    sock = socket.create_connection((s.host, s.port), timeout=5)
    try:
        # A header line every 0.4 s: never idle, never finished.
        lines = [b"GET /healthz HTTP/1.1\r\nHost: x\r\n"] + [b"X-Slow-%d: 1\r\n" % k for k in range(30)]
        took, got = drip_until_closed(sock, lines, 0.4, 5.0)
    finally:
        sock.close()
    check_closed_by_deadline(took, got, "headers sent one line every 0.4 s")


def test_slow_body_closed_at_the_read_deadline(make_server):
    s = make_server(serve_args("--request-read-seconds", 2))
    sock = socket.create_connection((s.host, s.port), timeout=5)
    try:
        body = b'{"model":"first_order","params":{"m":6,"v":1,"e":0.01},"options":{"history":0}}'
        head = (b"POST /v1/solve HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                b"Content-Length: %d\r\n\r\n" % len(body))
        lines = [head] + [body[k : k + 1] for k in range(len(body))]  # a byte every 0.4 s
        took, got = drip_until_closed(sock, lines, 0.4, 5.0)
    finally:
        sock.close()
    check_closed_by_deadline(took, got, "a body sent a byte every 0.4 s")


def test_idle_keepalive_closed_at_the_read_deadline(make_server):
    s = make_server(serve_args("--request-read-seconds", 2))
    sock = socket.create_connection((s.host, s.port), timeout=5)
    try:
        sock.sendall(raw_request("GET", "/healthz", close=False))
        data = b""
        while b"\r\n\r\n" not in data:
            chunk = sock.recv(4096)
            assert chunk, "closed before the answer"
            data += chunk
        assert data.startswith(b"HTTP/1.1 200"), data[:200]
        # The answer is in (healthz is small: head and body in one read or a
        # few); the deadline now counts from it.
        took, got = drip_until_closed(sock, [], 0, 5.0)
    finally:
        sock.close()
    check_closed_by_deadline(took, got, "an idle keep-alive connection")


def test_active_keepalive_not_closed(make_server):
    """The deadline counts from the previous answer: a keep-alive client
    asking every 0.8 s for 4 s is never cut off by --request-read-seconds 2."""
    s = make_server(serve_args("--request-read-seconds", 2))
    conn = http.client.HTTPConnection(s.host, s.port, timeout=5)
    try:
        statuses = []
        for _ in range(6):
            conn.request("GET", "/healthz")
            r = conn.getresponse()
            r.read()
            statuses.append(r.status)
            assert not r.will_close, "the server closed the keep-alive connection"
            time.sleep(0.8)
        sock = conn.sock
        assert sock is not None
        r, _, _ = select.select([sock], [], [], 0)
        assert not r or sock.recv(1, socket.MSG_PEEK), "the connection was closed by the server"
    finally:
        conn.close()
    assert statuses == [200] * 6, statuses


def test_per_address_connection_limit(make_server):
    s = make_server(serve_args("--max-connections-per-ip", 8))
    conns = []
    try:
        for _ in range(8):
            c = http.client.HTTPConnection(s.host, s.port, timeout=5, source_address=("127.0.0.1", 0))
            c.request("GET", "/healthz")
            r = c.getresponse()
            r.read()
            assert r.status == 200, r.status
            conns.append(c)  # open, idle, counted by the server
        ninth = exchange(s.host, s.port, raw_request("GET", "/healthz"), "ninth", source="127.0.0.1", timeout=3)
        other = exchange(s.host, s.port, raw_request("GET", "/healthz"), "other", source="127.0.0.2", timeout=3)
        print("9th from 127.0.0.1:", ninth, ninth.body[:100], "| from 127.0.0.2:", other)
        assert not (ninth.ok and ninth.status == 200), "the 9th connection from 127.0.0.1 was answered 200"
        assert ninth.error in ("refused", "reset", "closed") or ninth.status == 503, ninth
        assert ninth.ended - ninth.start < 1.0, "the 9th connection hung %.2f s" % (ninth.ended - ninth.start)
        assert other.ok and other.status == 200 and other.latency < 0.100, other
        # the 8 are still served
        for c in conns:
            c.request("GET", "/healthz")
            r = c.getresponse()
            r.read()
            assert r.status == 200
        # one gone: a place is free again
        conns.pop().close()
        time.sleep(0.3)
        again = exchange(s.host, s.port, raw_request("GET", "/healthz"), "again", source="127.0.0.1", timeout=3)
        assert again.ok and again.status == 200, "after one of the 8 closed: %r" % again
    finally:
        for c in conns:
            c.close()
