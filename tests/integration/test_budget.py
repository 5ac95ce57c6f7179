"""The work budget over HTTP: a request whose estimate exceeds the budget is
refused before any work, one that runs past its deadline is stopped with
503 deadline_exceeded, and a client that disconnects has its computation
cancelled (the log says so)."""

import json
import signal
import socket
import threading
import time

from conftest import Reply
from test_http import JSON_HEADERS, SOLVE, expect_error

# Measured on main: 256,000 elements at ~17 ms a step, ~10 hours.
TEN_HOURS = {
    "model": "fe",
    "params": {"m": 6, "v": 1, "e": 0.01, "eps_E": 0.001, "N": 1000},
    "options": {"fe_elements": 256, "history": 0},
}


def expensive_but_allowed():
    """Finite elements in the collapse region: estimated at 4.2 s (the
    collapse's long response counted: 561 tau, 512 elements, about 79,000
    steps), takes about 3.6 s: admitted under the default 30 s, and long
    enough to be under way when its client leaves."""
    return {
        "model": "fe",
        "params": {"m": 30, "v": 3, "e": 0.01, "eps_E": 0.001, "N": 32},
        "options": {"fe_elements": 16, "history": 0},
    }


def too_dear_for(seconds, bays=100):
    """8 elements a bay for ~35,500 steps at 100 bays: estimated at 3.0 s
    (about 2 s measured); at 55 bays 0.89 s (about 0.55 s); at 50, 0.74 s."""
    return {
        "model": "fe",
        "params": {"m": 6, "v": 1, "e": 0.01, "eps_E": 0.001, "N": bays},
        "options": {"fe_elements": 8, "history": 0, "max_seconds": seconds},
    }


def solve_while_stalled(s, body, stall_after=0.2, stall_for=1.0):
    """The estimate is on the safe side: a run goes past its deadline only
    on a machine slower than the one the estimate was measured on.  Be that
    machine: stop the server (SIGSTOP) stall_after seconds into the request
    for stall_for seconds, then let it go on.  Returns (reply, seconds from
    the request to the answer, seconds from SIGCONT to the answer)."""
    done = {}

    def run():
        done["reply"] = s.solve(body)
        done["at"] = time.monotonic()

    t = threading.Thread(target=run)
    t0 = time.monotonic()
    t.start()
    time.sleep(stall_after)
    s.proc.send_signal(signal.SIGSTOP)
    time.sleep(stall_for)
    s.proc.send_signal(signal.SIGCONT)
    resumed = time.monotonic()
    t.join(30)
    assert "reply" in done, "no answer within 30 s of SIGCONT"
    return done["reply"], done["at"] - t0, done["at"] - resumed


def test_ten_hour_request_refused_fast(make_server, contract):
    s = make_server()
    body = json.dumps(TEN_HOURS).encode()
    conn = s.connection()
    try:
        conn.connect()
        t0 = time.monotonic()
        conn.request("POST", SOLVE, body, JSON_HEADERS)
        resp = conn.getresponse()
        data = resp.read()
        took = time.monotonic() - t0
    finally:
        conn.close()
    assert took < 0.1, "the refusal took %.3f s" % took

    reply = Reply(resp.status, resp.headers, data)
    err = expect_error(contract, reply, 422, "limit_exceeded", "options.fe_elements")
    assert "256000 elements" in err["message"] and "30 s" in err["message"], err
    print("10-hour request refused in %.1f ms" % (took * 1e3))


def test_request_asks_for_less(make_server, contract):
    s = make_server()
    err = expect_error(contract, s.solve(too_dear_for(0.5)), 422, "limit_exceeded", "params.N")
    assert "0.5 s" in err["message"] and "800 elements" in err["message"], err


def test_deadline_stops_the_computation(make_server, contract):
    s = make_server(["--max-request-seconds", "1"])
    since = s.mark()
    # estimated at 0.89 s: admitted under 1 s; stalled past its deadline
    reply, took, after = solve_while_stalled(s, too_dear_for(0, bays=55))
    err = expect_error(contract, reply, 503, "deadline_exceeded", "options.max_seconds")
    assert "deadline of 1 s" in err["message"], err
    assert after < 0.1, "answered %.3f s after the server went on, not at once" % after
    assert took > 1.0, "answered after %.3f s, before the 1 s deadline" % took
    got = s.wait_lines(lambda l: "deadline of 1 s passed: computation cancelled" in l, 1, since)
    assert got, "no cancel line in the log:\n%s" % "\n".join(s.log_lines(since))
    # the server goes on answering
    assert s.solve({"params": {"m": 6.5, "v": 1}, "options": {"history": 0}}).status == 200


def test_request_deadline_shorter_than_the_server(make_server, contract):
    s = make_server()  # 30 s
    # estimated at 0.74 s: admitted under its own 0.9 s.  The stall must
    # come while it computes: a third of the way through a run of the same
    # size (another m, so that it is not a cache hit), however fast this
    # machine is.
    probe = too_dear_for(30, bays=50)
    probe["params"]["m"] = 6.01
    t0 = time.monotonic()
    assert s.solve(probe).status == 200
    run_s = time.monotonic() - t0
    reply, took, after = solve_while_stalled(s, too_dear_for(0.9, bays=50), stall_after=min(0.2, run_s / 3))
    err = expect_error(contract, reply, 503, "deadline_exceeded")
    assert "deadline of 0.9 s" in err["message"], err
    assert after < 0.1, "answered %.3f s after the server went on" % after


def test_disconnect_cancels(make_server):
    s = make_server()
    since = s.mark()
    body = json.dumps(expensive_but_allowed()).encode()
    sock = socket.create_connection((s.host, s.port), timeout=10)
    head = (
        "POST %s HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
        "Content-Length: %d\r\n\r\n" % (SOLVE, len(body))
    ).encode()
    sock.sendall(head + body)
    time.sleep(0.3)  # the computation is under way
    t0 = time.monotonic()
    sock.close()
    got = s.wait_lines(lambda l: "client disconnected: computation cancelled" in l, 1, since, timeout=5)
    seen = time.monotonic() - t0
    assert got, "no cancel line in the log:\n%s" % "\n".join(s.log_lines(since))
    assert seen < 0.5, "cancelled %.3f s after the disconnect" % seen
    print(got[0])
    # the worker is free again
    assert s.solve({"params": {"m": 6.25, "v": 1}, "options": {"history": 0}}).status == 200


def test_sweep_and_regions_refused(make_server, contract):
    s = make_server()
    sweep = {
        "vary": "m",
        "values": {"from": 1, "to": 30, "points": 10000, "log": True},
        "fixed": {"v": 1, "e": 0.01, "eps_E": 0.001},
        "model": "auto",
        "options": {"tolerance": 1e-8},
    }
    r = s.request("POST", "/v1/sweep", json.dumps(sweep).encode(), JSON_HEADERS)
    expect_error(contract, r, 422, "limit_exceeded", "points", path="/v1/sweep")
    regions = {
        "e": 0.01,
        "N": 1,
        "m_range": [1e-6, 1e6],
        "v_range": [1e-6, 1e3],
        "grid": [400, 400],
        "tol_m": 1e-6,
    }
    r = s.request("POST", "/v1/regions", json.dumps(regions).encode(), JSON_HEADERS)
    expect_error(contract, r, 422, "limit_exceeded", "grid", path="/v1/regions")
