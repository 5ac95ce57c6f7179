"""A sweep answered as a picture ("format": "svg" or Accept: image/svg+xml):
for the first-order and linear models, finite elements (chosen by auto),
physical input and a sweep with points that have no answer, an SVG
document rendered by a real renderer (librsvg's rsvg-convert) and checked
as a reader sees it: it renders, the plot is not blank, the C_R series is
drawn in its colour where the data says (and not where a point has no
answer), the region bands lie where the points' regions say, and the
title, plots, legend and caption neither overlap nor run off the picture
(each rendered alone, the others hidden, and the boxes of their inked
pixels compared).  The renderer and the PNG decoder are render.py's."""
import json
import math
import re
import subprocess

import pytest

from conftest import check_json
from render import RSVG, colour, disjoint, ink_box, only, render

SWEEP = "/v1/sweep"
JSON_HEADERS = {"Content-Type": "application/json"}
IS_CR = colour("#1f77b4")  # plot_colour(0)
REGION_FILL = {"linear": "#cfe8cf", "transition": "#fbe3b4", "collapse": "#f4c7c3"}
GROUPS = ("title", "plot", "legend", "caption")

SCENES = [
    ("first_order", {"vary": "m", "values": {"from": 1, "to": 30, "points": 12},
                     "fixed": {"v": 1, "e": 0.01}, "model": "first_order"}),
    ("linear", {"vary": "v", "values": [0.2, 0.6, 1.0, 1.4, 1.8], "fixed": {"m": 2},
                "model": "linear"}),
    ("fe", {"vary": "m", "values": [2, 4, 6, 10, 15], "fixed": {"v": 1, "e": 0.01, "eps_E": 1e-3},
            "model": "fe", "options": {"fe_elements": 8}}),
    # auto chooses finite elements (its own mesh) at a tight tolerance with eps_E known
    ("auto_fe", {"vary": "m", "values": [2, 6, 10], "fixed": {"v": 1, "e": 0.01, "eps_E": 1e-3},
                 "model": "auto", "options": {"tolerance": 1e-3}}),
    ("physical", {"vary": "v0", "values": {"from": 0.02, "to": 5, "points": 8},
                  "physical": {"E": 70e9, "rho": 2700, "A": 7.54e-5, "r": 8.49e-3, "L": 1.0,
                               "mass": 50, "imperfection": 1e-3}, "model": "auto"}),
    ("gaps", {"vary": "m", "values": [1, 2, 4, 6, 8, 12, 16, 24], "fixed": {"v": 1, "e": 0.01},
              "model": "first_order", "options": {"max_steps": 35}}),
]


def post(server, doc, headers=JSON_HEADERS):
    return server.request("POST", SWEEP, json.dumps(doc).encode(), headers)


def svg_of(server, doc, headers=JSON_HEADERS):
    r = post(server, doc, headers)
    assert r.status == 200, r.body[:300]
    assert r.header("Content-Type").startswith("image/svg+xml"), r.header("Content-Type")
    text = r.body.decode()
    assert text.startswith("<svg") and text.rstrip().endswith("</svg>")
    return text


def frame_of(text, ident):
    """The plot area (x, y, w, h) of group ident: its clip rectangle."""
    g = text[text.index('<g class="plot" id="%s">' % ident):]
    m = re.search(r'<clipPath id="plot\d+"><rect x="([0-9.]+)" y="([0-9.]+)" '
                  r'width="([0-9.]+)" height="([0-9.]+)"', g)
    return tuple(float(v) for v in m.groups())


def cr_vertices(text):
    """The vertices of the C_R series' polylines (pixels), in order."""
    g = text[text.index('<g class="plot" id="cr">'):text.index('<g class="plot" id="peak_load">')]
    pts = []
    for m in re.finditer(r'<polyline[^>]*stroke="#1f77b4"[^>]*points="([^"]*)"', g):
        pts += [tuple(map(float, p.split(","))) for p in m.group(1).split()]
    return pts


def fit_residual(u, p):
    """The largest residual of the least-squares line p = a + b u, and b."""
    n = len(u)
    mu, mp = sum(u) / n, sum(p) / n
    suu = sum((x - mu) ** 2 for x in u)
    b = sum((x - mu) * (y - mp) for x, y in zip(u, p)) / suu if suu else 0.0
    return max(abs(y - (mp + b * (x - mu))) for x, y in zip(u, p)), b


def swept(answer, point):
    return point.get("mass_kg", point.get("v0_ms", point["m" if answer["vary"] == "m" else "v"]))


@pytest.mark.skipif(not RSVG, reason="rsvg-convert is not installed (Debian librsvg2-bin)")
@pytest.mark.parametrize("name,doc", SCENES, ids=[s[0] for s in SCENES])
def test_sweep_picture_as_a_reader_sees_it(server, name, doc, tmp_path):
    answer = check_json(post(server, doc))
    text = svg_of(server, dict(doc, format="svg"))
    for g in GROUPS:
        assert '<g class="%s"' % g in text, g
    assert ("Model %s;" % doc["model"]) in text, name
    ok = sorted((swept(answer, p), p) for p in answer["points"] if "cr_raw" in p)
    failed = [swept(answer, p) for p in answer["points"] if "error" in p]
    assert ok, "no point answered: nothing to check"
    if name == "physical":
        assert "(kN)" in text and "v0 (m/s)" in text and "Column (SI)" in text
    if name in ("fe", "auto_fe"):
        assert all(p["model"] == "fe" for _, p in ok)
    if name == "auto_fe":
        assert "answered by fe" in text
    if name == "gaps":
        assert failed, "the gaps scene should have points without an answer"

    w, h, rows = render(text, tmp_path)
    x, y, pw, ph = frame_of(text, "cr")
    inner = [p for row in rows[int(y) + 2:int(y + ph) - 2]
             for p in row[int(x) + 2:int(x + pw) - 2]]
    ink = sum(1 for p in inner if min(p) < 200 or p != (255, 255, 255)) / len(inner)
    assert ink > 0.2, "the C_R plot is nearly blank (%.3f inked or shaded)" % ink

    # the series is where the data says: its vertices an affine image of
    # (log) x and of C_R, and drawn in its colour there
    verts = cr_vertices(text)
    assert len(verts) == len(ok), (len(verts), len(ok))
    every = [swept(answer, p) for p in answer["points"]]
    logx = isinstance(doc["values"], dict) or max(every) > 10 * min(every)
    u = [math.log10(v) if logx else v for v, _ in ok]
    rx, bx = fit_residual(u, [px for px, _ in verts])
    ry, by = fit_residual([p["cr_raw"] for _, p in ok], [py for _, py in verts])
    assert rx < 0.6 and bx > 0, "x pixels are not the swept values (%.2f px off)" % rx
    assert ry < 0.6 and by < 0 or len(set(p["cr_raw"] for _, p in ok)) == 1, \
        "y pixels are not C_R (%.2f px off)" % ry
    for (px, py), (v, p) in zip(verts, ok):
        win = [rows[j][i] for j in range(int(py) - 3, int(py) + 4)
               for i in range(int(px) - 3, int(px) + 4)]
        assert any(IS_CR(q) for q in win), \
            "no C_R drawn at %s = %g (C_R %g, pixel %.0f, %.0f)" % (answer["vary"], v, p["cr_raw"],
                                                                  px, py)
        # the region band under the point, in the region's colour
        column = [rows[j][int(px) + 1] for j in range(int(y) + 2, int(y + ph) - 2)]
        share = sum(1 for q in column if colour(REGION_FILL[p["region"]], 6)(q)) / len(column)
        assert share > 0.5, "%s = %g: the %s band covers %.2f of its column" % (
            answer["vary"], v, p["region"], share)
    # a point without an answer is a gap: no C_R drawn in its column, no band
    for v in failed:
        col_x = verts[0][0] + ((math.log10(v) if logx else v) - u[0]) * bx
        column = [rows[j][int(col_x)] for j in range(int(y) + 2, int(y + ph) - 2)]
        assert not any(IS_CR(q) for q in column), "C_R drawn at %g, which failed" % v
        assert not any(colour(f, 6)(q) for q in column for f in REGION_FILL.values()), \
            "a band at %g, which failed" % v


@pytest.mark.skipif(not RSVG, reason="rsvg-convert is not installed (Debian librsvg2-bin)")
@pytest.mark.parametrize("name,doc", [SCENES[0], SCENES[2], SCENES[4], SCENES[5]],
                         ids=["first_order", "fe", "physical", "gaps"])
def test_parts_neither_overlap_nor_run_off(server, name, doc, tmp_path):
    text = svg_of(server, dict(doc, format="svg"))
    W, H = (int(v) for v in re.match(r'<svg [^>]*width="(\d+)" height="(\d+)"', text).groups())
    boxes = {}
    for part in ("title", "plot#cr", "plot#peak_load", "legend", "caption"):
        w, h, rows = render(only(text, part), tmp_path, part.replace("#", "_"))
        assert (w, h) == (W, H)
        box = ink_box(rows)
        assert box, "%s: nothing drawn" % part
        assert box[0] >= 2 and box[1] >= 2 and box[2] <= W - 3 and box[3] <= H - 3, \
            "%s runs off the %dx%d picture: inked box %s" % (part, W, H, box)
        boxes[part] = box
    parts = list(boxes)
    for i, a in enumerate(parts):
        for b in parts[i + 1:]:
            assert disjoint(boxes[a], boxes[b]), "%s %s overlaps %s %s" % (
                a, boxes[a], b, boxes[b])


def test_accept_header_asks_for_the_picture(server):
    doc = SCENES[0][1]
    text = svg_of(server, doc, dict(JSON_HEADERS, Accept="image/svg+xml"))
    assert text.count('<g class="plot"') == 2
    r = post(server, dict(doc, format="json"), dict(JSON_HEADERS, Accept="image/svg+xml"))
    assert r.status == 200 and check_json(r)["vary"] == "m"
    r = post(server, dict(doc, format="csv"), dict(JSON_HEADERS, Accept="image/svg+xml"))
    assert r.status == 200 and r.header("Content-Type").startswith("text/csv")


def test_same_request_same_picture(server):
    """Sweeps are not cached (JSON and csv alike): the picture is drawn anew,
    byte for byte the same."""
    doc = dict(SCENES[0][1], format="svg")
    a, b = post(server, doc), post(server, doc)
    assert a.status == b.status == 200 and a.body == b.body
    assert a.header("X-Cache") is None and b.header("X-Cache") is None


@pytest.mark.parametrize("doc,field", [
    (dict(SCENES[0][1], format="png"), "format"),
    (dict(SCENES[0][1], format=["svg"]), "format"),
    (dict(SCENES[0][1], format="svg", options={"history": 10}), "options.history"),
    # model fe: the Euler strain needed, the options finite elements do not use refused
    ({"vary": "m", "values": [2, 6], "fixed": {"v": 1, "e": 0.01}, "model": "fe"}, "fixed.eps_E"),
    (dict(SCENES[2][1], options={"integrator": "rk4"}), "options.integrator"),
    (dict(SCENES[2][1], options={"damping": {"c_u": 0.1, "c_f": 0}}), "options.damping"),
    (dict(SCENES[0][1], options={"fe_elements": 8}), "options.fe_elements"),
])
def test_picture_refusals_name_the_field(server, doc, field):
    r = post(server, doc)
    assert r.status == 400 and check_json(r)["error"]["field"] == field, r.body[:300]
