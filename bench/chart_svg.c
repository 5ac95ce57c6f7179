/* chart_svg.c - log-log scatter panels side by side, a legend and a
 * staircase Pareto front per panel, drawn with server/plot.h: the title,
 * the plot (the panels with their titles and axes), the legend and the
 * caption one under the other, placed by the heights they used. */
#include "chart_svg.h"

#include "plot.h"
#include "strbuf.h"

#include <math.h>
#include <stdlib.h>

#define PANEL_W 470.0
#define AREA_L  80.0 /* the area's left edge in its panel */
#define AREA_R  20.0
#define AREA_H  270.0
#define MARGIN  20.0

/* Six series, six shapes: no two alike. */
static const plot_marker marks[6] = {PLOT_MARK_CIRCLE,  PLOT_MARK_SQUARE, PLOT_MARK_TRIANGLE,
                                     PLOT_MARK_DIAMOND, PLOT_MARK_CROSS,  PLOT_MARK_DOT};
static const plot_style front_style = {"black", 1.5, "5 3"};

static double clampy(const chart_panel *p, double y)
{
    return y < p->y_floor ? p->y_floor : y;
}

/* The decade box around every finite point of the panel. */
static void bounds(const chart_panel *p, plot_area *a)
{
    double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
    for (int s = 0; s < p->n_series; s++)
        for (int i = 0; i < p->series[s].n; i++) {
            double x = p->series[s].x[i], y = p->series[s].y[i];
            if (!isfinite(x) || !isfinite(y) || x <= 0)
                continue;
            y = clampy(p, y);
            xmin = fmin(xmin, x);
            xmax = fmax(xmax, x);
            ymin = fmin(ymin, y);
            ymax = fmax(ymax, y);
        }
    if (!isfinite(xmin)) {
        xmin = ymin = 1;
        xmax = ymax = 10;
    }
    a->x_lo = xmin;
    a->x_hi = xmax;
    a->y_lo = ymin;
    a->y_hi = ymax;
    plot_pad_range(&a->x_lo, &a->x_hi, 0.0, PLOT_LOG);
    plot_pad_range(&a->y_lo, &a->y_hi, 0.0, PLOT_LOG);
}

/* The staircase through the front: the best error reachable at each cost,
   on to the right edge. */
static void front(strbuf *b, const plot_area *a, const chart_panel *p)
{
    if (p->n_front < 1)
        return;
    double *x = malloc(2 * (2 * (size_t)p->n_front + 1) * sizeof *x);
    if (!x) {
        b->fail = 1;
        return;
    }
    double *y = x + 2 * p->n_front + 1;
    int n = 0;
    for (int i = 0; i < p->n_front; i++) {
        if (i > 0) {
            x[n] = p->front_x[i];
            y[n++] = clampy(p, p->front_y[i - 1]);
        }
        x[n] = p->front_x[i];
        y[n++] = clampy(p, p->front_y[i]);
    }
    x[n] = a->x_hi;
    y[n] = y[n - 1];
    plot_line(b, a, x, y, n + 1, front_style);
    free(x);
}

/* The series' markers, errors below the floor at the floor. */
static void markers(strbuf *b, const plot_area *a, const chart_panel *p)
{
    for (int s = 0; s < p->n_series; s++) {
        const chart_series *c = &p->series[s];
        for (int i = 0; i < c->n; i++)
            if (isfinite(c->x[i]) && isfinite(c->y[i]) && c->x[i] > 0)
                plot_marker_at(b, plot_px(a, c->x[i]), plot_py(a, clampy(p, c->y[i])), marks[s % 6],
                               plot_colour(s));
    }
}

static void panel(strbuf *b, const chart_panel *p, int k, double top)
{
    plot_area a = {MARGIN / 2 + PANEL_W * k + AREA_L,
                   top,
                   PANEL_W - AREA_L - AREA_R,
                   AREA_H,
                   1,
                   10,
                   1,
                   10,
                   PLOT_LOG,
                   PLOT_LOG,
                   k};
    bounds(p, &a);
    plot_text(b, a.x + a.w / 2, a.y - 10, 13, "middle", NULL, p->title);
    plot_clip_begin(b, &a);
    front(b, &a, p);
    plot_clip_end(b);
    markers(b, &a, p);
    plot_frame(b, &a);
    plot_x_axis(b, &a, p->xlabel);
    plot_y_axis(b, &a, p->ylabel);
}

/* The legend (the first panel's series; every panel has the same ones) and
   the front's key from top: returns the height. */
static double legend(strbuf *b, const chart_panel *p, double top, double width)
{
    int n = p->n_series < 15 ? p->n_series : 15;
    plot_key k[16];
    for (int s = 0; s < n; s++)
        k[s] =
            (plot_key){p->series[s].name, {plot_colour(s), PLOT_NO_LINE, NULL}, marks[s % 6], NULL};
    k[n++] = (plot_key){"Pareto front (cheapest setting for each error level)", front_style,
                        PLOT_MARK_NONE, NULL};
    return plot_legend(b, MARGIN, top, width, 12, k, n);
}

int chart_svg_write(FILE *out, const char *title, const chart_panel *panels, int n_panels,
                    const char *const *caption, int n_caption)
{
    const double W = PANEL_W * n_panels + MARGIN;
    strbuf b = STRBUF_INIT;
    double y = MARGIN + plot_title(&b, MARGIN, MARGIN, W - 2 * MARGIN, 15, title) + 32;
    plot_group_begin(&b, "plot");
    for (int k = 0; k < n_panels; k++)
        panel(&b, &panels[k], k, y);
    plot_group_end(&b);
    y += AREA_H + 50;
    if (n_panels > 0)
        y += legend(&b, &panels[0], y, W - 2 * MARGIN) + 8;
    y += plot_caption(&b, MARGIN, y, W - 2 * MARGIN, 11, caption, n_caption) + MARGIN;
    char *doc = plot_document(&b, W, y, title);
    if (!doc)
        return -1;
    fputs(doc, out);
    free(doc);
    return ferror(out) ? -1 : 0;
}
