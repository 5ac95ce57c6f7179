"""The HTTP niceties of `colimpact serve` (README, The HTTP service):
opt-in CORS (--cors-origin, with preflight; a POST still needs a JSON
Content-Type), gzip when the client accepts it, and the ETag of cached
answers with If-None-Match giving 304 on GET and HEAD.

http.client sends `Accept-Encoding: identity` unless told otherwise, so
every other test of the suite gets plain answers.
"""

import gzip
import json
import subprocess

from prometheus_client.parser import text_string_to_metric_families

from conftest import BIN, TOP, check_json

SOLVE = "/v1/solve"
CLASSIFY = "/v1/classify?m=6&v=1&e=0.01"
JSON_HEADERS = {"Content-Type": "application/json"}
# A default-history solve: about 47 KB of JSON, well over the 1 KiB threshold.
BIG = json.dumps({"params": {"m": 6.125, "v": 1.0625, "e": 0.01}})
SMALL = json.dumps({"params": {"m": 6.125, "v": 1.0625, "e": 0.01},
                    "options": {"history": 0, "fields": ["cr"]}})


def cors_headers(reply):
    return {k.lower(): v for k, v in reply.headers.items() if k.lower().startswith("access-control-")}


def vary(reply):
    return [v.strip().lower() for v in (reply.header("Vary") or "").split(",") if v.strip()]


def post(s, body, headers=None):
    h = dict(JSON_HEADERS)
    h.update(headers or {})
    return s.request("POST", SOLVE, body.encode(), h)


# ---------------------------------------------------------------------------
# CORS


def test_cors_off_by_default(server):
    """No --cors-origin: no CORS header on any answer, OPTIONS stays a 405."""
    r = post(server, SMALL, {"Origin": "http://a.test"})
    assert r.status == 200
    assert cors_headers(r) == {}
    assert "origin" not in vary(r)
    r = server.request("OPTIONS", SOLVE, None, {"Origin": "http://a.test",
                                               "Access-Control-Request-Method": "POST"})
    assert r.status == 405 and r.header("Allow") == "POST"
    assert cors_headers(r) == {}


def test_cors_matching_origin(make_server):
    s = make_server(["--cors-origin", "http://a.test, https://b.test:8443",
                     "--cors-origin", "http://c.test"])
    for origin in ("http://a.test", "https://b.test:8443", "http://c.test"):
        r = post(s, SMALL, {"Origin": origin})
        assert r.status == 200, r
        h = cors_headers(r)
        assert h["access-control-allow-origin"] == origin
        exposed = {x.strip() for x in h["access-control-expose-headers"].split(",")}
        assert {"X-Cache", "X-Request-Id", "Retry-After", "ETag"} <= exposed
        assert "origin" in vary(r)
    # an error answer can be read by the page too
    r = s.request("GET", "/nope", None, {"Origin": "http://a.test"})
    assert r.status == 404 and cors_headers(r)["access-control-allow-origin"] == "http://a.test"


def test_cors_non_matching_origin(make_server):
    s = make_server(["--cors-origin", "http://a.test"])
    for origin in ("http://b.test", "http://a.test:8080", "https://a.test", "null"):
        r = post(s, SMALL, {"Origin": origin})
        assert r.status == 200
        assert cors_headers(r) == {}, origin
        assert "origin" in vary(r)  # the answer depends on Origin, for caches
    r = post(s, SMALL)  # no Origin: no CORS request
    assert cors_headers(r) == {}
    r = s.request("OPTIONS", SOLVE, None, {"Origin": "http://b.test",
                                          "Access-Control-Request-Method": "POST"})
    assert r.status == 405 and cors_headers(r) == {}


def test_preflight(make_server):
    s = make_server(["--cors-origin", "http://a.test"])
    for path, methods in ((SOLVE, "POST"), ("/v1/classify", "GET, HEAD"), ("/healthz", "GET, HEAD"),
                          ("/v1/regions", "POST")):
        r = s.request("OPTIONS", path, None, {"Origin": "http://a.test",
                                             "Access-Control-Request-Method": methods.split(",")[0],
                                             "Access-Control-Request-Headers": "content-type"})
        assert r.status == 204, r
        assert r.body == b""
        assert r.header("Content-Length") is None and r.header("Content-Type") is None
        h = cors_headers(r)
        assert h["access-control-allow-origin"] == "http://a.test"
        assert h["access-control-allow-methods"] == methods
        allowed = {x.strip().lower() for x in h["access-control-allow-headers"].split(",")}
        assert {"content-type", "accept", "x-request-id", "if-none-match", "accept-encoding"} <= allowed
        assert int(h["access-control-max-age"]) > 0
        assert r.header("X-Request-Id")
    # OPTIONS without Access-Control-Request-Method is no preflight: as before
    r = s.request("OPTIONS", SOLVE, None, {"Origin": "http://a.test"})
    assert r.status == 405
    # no such path: still a 404
    r = s.request("OPTIONS", "/v1/nope", None, {"Origin": "http://a.test",
                                               "Access-Control-Request-Method": "POST"})
    assert r.status == 404


def test_simple_request_still_415_with_cors(make_server):
    """A page's text/plain POST needs no preflight: it must stay refused."""
    s = make_server(["--cors-origin", "*"])
    for ctype in ("text/plain", "application/x-www-form-urlencoded", None):
        headers = {"Origin": "http://a.test"}
        if ctype:
            headers["Content-Type"] = ctype
        r = s.request("POST", SOLVE, SMALL.encode(), headers)
        assert r.status == 415, (ctype, r)
        assert check_json(r)["error"]["code"] == "unsupported_media_type"


def test_cors_wildcard_and_environment(make_server, monkeypatch):
    monkeypatch.setenv("COLIMPACT_CORS_ORIGIN", "*")
    s = make_server()
    r = post(s, SMALL, {"Origin": "http://anywhere.test"})
    assert cors_headers(r)["access-control-allow-origin"] == "*"
    # a flag replaces the variable's list
    s2 = make_server(["--cors-origin", "http://a.test"])
    assert cors_headers(post(s2, SMALL, {"Origin": "http://anywhere.test"})) == {}
    assert cors_headers(post(s2, SMALL, {"Origin": "http://a.test"}))


def test_cors_origin_checked_at_start():
    for bad in ("http://a.test/", "a.test", "null", "http://a.test,,http://b.test", ""):
        r = subprocess.run([BIN, "serve", "--port", "0", "--cors-origin", bad], cwd=TOP,
                           capture_output=True, timeout=30)
        assert r.returncode == 2, (bad, r.stderr)
        assert b"--cors-origin" in r.stderr


# ---------------------------------------------------------------------------
# gzip


def test_gzip_large_answer(make_server):
    s = make_server()
    plain_miss = post(s, BIG)
    assert plain_miss.status == 200 and plain_miss.header("Content-Encoding") is None
    assert "accept-encoding" in vary(plain_miss)
    z = post(s, BIG, {"Accept-Encoding": "gzip"})
    assert z.status == 200 and z.header("X-Cache") == "hit"
    assert z.header("Content-Encoding") == "gzip"
    assert int(z.header("Content-Length")) == len(z.body)
    assert "accept-encoding" in vary(z)
    plain = post(s, BIG)
    assert plain.header("X-Cache") == "hit"
    assert gzip.decompress(z.body) == plain.body
    assert len(z.body) < len(plain.body) * 0.6
    for ae in ("br;q=1, gzip;q=0.5", "*", "GZIP"):
        r = post(s, BIG, {"Accept-Encoding": ae})
        assert r.header("Content-Encoding") == "gzip", ae
        assert gzip.decompress(r.body) == plain.body
    for ae in ("gzip;q=0", "identity", "br, deflate", "*;q=0", "gzip;q=0, identity"):
        r = post(s, BIG, {"Accept-Encoding": ae})
        assert r.header("Content-Encoding") is None, ae
        assert r.body == plain.body
        assert "accept-encoding" in vary(r)


def test_gzip_small_answers_and_errors_plain(server):
    z = {"Accept-Encoding": "gzip"}
    r = post(server, SMALL, z)
    assert r.status == 200 and len(r.body) < 1024
    assert r.header("Content-Encoding") is None and "accept-encoding" not in vary(r)
    r = server.request("GET", "/healthz", None, z)
    assert r.header("Content-Encoding") is None
    r = post(server, '{"params":{"m":-1,"v":1}}', z)
    assert r.status == 400 and r.header("Content-Encoding") is None
    check_json(r)


def test_gzip_head_as_get(server):
    """HEAD: the GET's headers, Content-Length of the coded body, no body."""
    z = {"Accept-Encoding": "gzip"}
    g = server.request("GET", "/metrics", None, z)
    h = server.request("HEAD", "/metrics", None, z)
    assert g.header("Content-Encoding") == h.header("Content-Encoding") == "gzip"
    assert int(g.header("Content-Length")) == len(g.body)
    assert int(h.header("Content-Length")) > 0 and h.body == b""
    text = gzip.decompress(g.body).decode()
    assert list(text_string_to_metric_families(text))
    g = server.request("GET", CLASSIFY, None, z)
    h = server.request("HEAD", CLASSIFY, None, z)
    assert g.status == h.status == 200
    assert g.header("ETag") == h.header("ETag") and g.header("ETag")
    assert g.header("Content-Length") == h.header("Content-Length")


# ---------------------------------------------------------------------------
# ETag and If-None-Match


def test_etag_same_for_the_same_answer(make_server):
    s = make_server()
    a = post(s, BIG)
    b = post(s, BIG)
    assert (a.header("X-Cache"), b.header("X-Cache")) == ("miss", "hit")
    tag = a.header("ETag")
    assert tag and tag.startswith('"') and tag.endswith('"') and not tag.startswith("W/")
    assert b.header("ETag") == tag
    other = post(s, BIG.replace("6.125", "6.25"))
    assert other.header("ETag") not in (None, tag)
    # the gzip form is another representation: another strong tag
    z = post(s, BIG, {"Accept-Encoding": "gzip"})
    assert z.header("ETag") not in (None, tag)
    # answers that are not cached have none
    assert s.request("GET", "/healthz").header("ETag") is None
    assert s.request("GET", "/v1/version").header("ETag") is None


def test_if_none_match_304_on_get_and_head(make_server):
    s = make_server()
    first = s.request("GET", CLASSIFY)
    assert first.status == 200
    tag = first.header("ETag")
    assert tag
    for inm in (tag, "W/" + tag, '"nope", ' + tag, "*"):
        for method in ("GET", "HEAD"):
            r = s.request(method, CLASSIFY, None, {"If-None-Match": inm})
            assert r.status == 304, (method, inm, r)
            assert r.body == b""
            assert r.header("ETag") == tag
            assert r.header("Content-Type") is None
    r = s.request("GET", CLASSIFY, None, {"If-None-Match": '"0000000000000000"'})
    assert r.status == 200 and r.body == first.body and r.header("ETag") == tag
    # another point: another answer, another tag
    r = s.request("GET", CLASSIFY.replace("v=1", "v=1.5"), None, {"If-None-Match": tag})
    assert r.status == 200 and r.header("ETag") != tag
    log = s.wait_lines(lambda l: " 304 " in l and "/v1/classify" in l, 8)
    assert len(log) == 8 and all(" 304 0 " in l for l in log), log


def test_post_ignores_if_none_match(make_server):
    """README: a POST's target has no current representation (no GET), so
    If-None-Match is true for it: the answer is sent, with its ETag."""
    s = make_server()
    a = post(s, BIG)
    tag = a.header("ETag")
    for inm in (tag, "*", "W/" + tag):
        r = post(s, BIG, {"If-None-Match": inm})
        assert r.status == 200 and r.header("ETag") == tag
        assert json.loads(r.body)["cached"] is True


def test_etag_survives_restart(make_server, tmp_path):
    db = str(tmp_path / "kept.db")
    s = make_server(db=db)
    a = post(s, BIG)
    c = s.request("GET", CLASSIFY)
    z = post(s, BIG, {"Accept-Encoding": "gzip"})
    s.stop_and_check()
    s2 = make_server(db=db)
    b = post(s2, BIG)
    assert b.header("X-Cache") == "hit"
    assert b.header("ETag") == a.header("ETag")
    assert s2.request("GET", CLASSIFY).header("ETag") == c.header("ETag")
    assert post(s2, BIG, {"Accept-Encoding": "gzip"}).header("ETag") == z.header("ETag")
    r = s2.request("GET", CLASSIFY, None, {"If-None-Match": c.header("ETag")})
    assert r.status == 304


def test_304_counted_as_answer_not_refusal(make_server):
    s = make_server()
    tag = s.request("GET", CLASSIFY).header("ETag")

    def scrape():
        text = s.request("GET", "/metrics").body.decode()
        out = {}
        for fam in text_string_to_metric_families(text):
            for smp in fam.samples:
                out[(smp.name, tuple(sorted(smp.labels.items())))] = smp.value
        return out

    before = scrape()
    assert s.request("GET", CLASSIFY, None, {"If-None-Match": tag}).status == 304
    after = scrape()
    key = ("colimpact_requests_total", (("code", "304"), ("endpoint", "/v1/classify")))
    assert after.get(key, 0) - before.get(key, 0) == 1
    refusals = lambda m: sum(v for (n, _), v in m.items() if n == "colimpact_refusals_total")
    assert refusals(after) == refusals(before)
