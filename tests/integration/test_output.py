"""The output choices of /v1/solve over real HTTP: "format": "csv" and
Accept: text/csv (media type, header line, rows against the JSON answer's
history, cache hits), options.fields and options.history_series (a subset
of the full answer, valid against the contract with the members asked
for), and their errors."""

import csv
import io
import itertools
import json

from conftest import check_json

SOLVE = "/v1/solve"
JSON = {"Content-Type": "application/json"}
_unique = itertools.count(1)


def body(history=30, **extra):
    """A first-order request whose m makes it distinct (a cache miss)."""
    b = {"model": "first_order",
         "params": {"m": 6 + next(_unique) * 1e-7, "v": 1, "e": 0.01, "alpha": 0},
         "options": {"history": history}}
    for k, v in extra.items():
        if k in ("fields", "history_series"):
            b["options"][k] = v
        else:
            b[k] = v
    return b


def post(server, b, headers=None):
    h = dict(JSON)
    h.update(headers or {})
    return server.request("POST", SOLVE, json.dumps(b).encode(), h)


def rows_of(reply):
    ctype = reply.header("Content-Type") or ""
    assert ctype.startswith("text/csv"), ctype
    assert "header=present" in ctype
    return list(csv.reader(io.StringIO(reply.body.decode("utf-8"))))


def test_csv_rows_are_the_json_history(server):
    b = body(history=40)
    full = check_json(post(server, b))
    for how in ({"format": "csv"}, {"accept": "text/csv"}):
        b2 = dict(b)
        headers = None
        if "format" in how:
            b2["format"] = "csv"
        else:
            headers = {"Accept": "text/csv"}
        r = post(server, b2, headers)
        assert r.status == 200, r
        rows = rows_of(r)
        assert rows[0] == ["tau", "u0", "du0", "f", "P", "P1", "contact"]
        assert len(rows) == 41
        for i, row in enumerate(rows[1:]):
            for name, cell in zip(rows[0], row):
                # The same text as JSON numbers: equal doubles.
                assert float(cell) == full["history"][name][i], (name, i, cell)


def test_csv_answers_are_cached_as_csv(server):
    b = body(format="csv")
    miss = post(server, b)
    hit = post(server, b)
    assert miss.header("X-Cache") == "miss" and hit.header("X-Cache") == "hit"
    assert hit.body == miss.body
    assert hit.header("Content-Type") == miss.header("Content-Type")
    # The JSON answer of the same question is a different cache row.
    j = post(server, {k: v for k, v in b.items() if k != "format"})
    assert j.header("X-Cache") == "miss"
    check_json(j)


def test_csv_physical_input_has_si_columns(server):
    b = {"model": "first_order", "format": "csv",
         "physical": {"E": 70e9, "rho": 2700, "A": 1e-4, "r": 0.01, "L": 1,
                      "mass": 10 + next(_unique) * 1e-6, "v0": 5},
         "options": {"history": 12, "history_series": ["tau", "P"]}}
    rows = rows_of(post(server, b))
    assert rows[0] == ["tau", "P", "t_s", "P_N"]
    b["format"] = "json"
    full = check_json(post(server, b))
    for i, row in enumerate(rows[1:]):
        assert float(row[2]) == full["history_si"]["t_s"][i]
        assert float(row[3]) == full["history_si"]["P_N"][i]


def test_fields_answer_is_a_valid_subset(server, contract):
    b = body(fields=["cr", "region", "peak_load", "history"], history_series=["tau", "P"])
    r = post(server, b)
    doc = check_json(r)
    assert list(doc) == ["model", "cr", "region", "peak_load", "warnings", "warning_codes",
                         "history", "cached"]
    assert list(doc["history"]) == ["tau", "P"]
    schema = json.loads(json.dumps(contract.schema_of("SolveResponse")))
    schema["required"] = [k for k in schema["required"] if k in doc]
    history = json.loads(json.dumps(contract.schema_of("History")))
    history["required"] = list(doc["history"])
    schema["properties"]["history"] = history
    assert contract.errors(schema, doc) == []
    full = check_json(post(server, {k: v for k, v in b.items()} | {
        "options": {"history": b["options"]["history"]}}))
    for k in ("cr", "region", "peak_load"):
        assert doc[k] == full[k]
    assert doc["history"]["P"] == full["history"]["P"]
    # A repeat is a hit of the same shape.
    again = post(server, b)
    assert again.header("X-Cache") == "hit"
    assert json.loads(again.body)["cached"] is True


def test_bad_output_choices_name_the_field(server):
    cases = [
        (body(fields=["cr", "nope"]), "options.fields"),
        (body(history_series=["tau", "tau"]), "options.history_series"),
        (body(format="svgz"), "format"),
        (body(history=0, format="csv"), "options.history"),
        (body(format="csv", fields=["cr"]), "options.fields"),
    ]
    for b, field in cases:
        r = post(server, b)
        assert r.status == 400, (b, r)
        doc = check_json(r)
        assert doc["error"]["field"] == field, doc
    # Accept: text/csv without a history: a JSON 400 too.
    r = post(server, body(history=0), {"Accept": "text/csv"})
    assert r.status == 400 and check_json(r)["error"]["field"] == "options.history"


def test_batch_refuses_csv_items(server):
    items = [body(history=5), body(history=5, format="csv")]
    r = server.request("POST", "/v1/batch", json.dumps({"requests": items}).encode(), JSON)
    doc = check_json(r)
    assert r.status == 200
    assert doc["results"][0]["cr"] >= 0
    assert doc["results"][1]["status"] == 400
    assert doc["results"][1]["error"]["field"] == "format"


def test_sweep_csv_rows_are_the_json_points(server):
    b = {"vary": "m", "values": {"from": 1, "to": 40, "points": 9},
         "fixed": {"v": 1, "e": 0.01}, "model": "first_order"}
    j = check_json(server.request("POST", "/v1/sweep", json.dumps(b).encode(), JSON))
    for r in (server.request("POST", "/v1/sweep", json.dumps(dict(b, format="csv")).encode(), JSON),
              server.request("POST", "/v1/sweep", json.dumps(b).encode(),
                             dict(JSON, Accept="text/csv"))):
        assert r.status == 200, r
        rows = rows_of(r)
        assert rows[0] == ["m", "v", "cr", "cr_raw", "region", "peak_load", "linear_peak_load",
                           "model", "error"]
        assert len(rows) == 1 + len(j["points"])
        for row, p in zip(rows[1:], j["points"]):
            assert float(row[0]) == p["m"] and float(row[1]) == p["v"]
            if "error" in p:
                assert row[8] == p["error"]["code"] and row[2] == ""
            else:
                assert float(row[2]) == p["cr"] and float(row[3]) == p["cr_raw"]
                assert row[4] == p["region"] and row[7] == p["model"] and row[8] == ""
                assert float(row[5]) == p["peak_load"]
    bad = server.request("POST", "/v1/sweep", json.dumps(dict(b, format="tsv")).encode(), JSON)
    assert bad.status == 400 and check_json(bad)["error"]["field"] == "format"
