"""Pictures checked as a reader sees them: an SVG document rendered by a
real renderer (librsvg's rsvg-convert), the PNG decoded in pure Python,
and its parts -- the groups <g class="plot">, "legend", "caption" and
"title" every picture of the service is made of -- rendered one at a time
(the others hidden) to find where each one's ink lies."""
import re
import shutil
import struct
import subprocess
import zlib

RSVG = shutil.which("rsvg-convert")
PARTS = ("plot", "legend", "caption", "title")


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


def render(text, tmp_path, name="picture"):
    """The document text rendered at its own size: (width, height, rows)."""
    svg, png = tmp_path / (name + ".svg"), tmp_path / (name + ".png")
    svg.write_text(text)
    done = subprocess.run([RSVG, str(svg), "-o", str(png)], capture_output=True, timeout=60)
    assert done.returncode == 0 and not done.stderr.strip(), done.stderr[:500]
    return png_pixels(png.read_bytes())


def only(text, part):
    """The document with every part but part hidden: part a class ("plot")
    or a class and an id ("plot#cr", one of several plot areas)."""
    def hide(m):
        cls, ident = m.group(1), m.group(3)
        shown = part == cls if "#" not in part else part == "%s#%s" % (cls, ident)
        return m.group(0) if shown else m.group(0)[:-1] + ' display="none">'
    return re.sub(r'<g class="(%s)"( id="([^"]*)")?>' % "|".join(PARTS), hide, text)


def ink_box(rows, light=235):
    """(x0, y0, x1, y1) of the pixels darker than light, or None."""
    box = None
    for y, row in enumerate(rows):
        xs = [x for x, p in enumerate(row) if min(p) < light]
        if xs:
            x0, x1 = xs[0], xs[-1]
            box = (x0, y, x1, y) if box is None else (min(box[0], x0), box[1], max(box[2], x1), y)
    return box


def part_boxes(text, tmp_path):
    """Each part's ink box, the part rendered alone, and the picture's size
    (a picture of several plot areas has one plot group each: their
    union)."""
    boxes, size = {}, None
    for part in PARTS:
        n = len(re.findall(r'<g class="%s"[ >]' % part, text))
        assert n == 1 or (part == "plot" and n > 1), "%s: %d groups" % (part, n)
        w, h, rows = render(only(text, part), tmp_path, part)
        size = (w, h)
        boxes[part] = ink_box(rows)
    return boxes, size


def disjoint(a, b):
    return a[2] < b[0] or b[2] < a[0] or a[3] < b[1] or b[3] < a[1]


def assert_clear_layout(text, tmp_path):
    """The plot, legend, caption and title each drawn, inside the picture
    (clear of its edges: what runs off is cut there) and clear of each
    other.  Returns the boxes."""
    boxes, (w, h) = part_boxes(text, tmp_path)
    for part, box in boxes.items():
        assert box is not None, "the %s draws nothing" % part
        x0, y0, x1, y1 = box
        assert x0 > 0 and y0 > 0 and x1 < w - 1 and y1 < h - 1, \
            "the %s %s runs off the %dx%d picture" % (part, box, w, h)
    for i, a in enumerate(PARTS):
        for b in PARTS[i + 1:]:
            assert disjoint(boxes[a], boxes[b]), \
                "the %s %s overlaps the %s %s" % (a, boxes[a], b, boxes[b])
    return boxes


def frames(text):
    """The plot areas' frames (x, y, w, h), in document order."""
    return [tuple(float(v) for v in m) for m in re.findall(
        r'<rect x="([-0-9.]+)" y="([-0-9.]+)" width="([0-9.]+)" height="([0-9.]+)" '
        r'fill="none" stroke="#333"/>', text)]


def count(rows, box, test):
    """How many pixels of box (x0, y0, x1, y1) pass test((r, g, b))."""
    x0, y0, x1, y1 = (int(round(v)) for v in box)
    return sum(1 for row in rows[max(y0, 0):y1 + 1] for p in row[max(x0, 0):x1 + 1] if test(p))


def near(rows, x, y, test, r=3):
    """Whether a pixel within r of (x, y) passes test."""
    return count(rows, (x - r, y - r, x + r, y + r), test) > 0


def colour(hex_rgb, tol=40):
    """A test for pixels within tol (per channel) of #rrggbb."""
    want = tuple(int(hex_rgb[i:i + 2], 16) for i in (1, 3, 5))
    return lambda p: all(abs(a - b) <= tol for a, b in zip(p, want))
