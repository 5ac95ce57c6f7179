"""Long jobs: a map, sweep or batch with "async": true answers 202 with a
Location; GET /v1/jobs/ID reports its state and progress, and its result
when done; DELETE cancels; jobs survive a restart of the server (SIGTERM:
queued again; kill -9: run again from the start, counted in restarts).

The job store is its own SQLite file beside the cache (--jobs-db, default
the --db name with -jobs before .db), so a restart on the same --db finds
its jobs.
"""

import json
import os
import time

import pytest

from conftest import Server, check_json

REGIONS = "/v1/regions"
JSON = {"Content-Type": "application/json"}
SANITIZED = "build-san" in os.environ.get("COLIMPACT_BIN", "")


def big_map(grid=400, e=0.01):
    """The default box at grid x grid (400: the issue's map, ~8 s alone on
    2 cores; the sanitizer build several times that)."""
    return {"e": e, "alpha": 0, "N": 1, "m_range": [0.01, 1000], "v_range": [0.03, 30],
            "grid": [grid, grid]}


def post(s, path, body, **kw):
    return s.request("POST", path, json.dumps(body).encode(), JSON, **kw)


def submit(s, path, body):
    r = post(s, path, dict(body, **{"async": True}))
    assert r.status == 202, r
    doc = check_json(r)
    assert set(doc) == {"id", "state", "location"}, doc
    assert r.header("Location") == "/v1/jobs/" + doc["id"] == doc["location"], r.headers
    assert len(doc["id"]) == 32 and all(c in "0123456789abcdef" for c in doc["id"]), doc
    return doc


def job(s, jid):
    r = s.request("GET", "/v1/jobs/" + jid)
    assert r.status == 200, r
    return check_json(r)


def wait_for(s, jid, pred, timeout, every=0.1):
    """Poll the job until pred(doc); the doc, or an AssertionError with the
    last state."""
    deadline = time.monotonic() + timeout
    doc = None
    while time.monotonic() < deadline:
        doc = job(s, jid)
        if pred(doc):
            return doc
        time.sleep(every)
    raise AssertionError("job %s: condition not met within %.0f s; last %r" % (jid, timeout, doc))


def running_with_progress(doc):
    return doc["state"] == "running" and doc["progress"]["solves_done"] > 0


def finished(doc):
    return doc["state"] in ("done", "failed", "cancelled")


def without_run_facts(answer):
    """An answer without what differs between two runs of the same
    question: the compute time and whether it came from the cache."""
    doc = json.loads(answer)
    doc.pop("cached", None)
    doc.get("cost", {}).pop("compute_ms", None)
    return doc


def documented(contract, path, method, status, doc):
    schema = contract.response_schema(path, method, status)
    assert schema is not None, "api/openapi.yaml documents no %d for %s %s" % (status, method, path)
    errs = contract.errors(schema, doc)
    assert not errs, "%s %s %d does not match the contract:\n%s" % (method, path, status,
                                                                     "\n".join(errs))


def test_a_400_map_job_shows_progress_survives_kill9_and_equals_the_synchronous_map(
        make_server, tmp_path, contract):
    db = str(tmp_path / "jobs-cache.db")
    s = make_server(db=db)
    sub = submit(s, REGIONS, big_map())
    jid = sub["id"]

    first = wait_for(s, jid, running_with_progress, 60)
    p1 = first["progress"]
    assert p1["solves_expected"] >= p1["solves_done"] > 0, p1
    assert 0 < p1["fraction"] < 1 and p1["elapsed_s"] >= 0, p1
    assert p1["remaining_s"] is None or p1["remaining_s"] > 0, p1
    documented(contract, "/v1/jobs/{id}", "get", 200, first)
    later = wait_for(s, jid, lambda d: finished(d) or
                     d["progress"]["solves_done"] > p1["solves_done"], 60)
    if later["state"] == "running":
        assert later["progress"]["fraction"] >= p1["fraction"], (p1, later["progress"])
        assert later["progress"]["elapsed_s"] > p1["elapsed_s"], (p1, later["progress"])

    if finished(later):
        pytest.fail("the map finished before it could be interrupted: %r" % later["progress"])
    s.kill9()
    s2 = make_server(db=db)  # the same cache and job store
    after = job(s2, jid)
    assert after["state"] in ("queued", "running"), after
    assert after["restarts"] == 1, after
    done = wait_for(s2, jid, finished, 300, every=0.5)
    assert done["state"] == "done" and done["status"] == 200, done
    assert done["progress"]["fraction"] == 1 and done["restarts"] == 1, done
    documented(contract, "/v1/jobs/{id}", "get", 200, done)

    res = s2.request("GET", done["result_url"])
    assert res.status == 200 and res.header("Content-Type") == "application/json", res
    assert json.loads(res.body) == done["result"], "the embedded result differs from /result"

    # The same question asked synchronously of a server that has never seen it.
    fresh = make_server(args=("--max-request-seconds", "0"))
    sync = post(fresh, REGIONS, big_map(), timeout=300)
    assert sync.status == 200, sync
    assert without_run_facts(res.body) == without_run_facts(sync.body), \
        "the job's map differs from the synchronous one"


def test_a_finished_job_survives_a_restart_and_a_sigterm_requeues_a_running_one(
        make_server, tmp_path):
    db = str(tmp_path / "c.db")
    s = make_server(db=db)
    small = submit(s, "/v1/sweep", {"vary": "m", "values": [2, 4, 6], "fixed": {"v": 1, "e": 0.01}})
    wait_for(s, small["id"], finished, 60)
    long = submit(s, REGIONS, big_map(300))
    wait_for(s, long["id"], running_with_progress, 60)
    s.stop_and_check()  # SIGTERM: the running map goes back to the queue

    s2 = make_server(db=db)
    kept = job(s2, small["id"])
    assert kept["state"] == "done" and kept["result"]["points"], kept
    resumed = job(s2, long["id"])
    assert resumed["state"] in ("queued", "running") and resumed["restarts"] == 0, resumed
    done = wait_for(s2, long["id"], finished, 300, every=0.5)
    assert done["state"] == "done", done


def test_a_job_interrupted_too_often_fails_and_says_so(make_server, tmp_path):
    db = str(tmp_path / "c.db")
    s = make_server(db=db)
    jid = submit(s, REGIONS, big_map(400, e=0.02))["id"]
    for restarts in range(3):  # two are resumed, the third time it fails
        wait_for(s, jid, running_with_progress, 60)
        s.kill9()
        s = make_server(db=db)
        doc = job(s, jid)
        if restarts < 2:
            assert doc["state"] in ("queued", "running") and doc["restarts"] == restarts + 1, doc
    assert doc["state"] == "failed" and doc["status"] == 503, doc
    assert doc["error_result"]["error"]["code"] == "interrupted", doc
    res = s.request("GET", doc["result_url"])
    assert res.status == 503 and check_json(res)["error"]["code"] == "interrupted", res


def test_delete_cancels_a_running_job_then_removes_it(make_server, contract):
    s = make_server(args=("--job-threads", "1"))
    jid = submit(s, REGIONS, big_map(400, e=0.03))["id"]
    wait_for(s, jid, running_with_progress, 60)
    r = s.request("DELETE", "/v1/jobs/" + jid)
    assert r.status == 200, r
    doc = check_json(r)
    assert doc["state"] == "cancelled", doc
    documented(contract, "/v1/jobs/{id}", "delete", 200, doc)
    assert job(s, jid)["state"] == "cancelled"
    r = s.request("GET", "/v1/jobs/%s/result" % jid)
    assert r.status == 409 and check_json(r)["error"]["code"] == "not_ready", r
    # The worker is free again: a small job runs at once.
    small = submit(s, "/v1/sweep", {"vary": "v", "values": [0.5, 1], "fixed": {"m": 6, "e": 0.01}})
    assert wait_for(s, small["id"], finished, 30)["state"] == "done"
    r = s.request("DELETE", "/v1/jobs/" + jid)
    assert r.status == 204 and r.body == b"", r
    r = s.request("GET", "/v1/jobs/" + jid)
    assert r.status == 404 and check_json(r)["error"]["field"] == "id", r


def test_a_queued_job_is_cancelled_before_it_runs(make_server):
    s = make_server(args=("--job-threads", "1"))
    first = submit(s, REGIONS, big_map(400, e=0.04))["id"]
    wait_for(s, first, running_with_progress, 60)
    second = submit(s, REGIONS, big_map(200, e=0.04))["id"]
    assert job(s, second)["state"] == "queued"
    r = s.request("GET", "/v1/jobs/%s/result" % second)
    assert r.status == 409, r
    assert s.request("DELETE", "/v1/jobs/" + second).status == 200
    assert s.request("DELETE", "/v1/jobs/" + first).status == 200
    time.sleep(0.5)
    doc = job(s, second)
    assert doc["state"] == "cancelled" and doc["started"] is None, doc


def test_a_cached_question_is_a_job_done_at_once(make_server):
    s = make_server()
    sweep = {"vary": "m", "values": [3, 6], "fixed": {"v": 1, "e": 0.01}, "format": "svg"}
    m = {"e": 0.01, "alpha": 0, "N": 1, "m_range": [1, 100], "v_range": [0.1, 10], "grid": [20, 20]}
    sync = post(s, REGIONS, m)
    assert sync.status == 200, sync
    sub = submit(s, REGIONS, m)
    assert sub["state"] == "done", sub  # the cache had it
    doc = job(s, sub["id"])
    assert doc["result"]["cached"] is True and doc["status"] == 200, doc
    assert without_run_facts(json.dumps(doc["result"])) == without_run_facts(sync.body)
    # A picture is not embedded: its link gives it with its media type.
    pic = submit(s, "/v1/sweep", sweep)
    done = wait_for(s, pic["id"], finished, 60)
    assert "result" not in done and done["state"] == "done", done
    res = s.request("GET", done["result_url"])
    assert res.status == 200 and res.header("Content-Type") == "image/svg+xml", res
    assert res.body.startswith(b"<?xml") or res.body.startswith(b"<svg"), res.body[:80]


def test_a_batch_job_answers_every_item(make_server):
    s = make_server()
    items = [{"model": "first_order", "params": {"m": m, "v": 1, "e": 0.01},
              "options": {"history": 0}} for m in (2, 6)]
    items.append({"params": {"m": -1, "v": 1}})
    sub = submit(s, "/v1/batch", {"requests": items})
    done = wait_for(s, sub["id"], finished, 60)
    assert done["state"] == "done", done
    res = done["result"]["results"]
    assert len(res) == 3 and "cr" in res[0] and "cr" in res[1], res
    assert res[2]["status"] == 400 and res[2]["error"]["field"] == "params.m", res[2]


@pytest.mark.parametrize("path,body,status,field", [
    (REGIONS, dict(big_map(), **{"async": "yes"}), 400, "async"),
    (REGIONS, dict(big_map(), **{"async": 1}), 400, "async"),
    (REGIONS, dict(big_map(), **{"async": True, "grid": [401, 10]}), 400, "grid"),
    ("/v1/sweep", {"vary": "m", "values": [], "fixed": {"v": 1}, "async": True}, 400, "values"),
    ("/v1/batch", {"requests": "x", "async": True}, 400, "requests"),
    ("/v1/solve", {"params": {"m": 6, "v": 1}, "async": True}, 400, "async"),
])
def test_a_bad_job_is_refused_at_once_naming_the_field(server, path, body, status, field):
    r = post(server, path, body)
    assert r.status == status, r
    assert check_json(r)["error"]["field"] == field, r


def test_a_job_over_the_job_budget_is_refused_with_422(make_server):
    s = make_server(args=("--job-max-seconds", "1"))
    r = post(s, REGIONS, dict(big_map(), **{"async": True}))
    assert r.status == 422, r
    assert check_json(r)["error"]["code"] == "limit_exceeded", r


def test_async_false_is_the_synchronous_answer(server):
    m = {"e": 0.01, "alpha": 0, "N": 1, "m_range": [1, 10], "v_range": [0.1, 1], "grid": [12, 12]}
    a = post(server, REGIONS, dict(m, **{"async": False}))
    assert a.status == 200 and check_json(a)["cached"] is False, a


@pytest.mark.parametrize("method,path,status,field", [
    ("GET", "/v1/jobs/" + "0" * 32, 404, "id"),
    ("GET", "/v1/jobs/not-an-id", 404, "id"),
    ("GET", "/v1/jobs/" + "A" * 32, 404, "id"),
    ("DELETE", "/v1/jobs/" + "0" * 32, 404, "id"),
    ("GET", "/v1/jobs/" + "0" * 32 + "/other", 404, "path"),
    ("DELETE", "/v1/jobs/" + "0" * 32 + "/result", 405, "method"),
    ("POST", "/v1/jobs/" + "0" * 32, 405, "method"),
])
def test_job_paths_refuse_what_is_not_a_job(server, method, path, status, field):
    r = server.request(method, path, b"{}" if method == "POST" else None,
                       JSON if method == "POST" else None)
    assert r.status == status, r
    assert check_json(r)["error"]["field"] == field, r


def test_past_max_jobs_a_job_is_answered_503_with_retry_after(make_server):
    s = make_server(args=("--max-jobs", "1", "--job-threads", "1"))
    first = submit(s, REGIONS, big_map(400, e=0.05))["id"]
    r = post(s, REGIONS, dict(big_map(300, e=0.05), **{"async": True}))
    assert r.status == 503 and r.header("Retry-After"), r
    assert check_json(r)["error"]["code"] == "overloaded", r
    assert s.request("DELETE", "/v1/jobs/" + first).status == 200


def test_an_unusable_job_store_leaves_jobs_off_and_the_rest_served(make_server, tmp_path):
    bad = tmp_path / "not-a-dir" / "x.db"
    s = make_server(args=("--jobs-db", str(bad)))
    assert "no jobs" in s.stderr_text()
    r = post(s, REGIONS, dict(big_map(20), **{"async": True}))
    assert r.status == 503 and check_json(r)["error"]["code"] == "jobs_off", r
    assert s.request("GET", "/healthz").status == 200
