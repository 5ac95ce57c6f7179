"""Strictness over real HTTP: classify's query as libmicrohttpd decodes it
(repeated, unknown and percent-encoded names, malformed values), options a
sweep or a region map cannot use, range messages that quote the value sent,
and a failed sweep point or batch item carrying its own solve's error."""

import json

import pytest

from conftest import check_json

JSON_HEADERS = {"Content-Type": "application/json"}
CLASSIFY = "/v1/classify"


def error_of(reply, status, code=None, field=None):
    assert reply.status == status, reply
    err = check_json(reply)["error"]
    if code is not None:
        assert err["code"] == code, err
    if field is not None:
        assert err["field"] == field, err
    return err


def post(server, path, doc):
    body = doc if isinstance(doc, (bytes, str)) else json.dumps(doc)
    if isinstance(body, str):
        body = body.encode()
    return server.request("POST", path, body, JSON_HEADERS)


# A point outside the mapped box: answered by a direct solve, no map needed.
OUTSIDE = "m=2000&v=1"


@pytest.mark.parametrize(
    "query, code, field",
    [
        ("m=6&m=7&v=1", "duplicate_field", "m"),
        (OUTSIDE + "&v=1", "duplicate_field", "v"),
        # percent-encoded names are decoded before the check
        (OUTSIDE + "&%61lpha=0&alpha=0", "duplicate_field", "alpha"),
        (OUTSIDE + "&%4E=1&N=1", "duplicate_field", "N"),
        (OUTSIDE + "&alpa=0.5", "unknown_field", "alpa"),
        (OUTSIDE + "&m%20=3", "unknown_field", "m%20"),
        (OUTSIDE + "&%FF=1", "unknown_field", "%FF"),
        (OUTSIDE + "&=5", "unknown_field", "query"),
        (OUTSIDE + "&e=", "invalid_value", "e"),
        (OUTSIDE + "&e", "invalid_value", "e"),
        (OUTSIDE + "&e=nan", "invalid_value", "e"),
        (OUTSIDE + "&e=NaN", "invalid_value", "e"),
        (OUTSIDE + "&e=inf", "invalid_value", "e"),
        (OUTSIDE + "&e=-Infinity", "invalid_value", "e"),
        (OUTSIDE + "&e=0x10", "invalid_value", "e"),
        (OUTSIDE + "&e=1e999", "invalid_value", "e"),
        ("m=%206&v=1", "invalid_value", "m"),
        ("m=+6&v=1", "invalid_value", "m"),
        ("m=6abc&v=1", "invalid_value", "m"),
        ("m=&v=1", "invalid_value", "m"),
        (OUTSIDE + "&N=1.5", "invalid_value", "N"),
        ("m=1000000.1&v=1", "invalid_request", "m"),
    ],
)
def test_classify_query_is_strict(server, contract, query, code, field):
    r = server.request("GET", CLASSIFY + "?" + query)
    err = error_of(r, 400, code, field)
    schema = contract.response_schema(CLASSIFY, "get", 400)
    assert not contract.errors(schema, check_json(r)), err
    if code == "unknown_field" and field != "query":
        assert "accepts: m, v, e, alpha, N" in err["message"], err


def test_classify_decoded_names_and_spellings_answer_alike(server):
    """Percent-encoded names and other spellings of the same numbers are the
    same query: the same answer (but for `defaults`, which lists the
    parameters left out)."""
    first = server.request("GET", CLASSIFY + "?" + OUTSIDE)
    assert first.status == 200, first
    for q in ("%6D=2000&v=1", "v=1&m=2000", "m=2e3&v=1.0&e=0&alpha=0&N=1", "m=2000&v=1&e=-0",
              "m=2000&v=1&", "&m=2000&v=1", "m=2000&&v=1"):
        r = server.request("GET", CLASSIFY + "?" + q)
        assert r.status == 200, (q, r)
        got, want = json.loads(r.body), json.loads(first.body)
        given = [k for k in ("e", "alpha", "N") if k + "=" in q]
        assert got.pop("defaults") == [k for k in want.pop("defaults") if k not in given], q
        assert got == want, q


def test_classify_head_is_strict_too(server):
    r = server.request("HEAD", CLASSIFY + "?m=6&m=7&v=1")
    assert r.status == 400, r


SWEEP_BASE = {"vary": "m", "values": [4, 8], "fixed": {"v": 1, "e": 0.01}}


@pytest.mark.parametrize(
    "model, options, field",
    [
        ("auto", {"history": 0}, "options.history"),
        ("first_order", {"tau_end": 50}, "options.tau_end"),
        ("auto", {"fe_elements": 8}, "options.fe_elements"),
        ("first_order", {"fe_scene": 1}, "options.fe_scene"),
        ("linear", {"integrator": "rk4"}, "options.integrator"),
        ("linear", {"damping": {"c_u": 1}}, "options.damping"),
        ("first_order", {"integrator": "adaptive", "step": 0.01}, "options.step"),
        ("fe", {"integrator": "rk4"}, "options.integrator"),
        ("fe", {"step": 0.01}, "options.step"),
        ("fe", {"damping": {"c_u": 1}}, "options.damping"),
        ("first_order", {"fe_elements": 8}, "options.fe_elements"),
    ],
)
def test_sweep_refuses_unusable_options(server, contract, model, options, field):
    doc = dict(SWEEP_BASE, model=model, options=options)
    r = post(server, "/v1/sweep", doc)
    err = error_of(r, 400, "invalid_value", field)
    assert err["message"].startswith(field + " is not used by"), err
    schema = contract.response_schema("/v1/sweep", "post", 400)
    assert not contract.errors(schema, check_json(r)), err


@pytest.mark.parametrize("vary, fixed", [("m", {"m": 3, "v": 1}), ("v", {"m": 6, "v": 1e7})])
def test_sweep_refuses_the_varied_parameter_in_fixed(server, contract, vary, fixed):
    """The values give the varied parameter: one in fixed as well (even out
    of range) would be ignored, so it is a 400 naming it, and the schema
    refuses the request too."""
    doc = {"vary": vary, "values": [4, 8], "fixed": dict(fixed, e=0.01)}
    err = error_of(post(server, "/v1/sweep", doc), 400, "invalid_value", "fixed." + vary)
    assert "is not used by a sweep along " + vary in err["message"], err
    assert contract.errors(contract.schema_of("SweepRequest"), doc), "the schema takes it"


@pytest.mark.parametrize(
    "options, field",
    [
        ({"step": 0.1}, "options.step"),
        ({"allow_unstable": True}, "options.allow_unstable"),
        ({"history": 0}, "options.history"),
        ({"tau_end": 10}, "options.tau_end"),
        ({"fe_elements": 8}, "options.fe_elements"),
        ({"fe_geometric": True}, "options.fe_geometric"),
    ],
)
def test_regions_refuse_unusable_options(server, options, field):
    r = post(server, "/v1/regions", {"options": options})
    err = error_of(r, 400, "invalid_value", field)
    assert "is not used by" in err["message"], err


def test_regions_fixed_step_still_answers(server):
    doc = {"m_range": [1, 10], "v_range": [0.3, 3], "grid": [4, 4], "tol_m": 0.01,
           "options": {"integrator": "rk4", "step": 0.05}}
    r = post(server, "/v1/regions", doc)
    assert r.status == 200, r


@pytest.mark.parametrize(
    "doc, field, text",
    [
        ({"params": {"m": 6, "v": 1}, "options": {"tau_end": 1000001}}, "options.tau_end",
         "options.tau_end = 1000001 exceeds the limit 1e+06"),
        ('{"params":{"m":6,"v":1,"alpha":-0.30000000000000004}}', "params.alpha",
         "params.alpha = -0.30000000000000004 must be >= 0"),
        ('{"params":{"m":1e-320,"v":1}}', "params.m", "params.m = 1e-320 is below the limit"),
        ('{"params":{"m":-0,"v":1}}', "params.m", "params.m = 0 must be > 0"),
        ('{"params":{"m":6,"v":1000.0000000000001}}', "params.v",
         "params.v = 1000.0000000000001 exceeds the limit 1000"),
    ],
)
def test_range_messages_quote_the_value(server, doc, field, text):
    r = post(server, "/v1/solve", doc)
    err = error_of(r, 400, "invalid_request", field)
    assert text in err["message"], err


def test_failed_sweep_point_has_the_solves_error(server, contract):
    fixed = {"v": 3, "e": 0.01, "alpha": 0.05}
    for options in ({"integrator": "explicit", "step": 5}, {"max_steps": 5}):
        doc = {"vary": "m", "values": [4.5, 10, 30], "fixed": fixed, "model": "first_order",
               "options": options}
        r = post(server, "/v1/sweep", doc)
        assert r.status == 200, r
        answer = check_json(r)
        errs = contract.errors(contract.response_schema("/v1/sweep", "post", 200), answer)
        assert not errs, errs
        points = answer["points"]
        assert all("error" in p for p in points), points
        for p in points:
            solve = post(server, "/v1/solve", {"model": "first_order",
                                               "params": dict(fixed, m=p["m"]),
                                               "options": options})
            assert solve.status == 422, solve
            assert p["error"] == check_json(solve)["error"], (p, solve.body)


def test_failed_batch_item_has_the_solves_error(server):
    items = [
        {"model": "first_order", "params": {"m": 6, "v": 1},
         "options": {"integrator": "explicit", "step": 5}},
        {"params": {"m": 6, "v": 1}, "options": {"tau_end": 1000001}},
        {"params": {"m": 6, "v": 1, "bogus": 1}},
    ]
    r = post(server, "/v1/batch", {"requests": items})
    assert r.status == 200, r
    results = check_json(r)["results"]
    for item, got in zip(items, results):
        solve = post(server, "/v1/solve", item)
        assert solve.status in (400, 422), solve
        assert got == {"error": check_json(solve)["error"], "status": solve.status}, (got, solve)


def test_classify_solves_the_point_when_its_map_is_over_budget(server, contract):
    """The map this point needs (e = 50: a column bent far out of straight,
    whose map is estimated at hours) costs more than a request may: the
    point alone is cheap, so it is solved directly, not refused with the
    map's 422 naming a grid the query never had."""
    r = server.request("GET", CLASSIFY + "?m=0.5&v=20&e=50&alpha=0.1")
    assert r.status == 200, r
    doc = check_json(r)
    assert doc["method"] == "solved" and "over the work budget" in doc["reason"], doc
    assert (doc["region"] == "collapse") == (doc["cr_raw"] < 0), doc
    schema = contract.response_schema(CLASSIFY, "get", 200)
    assert not contract.errors(schema, doc), doc
