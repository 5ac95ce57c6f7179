/*
 * plot.c - SVG plotting: areas, axes, series, legend, captions (plot.h).
 */
#include "plot.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const char *const colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                      "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};
#define N_COLOURS (int)(sizeof colours / sizeof colours[0])

const char *plot_colour(int k)
{
    return colours[((k % N_COLOURS) + N_COLOURS) % N_COLOURS];
}

static double frac_of(double v, double lo, double hi, plot_scale s)
{
    if (s == PLOT_LOG)
        return (log10(v) - log10(lo)) / (log10(hi) - log10(lo));
    return (v - lo) / (hi - lo);
}

double plot_px(const plot_area *a, double x)
{
    return a->x + a->w * frac_of(x, a->x_lo, a->x_hi, a->xs);
}

double plot_py(const plot_area *a, double y)
{
    return a->y + a->h * (1.0 - frac_of(y, a->y_lo, a->y_hi, a->ys));
}

double plot_tick_step(double span, int n)
{
    double raw = span / (n > 0 ? n : 1), e = pow(10.0, floor(log10(raw))), f = raw / e;
    return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * e;
}

void plot_pad_range(double *lo, double *hi, double frac, plot_scale s)
{
    if (s == PLOT_LOG) {
        if (!(*lo > 0.0) || !isfinite(*lo))
            *lo = *hi > 0.0 && isfinite(*hi) ? *hi / 10.0 : 1.0;
        if (!(*hi >= *lo) || !isfinite(*hi))
            *hi = *lo * 10.0;
        double l0 = floor(log10(*lo) + 1e-9), l1 = ceil(log10(*hi) - 1e-9);
        if (l1 <= l0)
            l1 = l0 + 1.0;
        *lo = pow(10.0, l0);
        *hi = pow(10.0, l1);
        return;
    }
    if (!isfinite(*lo) || !isfinite(*hi) || !(*hi > *lo)) {
        double c = isfinite(*lo) ? *lo : 0.0;
        *lo = c - 0.5;
        *hi = c + 0.5;
        return;
    }
    double pad = frac * (*hi - *lo);
    *lo -= pad;
    *hi += pad;
}

void plot_escape(strbuf *b, const char *s)
{
    for (; *s; s++) {
        if (*s == '<')
            sb_puts(b, "&lt;");
        else if (*s == '>')
            sb_puts(b, "&gt;");
        else if (*s == '&')
            sb_puts(b, "&amp;");
        else
            sb_putc(b, *s);
    }
}

/* Advances of DejaVu Sans (what librsvg draws for Helvetica on Debian),
   thousandths of an em, of the printable ASCII characters from ' '. */
static const short advance[95] = {
    318, 401, 460, 838, 636, 950, 780, 275, 390, 390, 500, 838, 318, 361,  318, 337, 636, 636, 636,
    636, 636, 636, 636, 636, 636, 636, 337, 337, 838, 838, 838, 531, 1000, 684, 686, 698, 770, 632,
    575, 775, 752, 295, 295, 656, 557, 863, 748, 787, 603, 787, 695, 635,  611, 732, 684, 989, 685,
    611, 685, 390, 337, 390, 838, 500, 500, 613, 635, 550, 635, 615, 352,  635, 634, 278, 278, 579,
    278, 974, 634, 612, 635, 635, 411, 521, 392, 634, 592, 818, 592, 592,  525, 636, 337, 636, 838,
};

double plot_text_width(const char *text, double size)
{
    /* Other characters as a wide letter; UTF-8 continuation bytes take no
       room of their own. */
    double n = 0.0;
    for (const unsigned char *p = (const unsigned char *)text; *p; p++)
        if (*p >= 32 && *p < 127)
            n += advance[*p - 32];
        else if ((*p & 0xC0) != 0x80)
            n += 800;
    return n * 1e-3 * size;
}

void plot_begin(strbuf *b, double W, double H, const char *title)
{
    sb_printf(b,
              "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
              "viewBox=\"0 0 %.0f %.0f\" font-family=\"Helvetica, Arial, sans-serif\" "
              "font-size=\"12\">\n<title>",
              W, H, W, H);
    plot_escape(b, title);
    sb_puts(b, "</title>\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n");
}

void plot_end(strbuf *b)
{
    sb_puts(b, "</svg>\n");
}

void plot_text(strbuf *b, double x, double y, double size, const char *anchor, const char *colour,
               const char *text)
{
    sb_printf(b, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"%g\" text-anchor=\"%s\"", x, y, size,
              anchor);
    if (colour)
        sb_printf(b, " fill=\"%s\"", colour);
    sb_putc(b, '>');
    plot_escape(b, text);
    sb_puts(b, "</text>\n");
}

void plot_text_up(strbuf *b, double x, double y, double size, const char *text)
{
    sb_printf(b,
              "<text x=\"%.1f\" y=\"%.1f\" font-size=\"%g\" text-anchor=\"middle\" "
              "transform=\"rotate(-90 %.1f %.1f)\">",
              x, y, size, x, y);
    plot_escape(b, text);
    sb_puts(b, "</text>\n");
}

void plot_frame(strbuf *b, const plot_area *a)
{
    sb_printf(b,
              "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" "
              "stroke=\"#333\"/>\n",
              a->x, a->y, a->w, a->h);
}

void plot_clip_begin(strbuf *b, const plot_area *a)
{
    sb_printf(b,
              "<clipPath id=\"plot%d\"><rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" "
              "height=\"%.1f\"/></clipPath>\n<g clip-path=\"url(#plot%d)\">\n",
              a->id, a->x, a->y, a->w, a->h, a->id);
}

void plot_clip_end(strbuf *b)
{
    sb_puts(b, "</g>\n");
}

static void tick_line(strbuf *b, double x1, double y1, double x2, double y2)
{
    sb_printf(b, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#333\"/>\n", x1,
              y1, x2, y2);
}

/* A tick label: "%g" of a round value (its rounding noise removed). */
static void number_label(strbuf *b, double x, double y, const char *anchor, double v, double step)
{
    char t[32];
    snprintf(t, sizeof t, "%g", fabs(v) < 1e-9 * step ? 0.0 : v);
    plot_text(b, x, y, 10, anchor, NULL, t);
}

/* "10^k" with a raised exponent. */
static void decade_label(strbuf *b, double x, double y, const char *anchor, int k)
{
    if (k >= -1 && k <= 2) { /* 0.1, 1, 10, 100 read better plain */
        char t[16];
        snprintf(t, sizeof t, "%g", pow(10.0, k));
        plot_text(b, x, y, 10, anchor, NULL, t);
        return;
    }
    sb_printf(b,
              "<text x=\"%.1f\" y=\"%.1f\" font-size=\"10\" text-anchor=\"%s\">10<tspan dy=\"-5\" "
              "font-size=\"8\">%d</tspan></text>\n",
              x, y, anchor, k);
}

/* Calls tick(v, major, label_it) for each tick of [lo, hi] on scale s. */
typedef void (*tick_fn)(strbuf *b, const plot_area *a, double v, int major, int label);

static void each_tick(strbuf *b, const plot_area *a, double lo, double hi, plot_scale s,
                      double n_major, tick_fn fn)
{
    if (s == PLOT_LINEAR) {
        double st = plot_tick_step(hi - lo, (int)n_major);
        for (double v = ceil(lo / st - 1e-9) * st; v <= hi + 1e-9 * st; v += st)
            fn(b, a, v, 1, 1);
        return;
    }
    int k0 = (int)floor(log10(lo) + 1e-9), k1 = (int)ceil(log10(hi) - 1e-9);
    /* the range's own span, not its whole decades: 0.17 .. 2.6 spans 1.2 */
    int few = log10(hi / lo)<2.0 - 1e-9, every = k1 - k0> 8 ? 2 : 1;
    for (int k = k0; k <= k1; k++)
        for (int d = 1; d < 10; d++) {
            double v = d * pow(10.0, k);
            if (v < lo * (1 - 1e-9) || v > hi * (1 + 1e-9))
                continue;
            int major = d == 1;
            fn(b, a, v, major, major ? (k - k0) % every == 0 : few && (d == 2 || d == 5));
        }
}

static void x_tick(strbuf *b, const plot_area *a, double v, int major, int label)
{
    double x = plot_px(a, v), y = a->y + a->h;
    tick_line(b, x, y, x, y + (major ? 5 : 3));
    if (!label)
        return;
    if (a->xs == PLOT_LOG && major)
        decade_label(b, x, y + 16, "middle", (int)lround(log10(v)));
    else
        number_label(b, x, y + 16, "middle", v, a->xs == PLOT_LOG ? v : (a->x_hi - a->x_lo));
}

static void y_tick(strbuf *b, const plot_area *a, double v, int major, int label)
{
    double y = plot_py(a, v);
    tick_line(b, a->x - (major ? 5 : 3), y, a->x, y);
    if (!label)
        return;
    if (a->ys == PLOT_LOG && major)
        decade_label(b, a->x - 7, y + 3.5, "end", (int)lround(log10(v)));
    else
        number_label(b, a->x - 7, y + 3.5, "end", v, a->ys == PLOT_LOG ? v : (a->y_hi - a->y_lo));
}

void plot_x_axis(strbuf *b, const plot_area *a, const char *title)
{
    each_tick(b, a, a->x_lo, a->x_hi, a->xs, a->w / 70.0, x_tick);
    if (title)
        plot_text(b, a->x + a->w / 2, a->y + a->h + 34, 12, "middle", NULL, title);
}

void plot_y_axis(strbuf *b, const plot_area *a, const char *title)
{
    each_tick(b, a, a->y_lo, a->y_hi, a->ys, a->h > 200 ? 6 : 4, y_tick);
    if (title)
        plot_text_up(b, a->x - 48, a->y + a->h / 2, 12, title);
}

void plot_zero_lines(strbuf *b, const plot_area *a)
{
    if (a->ys == PLOT_LINEAR && a->y_lo < 0.0 && a->y_hi > 0.0)
        sb_printf(b,
                  "<line x1=\"%.1f\" y1=\"%.2f\" x2=\"%.1f\" y2=\"%.2f\" stroke=\"#999\" "
                  "stroke-width=\"0.5\"/>\n",
                  a->x, plot_py(a, 0.0), a->x + a->w, plot_py(a, 0.0));
    if (a->xs == PLOT_LINEAR && a->x_lo < 0.0 && a->x_hi > 0.0)
        sb_printf(b,
                  "<line x1=\"%.2f\" y1=\"%.1f\" x2=\"%.2f\" y2=\"%.1f\" stroke=\"#999\" "
                  "stroke-width=\"0.5\"/>\n",
                  plot_px(a, 0.0), a->y, plot_px(a, 0.0), a->y + a->h);
}

static void style_attrs(strbuf *b, plot_style s)
{
    sb_printf(b, " stroke=\"%s\" stroke-width=\"%g\"", s.colour ? s.colour : "#000",
              s.width > 0 ? s.width : 1.0);
    if (s.dash)
        sb_printf(b, " stroke-dasharray=\"%s\"", s.dash);
}

static int plottable(const plot_area *a, double x, double y)
{
    return isfinite(x) && isfinite(y) && (a->xs != PLOT_LOG || x > 0.0) &&
           (a->ys != PLOT_LOG || y > 0.0);
}

void plot_line(strbuf *b, const plot_area *a, const double *x, const double *y, int n, plot_style s)
{
    int open = 0;
    for (int i = 0; i < n; i++) {
        if (!plottable(a, x[i], y[i])) {
            if (open)
                sb_puts(b, "\"/>\n");
            open = 0;
            continue;
        }
        if (!open) {
            sb_puts(b, "<polyline fill=\"none\" stroke-linejoin=\"round\"");
            style_attrs(b, s);
            sb_puts(b, " points=\"");
            open = 1;
        }
        sb_printf(b, "%.2f,%.2f ", plot_px(a, x[i]), plot_py(a, y[i]));
    }
    if (open)
        sb_puts(b, "\"/>\n");
}

void plot_marker_at(strbuf *b, double x, double y, plot_marker m, const char *c)
{
    switch (m) {
    case PLOT_MARK_CIRCLE:
        sb_printf(b,
                  "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3.5\" fill=\"none\" stroke=\"%s\" "
                  "stroke-width=\"1.3\"/>\n",
                  x, y, c);
        break;
    case PLOT_MARK_SQUARE:
        sb_printf(b,
                  "<rect x=\"%.1f\" y=\"%.1f\" width=\"7\" height=\"7\" fill=\"none\" "
                  "stroke=\"%s\" stroke-width=\"1.3\"/>\n",
                  x - 3.5, y - 3.5, c);
        break;
    case PLOT_MARK_TRIANGLE:
        sb_printf(b,
                  "<path d=\"M%.1f %.1fl4 7h-8z\" fill=\"none\" stroke=\"%s\" "
                  "stroke-width=\"1.3\"/>\n",
                  x, y - 4.5, c);
        break;
    case PLOT_MARK_DIAMOND:
        sb_printf(b,
                  "<path d=\"M%.1f %.1fl4 4l-4 4l-4 -4z\" fill=\"none\" stroke=\"%s\" "
                  "stroke-width=\"1.3\"/>\n",
                  x, y - 4, c);
        break;
    case PLOT_MARK_CROSS:
        sb_printf(b,
                  "<path d=\"M%.1f %.1fl7 7m0 -7l-7 7\" fill=\"none\" stroke=\"%s\" "
                  "stroke-width=\"1.3\"/>\n",
                  x - 3.5, y - 3.5, c);
        break;
    case PLOT_MARK_DOT:
        sb_printf(b, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3\" fill=\"%s\"/>\n", x, y, c);
        break;
    case PLOT_MARK_NONE:
        break;
    }
}

void plot_markers(strbuf *b, const plot_area *a, const double *x, const double *y, int n,
                  plot_marker m, const char *colour)
{
    for (int i = 0; i < n; i++)
        if (plottable(a, x[i], y[i]))
            plot_marker_at(b, plot_px(a, x[i]), plot_py(a, y[i]), m, colour);
}

void plot_band_x(strbuf *b, const plot_area *a, double x0, double x1, const char *fill)
{
    double p0 = fmax(plot_px(a, x0), a->x), p1 = fmin(plot_px(a, x1), a->x + a->w);
    if (!(p1 > p0))
        return;
    sb_printf(b, "<rect x=\"%.2f\" y=\"%.1f\" width=\"%.2f\" height=\"%.1f\" fill=\"%s\"/>\n", p0,
              a->y, fmax(p1 - p0, 0.5), a->h, fill);
}

void plot_band_y(strbuf *b, const plot_area *a, double y0, double y1, const char *fill)
{
    double p0 = fmax(plot_py(a, fmax(y0, y1)), a->y),
           p1 = fmin(plot_py(a, fmin(y0, y1)), a->y + a->h);
    if (!(p1 > p0))
        return;
    sb_printf(b, "<rect x=\"%.1f\" y=\"%.2f\" width=\"%.1f\" height=\"%.2f\" fill=\"%s\"/>\n", a->x,
              p0, a->w, p1 - p0, fill);
}

void plot_vline(strbuf *b, const plot_area *a, double x, plot_style s)
{
    double p = plot_px(a, x);
    sb_printf(b, "<line x1=\"%.2f\" y1=\"%.1f\" x2=\"%.2f\" y2=\"%.1f\"", p, a->y, p, a->y + a->h);
    style_attrs(b, s);
    sb_puts(b, "/>\n");
}

void plot_hline(strbuf *b, const plot_area *a, double y, plot_style s)
{
    double p = plot_py(a, y);
    sb_printf(b, "<line x1=\"%.1f\" y1=\"%.2f\" x2=\"%.1f\" y2=\"%.2f\"", a->x, p, a->x + a->w, p);
    style_attrs(b, s);
    sb_puts(b, "/>\n");
}

/* The sample of key k at (x, y) (y the text baseline), 24 px wide. */
static void key_sample(strbuf *b, const plot_key *k, double x, double y, double size)
{
    double mid = y - 0.35 * size;
    if (k->fill)
        sb_printf(b, "<rect x=\"%.1f\" y=\"%.1f\" width=\"20\" height=\"%.1f\" fill=\"%s\"/>\n", x,
                  y - 0.8 * size, 0.9 * size, k->fill);
    if (k->style.colour && k->style.width != PLOT_NO_LINE) {
        sb_printf(b, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\"", x, mid, x + 20, mid);
        style_attrs(b, k->style);
        sb_puts(b, "/>\n");
    }
    if (k->marker != PLOT_MARK_NONE)
        plot_marker_at(b, x + 10, mid, k->marker,
                       k->style.colour ? k->style.colour
                       : k->fill       ? k->fill
                                       : "#000");
}

double plot_legend(strbuf *b, double x, double top, double width, double size, const plot_key *k,
                   int n)
{
    const double row = 1.5 * size, gap = 1.2 * size;
    double cx = x, y = top + size;
    int rows = n > 0;
    sb_puts(b, "<g class=\"legend\">\n");
    for (int i = 0; i < n; i++) {
        double w = 26 + plot_text_width(k[i].label, size);
        if (cx > x && cx + w > x + width) {
            cx = x;
            y += row;
            rows++;
        }
        key_sample(b, &k[i], cx, y, size);
        plot_text(b, cx + 26, y, size, "start", NULL, k[i].label);
        cx += w + gap;
    }
    sb_puts(b, "</g>\n");
    return rows * row;
}

/* Where wrapped lines go: x (the centre when anchor is "middle"), the
   width they are broken to, their size and colour; anchor NULL: a caption
   line (start, #333). */
typedef struct {
    double x, width, size;
    const char *anchor, *colour;
} text_box;

/* Writes text[0..n) as one line at (t->x, y), escaped. */
static void wrapped_line(strbuf *b, const text_box *t, double y, const char *text, size_t n)
{
    strbuf one = STRBUF_INIT;
    sb_put(&one, text, n);
    const char *s = one.s ? one.s : "";
    if (t->anchor)
        plot_text(b, t->x, y, t->size, t->anchor, t->colour, s);
    else {
        sb_printf(b, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"%g\" fill=\"#333\">", t->x, y,
                  t->size);
        plot_escape(b, s);
        sb_puts(b, "</text>\n");
    }
    sb_free(&one);
}

/* How much of s (up to its end) fits within width at size: the part up to
   the last space that keeps it within, or up to the first space when no
   part fits. */
static size_t fitting(const char *s, double width, double size)
{
    size_t len = strlen(s), cut = len;
    char probe[512];
    while (cut > 0) {
        size_t m = cut < sizeof probe - 1 ? cut : sizeof probe - 1;
        memcpy(probe, s, m);
        probe[m] = 0;
        if (plot_text_width(probe, size) <= width || !strchr(probe, ' '))
            break;
        const char *sp = s + cut - 1;
        while (sp > s && *sp != ' ')
            sp--;
        cut = (size_t)(sp - s);
    }
    return cut == 0 ? len : cut;
}

/* s broken into lines from baseline y down: returns the baseline after the
   last. */
static double wrapped(strbuf *b, const text_box *t, double y, const char *s)
{
    const double row = 1.4 * t->size;
    do {
        size_t cut = fitting(s, t->width, t->size);
        wrapped_line(b, t, y, s, cut);
        y += row;
        s += cut;
        while (*s == ' ')
            s++;
    } while (*s);
    return y;
}

double plot_caption(strbuf *b, double x, double top, double width, double size,
                    const char *const *lines, int n)
{
    const text_box t = {x, width, size, NULL, NULL};
    double y = top + size;
    sb_puts(b, "<g class=\"caption\">\n");
    for (int i = 0; i < n; i++)
        y = wrapped(b, &t, y, lines[i]);
    sb_puts(b, "</g>\n");
    return y - size - top;
}

void plot_group_begin(strbuf *b, const char *cls)
{
    sb_printf(b, "<g class=\"%s\">\n", cls);
}

void plot_group_end(strbuf *b)
{
    sb_puts(b, "</g>\n");
}

double plot_title(strbuf *b, double x, double top, double width, double size, const char *text)
{
    const text_box t = {x + width / 2, width, size, "middle", NULL};
    plot_group_begin(b, "title");
    double y = wrapped(b, &t, top + size, text);
    plot_group_end(b);
    return y - size - top;
}

void plot_box(strbuf *b, const plot_area *a, double x0, double x1, double y0, double y1,
              plot_style s)
{
    double p0 = fmax(plot_px(a, fmin(x0, x1)), a->x),
           p1 = fmin(plot_px(a, fmax(x0, x1)), a->x + a->w);
    double q0 = fmax(plot_py(a, fmax(y0, y1)), a->y),
           q1 = fmin(plot_py(a, fmin(y0, y1)), a->y + a->h);
    if (!(p1 >= p0) || !(q1 >= q0))
        return;
    sb_printf(b, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"none\"", p0, q0,
              p1 - p0, q1 - q0);
    style_attrs(b, s);
    sb_puts(b, "/>\n");
}

char *plot_document(strbuf *body, double W, double H, const char *title)
{
    strbuf doc = STRBUF_INIT;
    sb_reserve(&doc, body->len + 512);
    plot_begin(&doc, W, H, title);
    if (body->len > 0)
        sb_put(&doc, body->s, body->len);
    if (body->fail)
        doc.fail = 1;
    sb_free(body);
    plot_end(&doc);
    return sb_finish(&doc);
}
