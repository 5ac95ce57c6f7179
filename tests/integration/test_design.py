"""POST /v1/design and `colimpact design`: allowable impact speed and mass
in SI for the README's aluminium tube, valid against the contract, cached,
each boundary end checked by solving the physical column at 0.99x and
1.01x, and bad requests named."""
import copy
import json
import subprocess

import pytest

from conftest import BIN, TOP, check_json, top_path

DESIGN = "/v1/design"
JSON_HEADERS = {"Content-Type": "application/json"}

with open(top_path("api", "examples", "design_tube.json")) as _f:
    TUBE = json.load(_f)


def cli(cmd, doc):
    out = subprocess.run([BIN, cmd, "-"], input=json.dumps(doc), capture_output=True, text=True,
                         timeout=120, cwd=TOP)
    return out.returncode, json.loads(out.stdout)


def region_si(physical):
    status, doc = cli("solve", {"model": "first_order", "physical": physical,
                                "options": {"history": 0, "integrator": "adaptive",
                                            "tolerance": 1e-10}})
    assert status == 0, doc
    return doc["region"]


def holds(target, region):
    return region == "linear" if target == "linear" else region != "collapse"


def test_example_http_cli_cache(make_server, contract):
    s = make_server()
    body = json.dumps(TUBE).encode()
    r = s.request("POST", DESIGN, body, JSON_HEADERS)
    assert r.status == 200, r.body[:300]
    assert r.header("X-Cache") == "miss"
    doc = check_json(r)
    errs = contract.errors(contract.response_schema(DESIGN, "post", 200), doc)
    assert not errs, errs[:10]
    hit = s.request("POST", DESIGN, body, JSON_HEADERS)
    assert hit.header("X-Cache") == "hit" and check_json(hit)["cached"] is True
    assert hit.body.replace(b'"cached":true', b'"cached":false') == r.body
    status, ref = cli("design", TUBE)
    assert status == 0
    for d in (doc, ref):
        d.pop("cached")
        d["cost"].pop("compute_ms")
    assert doc == ref


@pytest.mark.parametrize("free", ["v0", "mass"])
@pytest.mark.parametrize("target", ["linear", "no_collapse"])
def test_ends_against_solves_at_one_percent(free, target, contract):
    """Each end at a boundary: the column solved at 0.99x and 1.01x of it
    (in SI, the first-order model) is inside on one side and outside on the
    other; the answer's regions say the same."""
    req = copy.deepcopy(TUBE)
    req["target"] = target
    if free == "v0":
        req["physical"].pop("v0", None)
    else:
        req["physical"].pop("mass")
        req["physical"]["v0"] = 1.0
    status, doc = cli("design", req)
    assert status == 0, doc
    assert not contract.errors(contract.response_schema(DESIGN, "post", 200), doc)
    key = "v0_ms" if free == "v0" else "mass_kg"
    assert doc["free"] == free and doc["allowable"], doc
    checked = 0
    for iv in doc["allowable"]:
        for k, end in ((0, "lo_boundary"), (1, "hi_boundary")):
            if iv[end] is None:
                assert iv["lo_end" if k == 0 else "hi_end"] == "range"
                continue
            x = iv[key][k]
            inside, outside = (0.99, 1.01) if k else (1.01, 0.99)
            regions = []
            for f in (inside, outside):
                ph = dict(req["physical"])
                ph["v0" if free == "v0" else "mass"] = x * f
                regions.append(region_si(ph))
            assert holds(target, regions[0]) and not holds(target, regions[1]), (x, regions)
            assert iv[end]["region_below" if k else "region_above"] == regions[0]
            checked += 1
    assert checked >= 1


@pytest.mark.parametrize(
    "edit,field",
    [
        (lambda d: d.pop("target"), "target"),
        (lambda d: d.update(target="safe"), "target"),
        (lambda d: d.pop("physical"), "physical"),
        (lambda d: d["physical"].update(v0=1.0), "physical.v0"),
        (lambda d: d["physical"].pop("mass"), "physical.mass"),
        (lambda d: d["physical"].update(E=-1), "physical.E"),
        (lambda d: d["physical"].update(bogus=1), "physical.bogus"),
        (lambda d: d.update(range=[10, 1]), "range"),
        (lambda d: d.update(range=[1e-12, 1]), "range"),
        (lambda d: d.update(scan=1), "scan"),
        (lambda d: d.update(extra=1), "extra"),
    ],
)
def test_bad_request_names_the_field(server, contract, edit, field):
    doc = copy.deepcopy(TUBE)
    edit(doc)
    r = server.request("POST", DESIGN, json.dumps(doc).encode(), JSON_HEADERS)
    assert r.status == 400, (doc, r.status, r.body[:200])
    err = check_json(r)
    assert not contract.errors(contract.response_schema(DESIGN, "post", 400), err)
    assert err["error"]["field"] == field, (doc, err)


def test_sweep_in_si_is_the_nondimensional_sweep(contract):
    """A sweep along v0 (or mass) of a physical column: each point carries
    its SI value and is the nondimensional sweep's point at v = v0 x
    v_per_ms (m = mass x m_per_kg); the answer echoes every fixed
    parameter, eps_E too."""
    with open(top_path("api", "examples", "sweep_v0_tube.json")) as f:
        req = json.load(f)
    status, doc = cli("sweep", req)
    assert status == 0, doc
    assert not contract.errors(contract.response_schema("/v1/sweep", "post", 200), doc)
    fixed = doc["fixed"]
    assert doc["vary"] == "v0" and fixed["eps_E"] > 0, fixed
    nd = {"vary": "v", "values": [p["v"] for p in doc["points"]], "model": "first_order",
          "fixed": {k: fixed[k] for k in ("m", "e", "alpha", "N", "eps_E")}}
    status, ref = cli("sweep", nd)
    assert status == 0, ref
    for p, q in zip(doc["points"], ref["points"]):
        assert p["cr_raw"] == q["cr_raw"] and p["region"] == q["region"], (p, q)
    vs = [p["v0_ms"] for p in doc["points"]]
    assert abs(vs[0] - 0.02) < 1e-15 and abs(vs[-1] - 5) < 1e-12
    ratios = [p["v"] / p["v0_ms"] for p in doc["points"]]
    assert max(ratios) / min(ratios) - 1 < 1e-12


@pytest.mark.parametrize(
    "edit,field",
    [
        (lambda d: d.update(fixed={"m": 1}), "fixed"),
        (lambda d: d.pop("physical"), "physical"),
        (lambda d: d["physical"].update(v0=1.0), "physical.v0"),
        (lambda d: d.update(vary="mass"), "physical.mass"),
        (lambda d: d.update(vary="v", fixed={"m": 1}), "physical"),
    ],
)
def test_sweep_in_si_bad_requests(edit, field):
    with open(top_path("api", "examples", "sweep_v0_tube.json")) as f:
        req = json.load(f)
    edit(req)
    status, doc = cli("sweep", req)
    assert status == 2 and doc["error"]["field"] == field, doc


def test_worst_case_over_ranges(contract):
    """Imperfection and angle as ranges: the worst case, where it is, and
    how much C_R moves across them; valid against the contract; the
    worst sample's end no higher than the plain design's."""
    req = copy.deepcopy(TUBE)
    req["physical"]["imperfection"] = [0.2e-3, 2e-3]
    req["physical"]["angle_deg"] = [0, 2]
    req["samples"] = 3
    status, doc = cli("design", req)
    assert status == 0, doc
    assert not contract.errors(contract.response_schema(DESIGN, "post", 200), doc)
    wc = doc["worst_case"]
    assert wc["samples"] == 9 and wc["imperfection"] == [0.2e-3, 2e-3], wc
    status, plain = cli("design", TUBE)
    assert doc["allowable"][0]["v0_ms"][1] <= plain["allowable"][0]["v0_ms"][1]
    assert wc["allowable_everywhere"][0]["v0_ms"][1] == doc["allowable"][0]["v0_ms"][1]
    assert wc["cr_across"]["cr_min"] <= wc["cr_across"]["cr_max"]


@pytest.mark.parametrize(
    "edit,field",
    [
        (lambda d: d["physical"].update(imperfection=[2e-3, 1e-3]), "physical.imperfection"),
        (lambda d: d["physical"].update(angle_deg=[0, 95]), "physical.angle_deg"),
        (lambda d: d["physical"].update(imperfection=[1e-3]), "physical.imperfection"),
        (lambda d: d.update(samples=5), "samples"),
        (lambda d: (d["physical"].update(imperfection=[1e-3, 2e-3]), d.update(samples=1000)),
         "samples"),
    ],
)
def test_ranges_bad_requests(edit, field):
    doc = copy.deepcopy(TUBE)
    edit(doc)
    status, err = cli("design", doc)
    assert status == 2 and err["error"]["field"] == field, err


def test_solve_over_ranges_answers_the_worst_case(make_server, contract):
    """e and alpha as ranges: the answer is the solve at the lowest-C_R
    sample (its C_R the samples' minimum, no higher than the corners'),
    with worst_case; valid against the contract; cached; the same in SI."""
    s = make_server()
    body = {"model": "first_order", "params": {"m": 6, "v": 1, "e": [0.005, 0.02],
                                               "alpha": [0, 0.05]},
            "options": {"history": 0}}
    r = s.solve(body)
    assert r.status == 200 and r.header("X-Cache") == "miss", r.body[:300]
    doc = check_json(r)
    assert not contract.errors(contract.response_schema("/v1/solve", "post", 200), doc)
    wc = doc["worst_case"]
    assert wc["samples"] == 81 and wc["cr_min"] == doc["cr_raw"] <= wc["cr_max"], wc
    assert doc["params"]["e"] == wc["at"]["e"] and doc["params"]["alpha"] == wc["at"]["alpha"]
    for e in (0.005, 0.02):
        for a in (0, 0.05):
            status, one = cli("solve", {"model": "first_order",
                                         "params": {"m": 6, "v": 1, "e": e, "alpha": a},
                                         "options": {"history": 0}})
            assert status == 0 and one["cr_raw"] >= doc["cr_raw"], (e, a, one["cr_raw"])
    hit = s.solve(body)
    assert hit.header("X-Cache") == "hit" and check_json(hit)["worst_case"] == wc
    ph = {"E": 70e9, "rho": 2700, "A": 7.54e-5, "r": 8.49e-3, "L": 1.0, "mass": 50, "v0": 1,
          "imperfection": [2e-4, 2e-3], "angle_deg": [0, 2]}
    status, doc = cli("solve", {"physical": ph, "options": {"history": 0}})
    assert status == 0, doc
    assert 2e-4 <= doc["worst_case"]["at"]["imperfection"] <= 2e-3, doc["worst_case"]
    assert not contract.errors(contract.response_schema("/v1/solve", "post", 200), doc)


@pytest.mark.parametrize(
    "params,field",
    [
        ({"m": 6, "v": 1, "e": [0.02, 0.01]}, "params.e"),
        ({"m": 6, "v": 1, "e": [0.01]}, "params.e"),
        ({"m": 6, "v": 1, "alpha": [0, 20]}, "params.alpha"),
        ({"m": 6, "v": 1, "alpha": [0, "x"]}, "params.alpha"),
    ],
)
def test_solve_ranges_bad_requests(params, field):
    status, doc = cli("solve", {"params": params})
    assert status == 2 and doc["error"]["field"] == field, doc


def test_region_map_in_si_is_the_nondimensional_map(contract):
    """A map of the tube over mass and speed: the nondimensional map of the
    same box, every point with mass_kg = m / m_per_kg and v0_ms = v /
    v_per_ms; valid against the contract."""
    ph = {k: v for k, v in TUBE["physical"].items() if k != "mass"}
    status, doc = cli("regions", {"physical": ph, "mass_range": [1, 1000], "v0_range": [0.01, 10]})
    assert status == 0, doc
    assert not contract.errors(contract.response_schema("/v1/regions", "post", 200), doc)
    plane = doc["physical_plane"]
    status, ref = cli("regions", {"e": doc["e"], "alpha": doc["alpha"], "N": doc["N"],
                                  "m_range": doc["m_range"], "v_range": doc["v_range"]})
    assert status == 0, ref
    for key in ("linear_transition", "transition_collapse"):
        a = [(p["m"], p["v"]) for br in doc[key] for p in br]
        b = [(p["m"], p["v"]) for br in ref[key] for p in br]
        assert a == b, key
        for br in doc[key]:
            for p in br:
                assert abs(p["mass_kg"] * plane["m_per_kg"] / p["m"] - 1) < 1e-12
                assert abs(p["v0_ms"] * plane["v_per_ms"] / p["v"] - 1) < 1e-12


@pytest.mark.parametrize(
    "body,field",
    [
        ({"physical": {"E": 70e9, "rho": 2700, "A": 7.54e-5, "r": 8.49e-3, "L": 1.0}, "e": 0.01},
         "e"),
        ({"physical": {"E": 70e9, "rho": 2700, "A": 7.54e-5, "r": 8.49e-3, "L": 1.0,
                       "mass": 5}}, "physical.mass"),
        ({"mass_range": [1, 10]}, "mass_range"),
    ],
)
def test_region_map_in_si_bad_requests(body, field):
    status, doc = cli("regions", body)
    assert status == 2 and doc["error"]["field"] == field, doc
