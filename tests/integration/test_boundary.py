"""POST /v1/boundary and `colimpact boundary`: the boundary points on a
line, valid against the contract, equal between HTTP and the command line,
cached (a repeat is a hit with the same body), bisected by this test at
e = 0.01, alpha = 0 (the C_R = 0 point at v = 0.1 a jump near m = 200.7),
the closed linear lobe of alpha = 0.05, the regions curves read at the same
v, and bad requests named."""
import json
import math
import subprocess

import pytest

from conftest import BIN, TOP, check_json, cli_solve, top_path

BOUNDARY = "/v1/boundary"
JSON_HEADERS = {"Content-Type": "application/json"}


def documented(contract, path, method, status):
    schema = contract.response_schema(path, method, status)
    assert schema, "api/openapi.yaml documents no JSON answer for %s %s %d" % (method, path, status)
    return schema


def strip_volatile(doc):
    """An answer without what may differ between two computations: the
    compute time and cached."""
    doc = json.loads(json.dumps(doc))
    doc.pop("cached", None)
    doc.get("cost", {}).pop("compute_ms", None)
    return doc


def cli_boundary(doc):
    out = subprocess.run([BIN, "boundary", "-"], input=json.dumps(doc), capture_output=True,
                         text=True, timeout=120, cwd=TOP)
    return out.returncode, json.loads(out.stdout)


def cr(m, v, e=0.01, alpha=0.0):
    status, doc = cli_solve({"model": "first_order", "params": {"m": m, "v": v, "e": e,
                                                                 "alpha": alpha},
                             "options": {"history": 0, "integrator": "adaptive",
                                         "tolerance": 1e-12}})
    assert status == 0, doc
    return doc["cr_raw"]


def bisect(a, b, v, level, alpha=0.0):
    """C_R - level changes sign in [a, b]: its root (or jump) in m to 1e-7."""
    ga = cr(a, v, alpha=alpha) >= level
    assert ga != (cr(b, v, alpha=alpha) >= level), (a, b, v, level)
    while b / a - 1 > 1e-7:
        c = math.sqrt(a * b)
        if (cr(c, v, alpha=alpha) >= level) == ga:
            a = c
        else:
            b = c
    return math.sqrt(a * b)


def test_example_http_cli_and_cache(make_server, contract):
    s = make_server()
    with open(top_path("api", "examples", "boundary_v01.json"), "rb") as f:
        body = f.read()
    r = s.request("POST", BOUNDARY, body, JSON_HEADERS)
    assert r.status == 200, r.body[:300]
    assert r.header("X-Cache") == "miss"
    doc = check_json(r)
    errs = contract.errors(documented(contract, BOUNDARY, "post", 200), doc)
    assert not errs, errs[:10]
    assert doc["vary"] == "m" and doc["v"] == 0.1 and doc["cached"] is False
    hit = s.request("POST", BOUNDARY, body, JSON_HEADERS)
    assert hit.header("X-Cache") == "hit" and check_json(hit)["cached"] is True
    assert hit.body.replace(b'"cached":true', b'"cached":false') == r.body
    status, ref = cli_boundary(json.loads(body))
    assert status == 0 and strip_volatile(ref) == strip_volatile(doc)


@pytest.mark.parametrize("v", [0.1, 0.2, 0.5, 1, 2, 5, 10])
def test_points_against_a_bisection(v):
    """Both levels at e = 0.01, alpha = 0 within 0.5% (the issue's bar;
    the request's tolerance is 1e-4) of the test's own bisection of the
    adaptive solve at 1e-12, from +-1% around the point."""
    status, doc = cli_boundary({"e": 0.01, "v": v})
    assert status == 0, doc
    pts = doc["points"]
    levels = {p["level"] for p in pts}
    assert levels == {0.98, 0}, pts
    for i, p in enumerate(pts):
        lo, hi = p["m"] * 0.99, p["m"] * 1.01
        if i > 0:
            lo = max(lo, math.sqrt(pts[i - 1]["m"] * p["m"]))
        if i + 1 < len(pts):
            hi = min(hi, math.sqrt(pts[i + 1]["m"] * p["m"]))
        ref = bisect(lo, hi, v, p["level"])
        assert abs(p["m"] / ref - 1) < 0.005, (v, p, ref)
        assert p["bracket"][0] < p["m"] < p["bracket"][1]
    if v == 0.1:
        (zero,) = [p for p in pts if p["level"] == 0]
        assert zero["kind"] == "jump" and abs(zero["m"] / 200.7 - 1) < 0.005, zero
        assert zero["cr_below"] > 0.05 and zero["cr_above"] < -0.2, zero
        assert zero["region_below"] == "transition" and zero["region_above"] == "collapse"


def test_closed_lobe_left_end():
    status, doc = cli_boundary({"e": 0.01, "alpha": 0.05, "v": 0.1})
    assert status == 0, doc
    first = doc["points"][0]
    assert first["level"] == 0.98 and first["region_below"] == "transition" and \
        first["region_above"] == "linear", first
    assert abs(first["m"] / 0.198 - 1) < 0.01, first
    ref = bisect(first["m"] * 0.99, first["m"] * 1.01, 0.1, 0.98, alpha=0.05)
    assert abs(first["m"] / ref - 1) < 0.005, (first, ref)


def regions_crossings(doc, key, v):
    """m where the branches of doc[key] cross v (log-log interpolation)."""
    out = []
    for br in doc[key]:
        for a, b in zip(br, br[1:]):
            va, vb = math.log(a["v"]), math.log(b["v"])
            if (va <= math.log(v) < vb) or (vb <= math.log(v) < va):
                t = (math.log(v) - va) / (vb - va)
                out.append(math.exp(math.log(a["m"]) + t * (math.log(b["m"]) - math.log(a["m"]))))
    return sorted(out)


def test_regions_curves_agree_at_the_same_v():
    """The default map's curves interpolated at v agree with the boundary
    points within 1% where the map sees the same crossings (v = 0.2 to
    10: one each; v = 0.1: the C_R = 0 jump); at alpha = 0.05, v = 0.1 the
    map's C_R = 0.98 curve holds the lobe's left end."""
    out = subprocess.run([BIN, "regions", "-"], input='{"e": 0.01}', capture_output=True,
                         text=True, timeout=300, cwd=TOP)
    assert out.returncode == 0
    rmap = json.loads(out.stdout)
    for v in (0.2, 0.5, 1, 2, 5, 10):
        _, doc = cli_boundary({"e": 0.01, "v": v})
        for key, level in (("linear_transition", 0.98), ("transition_collapse", 0)):
            want = [p["m"] for p in doc["points"] if p["level"] == level]
            got = regions_crossings(rmap, key, v)
            assert len(got) == len(want), (v, key, got, want)
            for g, w in zip(got, want):
                assert abs(g / w - 1) < 0.01, (v, key, g, w)
    # v = 0.1, the grazing corner: the C_R = 0 curve runs through its jumps
    # and meets the boundary's jump near m = 200.7 (the C_R = 0.98 curve
    # there lies in the map's unresolved box, which says so)
    _, doc = cli_boundary({"e": 0.01, "v": 0.1})
    (want,) = [p["m"] for p in doc["points"] if p["level"] == 0]
    got = regions_crossings(rmap, "transition_collapse", 0.1)
    assert len(got) == 1 and abs(got[0] / want - 1) < 0.01, (got, want)
    assert any(u["level"] == 0.98 and u["m_range"][0] <= 150 <= u["m_range"][1] and
               u["v_range"][0] <= 0.1 <= u["v_range"][1] for u in rmap["unresolved"]), rmap["unresolved"]
    out = subprocess.run([BIN, "regions", "-"], input='{"e": 0.01, "alpha": 0.05}',
                         capture_output=True, text=True, timeout=300, cwd=TOP)
    assert out.returncode == 0
    lobe = regions_crossings(json.loads(out.stdout), "linear_transition", 0.1)
    _, doc = cli_boundary({"e": 0.01, "alpha": 0.05, "v": 0.1})
    left = doc["points"][0]["m"]
    assert lobe and min(abs(m / left - 1) for m in lobe) < 0.01, (lobe, left)


@pytest.mark.parametrize(
    "body,field",
    [
        ('{"e": 0.01}', "v"),
        ('{"v": 1, "m": 6}', "m"),
        ('{"v": 1, "range": [10, 1]}', "range"),
        ('{"v": 1, "range": [1e-9, 1]}', "range"),
        ('{"v": 1, "alpha": 0.1, "range": [0.01, 10]}', "range"),
        ('{"m": 0.01, "alpha": 0.1}', "m"),
        ('{"v": -1}', "v"),
        ('{"v": 1, "levels": [1.5]}', "levels"),
        ('{"v": 1, "levels": []}', "levels"),
        ('{"v": 1, "levels": [0, "x"]}', "levels[1]"),
        ('{"v": 1, "tolerance": 0.5}', "tolerance"),
        ('{"v": 1, "scan": 2}', "scan"),
        ('{"v": 1, "N": 0}', "N"),
        ('{"v": 1, "bogus": 1}', "bogus"),
    ],
)
def test_bad_request_names_the_field(server, contract, body, field):
    r = server.request("POST", BOUNDARY, body.encode(), JSON_HEADERS)
    assert r.status == 400, (body, r.status, r.body[:200])
    doc = check_json(r)
    assert not contract.errors(documented(contract, BOUNDARY, "post", 400), doc)
    assert doc["error"]["field"] == field, (body, doc)


TUBE = {"E": 70e9, "rho": 2700, "A": 7.54e-5, "r": 8.49e-3, "L": 1.0, "mass": 50,
        "imperfection": 1e-3}


def test_physical_line_is_the_nondimensional_line(contract):
    """The tube without v0: the speed's line, every point the
    nondimensional line's (same request derived) with v0_ms = v / v_per_ms."""
    status, doc = cli_boundary({"physical": TUBE})
    assert status == 0, doc
    assert not contract.errors(contract.response_schema(BOUNDARY, "post", 200), doc)
    line = doc["physical_line"]
    assert doc["vary"] == "v" and line["free"] == "v0" and doc["points"], doc
    status, ref = cli_boundary({"e": doc["e"], "alpha": doc["alpha"], "N": doc["N"],
                                "m": doc["m"]})
    assert status == 0, ref
    assert [p["v"] for p in doc["points"]] == [p["v"] for p in ref["points"]]
    for p in doc["points"]:
        assert abs(p["v0_ms"] * line["v_per_ms"] / p["v"] - 1) < 1e-12, p
    mass_free = dict(TUBE, v0=1.0)
    mass_free.pop("mass")
    status, doc = cli_boundary({"physical": mass_free, "range": [1, 200]})
    assert status == 0 and doc["vary"] == "m" and doc["physical_line"]["range_kg"] == [1, 200], doc
    assert all("mass_kg" in p for p in doc["points"]) and doc["points"], doc


@pytest.mark.parametrize(
    "body,field",
    [
        ({"physical": TUBE, "e": 0.01}, "e"),
        ({"physical": TUBE, "v": 1}, "v"),
        ({"physical": dict(TUBE, v0=1)}, "physical.v0"),
        ({"physical": dict(TUBE, E=-1)}, "physical.E"),
    ],
)
def test_physical_line_bad_requests(body, field):
    status, doc = cli_boundary(body)
    assert status == 2 and doc["error"]["field"] == field, doc
