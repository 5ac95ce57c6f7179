"""One source of truth for the limits: the C sources and api/openapi.yaml.

The limits are read from the C code itself: the numeric #define lines of
include/colimpact/*.h (and server/batch.h, server/request.h), the range
checks of core/params.c (every `check_range` call, every `x < LO || x > HI`
test) and of core/regions.c.  Each is then checked against the schema in
two ways:

- by keyword: the schema carries the bound as `minimum` / `maximum` (with
  OpenAPI 3.0's boolean `exclusiveMinimum` / `exclusiveMaximum` where the
  C check is strict), not only in prose;
- by probing: values at each bound and one double beyond it are validated
  against the whole request schema (jsonschema, as tests/integration
  validates answers) and must be accepted exactly when the C check accepts
  them; the refused ones are sent to the server, which must answer 400
  naming the field.

A macro of those headers that is not a limit of a request is listed in
ANSWER_AND_PROSE (where the schema says it) or INTERNAL (why it is not on
the wire); a new macro in neither, or a new check in core/params.c that
the table here does not map to the schema, fails the test.
"""

import json
import math
import os
import re
import urllib.parse

import jsonschema
import pytest

from conftest import _resolve, check_json, top_path

HEADERS = [
    "include/colimpact/colimpact.h",
    "include/colimpact/regions.h",
    "include/colimpact/sweep.h",
    "include/colimpact/boundary.h",
    "include/colimpact/design.h",
    "server/batch.h",
    "server/request.h",
]
JSON_HEADERS = {"Content-Type": "application/json"}


def source(rel):
    with open(top_path(*rel.split("/")), encoding="utf-8") as f:
        return re.sub(r"/\*.*?\*/", "", f.read(), flags=re.S)


def defines():
    """{NAME: (value, header)} of every #define whose value is a number (or
    a shift like (128u << 20))."""
    out = {}
    for h in HEADERS:
        for m in re.finditer(r"^#define\s+(\w+)\s+(.+?)\s*$", source(h), re.M):
            name, text = m.group(1), m.group(2).strip()
            v = c_number(text)
            if v is not None:
                out[name] = (v, h)
    return out


def c_number(text):
    t = text.strip()
    while t.startswith("(") and t.endswith(")"):
        t = t[1:-1].strip()
    m = re.fullmatch(r"(\d+)[uU]?\s*<<\s*(\d+)", t)
    if m:
        return int(m.group(1)) << int(m.group(2))
    m = re.fullmatch(r"\(?(\d+)[uU]?\s*\*\s*(\d+)[uU]?\)?", t)
    if m:
        return int(m.group(1)) * int(m.group(2))
    m = re.fullmatch(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?[uUlLfF]*", t)
    if m:
        s = t.rstrip("uUlLfF")
        return float(s) if re.search(r"[.eE]", s) else int(s)
    return None


DEFS = defines()


def c_value(expr, consts):
    """A bound as written in C: a literal, a macro, a local constant, -x."""
    e = expr.strip()
    if e.startswith("-"):
        return -c_value(e[1:], consts)
    if e in consts:
        return consts[e]
    if e in DEFS:
        return DEFS[e][0]
    v = c_number(e)
    assert v is not None, "cannot read the C bound %r" % expr
    return v


# ---------------------------------------------------------------------------
# The checks of core/params.c


class Range:
    """An interval with open or closed ends, minus some excluded points."""

    def __init__(self, lo, hi, lo_open=False, hi_open=False, excluded=(), integer=False):
        self.lo, self.hi, self.lo_open, self.hi_open = lo, hi, lo_open, hi_open
        self.excluded = set(excluded)
        self.integer = integer

    def intersect(self, o):
        r = Range(self.lo, self.hi, self.lo_open, self.hi_open, self.excluded | o.excluded,
                  self.integer or o.integer)
        if o.lo > r.lo or (o.lo == r.lo and o.lo_open):
            r.lo, r.lo_open = o.lo, o.lo_open
        if o.hi < r.hi or (o.hi == r.hi and o.hi_open):
            r.hi, r.hi_open = o.hi, o.hi_open
        return r

    def accepts(self, x):
        if x in self.excluded:
            return False
        if x < self.lo or (self.lo_open and x == self.lo):
            return False
        if x > self.hi or (self.hi_open and x == self.hi):
            return False
        return True

    def probes(self):
        """Each bound, one representable step inside and outside it, and the
        excluded points with their neighbours."""
        if self.integer:
            pts = {self.lo - 1, self.lo, self.lo + 1, self.hi - 1, self.hi, self.hi + 1}
            for x in self.excluded:
                pts |= {x - 1, x, x + 1}
            return sorted(int(p) for p in pts)
        pts = set()
        for b in (self.lo, self.hi):
            pts |= {b, math.nextafter(b, -math.inf), math.nextafter(b, math.inf)}
        for x in self.excluded:
            pts |= {x, math.nextafter(x, -math.inf), math.nextafter(x, math.inf)}
        return sorted(pts)

    def __repr__(self):
        return "%s%r, %r%s%s" % ("(" if self.lo_open else "[", self.lo, self.hi,
                                 ")" if self.hi_open else "]",
                                 " minus %s" % sorted(self.excluded) if self.excluded else "")


def params_c_checks():
    """{(field, C value expression): Range} of core/params.c."""
    text = source("core/params.c")
    consts = {m.group(1): c_value(m.group(2), {})
              for m in re.finditer(r"const double (\w+) = ([^;]+);", text)}
    checks = {}

    def add(key, r):
        checks[key] = checks[key].intersect(r) if key in checks else r

    for m in re.finditer(r'check_range\(err, "([^"]+)", ([^,]+), ([^,]+), ([^,]+), ([01])\)', text):
        field, x, lo, hi, lo_open = m.groups()
        add((field, x.strip()), Range(c_value(lo, consts), c_value(hi, consts), lo_open == "1"))
    # x < LO || x > HI (or >= HI), with the field named by the err_fail after it
    pat = re.compile(r"(\w+)->(\w+) < ([\w.]+) \|\| \1->\2 (>=?) ([\w.]+)\)+\s*"
                     r"return err_fail\(err, \w+, \"([^\"]+)\"")
    for m in pat.finditer(text):
        s, member, lo, op, hi, field = m.groups()
        integer = member in ("N", "history", "max_steps", "fe_elements", "fe_scene")
        add((field, "%s->%s" % (s, member)),
            Range(c_value(lo, consts), c_value(hi, consts), False, op == ">=", integer=integer))
    # the lower limits of m and v, checked apart (a message of their own)
    for m in re.finditer(r"p->(\w) < (CI_\w+)\)\s*return err_fail\(err, \w+, \"([^\"]+)\"", text):
        member, lo, field = m.groups()
        add((field, "p->" + member), Range(c_value(lo, consts), math.inf))
    # history 1 and the fe_elements default 0
    if re.search(r"o->history == 1\)", text):
        checks[("options.history", "o->history")].excluded.add(1)
    m = re.search(r"o->fe_elements != 0 && \(o->fe_elements < (\d+)", text)
    if m:
        r = checks[("options.fe_elements", "o->fe_elements")]
        checks[("options.fe_elements", "o->fe_elements")] = Range(
            0, r.hi, excluded=set(range(1, int(m.group(1)))), integer=True)
    return checks


CHECKS = params_c_checks()


def merged(field):
    """The Range of a field over every check that names it (the value it
    checks may have several spellings: p->m and the m range)."""
    rs = [r for (f, _), r in CHECKS.items() if f == field]
    assert rs, "core/params.c has no check naming %s" % field
    out = rs[0]
    for r in rs[1:]:
        out = out.intersect(r)
    return out


# What each check of core/params.c limits, and where a request carries it:
# (schema component, JSON path of the value in a request of that component,
# a valid base request, the field the server names).  Options go through
# SolveRequest with the model given, so that the per-model tolerance is
# checked on the whole request schema.
BASE_PARAMS = {"m": 6, "v": 1}
BASE_PHYSICAL = {"E": 7.0e10, "rho": 2700, "A": 1.0e-4, "r": 0.01, "L": 1, "mass": 10, "v0": 5}


def solve_with(where, value, model="first_order", base=None):
    body = {"model": model}
    if where[0] == "params":
        p = dict(base or BASE_PARAMS)
        p[where[1]] = value
        body["params"] = p
    elif where[0] == "physical":
        p = dict(base or BASE_PHYSICAL)
        if where[1] == "I":
            p.pop("r")
        p[where[1]] = value
        body["physical"] = p
    else:
        body["params"] = dict(BASE_PARAMS)
        node = body.setdefault("options", {})
        for k in where[1:-1]:
            node = node.setdefault(k, {})
        node[where[-1]] = value
    return body


# (C check key, [(request path, model, base params), ...])
SOLVE_LIMITS = [
    ("params.m", [(("params", "m"), "first_order", {"v": 1})]),
    ("params.v", [(("params", "v"), "first_order", {"m": 6})]),
    ("params.e", [(("params", "e"), "first_order", None)]),
    ("params.alpha", [(("params", "alpha"), "first_order", {"m": 1.0e6, "v": 1})]),
    ("params.N", [(("params", "N"), "first_order", None)]),
    ("params.eps_E", [(("params", "eps_E"), "first_order", None)]),
    ("options.step", [(("options", "step"), "first_order", None)]),
    ("options.tau_end", [(("options", "tau_end"), "first_order", None)]),
    ("options.history", [(("options", "history"), "first_order", None)]),
    ("options.max_steps", [(("options", "max_steps"), "first_order", None)]),
    ("options.max_seconds", [(("options", "max_seconds"), "first_order", None)]),
    ("options.fe_elements", [(("options", "fe_elements"), "fe", {"m": 6, "v": 1, "eps_E": 0.001})]),
    ("options.fe_scene", [(("options", "fe_scene"), "fe", {"m": 6, "v": 1, "eps_E": 0.001})]),
    ("options.damping.c_u", [(("options", "damping", "c_u"), "first_order", None)]),
    ("options.damping.c_f", [(("options", "damping", "c_f"), "first_order", None)]),
    ("physical.E", [(("physical", "E"), "first_order", None)]),
    ("physical.rho", [(("physical", "rho"), "first_order", None)]),
    ("physical.A", [(("physical", "A"), "first_order", None)]),
    ("physical.L", [(("physical", "L"), "first_order", None)]),
    ("physical.mass", [(("physical", "mass"), "first_order", None)]),
    ("physical.v0", [(("physical", "v0"), "first_order", None)]),
    ("physical.imperfection", [(("physical", "imperfection"), "first_order", None)]),
    ("physical.I", [(("physical", "I"), "first_order", None)]),
    ("physical.r", [(("physical", "r"), "first_order", None)]),
    ("physical.angle_deg", [(("physical", "angle_deg"), "first_order", None)]),
    ("physical.N", [(("physical", "N"), "first_order", None)]),
]

# The tolerance: the integrator's target for linear and first_order, the
# target error on C_R (o->accuracy) for auto and fe.
TOLERANCE = [
    (("options.tolerance", "o->tolerance"), ("linear", "first_order")),
    (("options.tolerance", "o->accuracy"), ("auto", "fe")),
]

# Where the schema must carry a field's bounds as keywords.
KEYWORDS = {
    "params.m": [("schemas", "Params", "m"), ("parameters", "ClassifyM"),
                 ("schemas", "SweepRequest", "fixed", "m"), ("schemas", "RegionsRequest", "m_range", "[]")],
    "params.v": [("schemas", "Params", "v"), ("parameters", "ClassifyV"),
                 ("schemas", "SweepRequest", "fixed", "v"), ("schemas", "RegionsRequest", "v_range", "[]")],
    "params.e": [("schemas", "Params", "e"), ("parameters", "ClassifyE"),
                 ("schemas", "SweepRequest", "fixed", "e"), ("schemas", "RegionsRequest", "e")],
    "params.alpha": [("schemas", "Params", "alpha"), ("parameters", "ClassifyAlpha"),
                     ("schemas", "SweepRequest", "fixed", "alpha"), ("schemas", "RegionsRequest", "alpha")],
    "params.N": [("schemas", "Params", "N"), ("parameters", "ClassifyN"),
                 ("schemas", "SweepRequest", "fixed", "N"), ("schemas", "RegionsRequest", "N")],
    "params.eps_E": [("schemas", "Params", "eps_E"), ("schemas", "SweepRequest", "fixed", "eps_E")],
    "options.step": [("schemas", "Options", "step"), ("schemas", "SweepOptions", "step")],
    "options.tau_end": [("schemas", "Options", "tau_end")],
    "options.history": [("schemas", "Options", "history")],
    "options.max_steps": [("schemas", "Options", "max_steps"), ("schemas", "SweepOptions", "max_steps"),
                          ("schemas", "RegionsOptions", "max_steps")],
    "options.max_seconds": [("schemas", "Options", "max_seconds"), ("schemas", "SweepOptions", "max_seconds"),
                            ("schemas", "RegionsOptions", "max_seconds")],
    "options.fe_elements": [("schemas", "Options", "fe_elements")],
    "options.fe_scene": [("schemas", "Options", "fe_scene")],
    "options.damping.c_u": [("schemas", "DampingCoefficients", "c_u")],
    "options.damping.c_f": [("schemas", "DampingCoefficients", "c_f")],
    "physical.E": [("schemas", "Physical", "E")],
    "physical.rho": [("schemas", "Physical", "rho")],
    "physical.A": [("schemas", "Physical", "A")],
    "physical.L": [("schemas", "Physical", "L")],
    "physical.mass": [("schemas", "Physical", "mass")],
    "physical.v0": [("schemas", "Physical", "v0")],
    "physical.imperfection": [("schemas", "Physical", "imperfection")],
    "physical.I": [("schemas", "Physical", "I")],
    "physical.r": [("schemas", "Physical", "r")],
    "physical.angle_deg": [("schemas", "Physical", "angle_deg")],
    "physical.N": [("schemas", "Physical", "N")],
}


def schema_at(contract, loc):
    """The resolved schema of a property: ("schemas", Component, prop,
    subprop, ...), "[]" for an array's items; or ("parameters", Name)."""
    doc = contract.doc["components"]
    if loc[0] == "parameters":
        return doc["parameters"][loc[1]]["schema"]
    node = contract.schema_of(loc[1])
    for k in loc[2:]:
        node = node["items"] if k == "[]" else node["properties"][k]
    return node


def keyword_range(s):
    """The interval the keywords of schema s state (enum: its span)."""
    if "enum" in s:
        return min(s["enum"]), max(s["enum"]), False, False
    assert "minimum" in s and "maximum" in s, "no minimum / maximum: %r" % s
    return s["minimum"], s["maximum"], bool(s.get("exclusiveMinimum")), bool(s.get("exclusiveMaximum"))


def test_every_params_c_check_is_mapped():
    fields = {f for f, _ in CHECKS}
    mapped = {f for f, _ in SOLVE_LIMITS} | {k[0] for k, _ in TOLERANCE}
    assert fields - mapped == set(), "checks of core/params.c with no place in the schema here"
    assert mapped - fields == set(), "limits here that core/params.c no longer checks"
    assert set(KEYWORDS) | {"options.tolerance"} == fields


@pytest.mark.parametrize("field", sorted(KEYWORDS))
def test_limit_is_a_keyword(contract, field):
    want = merged(field)
    lo, hi = want.lo, want.hi
    for loc in KEYWORDS[field]:
        s = schema_at(contract, loc)
        got = keyword_range(s)
        if hi == math.inf:
            pytest.fail("%s has no upper limit in C" % field)
        assert got == (lo, hi, want.lo_open, want.hi_open), \
            "%s: schema %s says %r, core/params.c %r" % (field, "/".join(loc), got, want)
        for x in sorted(want.excluded):
            inner = s.get("not", {})
            assert x in inner.get("enum", []), "%s: %s does not exclude %r" % (field, "/".join(loc), x)


def solve_validator(contract):
    return contract.validator(contract.schema_of("SolveRequest"))


@pytest.mark.parametrize("field,places", SOLVE_LIMITS, ids=[f for f, _ in SOLVE_LIMITS])
def test_limit_probes(contract, server, field, places):
    """Each bound and one double beyond: the schema accepts exactly what
    core/params.c accepts; the server refuses the rest naming the field."""
    v = solve_validator(contract)
    want = merged(field)
    for where, model, base in places:
        for x in want.probes():
            body = solve_with(where, x, model, base)
            ok = v.is_valid(body)
            assert ok == want.accepts(x), "%s = %r: schema %s, C %s (%r)" % (
                field, x, "accepts" if ok else "refuses", "accepts" if want.accepts(x) else "refuses", want)
            if not ok:
                r = server.solve(body)
                doc = check_json(r)
                named = {field}
                if field == "physical.r" and x == 0:
                    # ci_physical reads r = 0 as "not given": the error is
                    # then that neither I nor r is there.
                    named.add("physical.I")
                assert r.status == 400 and doc["error"]["field"] in named, (field, x, r.status, doc)


@pytest.mark.parametrize("key,models", TOLERANCE, ids=["integrator", "accuracy"])
def test_tolerance_depends_on_the_model(contract, server, key, models):
    v = solve_validator(contract)
    want = CHECKS[key]
    for model in models:
        base = {"m": 6, "v": 1, "eps_E": 0.001} if model == "fe" else None
        for x in want.probes():
            body = solve_with(("options", "tolerance"), x, model, base)
            assert v.is_valid(body) == want.accepts(x), (model, x, want)
            if not want.accepts(x):
                r = server.solve(body)
                assert r.status == 400 and check_json(r)["error"]["field"] == "options.tolerance", \
                    (model, x, r.status, r.body)


def test_tolerance_of_sweeps_and_maps(contract):
    integ, acc = CHECKS[TOLERANCE[0][0]], CHECKS[TOLERANCE[1][0]]
    sweep = contract.validator(contract.schema_of("SweepRequest"))
    for model, want in (("linear", integ), ("first_order", integ), ("auto", acc)):
        for x in want.probes():
            body = {"vary": "m", "values": [6], "fixed": {"v": 1}, "model": model,
                    "options": {"tolerance": x}}
            assert sweep.is_valid(body) == want.accepts(x), (model, x)
    assert keyword_range(schema_at(contract, ("schemas", "RegionsOptions", "tolerance"))) == \
        (integ.lo, integ.hi, False, False)


def test_exactly_one_of_params_and_physical(contract, server):
    v = solve_validator(contract)
    both = {"params": BASE_PARAMS, "physical": BASE_PHYSICAL}
    for body, ok in (({"params": BASE_PARAMS}, True), ({"physical": BASE_PHYSICAL}, True),
                     (both, False), ({}, False), ({"model": "linear"}, False)):
        assert v.is_valid(body) == ok, body
        if not ok:
            r = server.solve(body)
            assert r.status == 400 and check_json(r)["error"]["field"] == "params", (body, r.body)
    i_and_r = dict(BASE_PHYSICAL, I=1.0e-8)
    no_i_nor_r = {k: x for k, x in BASE_PHYSICAL.items() if k != "r"}
    for ph in (i_and_r, no_i_nor_r):
        assert not v.is_valid({"physical": ph})
        r = server.solve({"physical": ph})
        assert r.status == 400 and check_json(r)["error"]["field"] == "physical.I", (ph, r.body)


def test_damping_forms(contract, server):
    """Coefficients or ratios, never both; {} is no damping; ratios >= 0
    (server/request.c)."""
    v = solve_validator(contract)
    cases = [({}, True), ({"c_u": 10, "c_f": 10}, True), ({"c_u": 1}, True),
             ({"zeta_u": 0.4, "zeta_f": 0.07}, True), ({"zeta_f": 0}, True),
             ({"c_u": 1, "zeta_u": 0.1}, False), ({"c_f": 0, "zeta_f": 0}, False),
             ({"zeta_u": -0.1}, False), ({"zeta_f": math.nextafter(0, -1)}, False),
             ({"c_u": -1}, False), ({"k": 1}, False)]
    for damping, ok in cases:
        body = {"model": "first_order", "params": BASE_PARAMS, "options": {"damping": damping, "history": 0}}
        assert v.is_valid(body) == ok, damping
        if not ok:
            r = server.solve(body)
            doc = check_json(r)
            assert r.status == 400 and doc["error"]["field"].startswith("options.damping"), (damping, doc)


def probes_of(lo, hi, integer):
    return Range(lo, hi, integer=integer).probes()


def test_regions_limits(contract, server):
    """The map's own checks (core/regions.c, the handler) and the schema."""
    text = source("core/regions.c")
    m = re.search(r'check_range_pair\(err, "m_range", [^,]+, [^,]+, (\w+), (\w+)\)', text)
    n = re.search(r'check_range_pair\(err, "v_range", [^,]+, [^,]+, (\w+), (\w+)\)', text)
    assert m and n, "core/regions.c: the m_range / v_range checks are not where this test reads them"
    assert "fabs(rq->e) > CI_E_MAX" in text and "rq->alpha > CI_ALPHA_MAX" in text
    assert "rq->N > CI_N_MAX" in text
    v = contract.validator(contract.schema_of("RegionsRequest"))
    mlo, mhi = DEFS[m.group(1)][0], DEFS[m.group(2)][0]
    vlo, vhi = DEFS[n.group(1)][0], DEFS[n.group(2)][0]
    assert keyword_range(schema_at(contract, ("schemas", "RegionsRequest", "m_range", "[]"))) == \
        (mlo, mhi, False, False)
    assert keyword_range(schema_at(contract, ("schemas", "RegionsRequest", "v_range", "[]"))) == \
        (vlo, vhi, False, False)
    gmin, gmax = DEFS["CI_REGIONS_GRID_MIN"][0], DEFS["CI_REGIONS_GRID_MAX"][0]
    tmin, tmax = DEFS["CI_REGIONS_TOL_M_MIN"][0], DEFS["CI_REGIONS_TOL_M_MAX"][0]
    assert keyword_range(schema_at(contract, ("schemas", "RegionsRequest", "grid", "[]"))) == \
        (gmin, gmax, False, False)
    tol = schema_at(contract, ("schemas", "RegionsRequest", "tol_m"))
    assert tol["maximum"] == tmax and tol["default"] == DEFS["CI_REGIONS_TOL_M_DEFAULT"][0]
    # Probes: the schema's verdict, and the server's 400 (refused before any
    # work) for each value the schema refuses.
    def around(b):
        return [math.nextafter(b, -math.inf), b, math.nextafter(b, math.inf)]

    # (key, the request value for x, probes, the C verdict); a range's
    # other end is kept well inside (lo < hi is not a schema keyword).
    ranges = [
        ("grid", lambda x: [x, 10], Range(gmin, gmax, integer=True).probes(),
         Range(gmin, gmax, integer=True).accepts),
        ("grid", lambda x: [10, x], Range(gmin, gmax, integer=True).probes(),
         Range(gmin, gmax, integer=True).accepts),
        ("tol_m", lambda x: x, around(tmin) + around(tmax), Range(tmin, tmax).accepts),
        ("m_range", lambda x: [x, 1000], around(mlo), lambda x: x >= mlo),
        ("m_range", lambda x: [0.01, x], around(mhi), lambda x: x <= mhi),
        ("v_range", lambda x: [x, 30], around(vlo), lambda x: x >= vlo),
        ("v_range", lambda x: [0.03, x], around(vhi), lambda x: x <= vhi),
    ]
    for key, make, probes, accepts in ranges:
        for x in probes:
            body = {key: make(x)}
            ok = v.is_valid(body)
            assert ok == accepts(x), (key, x)
            if not ok:
                r = server.request("POST", "/v1/regions", json.dumps(body).encode(), JSON_HEADERS)
                assert r.status == 400 and check_json(r)["error"]["field"] == key, (key, x, r.body)
    assert v.is_valid({"tol_m": 0})


@pytest.mark.parametrize("key,value", [
    ("e", math.nextafter(100.0, math.inf)),
    ("e", math.nextafter(-100.0, -math.inf)),
    ("alpha", math.nextafter(0.0, -1.0)),
    ("alpha", -1.0),
    ("alpha", math.nextafter(10.0, math.inf)),
    ("N", 0),
    ("N", 1001),
])
def test_regions_point_limits(contract, server, key, value):
    """e, alpha and N of a map carry the limits of params: the schema
    refuses a value past them, and so must the server (400 naming it)."""
    body = {key: value, "m_range": [1, 10], "v_range": [0.5, 2], "grid": [4, 4]}
    assert not contract.validator(contract.schema_of("RegionsRequest")).is_valid(body)
    r = server.request("POST", "/v1/regions", json.dumps(body).encode(), JSON_HEADERS)
    doc = check_json(r)
    assert r.status == 400 and doc["error"]["field"] == key, (r.status, doc)


def test_classify_limits(contract, server):
    """The query parameters carry the limits of params (the handler checks
    them with ci_params_check); a value beyond is a 400 naming it."""
    names = {"m": "params.m", "v": "params.v", "e": "params.e", "alpha": "params.alpha", "N": "params.N"}
    base = {"m": 6, "v": 1, "e": 0.01, "alpha": 0, "N": 1}
    for q, field in names.items():
        p = contract.doc["components"]["parameters"]["Classify" + q.capitalize() if q != "N" else "ClassifyN"]
        assert p["name"] == q and "example" in p, p
        val = contract.validator(p["schema"])
        want = merged(field)
        for x in want.probes():
            if q == "alpha" and x > 0:
                base_m = 1.0e6
            else:
                base_m = base["m"]
            assert val.is_valid(x) == want.accepts(x), (q, x)
            if not want.accepts(x):
                query = dict(base, m=base_m)
                query[q] = x
                r = server.request("GET", "/v1/classify?" + urllib.parse.urlencode(
                    {k: repr(y) for k, y in query.items()}))
                assert r.status == 400 and check_json(r)["error"]["field"] == q, (q, x, r.body)


def test_sweep_and_batch_sizes(contract):
    smax = DEFS["CI_SWEEP_MAX"][0]
    values = contract.schema_of("SweepRequest")["properties"]["values"]["oneOf"]
    assert values[0]["maxItems"] == smax and values[0]["minItems"] == 1
    assert values[1]["properties"]["points"]["maximum"] == smax
    bmax = DEFS["HD_BATCH_MAX_ITEMS"][0]
    assert contract.schema_of("BatchRequest")["properties"]["requests"]["maxItems"] == bmax
    assert contract.schema_of("BatchResponse")["properties"]["results"]["maxItems"] == bmax


# Macros that are not a bound of a request value: where the schema (its
# answers' keywords, its defaults or its prose) says each.
def _prop(contract, comp, *path):
    node = contract.schema_of(comp)
    for k in path:
        node = node["items"] if k == "[]" else node["properties"][k]
    return node


def says(text, template, v):
    """template ("default %s") filled with any usual spelling of v is in
    text: 1e-06, 1e-6, 1.0e-6, 0.000001."""
    g = "%g" % v
    short = re.sub(r"e([-+])0*(\d)", r"e\1\2", g).replace("e+", "e")
    spellings = {g, short, repr(v), "%.1e" % v, short.replace("e", ".0e", 1) if "." not in short else short}
    if float(v) == int(v):
        spellings.add("%d" % v)
    return any(template % x in text for x in spellings)


def _text(contract):
    with open(top_path("api", "openapi.yaml"), encoding="utf-8") as f:
        return f.read()


ANSWER_AND_PROSE = {
    "CI_HISTORY_DEFAULT": lambda c, v: _prop(c, "Options", "history")["default"] == v,
    "CI_STEPS_DEFAULT_MAX": lambda c, v: _prop(c, "Options", "max_steps")["default"] == v,
    "CI_MAX_CONTACTS": lambda c, v: _prop(c, "SolveResponse", "contacts")["maxItems"] == v,
    "CI_MAX_WARNINGS": lambda c, v: _prop(c, "SolveResponse", "warnings")["maxItems"] == v
    and _prop(c, "SolveResponse", "warning_codes")["maxItems"] == v,
    "CI_WARNING_LEN": lambda c, v: _prop(c, "SolveResponse", "warnings", "[]")["maxLength"] == v - 1,
    "CI_TOLERANCE_DEFAULT": lambda c, v: says(_prop(c, "Options", "tolerance")["description"], "default %s", v),
    "CI_ACCURACY_DEFAULT": lambda c, v: says(_prop(c, "Options", "tolerance")["description"], "default %s", v),
    "CI_FE_AUTO_MAX": lambda c, v: "at most %d" % v in _prop(c, "Options", "tolerance")["description"],
    "CI_CR_LINEAR": lambda c, v: says(_prop(c, "SolveResponse", "region")["description"], "C_R >= %s", v),
    "CI_REGIONS_GRID_MIN": lambda c, v: _prop(c, "RegionsRequest", "grid", "[]")["minimum"] == v,
    "CI_REGIONS_GRID_MAX": lambda c, v: _prop(c, "RegionsRequest", "grid", "[]")["maximum"] == v,
    "CI_REGIONS_TOL_M_DEFAULT": lambda c, v: _prop(c, "RegionsRequest", "tol_m")["default"] == v,
    "CI_REGIONS_TOL_M_MIN": lambda c, v: _prop(c, "RegionsRequest", "tol_m")["not"]["maximum"] == v,
    "CI_REGIONS_TOL_M_MAX": lambda c, v: _prop(c, "RegionsRequest", "tol_m")["maximum"] == v,
    "CI_REGIONS_TOLERANCE_DEFAULT": lambda c, v: says(_prop(c, "RegionsOptions", "tolerance")["description"], "default %s for adaptive", v),
    "CI_REGIONS_TOLERANCE_STEPPER": lambda c, v: says(_prop(c, "RegionsOptions", "tolerance")["description"], "%s for the others", v),
    "CI_REGIONS_NODES_PER_DECADE_M": lambda c, v: says(_prop(c, "RegionsRequest", "grid")["description"], "%s per decade of m", v),
    "CI_REGIONS_NODES_PER_DECADE_V": lambda c, v: says(_prop(c, "RegionsRequest", "grid")["description"], "%s per decade of v", v),
    "CI_REGIONS_GRID_DEFAULT_MIN": lambda c, v: "at least %d" % v in _prop(c, "RegionsRequest", "grid")["description"],
    "CI_SWEEP_MAX": lambda c, v: _prop(c, "SweepRequest", "values")["oneOf"][0]["maxItems"] == v,
    "HD_BATCH_MAX_ITEMS": lambda c, v: _prop(c, "BatchRequest", "requests")["maxItems"] == v,
    "HD_BATCH_MAX_LINES": lambda c, v: "at most %d request lines" % v in c.doc["info"]["description"],
    "HD_BATCH_MAX_REPLY": lambda c, v: "bounded to %d MiB" % (v >> 20) in _text(c).replace("\n", " ").replace("  ", " "),
    "HD_MAX_BODY": lambda c, v: "(%d bytes)" % v in c.doc["info"]["description"],
    "HD_RANGE_SAMPLES": lambda c, v: "%d evenly spaced" % v in c.schema_of("RangedParams")["description"],
    "CI_DESIGN_SAMPLES_DEFAULT": lambda c, v: _prop(c, "DesignRequest", "samples")["default"] == v,
    "CI_DESIGN_SAMPLES_MIN": lambda c, v: _prop(c, "DesignRequest", "samples")["minimum"] == v,
    "CI_DESIGN_SAMPLES_MAX": lambda c, v: _prop(c, "DesignRequest", "samples")["maximum"] == v,
    "CI_BOUNDARY_LEVELS_MAX": lambda c, v: _prop(c, "BoundaryRequest", "levels")["maxItems"] == v,
    "CI_BOUNDARY_SCAN_DEFAULT": lambda c, v: _prop(c, "BoundaryRequest", "scan")["default"] == v,
    "CI_BOUNDARY_SCAN_MIN": lambda c, v: _prop(c, "BoundaryRequest", "scan")["not"]["maximum"] + 1 == v,
    "CI_BOUNDARY_SCAN_MAX": lambda c, v: _prop(c, "BoundaryRequest", "scan")["maximum"] == v,
    "CI_BOUNDARY_NODES_MAX": lambda c, v: "At most %d nodes" % v in _prop(c, "BoundaryRequest", "scan")["description"],
    "CI_BOUNDARY_TOL_DEFAULT": lambda c, v: _prop(c, "BoundaryRequest", "tolerance")["default"] == v,
    "CI_BOUNDARY_TOL_MIN": lambda c, v: _prop(c, "BoundaryRequest", "tolerance")["not"]["maximum"] == v,
    "CI_BOUNDARY_TOL_MAX": lambda c, v: _prop(c, "BoundaryRequest", "tolerance")["maximum"] == v,
    "CI_BOUNDARY_M_LO": lambda c, v: says(_prop(c, "BoundaryRequest", "range")["description"], "m in [max(%s, 4 alpha^2)", v),
    "CI_BOUNDARY_M_HI": lambda c, v: says(_prop(c, "BoundaryRequest", "range")["description"], "4 alpha^2), %s]", v),
    "CI_BOUNDARY_V_LO": lambda c, v: says(_prop(c, "BoundaryRequest", "range")["description"], "v in [%s,", v),
    "CI_BOUNDARY_V_HI": lambda c, v: says(_prop(c, "BoundaryRequest", "range")["description"], ", %s].", v),
}

# Macros that are neither a limit of a request nor in an answer.
INTERNAL = {
    "CI_CANCEL_EVERY": "how often a solve polls its cancel flag (steps)",
    "CI_CANCEL_EVERY_SLOW": "the same for the finite element model",
    "CI_INT_COUNT": "the number of integrators (the enum of options.integrator lists them)",
    "CI_REGIONS_JUMP": "the C_R step that marks a jump while refining (an algorithm constant)",
    "CI_THREADS_MAX": "the worker threads of a sweep or map (cost.threads reports them)",
}


def test_every_macro_is_in_the_schema(contract):
    text = "\n".join(source(h) for h in HEADERS + ["core/params.c", "core/regions.c"])
    checked = set()
    used_in_checks = set(re.findall(r"\b(CI_\w+|HD_\w+)\b", source("core/params.c"))) | {
        m for m in re.findall(r"\b(CI_\w+)\b", source("core/regions.c")) if m in DEFS}
    missing = []
    for name, (value, header) in sorted(DEFS.items()):
        if name in ANSWER_AND_PROSE:
            assert ANSWER_AND_PROSE[name](contract, value), "%s = %r (%s) is not in the schema as this test expects" % (name, value, header)
            checked.add(name)
        elif name in INTERNAL:
            checked.add(name)
        elif name in used_in_checks:
            checked.add(name)  # a bound: test_limit_is_a_keyword / probes check it
        else:
            missing.append("%s = %r (%s)" % (name, value, header))
    assert not missing, "macros with no place in api/openapi.yaml (map them here): %s" % missing
    assert text  # the sources were read


def request_properties(contract, name, path=""):
    """(dotted path, raw property schema) of every member a request of
    component name can carry, through $ref, oneOf branches and items."""
    comps = contract.doc["components"]["schemas"]

    def walk(node, where, seen):
        if "$ref" in node:
            ref = node["$ref"].split("/")[-1]
            if ref in seen:
                return
            yield from walk(comps[ref], where, seen + (ref,))
            return
        for branch in node.get("oneOf", []):
            yield from walk(branch, where, seen)
        for key, prop in node.get("properties", {}).items():
            p = "%s.%s" % (where, key) if where else key
            yield p, prop, seen
            yield from walk(prop, p, seen)

    yield from walk(comps[name], path, (name,))


@pytest.mark.parametrize("name", ["SolveRequest", "RegionsRequest", "SweepRequest", "BatchRequest",
                                  "BoundaryRequest", "DesignRequest"])
def test_every_request_member_has_a_valid_example(contract, name):
    """Generated tests and clients take the examples as their values: each
    member has one (a $ref's component, or the member itself), and it is
    valid under the member's own schema."""
    comps = contract.doc["components"]["schemas"]
    missing, invalid = [], []
    for path, prop, _ in request_properties(contract, name):
        target = comps[prop["$ref"].split("/")[-1]] if "$ref" in prop else prop
        if "example" in target:
            schema = contract.schema_of(prop["$ref"].split("/")[-1]) if "$ref" in prop else \
                _resolve(prop, contract.doc)
            if not contract.validator(schema).is_valid(target["example"]):
                invalid.append("%s = %r" % (path, target["example"]))
        elif "oneOf" in target and all("example" in b for b in target["oneOf"]):
            continue
        elif "$ref" in prop or "properties" in target or "oneOf" in target:
            continue  # an object: its members are checked one by one
        else:
            missing.append(path)
    assert not missing, "%s members without an example: %s" % (name, missing)
    assert not invalid, "%s examples their own schema refuses: %s" % (name, invalid)


def test_every_parameter_has_a_valid_example(contract):
    for name, p in contract.doc["components"]["parameters"].items():
        assert "example" in p, name
        assert contract.validator(p["schema"]).is_valid(p["example"]), (name, p["example"])
    for path, item in contract.doc["paths"].items():
        for method, op in item.items():
            for p in op.get("parameters", []):
                assert "$ref" in p or "example" in p, (method, path, p)
