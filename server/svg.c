/*
 * svg.c - the region map as an SVG picture: log-log axes with decade ticks
 * and labels, the three regions shaded (from the C_R grid, interpolated in
 * log coordinates) and named, the refined interaction curves drawn over
 * them, the Euler line dashed, the parameters in a caption.
 */
#include "svg.h"

#include "strbuf.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Plot geometry: the box in log10 coordinates mapped to pixels. */
typedef struct {
    double x0, y0, w, h;       /* plot area, px (y0 top) */
    double lm0, lm1, lv0, lv1; /* log10 of the box */
} frame;

static double px(const frame *f, double m)
{
    return f->x0 + (log10(m) - f->lm0) / (f->lm1 - f->lm0) * f->w;
}
static double py(const frame *f, double v)
{
    return f->y0 + f->h - (log10(v) - f->lv0) / (f->lv1 - f->lv0) * f->h;
}

/* C_R at (lm, lv) by bilinear interpolation of the grid in log coordinates;
   NaN outside or next to a failed node. */
static double cr_at(const ci_regions *r, double lm, double lv)
{
    int gm = r->grid_m, gv = r->grid_v;
    double am = log10(r->m_nodes[0]), bm = log10(r->m_nodes[gm - 1]);
    double av = log10(r->v_nodes[0]), bv = log10(r->v_nodes[gv - 1]);
    double fi = (lm - am) / (bm - am) * (gm - 1), fj = (lv - av) / (bv - av) * (gv - 1);
    int i = (int)floor(fi), j = (int)floor(fj);
    if (i < 0)
        i = 0;
    if (j < 0)
        j = 0;
    if (i > gm - 2)
        i = gm - 2;
    if (j > gv - 2)
        j = gv - 2;
    double s = fi - i, t = fj - j;
    const double *g = r->cr_grid;
    double c00 = g[j * gm + i], c10 = g[j * gm + i + 1], c01 = g[(j + 1) * gm + i],
           c11 = g[(j + 1) * gm + i + 1];
    return (1 - t) * ((1 - s) * c00 + s * c10) + t * ((1 - s) * c01 + s * c11);
}

static const char *fill_of(double cr)
{
    if (!isfinite(cr))
        return "#dddddd";
    if (cr >= CI_CR_LINEAR)
        return "#cfe8cf"; /* linear: green */
    if (cr > 0.0)
        return "#fbe3b4"; /* transition: amber */
    return "#f4c7c3";     /* collapse: red */
}

static void polyline(strbuf *b, const frame *f, const ci_curve *c, const char *style)
{
    if (c->n < 2)
        return;
    sb_printf(b, "<polyline fill=\"none\" %s points=\"", style);
    for (int k = 0; k < c->n; k++)
        sb_printf(b, "%.2f,%.2f ", px(f, c->pts[k].m), py(f, c->pts[k].v));
    sb_printf(b, "\"/>\n");
}

static void decade_label(strbuf *b, double x, double y, int e, const char *anchor)
{
    sb_printf(b,
              "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"%s\">10<tspan dy=\"-6\" "
              "font-size=\"10\">%d</tspan></text>\n",
              x, y, anchor, e);
}

/* Where each region's shaded sub-cells lie: their centres summed, to name
   the region at its centre. */
typedef struct {
    double sum_x[3], sum_y[3];
    long cnt[3];
} region_centres;

static void svg_head(strbuf *b, double W, double H)
{
    sb_printf(b,
              "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
              "viewBox=\"0 0 %.0f %.0f\" font-family=\"Helvetica, Arial, sans-serif\" "
              "font-size=\"13\">\n",
              W, H, W, H);
    sb_printf(b,
              "<title>colimpact response regions</title>\n<rect width=\"100%%\" height=\"100%%\" "
              "fill=\"white\"/>\n");
}

/* The fill of sub-cell (i, j) of an nx by ny raster, its centre counted
   in rc when C_R is known there. */
static const char *cell_fill(const ci_regions *r, const frame *f, int i, int j, int nx, int ny,
                             region_centres *rc)
{
    double y = f->y0 + f->h - (double)(j + 1) / ny * f->h;
    double lm = f->lm0 + (i + 0.5) / nx * (f->lm1 - f->lm0);
    double lv = f->lv0 + (j + 0.5) / ny * (f->lv1 - f->lv0);
    double cr = cr_at(r, lm, lv);
    if (isfinite(cr)) {
        int k = cr >= CI_CR_LINEAR ? 0 : cr > 0.0 ? 1 : 2;
        rc->sum_x[k] += f->x0 + (i + 0.5) / nx * f->w;
        rc->sum_y[k] += y + 0.5 * f->h / ny;
        rc->cnt[k]++;
    }
    return fill_of(cr);
}

/* Shading: 4 sub-cells per grid cell, C_R interpolated in log-log, one
   rect per run of equal colour along a row. */
static void shade_regions(strbuf *b, const ci_regions *r, const frame *f, region_centres *rc)
{
    int nx = 4 * (r->grid_m - 1), ny = 4 * (r->grid_v - 1);
    sb_printf(b, "<g shape-rendering=\"crispEdges\">\n");
    for (int j = 0; j < ny; j++) {
        double y = f->y0 + f->h - (double)(j + 1) / ny * f->h;
        const char *run = NULL;
        int run_start = 0;
        for (int i = 0; i <= nx; i++) {
            const char *fill = i < nx ? cell_fill(r, f, i, j, nx, ny, rc) : NULL;
            if (run && fill != run) {
                sb_printf(b,
                          "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" "
                          "fill=\"%s\"/>\n",
                          f->x0 + (double)run_start / nx * f->w, y,
                          (double)(i - run_start) / nx * f->w + 0.3, f->h / ny + 0.3, run);
                run = NULL;
            }
            if (!run && fill) {
                run = fill;
                run_start = i;
            }
        }
    }
    sb_printf(b, "</g>\n");
}

/* A level's branch in runs of one style: solid where C_R crosses the
   level, dotted where the boundary is a line of jumps (a segment between
   two jump points). */
static void level_curve(strbuf *b, const frame *f, const ci_curve *c, const char *colour)
{
    int i = 0;
    while (i + 1 < c->n) {
        int jump = c->pts[i].jump && c->pts[i + 1].jump, j = i + 1;
        while (j + 1 < c->n && (c->pts[j].jump && c->pts[j + 1].jump) == jump)
            j++;
        char style[160];
        snprintf(style, sizeof style, "stroke=\"%s\" stroke-width=\"%s\"%s", colour,
                 jump ? "3" : "2",
                 jump ? " stroke-dasharray=\"1.5 3\" stroke-linecap=\"round\"" : "");
        const ci_curve run = {j - i + 1, c->pts + i};
        polyline(b, f, &run, style);
        i = j;
    }
}

/* The interaction curves and the Euler line over the shading. */
static void draw_curves(strbuf *b, const ci_regions *r, const frame *f)
{
    for (int k = 0; k < r->n_lt; k++)
        level_curve(b, f, &r->lt[k], "#1b6e1b");
    for (int k = 0; k < r->n_tc; k++)
        level_curve(b, f, &r->tc[k], "#a3231a");
    for (int k = 0; k < r->n_euler; k++)
        polyline(b, f, &r->euler[k],
                 "stroke=\"#222222\" stroke-width=\"1.5\" stroke-dasharray=\"7 5\"");
    /* where the grid does not resolve a curve (both levels' boxes alike) */
    for (int k = 0; k < r->n_unresolved; k++) {
        const ci_box *x = &r->unresolved[k];
        double x0 = px(f, fmax(x->m_lo, pow(10, f->lm0))),
               x1 = px(f, fmin(x->m_hi, pow(10, f->lm1)));
        double y0 = py(f, fmin(x->v_hi, pow(10, f->lv1))),
               y1 = py(f, fmax(x->v_lo, pow(10, f->lv0)));
        sb_printf(b,
                  "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"none\" "
                  "stroke=\"#555555\" stroke-width=\"1\" stroke-dasharray=\"3 3\"/>\n",
                  x0, y0, x1 - x0, y1 - y0);
    }
}

/* Region names at the centre of each region's shaded area. */
static void name_regions(strbuf *b, const region_centres *rc)
{
    static const char *const names[3] = {"linear", "transition", "collapse"};
    for (int k = 0; k < 3; k++)
        if (rc->cnt[k] > 0)
            sb_printf(b,
                      "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" font-size=\"16\" "
                      "font-weight=\"bold\" fill=\"#333333\">%s</text>\n",
                      rc->sum_x[k] / rc->cnt[k], rc->sum_y[k] / rc->cnt[k], names[k]);
}

static void tick(strbuf *b, double x1, double y1, double x2, double y2)
{
    sb_printf(b, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"black\"/>\n", x1,
              y1, x2, y2);
}

/* The m axis: decade ticks with labels, minor ticks between. */
static void m_axis(strbuf *b, const frame *f)
{
    for (int e = (int)ceil(f->lm0 - 1e-9); e <= (int)floor(f->lm1 + 1e-9); e++) {
        double x = px(f, pow(10.0, e));
        tick(b, x, f->y0 + f->h, x, f->y0 + f->h + 6);
        decade_label(b, x, f->y0 + f->h + 22, e, "middle");
        for (int s = 2; s < 10; s++) {
            double lm = e + log10((double)s);
            if (lm < f->lm1)
                tick(b, px(f, pow(10.0, lm)), f->y0 + f->h, px(f, pow(10.0, lm)), f->y0 + f->h + 3);
        }
    }
}

/* The v axis, as the m axis. */
static void v_axis(strbuf *b, const frame *f)
{
    for (int e = (int)ceil(f->lv0 - 1e-9); e <= (int)floor(f->lv1 + 1e-9); e++) {
        double y = py(f, pow(10.0, e));
        tick(b, f->x0 - 6, y, f->x0, y);
        decade_label(b, f->x0 - 10, y + 5, e, "end");
        for (int s = 2; s < 10; s++) {
            double lv = e + log10((double)s);
            if (lv < f->lv1)
                tick(b, f->x0 - 3, py(f, pow(10.0, lv)), f->x0, py(f, pow(10.0, lv)));
        }
    }
}

/* Frame, both axes and their titles. */
static void draw_axes(strbuf *b, const frame *f)
{
    sb_printf(b,
              "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" "
              "stroke=\"black\"/>\n",
              f->x0, f->y0, f->w, f->h);
    m_axis(b, f);
    v_axis(b, f);
    sb_printf(b, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">mass parameter m</text>\n",
              f->x0 + f->w / 2, f->y0 + f->h + 44);
    sb_printf(b,
              "<text transform=\"translate(28 %.1f) rotate(-90)\" text-anchor=\"middle\">velocity "
              "parameter v</text>\n",
              f->y0 + f->h / 2);
}

/* Caption and legend. */
static void caption_legend(strbuf *b, const ci_regions *r, const ci_regions_req *rq, const frame *f,
                           double W, double H)
{
    sb_printf(b,
              "<text x=\"%.1f\" y=\"24\" text-anchor=\"middle\" font-size=\"14\">Response regions: "
              "e = %g, alpha = %g, N = %d (first-order model)</text>\n",
              W / 2, rq->e, rq->alpha, rq->N);
    sb_printf(b,
              "<text x=\"%.1f\" y=\"%.1f\" font-size=\"11\">"
              "<tspan fill=\"#1b6e1b\">&#8212; C_R = 0.98</tspan>   "
              "<tspan fill=\"#a3231a\">&#8212; C_R = 0</tspan>   "
              "&#183;&#183;&#183; C_R jumps across the level (the end grazing the wall)   "
              "- - Euler line (linear peak load = P_E)</text>\n"
              "<text x=\"%.1f\" y=\"%.1f\" font-size=\"11\">grid %d x %d, boundary points to "
              "%.2g in m, %ld solves; dashed boxes: not resolved by the grid</text>\n",
              f->x0, H - 26, f->x0, H - 12, r->grid_m, r->grid_v, r->tol_m, r->solves);
}

char *svg_regions(const ci_regions *r, const ci_regions_req *rq)
{
    strbuf b = STRBUF_INIT;
    if (sb_reserve(&b, 1 << 16) != 0)
        return NULL;
    const double W = 760, H = 560;
    frame f = {
        90, 40, 620, 420, log10(rq->m_lo), log10(rq->m_hi), log10(rq->v_lo), log10(rq->v_hi)};
    region_centres rc = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    svg_head(&b, W, H);
    shade_regions(&b, r, &f, &rc);
    draw_curves(&b, r, &f);
    name_regions(&b, &rc);
    draw_axes(&b, &f);
    caption_legend(&b, r, rq, &f, W, H);
    sb_printf(&b, "</svg>\n");
    return sb_finish(&b);
}
