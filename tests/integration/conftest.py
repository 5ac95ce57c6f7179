"""Fixtures of the HTTP integration tests: the real `colimpact serve`.

The binary is $COLIMPACT_BIN (default build/colimpact, relative to the
current directory like the Criterion tests; $COLIMPACT_TOP/build/colimpact
when only $COLIMPACT_TOP is set), the repository root $COLIMPACT_TOP
(default: the current directory).  Every server runs on --port 0 with a
temporary --db; the fixtures wait for its "listening on http://HOST:PORT"
line on stderr, keep reading stderr (the request log) in a thread, and stop
it with SIGTERM at the end, asserting exit status 0.

Contract: api/openapi.yaml, loaded with PyYAML; $ref is resolved into
components and OpenAPI 3.0's `nullable: true` becomes a JSON-Schema type
union, then jsonschema's Draft 4 validator (OpenAPI 3.0 schemas use Draft 4's
boolean exclusiveMinimum/exclusiveMaximum) checks the answers.
"""

import http.client
import json
import os
import re
import signal
import subprocess
import threading
import time

import jsonschema
import pytest
import yaml

TOP = os.path.abspath(os.environ.get("COLIMPACT_TOP") or ".")
if os.environ.get("COLIMPACT_BIN"):
    BIN = os.path.abspath(os.environ["COLIMPACT_BIN"])
else:
    BIN = os.path.join(TOP, "build", "colimpact")

START_TIMEOUT = 15.0  # seconds to wait for "listening on"
STOP_TIMEOUT = 30.0  # seconds to wait for exit after SIGTERM
LISTENING_RE = re.compile(r"listening on http://([0-9.]+):([0-9]+)")


def top_path(*parts):
    return os.path.join(TOP, *parts)


# ---------------------------------------------------------------------------
# The contract


def _resolve(node, root, seen=()):
    """A copy of node with every $ref inlined and nullable translated."""
    if isinstance(node, list):
        return [_resolve(x, root, seen) for x in node]
    if not isinstance(node, dict):
        return node
    if "$ref" in node:
        ref = node["$ref"]
        assert ref.startswith("#/"), "only local $ref are supported: %s" % ref
        assert ref not in seen, "recursive $ref %s" % ref
        target = root
        for part in ref[2:].split("/"):
            target = target[part.replace("~1", "/").replace("~0", "~")]
        return _resolve(target, root, seen + (ref,))
    out = {k: _resolve(v, root, seen) for k, v in node.items()}
    if out.pop("nullable", False):
        t = out.get("type")
        if isinstance(t, str):
            out["type"] = [t, "null"]
        elif isinstance(t, list) and "null" not in t:
            out["type"] = t + ["null"]
        if "enum" in out and None not in out["enum"]:
            out["enum"] = out["enum"] + [None]
    # OpenAPI-only keywords that JSON Schema does not know are ignored by
    # jsonschema (example, externalDocs, xml, readOnly, writeOnly...).
    return out


class Contract:
    """api/openapi.yaml with the schemas of its responses."""

    def __init__(self, path):
        with open(path, encoding="utf-8") as f:
            self.doc = yaml.safe_load(f)
        self.cls = jsonschema.Draft4Validator
        self.cls.check_schema(self.schema_of("Error"))

    def schema_of(self, component):
        return _resolve(self.doc["components"]["schemas"][component], self.doc)

    def response_schema(self, path, method, status):
        """Schema of the JSON answer documented for (path, method, status),
        or None when the contract does not document it."""
        item = self.doc.get("paths", {}).get(path, {})
        op = item.get(method.lower())
        resp = (op or {}).get("responses", {}).get(str(status))
        if not resp and status == 405:
            # A wrong method has no operation of its own: take the 405 the
            # path documents under any of its methods.
            for other in item.values():
                if isinstance(other, dict) and str(status) in other.get("responses", {}):
                    resp = other["responses"][str(status)]
                    break
        if not resp:
            return None
        resp = _resolve(resp, self.doc)
        schema = resp.get("content", {}).get("application/json", {}).get("schema")
        return schema

    def validator(self, schema):
        self.cls.check_schema(schema)
        return self.cls(schema)

    def errors(self, schema, instance):
        """Every validation error, as readable lines (empty: valid)."""
        v = self.validator(schema)
        return [
            "%s: %s" % ("/".join(str(p) for p in e.absolute_path) or "(top)", e.message)
            for e in sorted(v.iter_errors(instance), key=lambda e: list(map(str, e.path)))
        ]


@pytest.fixture(scope="session")
def contract():
    return Contract(top_path("api", "openapi.yaml"))


# ---------------------------------------------------------------------------
# HTTP answers


class Reply:
    def __init__(self, status, headers, body, version=11):
        self.status = status
        self.headers = headers  # http.client.HTTPMessage (case-insensitive)
        self.body = body  # bytes
        self.version = version

    def header(self, name):
        return self.headers.get(name) if self.headers is not None else None

    def json(self):
        return json.loads(self.body.decode("utf-8"))

    def __repr__(self):
        return "<Reply %s %r>" % (self.status, self.body[:300])


def check_json(reply):
    """Every answer is JSON with Content-Type: application/json."""
    ctype = reply.header("Content-Type") or ""
    assert ctype.split(";")[0].strip().lower() == "application/json", (
        "Content-Type %r on a %d answer: %r" % (ctype, reply.status, reply.body[:200])
    )
    try:
        return reply.json()
    except ValueError as e:
        raise AssertionError("%d answer is not JSON (%s): %r" % (reply.status, e, reply.body[:300]))


# ---------------------------------------------------------------------------
# The server


class Server:
    """One `colimpact serve` process."""

    def __init__(self, db, args=()):
        self.db = db
        self.args = list(args)
        self.proc = None
        self.host = None
        self.port = None
        self.lines = []  # stderr lines, without newline
        self.cond = threading.Condition()
        self.eof = False
        self.killed = False
        self.signalled = None  # the signal sent, if any
        self.returncode = None

    # -- life cycle --------------------------------------------------------

    def start(self, timeout=START_TIMEOUT):
        assert os.access(BIN, os.X_OK), "no executable %s (run make all)" % BIN
        cmd = [BIN, "serve", "--bind", "127.0.0.1", "--port", "0", "--db", self.db] + self.args
        self.proc = subprocess.Popen(
            cmd,
            cwd=TOP,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
        )
        self.reader = threading.Thread(target=self._read_stderr, daemon=True)
        self.reader.start()
        deadline = time.monotonic() + timeout
        with self.cond:
            while True:
                for line in self.lines:
                    m = LISTENING_RE.search(line)
                    if m:
                        self.host, self.port = m.group(1), int(m.group(2))
                        return self
                if self.eof:
                    break
                left = deadline - time.monotonic()
                if left <= 0:
                    break
                self.cond.wait(left)
        rc = self.proc.poll()
        if rc is None:
            self.proc.kill()
            self.proc.wait()
        # Reported here; the fixtures' teardown must not report it again.
        self.returncode = self.proc.returncode
        raise AssertionError(
            "%s did not print 'listening on' within %.0f s (exit %r); stderr:\n%s"
            % (" ".join(cmd), timeout, rc, self.stderr_text())
        )

    def _read_stderr(self):
        for raw in self.proc.stderr:
            line = raw.decode("utf-8", "replace").rstrip("\r\n")
            with self.cond:
                self.lines.append(line)
                self.cond.notify_all()
        with self.cond:
            self.eof = True
            self.cond.notify_all()

    def stop(self, sig=signal.SIGTERM, timeout=STOP_TIMEOUT):
        """Signal the server, wait for it, return its exit status."""
        if self.proc is None or self.returncode is not None:
            return self.returncode
        if self.proc.poll() is None and (self.signalled != sig or sig == signal.SIGKILL):
            self.send_signal(sig)
        try:
            self.returncode = self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
            self.returncode = self.proc.returncode
            raise AssertionError(
                "server did not exit within %.0f s of signal %d; stderr tail:\n%s"
                % (timeout, sig, "\n".join(self.lines[-20:]))
            )
        self.reader.join(5)
        return self.returncode

    def send_signal(self, sig):
        """Signal the server without waiting (stop() then only waits)."""
        self.signalled = sig
        self.proc.send_signal(sig)

    def kill9(self):
        self.killed = True
        return self.stop(signal.SIGKILL)

    def stop_and_check(self):
        """SIGTERM; the exit status must be 0."""
        rc = self.stop()
        assert rc == 0, "server exited with %r after SIGTERM; stderr tail:\n%s" % (
            rc,
            "\n".join(self.lines[-20:]),
        )

    # -- stderr ------------------------------------------------------------

    def stderr_text(self):
        with self.cond:
            return "\n".join(self.lines)

    def log_lines(self, since=0):
        with self.cond:
            return list(self.lines[since:])

    def mark(self):
        with self.cond:
            return len(self.lines)

    def wait_lines(self, pred, count, since=0, timeout=10.0):
        """Wait until count lines after index `since` satisfy pred; return
        those lines (fewer on timeout)."""
        deadline = time.monotonic() + timeout
        with self.cond:
            while True:
                got = [l for l in self.lines[since:] if pred(l)]
                if len(got) >= count or self.eof:
                    return got
                left = deadline - time.monotonic()
                if left <= 0:
                    return got
                self.cond.wait(left)

    # -- HTTP ----------------------------------------------------------------

    def connection(self, timeout=60):
        return http.client.HTTPConnection(self.host, self.port, timeout=timeout)

    def request(self, method, path, body=None, headers=None, timeout=60):
        """One request on a fresh connection."""
        conn = self.connection(timeout)
        try:
            return send(conn, method, path, body, headers)
        finally:
            conn.close()

    def solve(self, body, **kw):
        if isinstance(body, (dict, list)):
            body = json.dumps(body)
        if isinstance(body, str):
            body = body.encode("utf-8")
        return self.request(
            "POST", "/v1/solve", body, {"Content-Type": "application/json"}, **kw
        )


def send(conn, method, path, body=None, headers=None):
    """A request on an open http.client connection (kept open)."""
    conn.request(method, path, body=body, headers=headers or {})
    r = conn.getresponse()
    data = r.read()
    record(method, path, body, r.status, data)
    return Reply(r.status, r.headers, data, r.version)


def record(method, path, body, status, answer):
    """With COLIMPACT_RECORD=FILE, every exchange is appended to FILE as a JSON
    line, so that two builds' answers over the whole suite can be compared
    (tests/golden/compare.py)."""
    out = os.environ.get("COLIMPACT_RECORD")
    if not out:
        return
    if isinstance(body, str):
        body = body.encode("utf-8")
    line = {"method": method, "path": path, "status": status,
            "body": (body or b"").decode("utf-8", "replace"),
            "answer": answer.decode("utf-8", "replace")}
    with open(out, "a") as f:
        f.write(json.dumps(line) + "\n")


@pytest.fixture(scope="session")
def server(tmp_path_factory):
    """A server shared by the tests that do not need one of their own."""
    d = tmp_path_factory.mktemp("shared-server")
    s = Server(str(d / "cache.db")).start()
    yield s
    s.stop_and_check()


@pytest.fixture
def make_server(tmp_path):
    """Factory: make_server(args=(), db=None) starts a server of the test's
    own (db default: a fresh file in tmp_path); each is stopped at the end
    with SIGTERM and must exit 0 (unless the test killed it)."""
    started = []

    def make(args=(), db=None):
        s = Server(db or str(tmp_path / ("cache%d.db" % len(started))), args)
        started.append(s)
        return s.start()

    yield make
    failures = []
    for s in started:
        if s.killed or s.returncode is not None:
            continue
        rc = s.stop()
        if rc != 0:
            failures.append("server on %s exited %r; stderr tail:\n%s" % (s.db, rc, "\n".join(s.lines[-20:])))
    assert not failures, "\n".join(failures)


# ---------------------------------------------------------------------------
# The command line, for reference answers


def cli_solve(body):
    """(exit status, parsed stdout) of `colimpact solve` on body (str)."""
    if isinstance(body, (dict, list)):
        body = json.dumps(body)
    r = subprocess.run(
        [BIN, "solve"], input=body.encode("utf-8"), capture_output=True, cwd=TOP, timeout=120
    )
    record("CLI", "solve", body, r.returncode, r.stdout)
    return r.returncode, json.loads(r.stdout.decode("utf-8"))


@pytest.fixture(scope="session")
def cli():
    return cli_solve
