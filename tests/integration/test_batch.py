"""POST /v1/batch over real HTTP (fixtures in conftest.py).

Every item is answered as POST /v1/solve answers it, through the same
cache, in order and byte for byte; a bad item gets its own error and
status while the others are answered; the limits (items, body) and the
body's shape are refused with a 400 / 413 naming the field; the answers
validate against api/openapi.yaml.
"""

import json
import select
import subprocess

from conftest import BIN, TOP, check_json, cli_solve, top_path
from test_http import (
    JSON_HEADERS,
    MIB,
    _Raw,
    documented,
    expect_error,
    raw_exchange,
    strip_volatile,
)

BATCH = "/v1/batch"

with open(top_path("api", "examples", "batch.json"), "rb") as _f:
    EXAMPLE = _f.read()

GOOD = {"model": "first_order", "params": {"m": 6.5, "v": 1, "e": 0.01}, "options": {"history": 0}}
# More steps than the request allows: a 422 limit_exceeded.
REFUSED = {"model": "first_order", "params": {"m": 6.5, "v": 1, "e": 0.01},
           "options": {"history": 0, "max_steps": 10}}


def post_batch(server, body):
    if not isinstance(body, bytes):
        body = json.dumps(body).encode("utf-8")
    return server.request("POST", BATCH, body, JSON_HEADERS)


def expect_batch(contract, reply, n):
    assert reply.status == 200, reply
    doc = check_json(reply)
    errs = contract.errors(documented(contract, BATCH, "post", 200), doc)
    assert not errs, "batch answer does not match the contract: %s" % errs[:10]
    assert len(doc["results"]) == n
    return doc


def test_example_equals_single_solves_and_hits_the_cache(make_server, contract):
    """A fresh cache: the batch computes every item; each single solve of
    an item is then a hit whose body is the item's, byte for byte (but for
    "cached"); the repeated batch is all hits, equal to those bodies."""
    s = make_server()
    items = json.loads(EXAMPLE)["requests"]
    first = post_batch(s, EXAMPLE)
    doc = expect_batch(contract, first, len(items))
    assert all(r["cached"] is False for r in doc["results"])

    singles = []
    for i, item in enumerate(items):
        r = s.solve(item)
        assert r.status == 200 and r.header("X-Cache") == "hit", (i, r)
        assert r.body.count(b'"cached":true') == 1
        singles.append(r.body)
    expected_miss = b'{"results":[' + b",".join(b.replace(b'"cached":true', b'"cached":false')
                                                for b in singles) + b"]}"
    assert first.body == expected_miss, "batch items differ from the single solves"

    again = post_batch(s, EXAMPLE)
    doc2 = expect_batch(contract, again, len(items))
    assert all(r["cached"] is True for r in doc2["results"])
    assert again.body == b'{"results":[' + b",".join(singles) + b"]}"

    # Computed independently (the command line, no cache): the same answers.
    for item, got in zip(items, doc["results"]):
        status, ref = cli_solve(item)
        assert status == 0
        assert strip_volatile(got) == strip_volatile(ref)


def test_bad_items_get_their_own_error(server, contract):
    items = [
        GOOD,
        {"params": {"m": -1, "v": 1}},
        REFUSED,
        {"params": {"m": 6, "v": 1}, "modle": "linear"},
        42,
        {"model": "linear", "params": {"m": 2.5, "v": 1}, "options": {"history": 0}},
    ]
    doc = expect_batch(contract, post_batch(server, {"requests": items}), len(items))
    res = doc["results"]
    for i, item in enumerate(items):
        single = server.solve(json.dumps(item))
        want = check_json(single)
        if single.status == 200:
            assert "error" not in res[i], (i, res[i])
            assert strip_volatile(res[i]) == strip_volatile(want), i
        else:
            assert res[i] == dict(want, status=single.status), (i, res[i])
    assert [r.get("status") for r in res] == [None, 400, 422, 400, 400, None]
    assert res[1]["error"]["field"] == "params.m"
    assert res[2]["error"]["code"] == "limit_exceeded"
    assert res[3]["error"]["field"] == "modle"


def test_every_item_failed_is_still_200(server, contract):
    doc = expect_batch(contract, post_batch(server, {"requests": [{}, REFUSED]}), 2)
    assert [r["status"] for r in doc["results"]] == [400, 422]


def test_item_limit(server, contract):
    doc = expect_batch(contract, post_batch(server, {"requests": [{}] * 1000}), 1000)
    assert all(r["status"] == 400 for r in doc["results"])
    r = post_batch(server, {"requests": [{}] * 1001})
    err = expect_error(contract, r, 400, "invalid_value", "requests", path=BATCH)
    assert "1000" in err["message"]


def test_wrong_shape_is_400(server, contract):
    expect_error(contract, post_batch(server, [GOOD]), 400, "invalid_type", "requests", path=BATCH)
    expect_error(contract, post_batch(server, {"requests": GOOD}), 400, "invalid_type", "requests",
                 path=BATCH)
    expect_error(contract, post_batch(server, {}), 400, "missing_field", "requests", path=BATCH)
    expect_error(contract, post_batch(server, {"requests": [], "extra": 1}), 400, "unknown_field",
                 "extra", path=BATCH)
    expect_error(contract, post_batch(server, b'{"requests": [{}'), 400, "bad_json", "body",
                 path=BATCH)
    expect_error(contract, post_batch(server, b'"requests"'), 400, "invalid_type", "body",
                 path=BATCH)
    r = post_batch(server, {"requests": []})
    assert r.status == 200 and check_json(r) == {"results": []}


def test_body_over_one_mib_is_413(server, contract):
    pad = b" " * (MIB + 1 - len(b'{"requests":[]}'))
    body = b'{"requests":[]' + pad + b"}"
    assert len(body) == MIB + 1
    head = (
        "POST /v1/batch HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
        "Content-Length: %d\r\n\r\n" % len(body)
    ).encode()
    status, headers, rbody, _ = raw_exchange(server, head, body)
    expect_error(contract, _Raw(status, headers, rbody), 413, "too_large", "body", path=BATCH)
    ok = body[: MIB - 1] + b"}"
    assert len(ok) == MIB
    r = post_batch(server, ok)
    assert r.status == 200 and check_json(r) == {"results": []}


def test_wrong_method_is_405(server, contract):
    r = server.request("GET", BATCH)
    expect_error(contract, r, 405, "method_not_allowed", path=BATCH, method="get")
    assert r.header("Allow") == "POST"


def test_batch_answers_each_line_before_the_next_is_sent():
    """A tool on a pipe sends a line and waits: its answer must come
    without the next line or the end of the input (the output is flushed
    whenever no further request line is buffered)."""

    p = subprocess.Popen([BIN, "batch", "-"], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, cwd=TOP)
    try:
        for m in (6, 7, 8):
            p.stdin.write(json.dumps({"model": "first_order", "params": {"m": m, "v": 1},
                                      "options": {"history": 0}}).encode() + b"\n")
            p.stdin.flush()
            ready, _, _ = select.select([p.stdout], [], [], 10)
            assert ready, "no answer to line m=%s within 10 s while the pipe stays open" % m
            answer = json.loads(p.stdout.readline())
            assert answer["params"]["m"] == m
        p.stdin.close()
        assert p.stdout.read() == b""
        assert p.wait(timeout=30) == 0
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
