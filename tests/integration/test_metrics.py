"""GET /metrics (server/metrics.c): the Prometheus text exposition, read
with the reference parser of the Debian package python3-prometheus-client
(prometheus_client.parser), and its counts checked against the requests
the test made: exactly what was done, the histogram cumulative with its
+Inf bucket equal to its count, the types right, and an answer at once
while the long lane is full."""

import json
import threading
import time

import pytest

from prometheus_client.parser import text_string_to_metric_families

SOLVE = "/v1/solve"
REGIONS = "/v1/regions"
JSON_HEADERS = {"Content-Type": "application/json"}
CTYPE = "text/plain; version=0.0.4; charset=utf-8"


class Scrape:
    """One /metrics answer, parsed."""

    def __init__(self, text):
        self.text = text
        self.families = {f.name: f for f in text_string_to_metric_families(text)}
        self.samples = {}
        for f in self.families.values():
            for s in f.samples:
                self.samples[(s.name, tuple(sorted(s.labels.items())))] = s.value

    def value(self, name, **labels):
        """A sample's value; 0 for a counter series not written yet."""
        return self.samples.get((name, tuple(sorted(labels.items()))), 0.0)

    def type_of(self, family):
        return self.families[family].type


def scrape(s):
    r = s.request("GET", "/metrics")
    assert r.status == 200, r
    assert r.header("Content-Type") == CTYPE, r.header("Content-Type")
    assert r.header("X-Cache") is None, "a /metrics answer went through the cache"
    return Scrape(r.body.decode("utf-8"))


def diff(a, b, name, **labels):
    return b.value(name, **labels) - a.value(name, **labels)


def small_map():
    return {"e": 0.01, "alpha": 0, "N": 1, "m_range": [1, 100], "v_range": [0.1, 3], "grid": [8, 6]}


def check_histograms(sc):
    """Every endpoint's buckets rise with le and end at +Inf = count."""
    fam = sc.families["colimpact_request_duration_seconds"]
    assert fam.type == "histogram"
    by_endpoint = {}
    for smp in fam.samples:
        ep = smp.labels["endpoint"]
        d = by_endpoint.setdefault(ep, {"buckets": [], "count": None, "sum": None})
        if smp.name.endswith("_bucket"):
            d["buckets"].append((float(smp.labels["le"]), smp.value))
        elif smp.name.endswith("_count"):
            d["count"] = smp.value
        elif smp.name.endswith("_sum"):
            d["sum"] = smp.value
    assert {"/v1/solve", "/metrics", "other"} <= set(by_endpoint), sorted(by_endpoint)
    for ep, d in by_endpoint.items():
        b = d["buckets"]
        les = [le for le, _ in b]
        assert les == sorted(les) and les[0] == 0.0005 and les[-2] == 30 and les[-1] == float("inf"), (ep, les)
        counts = [v for _, v in b]
        assert counts == sorted(counts), "%s: buckets not cumulative: %r" % (ep, counts)
        assert counts[-1] == d["count"], "%s: +Inf bucket %r, count %r" % (ep, counts[-1], d["count"])
        assert d["sum"] is not None and d["sum"] >= 0, (ep, d)
        if d["count"] == 0:
            assert d["sum"] == 0, (ep, d)
    return by_endpoint


def test_counts_move_by_what_was_done(make_server):
    s = make_server()
    before = scrape(s)
    body = {"model": "first_order", "params": {"m": 6.125, "v": 1, "e": 0.01}, "options": {"history": 0}}
    miss = s.solve(body)
    hit = s.solve(body)
    assert (miss.header("X-Cache"), hit.header("X-Cache")) == ("miss", "hit")
    bad = s.solve({"params": {"m": 0, "v": 1}})
    assert bad.status == 400, bad
    nope = s.request("GET", "/nope")
    assert nope.status == 404
    wrong = s.request("GET", SOLVE)
    assert wrong.status == 405
    reg = s.request("POST", REGIONS, json.dumps(small_map()).encode(), JSON_HEADERS)
    assert reg.status == 200, reg
    map_solves = reg.json()["cost"]["solves"]
    assert map_solves > 0
    lin = s.solve({"model": "linear", "params": {"m": 6, "v": 1}, "options": {"history": 0}})
    assert lin.status == 200
    after = scrape(s)

    req = "colimpact_requests_total"
    assert diff(before, after, req, endpoint=SOLVE, code="200") == 3
    assert diff(before, after, req, endpoint=SOLVE, code="400") == 1
    assert diff(before, after, req, endpoint=SOLVE, code="405") == 1
    assert diff(before, after, req, endpoint="other", code="404") == 1
    assert diff(before, after, req, endpoint=REGIONS, code="200") == 1
    assert diff(before, after, req, endpoint="/metrics", code="200") == 1  # the first scrape
    assert diff(before, after, "colimpact_solves_total", model="first_order") == 1 + map_solves
    assert diff(before, after, "colimpact_solves_total", model="linear") == 1
    assert diff(before, after, "colimpact_solves_total", model="fe") == 0
    assert diff(before, after, "colimpact_cache_hits_total") == 1
    assert diff(before, after, "colimpact_cache_misses_total") == 3  # two solves and the map
    ref = "colimpact_refusals_total"
    assert diff(before, after, ref, reason="bad_request") == 1
    assert diff(before, after, ref, reason="not_found") == 1
    assert diff(before, after, ref, reason="method_not_allowed") == 1
    total_refusals = sum(v for (n, _), v in after.samples.items() if n == ref)
    non_2xx = sum(v for (n, l), v in after.samples.items() if n == req and not dict(l)["code"].startswith("2"))
    assert total_refusals == non_2xx == 3

    hist = check_histograms(after)
    hb = check_histograms(before)
    assert hist[SOLVE]["count"] - hb[SOLVE]["count"] == 5
    assert hist["other"]["count"] - hb["other"]["count"] == 1

    # Types, and the gauges present.
    assert after.type_of("colimpact_requests") == "counter"
    assert after.type_of("colimpact_solves") == "counter"
    assert after.type_of("colimpact_refusals") == "counter"
    assert after.type_of("colimpact_cache_hits") == "counter"
    assert after.type_of("colimpact_cache_misses") == "counter"
    assert after.type_of("colimpact_cache_write_drops") == "counter"
    for g in ("colimpact_cache_rows", "colimpact_cache_bytes", "colimpact_lane_in_flight",
              "colimpact_lane_queue_depth", "colimpact_build_info", "process_start_time_seconds",
              "colimpact_cache_enabled"):
        assert after.type_of(g) == "gauge", g
    assert after.value("colimpact_lane_in_flight", lane="long") == 0
    assert after.value("colimpact_lane_queue_depth", lane="long") == 0
    assert after.value("colimpact_lane_in_flight_limit", lane="long") >= 1
    assert after.value("colimpact_cache_enabled") == 1
    info = [smp for smp in after.families["colimpact_build_info"].samples]
    assert len(info) == 1 and info[0].value == 1 and info[0].labels["version"], info
    version = s.request("GET", "/v1/version").json()["service"]
    assert info[0].labels["version"] == version
    start = after.value("process_start_time_seconds")
    assert time.time() - 600 < start <= time.time()

    # The writer commits within milliseconds: three rows, their bytes.
    deadline = time.monotonic() + 5
    while True:
        sc = scrape(s)
        if sc.value("colimpact_cache_rows") == 3 or time.monotonic() > deadline:
            break
        time.sleep(0.05)
    assert sc.value("colimpact_cache_rows") == 3, sc.text
    assert sc.value("colimpact_cache_bytes") > 1000
    assert sc.value("colimpact_cache_writes_total") == 3
    assert sc.value("colimpact_cache_write_drops_total") == 0


def test_rows_survive_a_restart(make_server, tmp_path):
    """The row gauge is counted when the writer opens the file, then kept."""
    db = str(tmp_path / "rows.db")
    s = make_server(db=db)
    for k in range(3):
        assert s.solve({"model": "linear", "params": {"m": 2 + k, "v": 1}, "options": {"history": 0}}).status == 200
    s.stop_and_check()
    s2 = make_server(db=db)
    sc = scrape(s2)
    assert sc.value("colimpact_cache_rows") == 3, sc.text
    # A replaced row adds none.
    assert s2.solve({"model": "linear", "params": {"m": 9, "v": 1}, "options": {"history": 0}}).status == 200
    deadline = time.monotonic() + 5
    while scrape(s2).value("colimpact_cache_rows") != 4 and time.monotonic() < deadline:
        time.sleep(0.05)
    assert scrape(s2).value("colimpact_cache_rows") == 4


def test_head_and_budget_refusal(make_server):
    s = make_server()
    r = s.request("HEAD", "/metrics")
    assert r.status == 200 and r.body == b"" and r.header("Content-Type") == CTYPE
    before = scrape(s)
    dear = {"model": "fe", "params": {"m": 6, "v": 1, "e": 0.01, "eps_E": 0.001, "N": 1000},
            "options": {"fe_elements": 256, "history": 0}}
    r = s.solve(dear)
    assert r.status == 422 and r.json()["error"]["code"] == "limit_exceeded", r
    after = scrape(s)
    assert diff(before, after, "colimpact_refusals_total", reason="budget") == 1
    assert diff(before, after, "colimpact_cache_misses_total") == 0  # refused: no miss
    assert diff(before, after, "colimpact_solves_total", model="fe") == 0


def big_map(e):
    """A 250 x 250 map of the default box (~2.6 s alone on 2 cores)."""
    return {"e": e, "alpha": 0, "N": 1, "m_range": [0.01, 1000], "v_range": [0.03, 30], "grid": [250, 250]}


def test_answers_while_the_long_lane_is_full(make_server):
    s = make_server(["--threads", "2", "--long-threads", "1", "--long-queue", "1"])
    before = scrape(s)
    results = {}

    def run(name, e):
        results[name] = s.request("POST", REGIONS, json.dumps(big_map(e)).encode(), JSON_HEADERS, timeout=60)

    threads = [threading.Thread(target=run, args=("map%d" % i, 0.02 + i / 1000.0)) for i in range(2)]
    threads[0].start()
    time.sleep(0.3)
    threads[1].start()
    time.sleep(0.3)
    t0 = time.monotonic()
    during = scrape(s)
    took = time.monotonic() - t0
    third = s.request("POST", REGIONS, json.dumps(big_map(0.025)).encode(), JSON_HEADERS)
    for t in threads:
        t.join(60)
    assert all(results[k].status == 200 for k in results), results
    assert took < 0.5, "/metrics took %.0f ms while the long lane was full" % (took * 1e3)
    assert during.value("colimpact_lane_in_flight", lane="long") == 1, during.text
    assert during.value("colimpact_lane_queue_depth", lane="long") == 1, during.text
    assert during.value("colimpact_lane_queue_limit", lane="long") == 1
    assert third.status == 503 and third.json()["error"]["code"] == "overloaded", third
    after = scrape(s)
    assert diff(before, after, "colimpact_refusals_total", reason="long_lane_full") == 1
    assert diff(before, after, "colimpact_requests_total", endpoint=REGIONS, code="200") == 2
    assert diff(before, after, "colimpact_requests_total", endpoint=REGIONS, code="503") == 1
    # A job counts itself out before its answer is handed on.
    assert after.value("colimpact_lane_in_flight", lane="long") == 0
    hist = check_histograms(after)
    slow = [le for le, v in hist[REGIONS]["buckets"] if v >= 2]
    assert slow and slow[0] >= 0.25, "two maps of seconds in a fast bucket: %r" % hist[REGIONS]
