"""A solve answered as a picture ("format": "svg" or Accept:
image/svg+xml): for the first-order, linear and finite element models and
for physical input, an SVG document of four panels, rendered by a real
renderer (librsvg's rsvg-convert) and checked as a reader sees it: the
picture is not blank, the model's series (blue) and the C_R moment (red)
are drawn where the data says, the legend and caption lie below the plot;
and the format's refusals named."""
import json
import re
import shutil
import struct
import subprocess
import zlib

import pytest

from conftest import BIN, TOP, check_json

SOLVE = "/v1/solve"
JSON_HEADERS = {"Content-Type": "application/json"}
RSVG = shutil.which("rsvg-convert")

SCENES = [
    ("first_order", {"model": "first_order", "params": {"m": 6, "v": 1, "e": 0.01}}),
    ("linear", {"model": "linear", "params": {"m": 2, "v": 0.5}}),
    ("fe", {"model": "fe", "params": {"m": 6, "v": 1, "e": 0.01, "eps_E": 1e-3},
            "options": {"fe_elements": 4}}),
    ("physical", {"model": "first_order", "physical": {
        "E": 70e9, "rho": 2700, "A": 7.54e-5, "r": 8.49e-3, "L": 1.0, "mass": 50, "v0": 1,
        "imperfection": 1e-3}}),
]


def png_pixels(data):
    """(width, height, rows of (r, g, b)) of an 8-bit RGB or RGBA PNG."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat = 8, b""
    w = h = ctype = 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and ctype in (2, 6), (depth, ctype)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    bpp = 4 if ctype == 6 else 3
    raw, stride, rows, prev = zlib.decompress(idat), w * bpp, [], bytearray(w * bpp)
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b, c = prev[i], prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[x * bpp:x * bpp + 3]) for x in range(w)])
        prev = line
    return w, h, rows


def svg_of(server, doc, headers=JSON_HEADERS):
    r = server.request("POST", SOLVE, json.dumps(doc).encode(), headers)
    assert r.status == 200, r.body[:300]
    assert r.header("Content-Type").startswith("image/svg+xml"), r.header("Content-Type")
    text = r.body.decode()
    assert text.startswith("<svg") and text.rstrip().endswith("</svg>")
    return text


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
    # the legend and the caption lie below the last panel and its axis
    panels = [float(y) for y in re.findall(r'<rect x="90.00" y="([0-9.]+)" width="[0-9.]+" '
                                           r'height="140.00" fill="none"', text)]
    assert len(panels) == 4
    texts = [float(y) for y in re.findall(r'<text x="90.0" y="([0-9.]+)" font-size="11"', text)]
    assert texts and min(texts) > panels[-1] + 140 + 36, (texts, panels[-1])
    if not RSVG:
        pytest.skip("rsvg-convert is not installed (Debian package librsvg2-bin): the picture "
                    "was checked as text only")
    svg, png = tmp_path / "a.svg", tmp_path / "a.png"
    svg.write_text(text)
    subprocess.run([RSVG, "-w", "760", str(svg), "-o", str(png)], check=True, timeout=60)
    w, h, rows = png_pixels(png.read_bytes())
    plot = [px for row in rows[int(h * 0.06):int(h * 0.88)] for px in row[int(w * 0.13):]]
    ink = sum(1 for p in plot if min(p) < 200) / len(plot)
    blue = sum(1 for r, g, b in plot if b - r > 60 and b - g > 30)  # the series, #1f4e9c
    red = sum(1 for r, g, b in plot if r - g > 60 and r - b > 60)  # the C_R moment, #a3231a
    assert ink > 0.02, "the plot area is nearly blank (%.3f inked)" % ink
    assert blue > 50, "no series drawn in the model's colour (%d pixels)" % blue
    if answer.get("cr_by") != "none":
        assert red > 5, "no C_R moment marked (%d red pixels)" % red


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
