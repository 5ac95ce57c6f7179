"""The request log (server/reqlog.c): one line per answer on stderr, text
by default, one JSON object with --log-format json; the request id taken
from X-Request-Id (printable ASCII without spaces, at most 128 characters)
or made, and echoed on every answer."""

import datetime
import json
import re
import socket

SOLVE = "/v1/solve"
JSON_HEADERS = {"Content-Type": "application/json"}
HEX16 = re.compile(r"[0-9a-f]{16}")
TIME_RE = re.compile(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z")
TEXT_RE = re.compile(
    r"(?P<time>\S+) (?P<client>\S+) (?P<method>[A-Z]+) (?P<target>/\S*) (?P<status>\d{3}) "
    r"(?P<bytes>\d+) (?P<ms>\d+\.\d{3})ms (?P<cache>hit|miss|miss\(write-failed\)|-) "
    r"(?P<model>\S+) (?P<id>[!-~]{1,128})"
)
BODY = {"model": "first_order", "params": {"m": 6.5, "v": 1, "e": 0.01}, "options": {"history": 0}}


def solve(s, body=BODY, rid=None):
    h = dict(JSON_HEADERS)
    if rid is not None:
        h["X-Request-Id"] = rid
    return s.request("POST", SOLVE, json.dumps(body).encode(), h)


def line_of(s, since, rid):
    """The log line of the request with id rid (waits for it)."""
    got = s.wait_lines(lambda l: l.endswith(" " + rid) or ('"request_id":%s' % json.dumps(rid)) in l, 1, since)
    assert len(got) == 1, "no single log line for %r:\n%s" % (rid, "\n".join(s.log_lines(since)))
    return got[0]


def check_time(t):
    assert TIME_RE.fullmatch(t), t
    when = datetime.datetime.fromisoformat(t.replace("Z", "+00:00"))
    now = datetime.datetime.now(datetime.timezone.utc)
    assert abs((now - when).total_seconds()) < 600, (t, now)


def test_ids_echoed_kept_and_replaced(make_server):
    s = make_server()
    made = set()
    for r in (s.request("GET", "/healthz"), s.request("GET", "/nope"), solve(s, {"params": {"m": 0, "v": 1}}),
              s.request("GET", "/metrics"), s.request("GET", SOLVE)):
        rid = r.header("X-Request-Id")
        assert rid and HEX16.fullmatch(rid), (r.status, rid)
        made.add(rid)
    assert len(made) == 5, "made ids repeat: %r" % made
    for given in ("abc-123", "x" * 128, "!\"#$%&'()*+,-./:;<=>?@[\\]^_`{|}~"):
        r = s.request("GET", "/healthz", headers={"X-Request-Id": given})
        assert r.header("X-Request-Id") == given
    for bad in ("x" * 129, "has space", "tab\there"):
        r = s.request("GET", "/healthz", headers={"X-Request-Id": bad})
        rid = r.header("X-Request-Id")
        assert HEX16.fullmatch(rid) and rid not in made, (bad, rid)
        made.add(rid)
    # A byte outside ASCII, sent raw, and an early refusal: replaced, echoed.
    sock = socket.create_connection((s.host, s.port), timeout=10)
    try:
        sock.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\nX-Request-Id: caf\xc3\xa9\r\n\r\n"
                     b"GET /healthz HTTP/1.1\r\nHost: x\r\nHost: y\r\nX-Request-Id: early-1\r\n\r\n")
        data = b""
        while data.count(b"HTTP/1.1 ") < 2 or not data.endswith(b"}"):
            chunk = sock.recv(65536)
            if not chunk:
                break
            data += chunk
    finally:
        sock.close()
    heads = re.findall(rb"x-request-id: (\S+)\r\n", data, re.I)
    assert len(heads) == 2 and HEX16.fullmatch(heads[0].decode()), data
    assert heads[1] == b"early-1" and b" 400 " in data.split(b"HTTP/1.1", 2)[2][:8], data


def test_text_line_fields(make_server):
    s = make_server()
    since = s.mark()
    miss = solve(s, rid="req-miss")
    hit = solve(s, rid="req-hit")
    cls = s.request("GET", '/v1/classify?m=6&v=1&e=0.01&q="x', headers={"X-Request-Id": "req-cls"})
    assert cls.status == 400
    lines = {rid: line_of(s, since, rid) for rid in ("req-miss", "req-hit", "req-cls")}
    got = {rid: TEXT_RE.fullmatch(l) for rid, l in lines.items()}
    assert all(got.values()), lines
    m = got["req-miss"]
    check_time(m.group("time"))
    assert (m.group("client"), m.group("method"), m.group("target"), m.group("status")) == (
        "127.0.0.1", "POST", SOLVE, "200")
    assert int(m.group("bytes")) == len(miss.body)
    assert (m.group("cache"), m.group("model")) == ("miss", "first_order")
    h = got["req-hit"]
    assert int(h.group("bytes")) == len(hit.body) and (h.group("cache"), h.group("model")) == ("hit", "-")
    c = got["req-cls"]
    assert c.group("target") == '/v1/classify?m=6&v=1&e=0.01&q="x', lines["req-cls"]
    assert (c.group("method"), c.group("status"), c.group("cache"), c.group("model")) == ("GET", "400", "-", "-")
    assert int(c.group("bytes")) == len(cls.body)
    # HEAD sends no body.
    s.request("HEAD", "/healthz", headers={"X-Request-Id": "req-head"})
    hd = TEXT_RE.fullmatch(line_of(s, since, "req-head"))
    assert hd and hd.group("bytes") == "0" and hd.group("method") == "HEAD"


def test_json_lines(make_server):
    s = make_server(["--log-format", "json"])
    since = s.mark()
    miss = solve(s, rid="j-miss")
    solve(s, rid="j-hit")
    target = '/v1/classify?m=6&v=1&e=0.01&q="x\\y'
    s.request("GET", target, headers={"X-Request-Id": 'j"cls\\'})
    raw = {rid: line_of(s, since, rid) for rid in ("j-miss", "j-hit", 'j"cls\\')}
    objs = {rid: json.loads(l) for rid, l in raw.items()}
    keys = {"time", "client", "method", "path", "status", "bytes", "duration_ms", "cache", "model", "request_id"}
    for rid, o in objs.items():
        assert set(o) == keys, o
        assert o["request_id"] == rid
        check_time(o["time"])
        assert o["client"] == "127.0.0.1"
        assert isinstance(o["status"], int) and isinstance(o["bytes"], int)
        assert isinstance(o["duration_ms"], (int, float)) and o["duration_ms"] >= 0
    m = objs["j-miss"]
    assert (m["method"], m["path"], m["status"], m["cache"], m["model"]) == ("POST", SOLVE, 200, "miss", "first_order")
    assert m["bytes"] == len(miss.body)
    h = objs["j-hit"]
    assert (h["cache"], h["model"]) == ("hit", None)
    c = objs['j"cls\\']
    assert (c["path"], c["status"], c["cache"], c["model"]) == (target, 400, None, None)
    # The other lines of stderr (start-up) stay text; every request line is JSON.
    for l in s.log_lines(since):
        if l.startswith("{"):
            json.loads(l)


def test_bad_log_format_refused(tmp_path):
    import subprocess
    from conftest import BIN, TOP
    r = subprocess.run([BIN, "serve", "--port", "0", "--db", str(tmp_path / "x.db"), "--log-format", "xml"],
                       capture_output=True, cwd=TOP, timeout=30)
    assert r.returncode == 2 and b"--log-format" in r.stderr, r
