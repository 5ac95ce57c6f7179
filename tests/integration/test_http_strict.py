"""Strict HTTP intake of `colimpact serve` (server/http_strict.h), over raw
sockets where the request must be malformed on purpose.

Ambiguous framing (two Content-Length, Content-Length with
Transfer-Encoding, a name with whitespace before the colon) is the
request-smuggling vector behind a proxy: it must get a JSON 400 naming the
header and the connection must close, so that a second request hidden in
the body is never answered.  An unsupported transfer coding is a 501 at
once (not a wait for the timeout).  A NUL in the request target, raw or
%00, is a 400 (field "path"), not a route.  A POST body not declared JSON
is a 415: that is what a web page can send without a CORS preflight.
HEAD works on every GET endpoint.
"""

import json
import re
import socket
import time

import pytest

from conftest import check_json, send
from test_http import JSON_HEADERS, _Raw, expect_error, raw_exchange

SOLVE = "/v1/solve"
BODY = b'{"model":"linear","params":{"m":6.5,"v":1},"options":{"history":0}}'
POST_PATHS = {
    "/v1/solve": BODY,
    "/v1/sweep": b'{"vary":"m","values":[6],"base":{"model":"linear","params":{"m":6,"v":1}}}',
    "/v1/regions": b'{"grid":[3,3]}',
    "/v1/batch": b'{"requests":[]}',
}


def answers_until_close(server, data, timeout=10):
    """Send data on a fresh socket (shut for writing after it), read until
    the server closes; return (list of (status, headers, body), seconds).
    More than one answer means the server read a second request out of
    what the first one's framing made its body."""
    raw, secs = bytes_until_close(server, data, timeout)
    out = []
    while raw:
        end = raw.find(b"\r\n\r\n")
        assert end >= 0, "incomplete answer: %r" % raw[:300]
        lines = raw[:end].decode("latin-1").split("\r\n")
        headers = {}
        for l in lines[1:]:
            k, _, v = l.partition(":")
            headers[k.strip().lower()] = v.strip()
        n = int(headers.get("content-length", "0"))
        out.append((int(lines[0].split()[1]), headers, raw[end + 4 : end + 4 + n]))
        raw = raw[end + 4 + n :]
    return out, secs


def bytes_until_close(server, data, timeout=10):
    """What the server sends back for data until it closes, and the seconds."""
    t0 = time.monotonic()
    s = socket.create_connection((server.host, server.port), timeout=timeout)
    raw = b""
    try:
        try:
            s.sendall(data)
            s.shutdown(socket.SHUT_WR)
        except OSError:
            # The server may answer and close before the last bytes are
            # sent (a 414 on a long target): EPIPE, ECONNRESET or ENOTCONN.
            pass
        while True:
            try:
                chunk = s.recv(65536)
            except ConnectionResetError:
                break
            if not chunk:
                break
            raw += chunk
    finally:
        s.close()
    return raw, time.monotonic() - t0


def post_head(path=SOLVE, extra=""):
    return ("POST %s HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n%s\r\n"
            % (path, extra)).encode()


def chunked(body):
    return b"%x\r\n%s\r\n0\r\n\r\n" % (len(body), body)


SMUGGLED = b"GET /v1/version HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"


def expect_refused_and_closed(server, contract, data, status, code, field, path=SOLVE):
    """One JSON error answer, Connection: close, and nothing answered after
    it (SMUGGLED rides in every such request)."""
    answers, secs = answers_until_close(server, data)
    assert answers, "no answer at all"
    st, headers, body = answers[0]
    expect_error(contract, _Raw(st, headers, body), status, code, field, path=path)
    assert headers.get("connection", "").lower() == "close", headers
    assert len(answers) == 1, "the server answered a request hidden in the body: %r" % (answers[1:],)
    assert secs < 5, "the refusal took %.1f s" % secs
    return json.loads(body)["error"]


# ---------------------------------------------------------------------------
# Framing


@pytest.mark.parametrize("second", ["3", str(len(BODY))], ids=["different", "same"])
def test_two_content_lengths_refused(server, contract, second):
    data = post_head(extra="Content-Length: %d\r\nContent-Length: %s\r\n" % (len(BODY), second))
    err = expect_refused_and_closed(server, contract, data + BODY + SMUGGLED, 400, "bad_request",
                                    "Content-Length")
    assert "Content-Length" in err["message"]


@pytest.mark.parametrize("order", ["cl-first", "te-first"])
def test_content_length_with_chunked_refused(server, contract, order):
    cl, te = "Content-Length: 4\r\n", "Transfer-Encoding: chunked\r\n"
    data = post_head(extra=cl + te if order == "cl-first" else te + cl)
    err = expect_refused_and_closed(server, contract, data + chunked(BODY) + SMUGGLED, 400,
                                    "bad_request", "Content-Length")
    assert "Transfer-Encoding" in err["message"]


def test_two_transfer_encodings_refused(server, contract):
    data = post_head(extra="Transfer-Encoding: chunked\r\nTransfer-Encoding: chunked\r\n")
    expect_refused_and_closed(server, contract, data + chunked(BODY) + SMUGGLED, 400,
                              "bad_request", "Transfer-Encoding")


@pytest.mark.parametrize("name", ["Transfer-Encoding ", "Content-Length\t", "X-Note "])
def test_whitespace_before_colon_refused(server, contract, name):
    """RFC 9112 5.1: "Transfer-Encoding : chunked" is the classic smuggling
    spelling (one hop reads it, the next does not): refused, whatever the
    name."""
    value = {"Transfer-Encoding ": "chunked", "Content-Length\t": "4", "X-Note ": "x"}[name]
    data = post_head(extra="Content-Length: %d\r\n%s: %s\r\n" % (len(BODY), name, value))
    expect_refused_and_closed(server, contract, data + BODY + SMUGGLED, 400, "bad_request",
                              name.strip())


@pytest.mark.parametrize("coding", ["gzip", "gzip, chunked", "chunked;ext=1", "identity"])
def test_unsupported_transfer_coding_501_at_once(server, contract, coding):
    """Today's library waits for a body it cannot delimit until the 30 s
    timeout; the answer must be an immediate 501."""
    data = post_head(extra="Transfer-Encoding: %s\r\n" % coding)
    err = expect_refused_and_closed(server, contract, data + BODY, 501, "not_implemented",
                                    "Transfer-Encoding")
    assert "chunked" in err["message"]


@pytest.mark.parametrize("value", ["chunked, chunked", "", " chunked ", "chunked,"])
def test_malformed_chunked_list_refused(server, contract, value):
    """Any spelling but "chunked" itself: the library would not frame the
    body as chunked and wait for the timeout."""
    data = post_head(extra="Transfer-Encoding: %s\r\n" % value)
    expect_refused_and_closed(server, contract, data + chunked(BODY) + SMUGGLED, 400,
                              "bad_request", "Transfer-Encoding")


def test_chunked_in_http10_refused(server, contract):
    """RFC 9112 6.1: Transfer-Encoding in an HTTP/1.0 message is faulty
    framing."""
    data = (b"POST /v1/solve HTTP/1.0\r\nContent-Type: application/json\r\n"
            b"Transfer-Encoding: chunked\r\n\r\n") + chunked(BODY)
    expect_refused_and_closed(server, contract, data, 400, "bad_request", "Transfer-Encoding")


@pytest.mark.parametrize("te", ["chunked", "Chunked", "CHUNKED"])
def test_plain_chunked_still_solved(server, contract, te):
    """Guard: one Transfer-Encoding: chunked (any case) is
    accepted, and keep-alive survives it."""
    data = post_head(extra="Transfer-Encoding: %s\r\n" % te) + chunked(BODY)
    status, headers, body, _ = raw_exchange(server, data)
    assert status == 200, body[:300]
    assert headers.get("connection", "").lower() != "close"


# ---------------------------------------------------------------------------
# The request target


@pytest.mark.parametrize(
    "target",
    [b"/healthz%00abc", b"/healthz\x00abc", b"/v1/classify?m=6%00x&v=1", b"/v1/version%00",
     b"/v1/classify?m=6\x00&v=1"],
    ids=["encoded", "raw", "encoded-in-query", "encoded-at-end", "raw-in-query"],
)
def test_nul_in_target_refused(server, contract, target):
    data = b"GET " + target + b" HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"
    err = expect_refused_and_closed(server, contract, data, 400, "bad_request", "path",
                                    path="/healthz")
    assert "NUL" in err["message"]


@pytest.mark.parametrize("target", [b"/healthz x", b"/healthz\tx", b"/healthz\x7f", b"/healthz\xc3\xa9"],
                         ids=["space", "tab", "del", "non-ascii"])
def test_control_or_non_ascii_byte_in_target_refused(server, contract, target):
    data = b"GET " + target + b" HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"
    expect_refused_and_closed(server, contract, data, 400, "bad_request", "path", path="/healthz")


def test_percent_encoded_path_still_routed(server):
    """Guard: percent-decoding itself is fine (%74 is t)."""
    r = server.request("GET", "/heal%74hz")
    assert r.status == 200 and check_json(r) == {"status": "ok"}


# ---------------------------------------------------------------------------
# Host


def test_http11_without_host_refused(server, contract):
    expect_refused_and_closed(server, contract, b"GET /healthz HTTP/1.1\r\n\r\n", 400,
                              "bad_request", "Host", path="/healthz")


def test_two_hosts_refused(server, contract):
    data = b"GET /healthz HTTP/1.1\r\nHost: a\r\nHost: b\r\n\r\n"
    expect_refused_and_closed(server, contract, data, 400, "bad_request", "Host", path="/healthz")


def test_http10_without_host_answered(server):
    """Guard: HTTP/1.0 needs no Host (the Docker HEALTHCHECK and HAProxy's
    default httpchk send none)."""
    answers, _ = answers_until_close(server, b"GET /healthz HTTP/1.0\r\n\r\n")
    assert [a[0] for a in answers] == [200] and json.loads(answers[0][2]) == {"status": "ok"}


# ---------------------------------------------------------------------------
# Content-Type of POST bodies

NOT_JSON = [
    None,
    "text/plain",
    "text/plain;charset=UTF-8",
    "application/x-www-form-urlencoded",
    "multipart/form-data; boundary=x",
    "text/json",
    "application/jsonx",
    "application/json; charset=latin-1",
    "application/+json",
    "",
]


@pytest.mark.parametrize("path", sorted(POST_PATHS))
@pytest.mark.parametrize("ctype", NOT_JSON, ids=lambda c: "none" if c is None else (c or "empty"))
def test_post_not_declared_json_is_415(server, contract, path, ctype):
    headers = {} if ctype is None else {"Content-Type": ctype}
    conn = server.connection()
    try:
        r = send(conn, "POST", path, POST_PATHS[path], headers)
        err = expect_error(contract, r, 415, "unsupported_media_type", "Content-Type", path=path)
        assert "application/json" in err["message"] and "+json" in err["message"], err
        assert r.header("X-Cache") is None, "the body was solved anyway"
        assert r.header("Accept-Post") == "application/json, application/*+json"
        # the connection is kept: the same socket answers the next request
        again = send(conn, "GET", "/healthz")
        assert again.status == 200
    finally:
        conn.close()


@pytest.mark.parametrize(
    "ctype",
    ["application/json", "application/json; charset=utf-8", "Application/JSON;Charset=UTF-8",
     "application/problem+json", 'application/vnd.colimpact+json; charset="utf-8"; v=1'],
)
def test_json_media_types_accepted(server, contract, ctype):
    r = server.request("POST", SOLVE, BODY, {"Content-Type": ctype})
    assert r.status == 200, r
    check_json(r)


def test_two_content_types_are_415(server, contract):
    data = post_head(extra="Content-Type: text/plain\r\nContent-Length: %d\r\n" % len(BODY)) + BODY
    status, headers, body, _ = raw_exchange(server, data)
    expect_error(contract, _Raw(status, headers, body), 415, "unsupported_media_type",
                 "Content-Type")


def test_cors_preflight_not_granted(server):
    """A page's JSON POST needs a preflight first: it is refused (405) and
    grants nothing, so the browser never sends the POST."""
    r = server.request("OPTIONS", SOLVE, None, {"Origin": "http://example.test",
                                                "Access-Control-Request-Method": "POST"})
    assert r.status == 405
    assert not [k for k in r.headers.keys() if k.lower().startswith("access-control-")]


# ---------------------------------------------------------------------------
# HEAD


@pytest.mark.parametrize("path", ["/healthz", "/v1/version", "/v1/classify?m=6&v=-1",
                                  "/v1/classify?m=6&v=1&e=0.01"])
def test_head_like_get_without_body(server, path):
    conn = server.connection()
    try:
        send(conn, "GET", path)  # a classify map is computed (and cached) once
        get = send(conn, "GET", path)
        head = send(conn, "HEAD", path)
        assert head.status == get.status, (head, get)
        assert head.body == b""
        for h in ("Content-Type", "Content-Length", "X-Cache", "Allow"):
            assert head.header(h) == get.header(h), (h, head.header(h), get.header(h))
        assert int(head.header("Content-Length")) == len(get.body)
        again = send(conn, "GET", "/healthz")  # kept alive, no stray body bytes
        assert again.status == 200 and again.json() == {"status": "ok"}
    finally:
        conn.close()


def test_head_on_post_endpoint_is_405(server, contract):
    r = server.request("HEAD", SOLVE)
    assert r.status == 405 and r.header("Allow") == "POST" and r.body == b""


def test_allow_lists_head(server):
    r = server.request("POST", "/healthz", b"{}", JSON_HEADERS)
    assert r.status == 405
    assert {a.strip() for a in r.header("Allow").split(",")} == {"GET", "HEAD"}


def test_head_documented(contract):
    for path in ("/healthz", "/v1/version", "/v1/classify"):
        op = contract.doc["paths"][path]
        assert "head" in op, "api/openapi.yaml has no HEAD operation for %s" % path
        assert set(op["head"]["responses"]) >= {"200", "405"}, path


def test_415_documented(contract):
    for path in POST_PATHS:
        assert contract.response_schema(path, "post", 415), "no 415 documented on POST %s" % path


# ---------------------------------------------------------------------------
# What libmicrohttpd 0.9.75 still refuses itself (HTML; README, openapi)

LIBRARY_REFUSALS = [
    ("request-line", b"GARBAGE /healthz\r\n\r\n", 400),
    ("http09", b"GET /healthz\r\n\r\n", 400),
    ("content-length-abc", post_head(extra="Content-Length: abc\r\n") + BODY, 400),
    ("chunk-syntax", post_head(extra="Transfer-Encoding: chunked\r\n") + b"zz\r\n" + BODY + b"\r\n0\r\n\r\n", 400),
    ("content-length-65-bits", post_head(extra="Content-Length: 99999999999999999999999\r\n"), 413),
    ("uri-70k", b"GET /healthz?" + b"a" * 70000 + b" HTTP/1.1\r\nHost: x\r\n\r\n", 414),
    ("header-40k", b"GET /healthz HTTP/1.1\r\nHost: x\r\nX-A: " + b"a" * 40000 + b"\r\n\r\n", 431),
    ("http2", b"GET /healthz HTTP/2.0\r\nHost: x\r\n\r\n", 505),
]


@pytest.mark.parametrize("data,status", [c[1:] for c in LIBRARY_REFUSALS], ids=[c[0] for c in LIBRARY_REFUSALS])
def test_library_refusals_as_documented(server, data, status):
    """The cases the library answers before the service sees them: the
    status the docs give, and the connection closed (the request after it
    is not answered).  Raw bytes: 0.9.75 sends some of these status lines
    and headers twice."""
    raw, secs = bytes_until_close(server, data + SMUGGLED)
    assert raw.startswith(b"HTTP/1.1 %d " % status), raw[:200]
    assert b"HTTP/1.1 200 " not in raw and secs < 5, (raw[-300:], secs)


# ---------------------------------------------------------------------------
# Log and clean state


def test_refusals_logged_and_state_freed(make_server):
    """A refusal has its log line; requests the library itself refuses after
    the request line (431) leave no request open: SIGTERM stops at once."""
    s = make_server()
    since = s.mark()
    answers_until_close(s, b"GET /healthz%00 HTTP/1.1\r\nHost: x\r\n\r\n")
    answers_until_close(s, post_head(extra="Transfer-Encoding: gzip\r\n") + BODY)
    big = b"GET /healthz HTTP/1.1\r\nHost: x\r\nX-A: " + b"a" * 40000 + b"\r\n\r\n"
    answers, _ = answers_until_close(s, big)
    assert answers and answers[0][0] == 431
    lines = s.wait_lines(lambda l: re.search(r" (GET|POST) \S+ (400|501) ", l), 2, since)
    assert len(lines) == 2, s.log_lines(since)
    t0 = time.monotonic()
    s.stop_and_check()
    assert time.monotonic() - t0 < 5, "SIGTERM waited for requests that were never open"
