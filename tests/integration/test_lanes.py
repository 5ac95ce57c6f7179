"""Two lanes: cheap requests never wait behind long ones.

The server computes long work (region maps, large sweeps and batches, finite
elements above a cost) in a bounded pool of its own (`--long-threads`,
`--long-queue`), its connection suspended, so that health, version, cache
hits and small solves are answered at once by the libmicrohttpd threads; a
full long queue is answered 503 `overloaded` with Retry-After at once.

Latencies are measured with time.monotonic() around raw sockets
(netload.py): every probe and every map is a NEW connection (connect, send,
read the whole answer; the accept is included, as for a health check).  The
250 x 250 maps of the default box take 1.1-2.6 s each alone on this 2-core
VM (67,000 solves; the more the machine is shared, the longer); each has
its own e so that no answer comes from the cache.

Before the lanes (a server without them, run with
COLIMPACT_BASELINE=1, which drops the new flags, see netload.py) these tests
fail: the server refuses the flags, or /healthz waits seconds behind the
maps (0 of 225 probes answered within 3 s), the third map is answered 200
after 3 s instead of a 503, and /healthz waits ~100 ms for the abandoned
maps' cancellation.
"""

import socket
import time

from netload import Prober, exchange, exchange_async, percentile, raw_request, serve_args, summary

REGIONS = "/v1/regions"


def big_map(e):
    """A 250 x 250 map of the default box (~2.6 s alone on 2 cores)."""
    return {"e": e, "alpha": 0, "N": 1, "m_range": [0.01, 1000], "v_range": [0.03, 30],
            "grid": [250, 250]}


def cached_bodies():
    return [{"model": "first_order", "params": {"m": 6 + k / 8.0, "v": 1, "e": 0.01},
             "options": {"history": 0}} for k in range(4)]


def warm(s, bodies):
    for b in bodies:
        for _ in range(2):
            r = s.solve(b, timeout=30)
            assert r.status == 200, r
        assert r.header("X-Cache") == "hit", "warm-up: the second answer was not a hit: %r" % r


def end_of(res):
    """When an exchange finished (monotonic), or None if it did not."""
    return res.start + res.latency if res.ok else None


def test_healthz_and_cache_hits_while_four_maps_run(make_server):
    # 2 long workers, 4 maps: 2 compute, 2 wait; a queue of 4 holds them all,
    # so each map must be answered 200 (no 503 is expected here).
    s = make_server(serve_args("--threads", 2, "--long-threads", 2, "--long-queue", 4))
    bodies = cached_bodies()
    warm(s, bodies)
    cached_raw = [raw_request("POST", "/v1/solve", b) for b in bodies]
    health_raw = raw_request("GET", "/healthz")

    maps = [exchange_async(s.host, s.port, raw_request("POST", REGIONS, big_map(0.010 + k * 0.001)),
                           "map%d" % k, timeout=28) for k in range(4)]
    time.sleep(0.2)  # the maps are read and under way

    def make(i):  # every 10th probe a cached solve, the others /healthz
        if i % 10 == 5:
            return "cached", cached_raw[(i // 10) % len(cached_raw)]
        return "healthz", health_raw

    probe = Prober(s.host, s.port, make, interval=0.02, duration=5.0, timeout=3.0)
    probe.start()
    probe.join(15)
    assert not probe.is_alive() and probe.failure is None, probe.failure
    for t, _ in maps:
        t.join(30)
    got = [h[0] for _, h in maps]
    assert all(g is not None for g in got), "a map thread did not end"

    # Only the probes started while a map was still being computed count.
    busy_until = max(end_of(m) or time.monotonic() for m in got)
    during = [r for r in probe.results if r.start < busy_until]
    health = [r for r in during if r.tag == "healthz"]
    cached = [r for r in during if r.tag == "cached"]
    print("maps:", got)
    print("healthz during the maps:", summary(health))
    print("cached solves during the maps:", summary(cached))
    assert len(health) >= 100, (
        "only %d healthz probes ran while the maps were computing (%s): the maps are too fast "
        "for this measurement" % (len(health), got))

    bad = [r for r in health if not r.ok or r.status != 200]
    assert not bad, "healthz not answered 200 while the maps run: %d of %d, e.g. %r; %s" % (
        len(bad), len(health), bad[:5], summary(health))
    p99 = percentile([r.latency for r in health], 99)
    assert p99 < 0.010, "healthz p99 %.1f ms (>= 10 ms) while 4 maps run: %s" % (p99 * 1e3, summary(health))

    slow = [r for r in cached
            if not r.ok or r.status != 200 or r.headers.get("x-cache") != "hit" or r.latency >= 0.050]
    assert not slow, "cached solves not answered 200 + X-Cache: hit within 50 ms: %r (of %d); %s" % (
        [(r, r.headers.get("x-cache")) for r in slow[:5]], len(cached), summary(cached))

    for m in got:
        assert m.ok and m.status == 200, "map %r: %s" % (m, m.body[:300])
        doc = m.json()
        assert doc["grid"] == {"m": 250, "v": 250} and doc["cached"] is False, doc.get("grid")


def test_full_long_queue_answers_503_at_once(make_server):
    # 1 long worker and 1 place in the queue: the first map computes, the
    # second waits, the third is refused at once.
    s = make_server(serve_args("--threads", 2, "--long-threads", 1, "--long-queue", 1))
    first = exchange_async(s.host, s.port, raw_request("POST", REGIONS, big_map(0.020)), "map1", timeout=25)
    time.sleep(0.15)
    second = exchange_async(s.host, s.port, raw_request("POST", REGIONS, big_map(0.021)), "map2", timeout=25)
    time.sleep(0.15)
    third = exchange(s.host, s.port, raw_request("POST", REGIONS, big_map(0.022)), "map3", timeout=12)
    print("third map:", third, third.headers, third.body[:200])
    first[0].join(30)
    one = first[1][0]
    assert one is not None and one.ok, "the first map: %r" % one
    assert end_of(one) > third.ended, (
        "the first map (%r) ended before the third was answered: the lane was not full, the maps "
        "are too fast for this test" % one)
    assert third.ok, "the third map got no answer: %r" % third
    assert third.status == 503, "the third map: %d, not 503, after %.0f ms" % (third.status, third.latency * 1e3)
    assert third.latency < 0.100, "the 503 took %.1f ms" % (third.latency * 1e3)
    retry = third.headers.get("retry-after")
    assert retry is not None and retry.isdigit() and int(retry) >= 1, "Retry-After %r" % retry
    err = third.json()["error"]
    assert err["code"] == "overloaded", err
    assert third.headers.get("content-type", "").startswith("application/json")
    for t, h in (first, second):
        t.join(30)
        r = h[0]
        print(r)
        assert r is not None and r.ok and r.status == 200, "a map in the lane: %r" % r


def test_abandoned_maps_are_cancelled_and_healthz_stays_fast(make_server):
    s = make_server(serve_args("--threads", 2, "--long-threads", 2))
    since = s.mark()
    socks = []
    for k in range(2):
        c = socket.create_connection((s.host, s.port), timeout=5)
        c.sendall(raw_request("POST", REGIONS, big_map(0.030 + k * 0.001), close=False))
        socks.append(c)
    time.sleep(0.3)  # both computations are under way (they take seconds)

    probe = Prober(s.host, s.port, lambda i: ("healthz", raw_request("GET", "/healthz")),
                   interval=0.02, duration=3.0, timeout=3.0)
    probe.start()
    time.sleep(0.1)
    t_close = time.monotonic()
    for c in socks:
        c.close()
    lines = s.wait_lines(lambda l: "client disconnected" in l and REGIONS in l, 2, since, timeout=5)
    seen = time.monotonic() - t_close
    probe.join(15)
    assert probe.failure is None, probe.failure
    print("cancel lines (%.0f ms after the close):" % (seen * 1e3), lines)
    print("healthz around the cancellation:", summary(probe.results))
    assert len(lines) == 2, "expected 2 'client disconnected' lines for the maps; log:\n%s" % "\n".join(
        s.log_lines(since))
    assert seen < 1.0, "the maps were cancelled %.0f ms after their clients closed" % (seen * 1e3)
    res = probe.results
    bad = [r for r in res if not r.ok or r.status != 200 or r.latency >= 0.100]
    assert not bad, "healthz probes unanswered or over 100 ms: %r; %s" % (bad[:5], summary(res))
    p99 = percentile([r.latency for r in res], 99)
    assert p99 < 0.010, "healthz p99 %.1f ms: %s" % (p99 * 1e3, summary(res))
