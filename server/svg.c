/*
 * svg.c - the region map as an SVG picture, drawn with plot.h: log-log
 * axes, the three regions shaded (from the C_R grid, interpolated in log
 * coordinates) and named, the refined interaction curves drawn over them
 * (jump stretches dotted), the Euler line dashed, the boxes the grid does
 * not resolve dashed; the title, a legend and a caption below the plot,
 * each placed under the one before by the height it used.
 */
#include "svg.h"

#include "plot.h"
#include "strbuf.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define W       760.0
#define MARGIN  20.0
#define AREA_X  90.0
#define AREA_W  620.0
#define AREA_H  420.0
#define GREEN   "#1b6e1b"
#define RED     "#a3231a"
#define F_LIN   "#cfe8cf" /* linear: green */
#define F_TRANS "#fbe3b4" /* transition: amber */
#define F_COLL  "#f4c7c3" /* collapse: red */
#define F_NONE  "#dddddd" /* no C_R (a failed node) */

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

/* The region of a C_R value: 0 linear, 1 transition, 2 collapse, 3 none. */
static int region_of(double cr)
{
    return !isfinite(cr) ? 3 : cr >= CI_CR_LINEAR ? 0 : cr > 0.0 ? 1 : 2;
}

static const char *const fills[4] = {F_LIN, F_TRANS, F_COLL, F_NONE};

/* Where each region's shaded sub-cells lie: their centres summed, to name
   the region at its centre (index 3: cells without C_R, counted only). */
typedef struct {
    double sum_x[4], sum_y[4];
    long cnt[4];
} region_centres;

/* The region of sub-cell (i, j) of an nx by ny raster over area a, its
   centre counted in rc. */
static int cell_region(const ci_regions *r, const plot_area *a, int i, int j, int nx, int ny,
                       region_centres *rc)
{
    double lm0 = log10(a->x_lo), lm1 = log10(a->x_hi), lv0 = log10(a->y_lo), lv1 = log10(a->y_hi);
    double lm = lm0 + (i + 0.5) / nx * (lm1 - lm0), lv = lv0 + (j + 0.5) / ny * (lv1 - lv0);
    int k = region_of(cr_at(r, lm, lv));
    rc->sum_x[k] += a->x + (i + 0.5) / nx * a->w;
    rc->sum_y[k] += a->y + a->h - (j + 0.5) / ny * a->h;
    rc->cnt[k]++;
    return k;
}

/* Shading: 4 sub-cells per grid cell, C_R interpolated in log-log, one
   rect per run of equal colour along a row. */
static void shade_regions(strbuf *b, const ci_regions *r, const plot_area *a, region_centres *rc)
{
    int nx = 4 * (r->grid_m - 1), ny = 4 * (r->grid_v - 1);
    sb_puts(b, "<g shape-rendering=\"crispEdges\">\n");
    for (int j = 0; j < ny; j++) {
        double y = a->y + a->h - (double)(j + 1) / ny * a->h;
        int run = -1, run_start = 0;
        for (int i = 0; i <= nx; i++) {
            int k = i < nx ? cell_region(r, a, i, j, nx, ny, rc) : -1;
            if (run >= 0 && k != run)
                sb_printf(b,
                          "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" "
                          "fill=\"%s\"/>\n",
                          a->x + (double)run_start / nx * a->w, y,
                          (double)(i - run_start) / nx * a->w + 0.3, a->h / ny + 0.3, fills[run]);
            if (k != run)
                run_start = i;
            run = k;
        }
    }
    sb_puts(b, "</g>\n");
}

/* The n points of pts as one line in style s. */
static void points_line(strbuf *b, const plot_area *a, const ci_mv *pts, int n, plot_style s)
{
    if (n < 2)
        return;
    double *x = malloc(2 * (size_t)n * sizeof *x);
    if (!x) {
        b->fail = 1;
        return;
    }
    double *y = x + n;
    for (int k = 0; k < n; k++) {
        x[k] = pts[k].m;
        y[k] = pts[k].v;
    }
    plot_line(b, a, x, y, n, s);
    free(x);
}

/* A level's branch in runs of one style: solid where C_R crosses the
   level, dotted where the boundary is a line of jumps (a segment between
   two jump points). */
static void level_curve(strbuf *b, const plot_area *a, const ci_curve *c, const char *colour)
{
    int i = 0;
    while (i + 1 < c->n) {
        int jump = c->pts[i].jump && c->pts[i + 1].jump, j = i + 1;
        while (j + 1 < c->n && (c->pts[j].jump && c->pts[j + 1].jump) == jump)
            j++;
        plot_style s = {colour, jump ? 3.0 : 2.0, jump ? "1.5 3" : NULL};
        points_line(b, a, c->pts + i, j - i + 1, s);
        i = j;
    }
}

static const plot_style euler_style = {"#222222", 1.5, "7 5"};
static const plot_style box_style = {"#555555", 1.0, "3 3"};

/* The interaction curves, the Euler line and the unresolved boxes. */
static void draw_curves(strbuf *b, const ci_regions *r, const plot_area *a)
{
    for (int k = 0; k < r->n_lt; k++)
        level_curve(b, a, &r->lt[k], GREEN);
    for (int k = 0; k < r->n_tc; k++)
        level_curve(b, a, &r->tc[k], RED);
    for (int k = 0; k < r->n_euler; k++)
        points_line(b, a, r->euler[k].pts, r->euler[k].n, euler_style);
    /* where the grid does not resolve a curve (both levels' boxes alike) */
    for (int k = 0; k < r->n_unresolved; k++) {
        const ci_box *x = &r->unresolved[k];
        plot_box(b, a, x->m_lo, x->m_hi, x->v_lo, x->v_hi, box_style);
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

/* The plot group: shading, curves, names, frame and axes. */
static void draw_plot(strbuf *b, const ci_regions *r, const plot_area *a, region_centres *rc)
{
    plot_group_begin(b, "plot");
    plot_clip_begin(b, a);
    shade_regions(b, r, a, rc);
    draw_curves(b, r, a);
    plot_clip_end(b);
    name_regions(b, rc);
    plot_frame(b, a);
    plot_x_axis(b, a, "mass parameter m");
    plot_y_axis(b, a, "velocity parameter v");
    plot_group_end(b);
}

/* The legend from top, a key for what the map shows: returns its height. */
static double legend(strbuf *b, const ci_regions *r, const region_centres *rc, double top)
{
    static const char *const names[4] = {"linear", "transition", "collapse",
                                         "no C_R (solve failed)"};
    const plot_style none = {NULL, 0, NULL};
    plot_key k[9];
    int n = 0;
    if (r->n_lt > 0)
        k[n++] = (plot_key){
            "C_R = 0.98 (linear | transition)", {GREEN, 2.0, NULL}, PLOT_MARK_NONE, NULL};
    if (r->n_tc > 0)
        k[n++] =
            (plot_key){"C_R = 0 (transition | collapse)", {RED, 2.0, NULL}, PLOT_MARK_NONE, NULL};
    if (r->n_jumps > 0)
        k[n++] = (plot_key){"C_R jumps across the level (the end grazing the wall)",
                            {"#555555", 3.0, "1.5 3"},
                            PLOT_MARK_NONE,
                            NULL};
    if (r->n_euler > 0)
        k[n++] =
            (plot_key){"Euler line (linear peak load = P_E)", euler_style, PLOT_MARK_NONE, NULL};
    if (r->n_unresolved > 0)
        k[n++] = (plot_key){"not resolved by the grid", box_style, PLOT_MARK_NONE, NULL};
    for (int i = 0; i < 4; i++)
        if (rc->cnt[i] > 0)
            k[n++] = (plot_key){names[i], none, PLOT_MARK_NONE, fills[i]};
    return plot_legend(b, MARGIN, top, W - 2 * MARGIN, 11, k, n);
}

char *svg_regions(const ci_regions *r, const ci_regions_req *rq)
{
    strbuf b = STRBUF_INIT;
    if (sb_reserve(&b, 1 << 16) != 0)
        return NULL;
    char title[160], facts[256];
    snprintf(title, sizeof title,
             "Response regions: e = %g, alpha = %g, N = %d (first-order model)", rq->e, rq->alpha,
             rq->N);
    snprintf(facts, sizeof facts,
             "Grid %d x %d, boundary points refined to %.2g in m, %ld solves; the shading "
             "interpolates C_R between grid nodes in log coordinates.",
             r->grid_m, r->grid_v, r->tol_m, r->solves);
    double y = MARGIN + plot_title(&b, MARGIN, MARGIN, W - 2 * MARGIN, 14, title) + 16;
    plot_area a = {AREA_X,   y,        AREA_W,   AREA_H,   rq->m_lo, rq->m_hi,
                   rq->v_lo, rq->v_hi, PLOT_LOG, PLOT_LOG, 0};
    region_centres rc = {{0}, {0}, {0}};
    draw_plot(&b, r, &a, &rc);
    y = a.y + a.h + 50;
    y += legend(&b, r, &rc, y) + 8;
    const char *lines[1] = {facts};
    y += plot_caption(&b, MARGIN, y, W - 2 * MARGIN, 11, lines, 1) + MARGIN;
    return plot_document(&b, W, y, "colimpact response regions");
}
