"""Warning codes on the wire: api/openapi.yaml lists exactly the core's
names (`colimpact --warning-codes`), every answer carries one code per
warning right after `warnings`, a scene for each cheaply provoked warning
answers with its code, and the cache key carries the answer version, so
that rows stored before the codes existed are not served."""

import glob
import json
import os
import sqlite3
import subprocess

import pytest

from conftest import BIN, TOP, check_json, cli_solve


def core_names():
    out = subprocess.run([BIN, "--warning-codes"], capture_output=True, check=True, text=True,
                         timeout=10).stdout
    return out.splitlines()


def openapi_names(contract):
    return contract.schema_of("SolveResponse")["properties"]["warning_codes"]["items"]["enum"]


def test_openapi_lists_exactly_the_core_names(contract):
    names = core_names()
    assert names, "no warning codes printed"
    assert all(n and n == n.lower() and " " not in n for n in names), names
    assert len(set(names)) == len(names), "a name is used twice: %s" % names
    assert openapi_names(contract) == names


def test_solve_response_requires_warning_codes(contract):
    schema = contract.schema_of("SolveResponse")
    assert "warning_codes" in schema["required"]
    assert schema["properties"]["warning_codes"]["maxItems"] == \
        schema["properties"]["warnings"]["maxItems"]


def check_codes(doc, names):
    keys = list(doc)
    assert keys[keys.index("warnings") + 1] == "warning_codes", keys
    assert len(doc["warning_codes"]) == len(doc["warnings"]), doc["warnings"]
    assert all(c in names for c in doc["warning_codes"]), doc["warning_codes"]


def test_every_solve_example_carries_its_codes():
    names = set(core_names())
    for path in sorted(glob.glob(os.path.join(TOP, "api", "examples", "solve_*.json"))):
        status, doc = cli_solve(open(path).read())
        assert status == 0, (path, doc)
        check_codes(doc, names)


def solve(params, model, **options):
    options.setdefault("history", 0)
    status, doc = cli_solve({"model": model, "params": params, "options": options})
    assert status == 0, doc
    check_codes(doc, set(core_names()))
    return doc


# (model, params, options, the codes expected among the answer's)
SCENES = [
    ("linear", {"m": 1, "v": 0.3}, {"damping": {"c_u": 0.1}}, ["linear_ignores_damping"]),
    ("linear", {"m": 0.5, "v": 1.85, "alpha": 0.16}, {},
     ["alpha_not_small", "linear_ignores_nonlinearity"]),
    ("first_order", {"m": 6, "v": 1, "e": 0.01, "alpha": 0.1}, {}, ["alpha_f_beyond_bound"]),
    ("first_order", {"m": 6, "v": 10, "e": 0.01, "eps_E": 1e-3}, {}, ["axial_wave_not_small"]),
    ("first_order", {"m": 0.1, "v": 0.3, "e": 0.01, "eps_E": 0.01}, {}, ["few_axial_transits"]),
    ("first_order", {"m": 6, "v": 0.3}, {"damping": {"zeta_u": 3}},
     ["separation_not_proven", "end_never_left_wall"]),
    ("first_order", {"m": 1000, "v": 1, "e": 0.01}, {}, ["contacts_truncated"]),
    ("first_order", {"m": 0.05, "v": 0.2, "e": 0.01},
     {"integrator": "rk4", "step": 0.1265036, "allow_unstable": True},
     ["step_above_stability_limit"]),
    ("first_order", {"m": 30, "v": 3, "e": 0.01, "alpha": 0.05}, {}, ["breakdown_after_cr"]),
    ("auto", {"m": 4.5, "v": 0.809, "e": 0.05, "alpha": 0.05}, {}, ["tolerance_not_met"]),
    ("auto", {"m": 5.066, "v": 1.858901808, "e": 0.01, "alpha": 0.05}, {}, ["no_error_bound"]),
    ("fe", {"m": 1.173, "v": 3, "e": 0.05, "eps_E": 1e-3}, {"fe_elements": 2},
     ["fe_mesh_too_coarse_to_buckle"]),
    ("fe", {"m": 3, "v": 3, "e": 0.01, "eps_E": 2e-3}, {"fe_elements": 3, "fe_geometric": False},
     ["fe_no_geometric_term_buckles_late"]),
    ("fe", {"m": 3, "v": 6, "e": 0.01, "eps_E": 5e-3}, {"fe_elements": 3},
     ["fe_element_rotation_large", "fe_energy_balance_off", "short_separations_merged"]),
    ("fe", {"m": 3, "v": 20, "e": 0.01, "eps_E": 5e-3}, {"fe_elements": 3},
     ["fe_stopped_element_rotation", "end_never_left_wall"]),
    ("fe", {"m": 3, "v": 10, "e": 0.01, "eps_E": 2e-3}, {"fe_elements": 3},
     ["fe_late_response_diverged"]),
    ("fe", {"m": 30, "v": 10, "e": 0.01, "eps_E": 5e-3}, {"fe_elements": 4},
     ["fe_column_folded", "short_separations_merged_near_threshold"]),
    ("fe", {"m": 6, "v": 1, "e": 0.01, "eps_E": 1e-3}, {"tolerance": 1e-7},
     ["fe_mesh_tolerance_not_met", "separation_judged_from_motion"]),
]


@pytest.mark.parametrize("model,params,options,codes", SCENES,
                         ids=["%s-%s" % (s[0], s[3][0]) for s in SCENES])
def test_each_warning_answers_with_its_code(model, params, options, codes):
    doc = solve(params, model, **options)
    for c in codes:
        assert c in doc["warning_codes"], (c, doc["warnings"])


def test_breakdown_after_cr_answers_what_it_found(contract):
    """The flexural orbit reaches alpha f = 1 in the free flight after the
    C_R moment: C_R, region and primary peak are answered, separation is
    unknown (null), the history stops at the breakdown; the same scene in a
    sweep is a point, not an error."""
    params = {"m": 30, "v": 3, "e": 0.01, "alpha": 0.05}
    doc = solve(params, "first_order", history=20)
    errs = contract.errors(contract.response_schema("/v1/solve", "post", 200), doc)
    assert not errs, errs
    assert doc["separated"] is None
    assert doc["tau_cr"] <= doc["tau_end"]
    assert max(doc["history"]["tau"]) <= doc["tau_end"]
    i = doc["warning_codes"].index("breakdown_after_cr")
    assert "tau = %.6g" % doc["tau_end"] in doc["warnings"][i], doc["warnings"][i]
    out = subprocess.run([BIN, "sweep", "-"], input=json.dumps(
        {"vary": "m", "values": [30], "fixed": {k: params[k] for k in ("v", "e", "alpha")},
         "model": "first_order"}), capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stdout
    (point,) = json.loads(out.stdout)["points"]
    assert "error" not in point and point["cr_raw"] == doc["cr_raw"], point


def test_fields_keep_the_codes_beside_the_warnings():
    doc = solve({"m": 6, "v": 1, "e": 0.01, "alpha": 0.1}, "first_order", fields=["cr"])
    assert list(doc) == ["model", "cr", "warnings", "warning_codes", "cached"], list(doc)
    assert doc["warning_codes"] == ["alpha_f_beyond_bound"]


def test_rows_stored_before_the_codes_miss(make_server, tmp_path):
    """A row whose key lacks the answer version (a body without
    warning_codes) is not served: the request misses and is answered anew,
    with its codes."""
    db = str(tmp_path / "answer_version.db")
    body = {"model": "first_order", "params": {"m": 6.25, "v": 1, "e": 0.01, "alpha": 0.1},
            "options": {"history": 0}}
    s = make_server(db=db)
    first = s.solve(body)
    assert first.status == 200 and first.header("X-Cache") == "miss"
    s.stop_and_check()
    con = sqlite3.connect(db)
    (key,) = con.execute("SELECT key FROM results").fetchone()
    assert ',"answer":"2"}' in key, key
    with con:  # what an older build wrote: its key without the answer version
        n = con.execute("UPDATE results SET key = replace(key, ',\"answer\":\"2\"', '')").rowcount
    con.close()
    assert n == 1
    s = make_server(db=db)
    r = s.solve(body)
    assert r.status == 200 and r.header("X-Cache") == "miss", r.header("X-Cache")
    doc = check_json(r)
    assert doc["warning_codes"] == ["alpha_f_beyond_bound"], doc["warning_codes"]
    assert s.solve(body).header("X-Cache") == "hit"
    s.stop_and_check()
