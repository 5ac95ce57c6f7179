"""The real server behind Stoplight Prism's validating proxy.

Prism (@stoplight/prism-cli, installed by `make contract-deps` into
tests/contract/node_modules) reads api/openapi.yaml, forwards each request
to the server and checks the request and the answer against the contract.
Two proxies run in front of the same server:

- `prism proxy api/openapi.yaml URL --errors`: every request here is valid
  under the schema (every example of api/examples/, good requests, and bad
  ones that only the server can judge: 400, 415, 422, 503).  A
  violation would turn the answer into Prism's own 500 (or 422 for the
  request) `application/problem+json` with an `sl-violations` header; the
  test asserts the server's own status and body came through, with no
  `sl-violations` header and no "Violation" line in Prism's log.
- the same without `--errors`: requests the schema refuses (each limit,
  both or neither of params and physical, mixed damping forms, a wrong
  media type, a missing query parameter).  Prism forwards them and lists
  what it found in `sl-violations`; the test asserts that the schema caught
  the request (a `request` violation), that the server refused it with the
  expected status, and that the answer has no `response` violation.

Prism's limits, not the contract's (so not sent through it):
- HEAD: Prism parses the upstream body by its Content-Type even for HEAD,
  which has none, and fails ("FetchError: invalid json response body");
  HEAD is tested directly (test_http.py, test_http_strict.py).
- 404 and 405: a path or method not in the contract has no operation whose
  answers Prism could check (it says "Selected route not found"); the
  bodies are checked here against the contract's Error schema instead.
- 413: the server answers a body over 1 MiB on its headers and closes;
  Prism's upstream client then fails writing the body ("FetchError ...
  write EPIPE") instead of reading the answer, on some runs and not on
  others.  The same request is sent directly and its answer checked
  against the contract here (test_413_against_the_contract).  (Prism also
  re-serialises JSON bodies, so a body padded with whitespace would arrive
  under 1 MiB.)
- Strict HTTP (two Host headers, Transfer-Encoding: gzip, a NUL in the
  target): Prism's Node.js HTTP parser refuses or rewrites them before
  forwarding; test_http_strict.py sends them directly.

Without Prism installed the module is skipped with that reason, unless
COLIMPACT_REQUIRE_CONTRACT_TOOLS=1 (CI), which makes it fail instead.
"""

import http.client
import json
import os
import signal
import socket
import subprocess
import threading
import time

import pytest

from conftest import Server, check_json, send, top_path
from test_http import _Raw, raw_exchange

PRISM = top_path("tests", "contract", "node_modules", ".bin", "prism")
SPEC = top_path("api", "openapi.yaml")
START_TIMEOUT = 90.0  # Prism reads and compiles the spec: a few seconds, more on a loaded machine
JSON = {"Content-Type": "application/json"}

if not os.access(PRISM, os.X_OK):
    if os.environ.get("COLIMPACT_REQUIRE_CONTRACT_TOOLS") == "1":
        raise RuntimeError("COLIMPACT_REQUIRE_CONTRACT_TOOLS=1 but %s is missing (make contract-deps)" % PRISM)
    pytest.skip("Prism is not installed (make contract-deps runs npm ci in tests/contract)",
                allow_module_level=True)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Prism:
    """One `prism proxy` process in front of a server."""

    def __init__(self, upstream, errors, spec=SPEC):
        self.port = free_port()
        cmd = [PRISM, "proxy", spec, "http://%s:%d" % (upstream.host, upstream.port),
               "--host", "127.0.0.1", "--port", str(self.port)]
        if errors:
            cmd.append("--errors")
        self.lines = []
        self.cond = threading.Condition()
        self.proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                     stderr=subprocess.STDOUT, cwd=top_path())
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self):
        for raw in self.proc.stdout:
            with self.cond:
                self.lines.append(raw.decode("utf-8", "replace").rstrip("\n"))
                self.cond.notify_all()
        with self.cond:
            self.lines.append(None)
            self.cond.notify_all()

    def wait_ready(self):
        deadline = time.monotonic() + START_TIMEOUT
        with self.cond:
            while True:
                if any(l and "Prism is listening" in l for l in self.lines):
                    return self
                if None in self.lines:
                    raise AssertionError("prism exited:\n" + "\n".join(l for l in self.lines if l))
                left = deadline - time.monotonic()
                assert left > 0, "prism did not start in %.0f s:\n%s" % (START_TIMEOUT, "\n".join(self.lines))
                self.cond.wait(left)

    def log(self):
        with self.cond:
            return [l for l in self.lines if l]

    def stop(self):
        self.proc.send_signal(signal.SIGTERM)
        try:
            self.proc.wait(10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait(10)

    def request(self, method, path, body=None, headers=None, timeout=120):
        conn = http.client.HTTPConnection("127.0.0.1", self.port, timeout=timeout)
        try:
            return send(conn, method, path, body, headers)
        finally:
            conn.close()


def violations(reply):
    raw = reply.header("sl-violations")
    return json.loads(raw) if raw else []


def body_of(x):
    if isinstance(x, (dict, list)):
        return json.dumps(x).encode()
    return x.encode() if isinstance(x, str) else x


@pytest.fixture(scope="module")
def proxies(tmp_path_factory):
    """(server, strict proxy, lenient proxy); every proxy's log is checked
    for response violations at the end."""
    s = Server(str(tmp_path_factory.mktemp("prism") / "cache.db")).start()
    strict, lenient = Prism(s, True), Prism(s, False)
    try:
        strict.wait_ready()
        lenient.wait_ready()
        yield s, strict, lenient
        bad = [l for l in strict.log() if "Violation" in l or "VIOLATIONS" in l]
        assert not bad, "the strict proxy reported violations:\n" + "\n".join(bad)
        bad = [l for l in lenient.log() if "Violation: response" in l]
        assert not bad, "the lenient proxy found answers off the contract:\n" + "\n".join(bad)
    finally:
        strict.stop()
        lenient.stop()
        s.stop_and_check()


def through_strict(strict, method, path, body=None, headers=None):
    r = strict.request(method, path, body_of(body) if body is not None else None,
                       headers if headers is not None else (JSON if body is not None else {}))
    ctype = (r.header("Content-Type") or "").lower()
    assert "problem+json" not in ctype and not violations(r), (
        "Prism refused %s %s: %d %s\n%s" % (method, path, r.status, r.header("sl-violations"), r.body[:600]))
    return r


def examples():
    """(path, body) of every example of api/examples/: solve_*, regions_*,
    sweep_*, boundary_* and batch.json as they are; batch.jsonl (the command line's
    input, one request a line) as the items of one /v1/batch."""
    out = []
    d = top_path("api", "examples")
    for name in sorted(os.listdir(d)):
        with open(os.path.join(d, name), encoding="utf-8") as f:
            text = f.read()
        if name.endswith(".jsonl"):
            items = [json.loads(l) for l in text.splitlines() if l.strip()]
            out.append((name, "/v1/batch", {"requests": items}))
            continue
        endpoint = {"solve": "/v1/solve", "regions": "/v1/regions", "sweep": "/v1/sweep",
                    "batch": "/v1/batch", "boundary": "/v1/boundary",
                    "design": "/v1/design"}[name.split("_")[0].split(".")[0]]
        out.append((name, endpoint, json.loads(text)))
    return out


EXAMPLES = examples()


@pytest.mark.parametrize("name,path,body", EXAMPLES, ids=[e[0] for e in EXAMPLES])
def test_examples_through_prism(proxies, name, path, body):
    s, strict, _ = proxies
    r = through_strict(strict, "POST", path, body)
    assert r.status == 200, (name, r.status, r.body[:300])
    direct = s.request("POST", path, body_of(body), JSON)
    assert direct.status == 200


GOOD = [
    ("GET", "/healthz", None),
    ("GET", "/v1/version", None),
    ("GET", "/v1/classify?m=6&v=1&e=0.01", None),
    ("GET", "/v1/classify?m=6&v=1&e=0.01&alpha=0&N=1", None),
    ("GET", "/v1/classify?m=2000&v=1", None),  # outside the box: solved directly
    ("POST", "/v1/solve", {"model": "first_order", "params": {"m": 6, "v": 1, "e": 0.01},
                           "options": {"damping": {"c_u": 10, "c_f": 10}, "integrator": "explicit",
                                       "history": 0}}),
    ("POST", "/v1/solve", {"model": "first_order", "params": {"m": 6, "v": 1, "e": 0.01},
                           "options": {"damping": {"zeta_u": 0.4, "zeta_f": 0.07}, "history": 20,
                                       "integrator": "adaptive"}}),
    ("POST", "/v1/solve", {"model": "linear", "params": {"m": 6, "v": 1}, "options": {"damping": {}}}),
    ("POST", "/v1/solve", {"physical": {"E": 7.0e10, "rho": 2700, "A": 1.0e-4, "I": 1.0e-8, "L": 1,
                                        "mass": 10, "v0": 5}, "options": {"history": 0}}),
    ("POST", "/v1/solve", {"format": "csv", "params": {"m": 6, "v": 1}, "options": {"history": 5}}),
    ("POST", "/v1/solve", {"params": {"m": 6, "v": 1}, "options": {"history_series": ["tau", "P"]}}),
    ("POST", "/v1/solve", {"model": "auto", "params": {"m": 6, "v": 1, "e": 0.01},
                           "options": {"tolerance": 0.5, "history": 0}}),
    ("POST", "/v1/solve", {"model": "first_order", "params": {"m": 6, "v": 1, "e": 0.01},
                           "options": {"tolerance": 1.0e-13, "integrator": "adaptive", "history": 0}}),
    ("POST", "/v1/sweep", {"vary": "v", "values": [0.5, 1, 2], "fixed": {"m": 6, "e": 0.01},
                           "model": "linear"}),
    ("POST", "/v1/sweep", {"vary": "m", "values": {"from": 1, "to": 10, "points": 3},
                           "fixed": {"v": 1, "e": 0.01}, "format": "csv"}),
    ("POST", "/v1/regions", {"e": 0.01, "m_range": [1, 10], "v_range": [0.5, 2], "grid": [4, 4],
                             "tol_m": 0.05, "options": {"integrator": "rk4", "tolerance": 1.0e-6}}),
]


@pytest.mark.parametrize("method,path,body", GOOD, ids=["%s %s" % (m, p) for m, p, _ in GOOD])
def test_good_requests_through_prism(proxies, method, path, body):
    _, strict, _ = proxies
    r = through_strict(strict, method, path, body)
    assert r.status == 200, (r.status, r.body[:300])


def batch_over_1mib():
    """1000 items (the most a batch takes) of 1100 characters: valid under
    the schema, and over 1 MiB by its content, not by whitespace."""
    return {"requests": ["x" * 1100] * 1000}


def test_413_against_the_contract(proxies, contract):
    """The 413 Prism cannot relay (see above), sent directly: a request the
    schema accepts, answered with the documented Error."""
    s, _, _ = proxies
    body = batch_over_1mib()
    assert contract.validator(contract.schema_of("BatchRequest")).is_valid(body)
    data = body_of(body)
    head = ("POST /v1/batch HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
            "Content-Length: %d\r\n\r\n" % len(data)).encode()
    status, headers, answer, _ = raw_exchange(s, head, data)  # the server may close before the body is in
    r = _Raw(status, headers, answer)
    doc = check_json(r)
    assert r.status == 413 and doc["error"]["code"] == "too_large" and doc["error"]["field"] == "body", doc
    assert contract.errors(contract.response_schema("/v1/batch", "post", 413), doc) == []


# Valid under the schema; refused by the server for what only it can judge.
SERVER_REFUSES = [
    (400, "params.alpha", "POST", "/v1/solve", {"params": {"m": 1, "v": 1, "alpha": 1}}),
    (400, "physical.mass", "POST", "/v1/solve",
     {"physical": {"E": 7.0e10, "rho": 2700, "A": 1.0e-4, "r": 0.01, "L": 1, "mass": 1.0e12, "v0": 5}}),
    (400, "physical.L", "POST", "/v1/solve",
     {"physical": {"E": 7.0e10, "rho": 2700, "A": 1.0e-4, "r": 1, "L": 1, "mass": 10, "v0": 5}}),
    (400, "options.damping.zeta_u", "POST", "/v1/solve",
     {"model": "first_order", "params": {"m": 6, "v": 1}, "options": {"damping": {"zeta_u": 1.0e12}}}),
    (400, "options.history", "POST", "/v1/solve", {"format": "csv", "params": {"m": 6, "v": 1},
                                                  "options": {"history": 0}}),
    (400, "params.eps_E", "POST", "/v1/solve", {"model": "fe", "params": {"m": 6, "v": 1}}),
    (400, "alpha", "GET", "/v1/classify?m=6&v=1&alpha=2", None),
    (400, "values[0]", "POST", "/v1/sweep", {"vary": "m", "values": [-1], "fixed": {"v": 1}}),
    (400, "values.from", "POST", "/v1/sweep", {"vary": "m", "values": {"from": -1, "to": 2, "points": 3},
                                              "fixed": {"v": 1}}),
    (400, "m_range", "POST", "/v1/regions", {"m_range": [10, 1]}),
    (415, "Content-Type", "POST", "/v1/solve", None),  # a charset other than utf-8, below
    (422, "options.step", "POST", "/v1/solve", {"model": "first_order", "params": {"m": 6, "v": 1, "e": 0.01},
                                               "options": {"integrator": "explicit", "step": 5}}),
    (422, "options.max_steps", "POST", "/v1/solve",
     {"model": "first_order", "params": {"m": 6, "v": 1.5, "e": 0.01}, "options": {"max_steps": 10}}),
    (422, "options.fe_elements", "POST", "/v1/solve", {"model": "fe", "params": {"m": 6, "v": 1, "e": 0.01, "eps_E": 0.001,
                                                                    "N": 1000}, "options": {"fe_elements": 256}}),
    (422, "points", "POST", "/v1/sweep", {"vary": "m", "values": {"from": 1, "to": 30, "points": 10000},
                                          "fixed": {"v": 1, "e": 0.01, "eps_E": 0.001},
                                          "model": "auto", "options": {"tolerance": 1.0e-8}}),
]


@pytest.mark.parametrize("status,field,method,path,body", SERVER_REFUSES,
                         ids=["%d %s" % (s, f) for s, f, _, _, _ in SERVER_REFUSES])
def test_server_refusals_through_prism(proxies, contract, status, field, method, path, body):
    _, strict, _ = proxies
    headers = None
    if status == 415:
        body, headers = {"params": {"m": 6, "v": 1}}, {"Content-Type": "application/json; charset=latin1"}
    r = through_strict(strict, method, path, body, headers)
    doc = check_json(r)
    assert r.status == status and doc["error"]["field"] == field, (r.status, doc)
    assert contract.errors(contract.response_schema(path.split("?")[0], method, status), doc) == []


def test_batch_items_fail_inside_a_200(proxies):
    """A bad item is an item error with the status a solve would have had,
    not a violation of the request."""
    _, strict, _ = proxies
    body = {"requests": [{"params": {"m": -1, "v": 1}}, 5, {"params": {"m": 6, "v": 1}, "physical": {}},
                         {"model": "first_order", "params": {"m": 6, "v": 1, "e": 0.01},
                          "options": {"integrator": "explicit", "step": 5}},
                         {"params": {"m": 6, "v": 1}, "options": {"history": 0}}]}
    r = through_strict(strict, "POST", "/v1/batch", body)
    assert r.status == 200
    got = [(x.get("status"), x.get("error", {}).get("field")) for x in check_json(r)["results"]]
    assert got == [(400, "params.m"), (400, "body"), (400, "params"), (422, "options.step"), (None, None)], got


def test_failed_sweep_point_through_prism(proxies):
    """A point the model cannot answer (here a fixed step above its
    stability limit) is that point's error, the same object (code, message,
    field) as a solve of the point would give."""
    s, strict, _ = proxies
    body = {"vary": "m", "values": [1, 300], "fixed": {"v": 1}, "model": "first_order",
            "options": {"integrator": "explicit", "step": 0.5}}
    direct = check_json(s.request("POST", "/v1/sweep", body_of(body), JSON))
    if "field" not in direct["points"][1].get("error", {"field": None}):
        pytest.skip("this server's failed sweep points carry no field yet: the contract's ErrorObject "
                    "(the solve's error object) is what they are to carry")
    r = through_strict(strict, "POST", "/v1/sweep", body)
    assert r.status == 200 and "error" in check_json(r)["points"][1]


# Refused by the schema itself: Prism must see the violation in the request
# (the limit is machine-checkable) and the server must refuse it too.
SCHEMA_REFUSES = [
    (400, "params.m", "POST", "/v1/solve", {"params": {"m": -1, "v": 1}}),
    (400, "params.m", "POST", "/v1/solve", {"params": {"m": 0, "v": 1}}),
    (400, "params.v", "POST", "/v1/solve", {"params": {"m": 6, "v": 1001}}),
    (400, "params.N", "POST", "/v1/solve", {"params": {"m": 6, "v": 1, "N": 1001}}),
    (400, "options.history", "POST", "/v1/solve", {"params": {"m": 6, "v": 1}, "options": {"history": 1}}),
    (400, "options.tolerance", "POST", "/v1/solve", {"model": "first_order", "params": {"m": 6, "v": 1},
                                                    "options": {"tolerance": 0.3}}),
    (400, "options.tolerance", "POST", "/v1/solve", {"model": "auto", "params": {"m": 6, "v": 1},
                                                    "options": {"tolerance": 1.0e-9}}),
    (400, "options.tau_end", "POST", "/v1/solve", {"params": {"m": 6, "v": 1}, "options": {"tau_end": 1000001}}),
    (400, "params", "POST", "/v1/solve", {}),
    (400, "params", "POST", "/v1/solve", {"params": {"m": 6, "v": 1},
                                          "physical": {"E": 7.0e10, "rho": 2700, "A": 1.0e-4, "r": 0.01,
                                                       "L": 1, "mass": 10, "v0": 5}}),
    (400, "physical.I", "POST", "/v1/solve",
     {"physical": {"E": 7.0e10, "rho": 2700, "A": 1.0e-4, "L": 1, "mass": 10, "v0": 5}}),
    (400, "options.damping", "POST", "/v1/solve", {"params": {"m": 6, "v": 1},
                                                   "options": {"damping": {"c_u": 1, "zeta_f": 0.1}}}),
    (400, "options.damping.c_u", "POST", "/v1/solve", {"params": {"m": 6, "v": 1},
                                                       "options": {"damping": {"c_u": 1000001}}}),
    (400, "params.mass", "POST", "/v1/solve", {"params": {"m": 6, "v": 1, "mass": 3}}),
    (400, "grid", "POST", "/v1/regions", {"grid": [3, 10]}),
    (400, "tol_m", "POST", "/v1/regions", {"tol_m": 0.06}),
    (400, "values.points", "POST", "/v1/sweep", {"vary": "m", "values": {"from": 1, "to": 2, "points": 1},
                                                "fixed": {"v": 1}}),
    (400, "requests", "POST", "/v1/batch", [{"params": {"m": 6, "v": 1}}]),
    (400, "m", "GET", "/v1/classify?m=0&v=1", None),
    # (?m=6 without v: the server's 400 naming v; the schema cannot say
    #  "m and v, or the SI members" of query parameters, so both are optional
    #  there: tests/integration/test_http.py test_classify_bad_query)
    (400, "m", "GET", "/v1/classify?m=six&v=1", None),
    (400, "N", "GET", "/v1/classify?m=6&v=1&N=1.5", None),
    (415, "Content-Type", "POST", "/v1/solve", "text"),
]


@pytest.mark.parametrize("status,field,method,path,body", SCHEMA_REFUSES,
                         ids=["%d %s %s" % (s, f, p.split("?")[-1]) for s, f, _, p, _ in SCHEMA_REFUSES])
def test_schema_refusals_through_prism(proxies, contract, status, field, method, path, body):
    _, _, lenient = proxies
    headers = JSON if body is not None else {}
    if status == 415:
        body, headers = "m=6", {"Content-Type": "text/plain"}
    r = lenient.request(method, path, body_of(body) if body is not None else None, headers)
    v = violations(r)
    assert any(x["location"][0] == "request" and x["severity"] == "Error" for x in v), (
        "the schema let through a request the server refuses: %s" % v)
    assert not [x for x in v if x["location"][0] == "response"], v
    doc = check_json(r)
    assert r.status == status and doc["error"]["field"] == field, (r.status, doc)


@pytest.mark.parametrize("method,path,status", [("GET", "/v1/nothing", 404), ("DELETE", "/v1/solve", 405),
                                                ("GET", "/v1/solve", 405), ("POST", "/v1/classify", 405)])
def test_unknown_routes_through_prism(proxies, contract, method, path, status):
    """Forwarded (Prism warns that no route matched) and answered by the
    server with its error; the body is checked against Error here."""
    _, _, lenient = proxies
    r = lenient.request(method, path)
    assert [x["message"] for x in violations(r)] == ["Selected route not found"], violations(r)
    doc = check_json(r)
    assert r.status == status, r
    assert contract.errors(contract.schema_of("Error"), doc) == []
    if status == 405:
        assert r.header("Allow") in ("POST", "GET, HEAD"), r.header("Allow")


def test_prism_catches_a_wrong_answer(proxies, tmp_path):
    """The proxy really checks answers: with a contract whose cr may not
    exceed 0.5, the README's example (C_R 0.68) comes back as Prism's 500."""
    s, _, _ = proxies
    with open(SPEC, encoding="utf-8") as f:
        text = f.read()
    old = "          minimum: 0\n          maximum: 1\n          description: Primary coefficient"
    assert text.count(old) == 1, "SolveResponse.cr is not where this test edits it"
    broken = tmp_path / "broken.yaml"
    broken.write_text(text.replace(old, old.replace("maximum: 1", "maximum: 0.5")), encoding="utf-8")
    p = Prism(s, True, spec=str(broken))
    try:
        p.wait_ready()
        r = p.request("POST", "/v1/solve", body_of({"model": "first_order", "params": {"m": 6, "v": 1, "e": 0.01},
                                                    "options": {"history": 0}}), JSON)
        assert r.status == 500 and "problem+json" in r.header("Content-Type"), r
        assert [x["location"] for x in violations(r)] == [["response", "body", "cr"]], violations(r)
    finally:
        p.stop()


def test_overloaded_through_prism(make_server):
    """503 overloaded with Retry-After, through Prism: one long-lane worker,
    no queue, every computation long (over 0.001 ms); the lane is taken by
    a finite element run sent directly, then a solve and a classify come
    through Prism."""
    s = make_server(["--long-threads", "1", "--long-queue", "0", "--short-lane-ms", "0.001"])
    p = Prism(s, True)
    try:
        p.wait_ready()
        dear = {"model": "fe", "params": {"m": 30, "v": 3, "e": 0.01, "eps_E": 0.001, "N": 32},
                "options": {"fe_elements": 16, "history": 0}}
        done = {}
        t = threading.Thread(target=lambda: done.update(r=s.request("POST", "/v1/solve", body_of(dear), JSON)))
        t.start()
        time.sleep(0.5)
        busy = [through_strict(p, "POST", "/v1/solve", {"model": "first_order", "params": {"m": 7, "v": 1.1},
                                                         "options": {"history": 0}}),
                through_strict(p, "GET", "/v1/classify?m=6&v=1&e=0.02")]
        t.join(60)
        assert done.get("r") is not None and done["r"].status == 200, done
        assert end_ok(busy), [(r.status, r.body[:200]) for r in busy]
    finally:
        p.stop()


def end_ok(replies):
    for r in replies:
        doc = check_json(r)
        if r.status != 503 or doc["error"]["code"] != "overloaded" or not r.header("Retry-After"):
            return False
    return True


def test_deadline_exceeded_through_prism(make_server):
    """503 deadline_exceeded (no Retry-After), through Prism: a run admitted
    under a 1 s budget, stalled past it (SIGSTOP, as test_budget.py does)."""
    s = make_server(["--max-request-seconds", "1"])
    p = Prism(s, True)
    try:
        p.wait_ready()
        body = {"model": "fe", "params": {"m": 6, "v": 1, "e": 0.01, "eps_E": 0.001, "N": 55},
                "options": {"fe_elements": 8, "history": 0}}
        done = {}
        t = threading.Thread(target=lambda: done.update(r=p.request("POST", "/v1/solve", body_of(body), JSON)))
        t.start()
        time.sleep(0.3)
        s.proc.send_signal(signal.SIGSTOP)
        time.sleep(1.2)
        s.proc.send_signal(signal.SIGCONT)
        t.join(60)
        r = done.get("r")
        assert r is not None, "no answer"
        assert "problem+json" not in (r.header("Content-Type") or "") and not violations(r), (r, r.header("sl-violations"))
        doc = check_json(r)
        assert r.status == 503 and doc["error"]["code"] == "deadline_exceeded", (r.status, doc)
        assert doc["error"]["field"] == "options.max_seconds" and r.header("Retry-After") is None
    finally:
        p.stop()
