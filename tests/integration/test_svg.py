"""The pictures of the service as a reader sees them, rendered by a real
renderer (librsvg's rsvg-convert, render.py): a solve's history ("format":
"svg" or Accept: image/svg+xml) for the first-order, linear and finite
element models and for physical input, the region map (/v1/regions with
"format": "svg") and the speed-accuracy chart (build/chart --svg-from the
committed docs/chart.csv: the picture `make chart` draws, without its
minutes of timing).  Each is checked for a plot that is not blank, series
of the expected colours where the data says, and its plot, legend,
caption and title each drawn inside the picture and clear of each other
(every part rendered alone, the others hidden); and the format's refusals
named."""
import csv
import json
import math
import os
import subprocess

import pytest

from conftest import BIN, TOP, check_json, top_path
from render import RSVG, assert_clear_layout, colour, count, frames, near, render

SOLVE = "/v1/solve"
REGIONS = "/v1/regions"
JSON_HEADERS = {"Content-Type": "application/json"}
CHART = os.path.join(os.path.dirname(BIN), "chart")
needs_rsvg = pytest.mark.skipif(not RSVG, reason="rsvg-convert is not installed (Debian "
                                "package librsvg2-bin): the pictures cannot be rendered")

SCENES = [
    ("first_order", {"model": "first_order", "params": {"m": 6, "v": 1, "e": 0.01}}),
    ("linear", {"model": "linear", "params": {"m": 2, "v": 0.5}}),
    ("fe", {"model": "fe", "params": {"m": 6, "v": 1, "e": 0.01, "eps_E": 1e-3},
            "options": {"fe_elements": 4}}),
    ("physical", {"model": "first_order", "physical": {
        "E": 70e9, "rho": 2700, "A": 7.54e-5, "r": 8.49e-3, "L": 1.0, "mass": 50, "v0": 1,
        "imperfection": 1e-3}}),
]


def dark(p):
    return min(p) < 200


def blue(p):  # the model's series, #1f4e9c
    r, g, b = p
    return b - r > 60 and b - g > 30


def red(p):  # the C_R moment and the primary peak, #a3231a
    r, g, b = p
    return r - g > 60 and r - b > 60


def svg_of(server, doc, headers=JSON_HEADERS):
    r = server.request("POST", SOLVE, json.dumps(doc).encode(), headers)
    assert r.status == 200, r.body[:300]
    assert r.header("Content-Type").startswith("image/svg+xml"), r.header("Content-Type")
    text = r.body.decode()
    assert text.startswith("<svg") and text.rstrip().endswith("</svg>")
    return text


@needs_rsvg
@pytest.mark.parametrize("name,doc", SCENES, ids=[s[0] for s in SCENES])
def test_history_picture_as_a_reader_sees_it(server, name, doc, tmp_path):
    doc = dict(doc, format="svg")
    text = svg_of(server, doc)
    assert text.count('<g class="panel"') == 4, name
    answer = json.loads(subprocess.run(
        [BIN, "solve", "-"], input=json.dumps({k: v for k, v in doc.items() if k != "format"}),
        capture_output=True, text=True, timeout=60, cwd=TOP).stdout)
    assert ("C_R = %.4g" % answer["cr_raw"]) in text and answer["model"] in text, name
    if name == "physical":
        assert "time t (ms)" in text and "P (kN)" in text
    boxes = assert_clear_layout(text, tmp_path)
    w, h, rows = render(text, tmp_path)
    plot = boxes["plot"]
    area = (plot[2] - plot[0] + 1) * (plot[3] - plot[1] + 1)
    ink = count(rows, plot, dark) / area
    assert ink > 0.02, "the plot area is nearly blank (%.3f inked)" % ink
    panels = frames(text)
    assert len(panels) == 4, panels
    tau = answer["history"]["tau"]
    for x, y, pw, ph in panels:  # the series runs the whole time, in every panel
        left, right = (x + 2, y, x + 0.1 * pw, y + ph), (x + 0.9 * pw, y, x + pw - 2, y + ph)
        assert count(rows, left, blue) > 3 and count(rows, right, blue) > 3, \
            "the model's series (blue) does not span the panel at y %.0f" % y
        if answer.get("cr_by") != "none":  # the C_R moment, dashed, at its time
            xc = x + pw * answer["tau_cr"] / tau[-1]
            assert count(rows, (xc - 2, y, xc + 2, y + ph), red) > 10, \
                "no C_R moment marked at x %.0f in the panel at y %.0f" % (xc, y)
    if answer.get("peak_load_primary", 0) > 0:  # the primary peak, circled on P
        x, y, pw, ph = panels[3]
        xp = x + pw * answer["tau_peak_primary"] / tau[-1]
        assert count(rows, (xp - 6, y, xp + 6, y + ph), red) > 10, "no primary peak at x %.0f" % xp


def test_accept_header_asks_for_the_picture(server):
    doc = {"model": "first_order", "params": {"m": 6, "v": 1, "e": 0.01}}
    text = svg_of(server, doc, dict(JSON_HEADERS, Accept="image/svg+xml"))
    assert text.count('<g class="panel"') == 4
    r = server.request("POST", SOLVE, json.dumps(dict(doc, format="json")).encode(),
                       dict(JSON_HEADERS, Accept="image/svg+xml"))
    assert r.status == 200 and check_json(r)["model"] == "first_order"


def test_cached_picture_is_the_same_picture(make_server):
    s = make_server()
    doc = json.dumps({"model": "first_order", "params": {"m": 6.5, "v": 1, "e": 0.01},
                      "format": "svg"}).encode()
    a = s.request("POST", SOLVE, doc, JSON_HEADERS)
    b = s.request("POST", SOLVE, doc, JSON_HEADERS)
    assert a.header("X-Cache") == "miss" and b.header("X-Cache") == "hit"
    assert a.body == b.body and b.header("Content-Type").startswith("image/svg+xml")


@pytest.mark.parametrize(
    "doc,field",
    [
        ({"params": {"m": 6, "v": 1}, "format": "png"}, "format"),
        ({"params": {"m": 6, "v": 1}, "format": "svg", "options": {"history": 0}},
         "options.history"),
        ({"params": {"m": 6, "v": 1}, "format": "svg", "options": {"fields": ["cr"]}},
         "options.fields"),
    ],
)
def test_picture_refusals_name_the_field(server, doc, field):
    r = server.request("POST", SOLVE, json.dumps(doc).encode(), JSON_HEADERS)
    assert r.status == 400 and check_json(r)["error"]["field"] == field, r.body[:300]


def test_batch_answers_json_only(server):
    r = server.request("POST", "/v1/batch", json.dumps({"requests": [
        {"params": {"m": 6, "v": 1}, "format": "svg"}]}).encode(), JSON_HEADERS)
    (item,) = check_json(r)["results"]
    assert item["status"] == 400 and item["error"]["field"] == "format", item


def region_curve_points(answer, key):
    return [(p["m"], p["v"]) for branch in answer[key] for p in branch]


@needs_rsvg
def test_region_map_as_a_reader_sees_it(server, tmp_path):
    """The Fig. 10 map: the three regions shaded, both curves drawn where the
    answer's points lie, the parts clear of each other."""
    with open(top_path("api", "examples", "regions_fig10.json")) as f:
        req = json.load(f)
    r = server.request("POST", REGIONS, json.dumps(req).encode(), JSON_HEADERS)
    answer = check_json(r)
    p = server.request("POST", REGIONS, json.dumps(dict(req, format="svg")).encode(), JSON_HEADERS)
    assert p.status == 200 and p.header("Content-Type").startswith("image/svg+xml")
    text = p.body.decode()
    for word in ("linear", "transition", "collapse", "e = 0.01", "Euler line"):
        assert word in text, word
    boxes = assert_clear_layout(text, tmp_path)
    w, h, rows = render(text, tmp_path)
    (x, y, fw, fh), = frames(text)
    inside = (x + 2, y + 2, x + fw - 2, y + fh - 2)
    area = (fw - 4) * (fh - 4)
    for shade, name in (("#cfe8cf", "linear"), ("#fbe3b4", "transition"), ("#f4c7c3", "collapse")):
        share = count(rows, inside, colour(shade, 6)) / area
        assert share > 0.03, "the %s region is not shaded (%.3f of the plot)" % (name, share)
    (m0, m1), (v0, v1) = req["m_range"], req["v_range"]

    def pixel(m, v):
        return (x + fw * math.log(m / m0) / math.log(m1 / m0),
                y + fh * (1 - math.log(v / v0) / math.log(v1 / v0)))

    for key, ink in (("linear_transition", "#1b6e1b"), ("transition_collapse", "#a3231a")):
        pts = [pixel(m, v) for m, v in region_curve_points(answer, key)]
        pts = [(px, py) for px, py in pts if x + 3 < px < x + fw - 3 and y + 3 < py < y + fh - 3]
        assert len(pts) > 10, key
        hit = sum(1 for px, py in pts if near(rows, px, py, colour(ink, 50)))
        assert hit >= 0.8 * len(pts), "%s drawn at %d of its %d points" % (key, hit, len(pts))
    assert boxes["legend"][1] > boxes["plot"][3]


@needs_rsvg
def test_chart_as_a_reader_sees_it(tmp_path):
    """The speed-accuracy chart drawn again from docs/chart.csv: every
    method's markers in its colour, the cheapest setting (linear) where the
    CSV puts it, the parts clear of each other."""
    if not os.access(CHART, os.X_OK):
        pytest.skip("%s not built (make all)" % CHART)
    subprocess.run([CHART, "--svg-from", top_path("docs", "chart.csv"), str(tmp_path)],
                   check=True, capture_output=True, timeout=30)
    text = (tmp_path / "chart.svg").read_text()
    assert_clear_layout(text, tmp_path)
    w, h, rows = render(text, tmp_path)
    with open(top_path("docs", "chart.csv")) as f:
        table = list(csv.DictReader(line for line in f if not line.startswith("#")))
    methods = list(dict.fromkeys(row["method"] for row in table))
    tab10 = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"]
    panels = frames(text)
    assert len(panels) == 2, panels
    for k, method in enumerate(methods):
        for x, y, fw, fh in panels:
            n = count(rows, (x, y, x + fw, y + fh), colour(tab10[k], 50))
            assert n > 10, "no %s markers (%s) in the panel at x %.0f" % (method, tab10[k], x)
    (lin,) = [row for row in table if row["method"] == "linear"]
    for (x, y, fw, fh), err in zip(panels, ("cr_err_fe_worst", "cr_err_fo_worst")):
        xs = [float(r["median_us"]) for r in table if r["n_ok"] == r["n_scenes"]]
        ys = [max(float(r[err]), 1e-13) for r in table if r["n_ok"] == r["n_scenes"]]
        lx0, lx1 = math.floor(math.log10(min(xs))), math.ceil(math.log10(max(xs)))
        ly0, ly1 = math.floor(math.log10(min(ys))), math.ceil(math.log10(max(ys)))
        px = x + fw * (math.log10(float(lin["median_us"])) - lx0) / (lx1 - lx0)
        py = y + fh * (1 - (math.log10(float(lin[err])) - ly0) / (ly1 - ly0))
        assert near(rows, px, py, colour(tab10[0], 50), 5), "no linear marker at (%.0f, %.0f)" % (
            px, py)
