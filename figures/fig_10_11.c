/* fig_10_11.c - Figs. 10 and 11: the interaction curves C_R = 0.98 and
   C_R = 0 and the three regions in the (m, v) plane, e = 0.01, alpha = 0
   (Fig. 10) and 0.05 (Fig. 11), with the Euler line (linear peak load =
   P_E) dashed (docs/model.md, region boundaries, lines and designs; the
   paper's results). */
#include "colimpact/regions.h"
#include "curves.h"
#include "fig.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define M_LO 0.01
#define M_HI 1e4
#define V_LO 0.01
#define V_HI 30.0
#define NS   161 /* the v scan of a crossing: 32 a decade over [0.01, 1000] */
#define NMS  6

static const double ms[NMS] = {0.1, 1.0, 10.0, 100.0, 1000.0, 1e4};

static const char *fill_of(double cr)
{
    if (!isfinite(cr))
        return "#dddddd";
    return cr >= CI_CR_LINEAR ? "#cfe8cf" : cr > 0.0 ? "#fbe3b4" : "#f4c7c3";
}

/* C_R at (log10 m, log10 v) by bilinear interpolation of the map's grid. */
static double grid_cr(const ci_regions *r, double lm, double lv)
{
    int gm = r->grid_m, gv = r->grid_v;
    double am = log10(r->m_nodes[0]), bm = log10(r->m_nodes[gm - 1]);
    double av = log10(r->v_nodes[0]), bv = log10(r->v_nodes[gv - 1]);
    double fi = (lm - am) / (bm - am) * (gm - 1), fj = (lv - av) / (bv - av) * (gv - 1);
    int i = (int)fmin(fmax(floor(fi), 0), gm - 2), j = (int)fmin(fmax(floor(fj), 0), gv - 2);
    double s = fi - i, t = fj - j;
    const double *g = r->cr_grid;
    return (1 - t) * ((1 - s) * g[j * gm + i] + s * g[j * gm + i + 1]) +
           t * ((1 - s) * g[(j + 1) * gm + i] + s * g[(j + 1) * gm + i + 1]);
}

static int region_k(double cr)
{
    return cr >= CI_CR_LINEAR ? 0 : cr > 0.0 ? 1 : 2;
}

/* The sub-cell raster of the shading: nx by ny cells over the area. */
typedef struct {
    const plot_area *a;
    const ci_regions *r;
    int nx, ny;
} raster;

static double raster_cr(const raster *g, int i, int j)
{
    double l0 = log10(g->a->x_lo), l1 = log10(g->a->x_hi);
    double k0 = log10(g->a->y_lo), k1 = log10(g->a->y_hi);
    return grid_cr(g->r, l0 + (i + 0.5) / g->nx * (l1 - l0), k0 + (j + 0.5) / g->ny * (k1 - k0));
}

/* The regions shaded: 4 x 4 sub-cells a grid cell, one rect per run of one
   colour along a row (a static helper: plot.h has no raster). */
static void shade(strbuf *b, const raster *g)
{
    const plot_area *a = g->a;
    int nx = g->nx, ny = g->ny;
    sb_puts(b, "<g shape-rendering=\"crispEdges\">\n");
    for (int j = 0; j < ny; j++) {
        double y = a->y + a->h * (1.0 - (j + 1.0) / ny);
        int start = 0;
        const char *run = fill_of(raster_cr(g, 0, j));
        for (int i = 1; i <= nx; i++) {
            const char *f = i < nx ? fill_of(raster_cr(g, i, j)) : NULL;
            if (f == run)
                continue;
            sb_printf(
                b, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"%s\"/>\n",
                a->x + a->w * start / nx, y, a->w * (i - start) / nx + 0.3, a->h / ny + 0.3, run);
            run = f;
            start = i;
        }
    }
    sb_puts(b, "</g>\n");
}

/* 1 when every sub-cell within di columns and dj rows of (i, j) is in
   region k (ks: the raster's regions, -1 where unknown). */
static int interior(const signed char *ks, const raster *g, int i, int j, int k, int di, int dj)
{
    if (i < di || j < dj || i + di >= g->nx || j + dj >= g->ny)
        return 0;
    for (int y = j - dj; y <= j + dj; y++)
        for (int x = i - di; x <= i + di; x++)
            if (ks[y * g->nx + x] != k)
                return 0;
    return 1;
}

/* Where region k's name goes: the sub-cell nearest the middle of the
   region's sub-cells that has room around it for the name (as much as
   there is). */
static void name_cell(const signed char *ks, const raster *g, int k, int *bi, int *bj)
{
    double si = 0, sj = 0;
    long n = 0;
    for (int j = 0; j < g->ny; j++)
        for (int i = 0; i < g->nx; i++)
            if (ks[j * g->nx + i] == k) {
                si += i;
                sj += j;
                n++;
            }
    *bi = *bj = -1;
    if (n == 0)
        return;
    double ci = si / n, cj = sj / n;
    /* the name's half width and half height in sub-cells, then less */
    int di = (int)ceil(40.0 / (g->a->w / g->nx)), dj = (int)ceil(9.0 / (g->a->h / g->ny));
    double best = INFINITY;
    for (int j = 0; j < g->ny; j++)
        for (int i = 0; i < g->nx; i++) {
            double d = (i - ci) * (i - ci) + (j - cj) * (j - cj);
            if (d < best && interior(ks, g, i, j, k, di, dj)) {
                best = d;
                *bi = i;
                *bj = j;
            }
        }
    if (*bi >= 0)
        return;
    /* no room anywhere: the middle of the widest stretch with room above
       and below */
    int wide = -1;
    for (int j = dj; j + dj < g->ny; j++)
        for (int i = 0, run = 0; i <= g->nx; i++) {
            if (i < g->nx && interior(ks, g, i, j, k, 0, dj)) {
                run++;
                continue;
            }
            if (run > wide) {
                wide = run;
                *bi = i - (run + 1) / 2;
                *bj = j;
            }
            run = 0;
        }
}

/* Each region's name inside it. */
static int name_regions(strbuf *b, const raster *g)
{
    static const char *const names[3] = {"linear", "transition", "collapse"};
    signed char *ks = malloc((size_t)g->nx * (size_t)g->ny);
    if (!ks)
        return -1;
    for (int j = 0; j < g->ny; j++)
        for (int i = 0; i < g->nx; i++) {
            double cr = raster_cr(g, i, j);
            ks[j * g->nx + i] = (signed char)(isfinite(cr) ? region_k(cr) : -1);
        }
    for (int k = 0; k < 3; k++) {
        int bi, bj;
        name_cell(ks, g, k, &bi, &bj);
        if (bi < 0)
            continue;
        double x = g->a->x + g->a->w * (bi + 0.5) / g->nx;
        double y = g->a->y + g->a->h * (1.0 - (bj + 0.5) / g->ny);
        plot_text(b, x, y + 4, 13, "middle", "#333", names[k]);
    }
    free(ks);
    return 0;
}

static void curve(strbuf *b, const plot_area *a, const ci_curve *c, plot_style s)
{
    double x[1024], y[1024];
    for (int i0 = 0; i0 + 1 < c->n; i0 += 1023) { /* in pieces that overlap by a point */
        int n = c->n - i0 < 1024 ? c->n - i0 : 1024;
        for (int i = 0; i < n; i++) {
            x[i] = c->pts[i0 + i].m;
            y[i] = c->pts[i0 + i].v;
        }
        plot_line(b, a, x, y, n, s);
    }
}

/* The v (from below) where C_R at mass m first falls below level: a scan
   along v, then bisection in ln v.  NaN when C_R at the scan's start is
   already below level or never falls below it.  Returns 0 or -1. */
static int v_cross(double m, double e, double alpha, double level, double *v)
{
    double vv[NS], cr[NS];
    ci_sweep_point pt[NS];
    fc_logspace(0.01, 1000.0, NS, vv);
    ci_params base = fig_params(m, 1.0, e, alpha, 0.0);
    if (fc_sweep(&base, CI_VARY_V, vv, NS, pt) != 0)
        return -1;
    fc_cr_of(pt, NS, cr);
    *v = NAN;
    if (cr[0] < level)
        return 0;
    int at;
    fc_cross_down(vv, cr, NS, level, 0, &at);
    if (at >= NS)
        return 0;
    double lo = vv[at - 1], hi = vv[at];
    for (int it = 0; it < 40 && hi / lo > 1.0 + 1e-6; it++) {
        double mid = sqrt(lo * hi), c;
        ci_params p = fig_params(m, mid, e, alpha, 0.0);
        if (fc_cr(CI_MODEL_FIRST_ORDER, &p, 0, &c, NULL) != 0)
            return -1;
        if (c >= level)
            lo = mid;
        else
            hi = mid;
    }
    *v = sqrt(lo * hi);
    return 0;
}

/* What the statements need. */
typedef struct {
    const char *fig;
    double alpha;
    double v98[NMS], v0[NMS];  /* the curves' v at ms[] */
    double v98_alpha0_m1;      /* Fig. 11: the alpha = 0 curve's v at m = 1 */
    double eu_min, eu_max;     /* C_R along the Euler line */
    double eu_tr_lo, eu_tr_hi; /* m range of the Euler line in the transition region */
} map_facts;

static int euler_facts(const ci_regions *r, map_facts *f)
{
    f->eu_min = INFINITY;
    f->eu_max = -INFINITY;
    f->eu_tr_lo = f->eu_tr_hi = NAN;
    for (int k = 0; k < r->n_euler; k++) {
        const ci_curve *c = &r->euler[k];
        int step = c->n > 60 ? c->n / 60 : 1;
        for (int i = 0; i < c->n; i += step) {
            ci_params p = fig_params(c->pts[i].m, c->pts[i].v, 0.01, f->alpha, 0.0);
            double cr;
            if (fc_cr(CI_MODEL_FIRST_ORDER, &p, 0, &cr, NULL) != 0)
                return -1;
            f->eu_min = fmin(f->eu_min, cr);
            f->eu_max = fmax(f->eu_max, cr);
            if (cr < CI_CR_LINEAR && cr > 0.0) {
                f->eu_tr_lo = isfinite(f->eu_tr_lo) ? fmin(f->eu_tr_lo, p.m) : p.m;
                f->eu_tr_hi = isfinite(f->eu_tr_hi) ? fmax(f->eu_tr_hi, p.m) : p.m;
            }
        }
    }
    return 0;
}

static int facts(const ci_regions *r, map_facts *f)
{
    for (int i = 0; i < NMS; i++)
        if (v_cross(ms[i], 0.01, f->alpha, CI_CR_LINEAR, &f->v98[i]) != 0 ||
            v_cross(ms[i], 0.01, f->alpha, 0.0, &f->v0[i]) != 0)
            return -1;
    f->v98_alpha0_m1 = NAN;
    if (f->alpha > 0.0 && v_cross(1.0, 0.01, 0.0, CI_CR_LINEAR, &f->v98_alpha0_m1) != 0)
        return -1;
    return euler_facts(r, f);
}

/* The largest |slope + 1| of a curve's v(m) over the decades of ms[] where
   both ends are known, and the slopes as text. */
static double slopes(const double *v, char *t, size_t cap)
{
    double worst = 0.0;
    size_t len = 0;
    t[0] = 0;
    for (int i = 0; i + 1 < NMS; i++) {
        if (!(isfinite(v[i]) && isfinite(v[i + 1])))
            continue;
        double s = log10(v[i + 1] / v[i]) / log10(ms[i + 1] / ms[i]);
        worst = fmax(worst, fabs(s + 1.0));
        int w = snprintf(t + len, cap - len, "%s%.2f", len ? " " : "", s);
        if (w > 0 && (size_t)w < cap - len)
            len += (size_t)w;
    }
    return worst;
}

static void book_shape(fig_book *b, const map_facts *f)
{
    char s98[64], s0[64];
    double w98 = slopes(f->v98, s98, sizeof s98), w0 = slopes(f->v0, s0, sizeof s0);
    fig_state(b, f->fig,
              "the interaction curves are not lines of constant momentum: not straight lines of "
              "slope -1 on log-log scales (some decade's slope off -1 by over 0.2)",
              "not slope -1", w98 > 0.2 && w0 > 0.2,
              "slopes per decade of m from 0.1 to 1e4: C_R = 0.98: %s; C_R = 0: %s", s98, s0);
    /* m = 10, 100, 1000, 1e4: ms[2..5] */
    double r98[4], r0[4];
    for (int i = 0; i < 4; i++) {
        double ve = 1.0 / sqrt(ms[i + 2]);
        r98[i] = f->v98[i + 2] / ve;
        r0[i] = f->v0[i + 2] / ve;
    }
    int shrinks = r0[3] / r98[3] < 1.01 && r0[3] / r98[3] < r0[0] / r98[0];
    fig_state(b, f->fig,
              "as m grows and v falls the transition region shrinks to zero (v on C_R = 0 "
              "within 1% of v on C_R = 0.98 at m = 1e4)",
              "shrinks to zero", shrinks,
              "v(C_R = 0) / v(C_R = 0.98) at m = 10, 100, 1000, 1e4: %.3g, %.3g, %.3g, %.3g",
              r0[0] / r98[0], r0[1] / r98[1], r0[2] / r98[2], r0[3] / r98[3]);
    int approach = 1;
    for (int i = 1; i < 4; i++)
        approach &= r98[i] <= r98[i - 1] && r0[i] <= r0[i - 1];
    approach &= r98[3] < 1.1 && r0[3] < 1.1;
    fig_differs(b, f->fig,
                "as m -> inf and v -> 0 both curves approach the Euler line (their v over the "
                "Euler v falling with m, within 10% at m = 1e4)",
                "approach", approach,
                "the curves come closest near m = 100 and leave the line again above: from m "
                "about 300 the first-order C_R (P1 back to zero) jumps to negative values where "
                "the end grazes the wall, while its lift-off velocity and the finite element C_R "
                "stay near 1 (m = 1000, v = 0.1: C_R -0.87, lift-off 0.975, FE 0.977)",
                "v/v_E at m = 10, 100, 1000, 1e4: C_R = 0.98 %.3g %.3g %.3g %.3g; C_R = 0 %.3g "
                "%.3g %.3g %.3g",
                r98[0], r98[1], r98[2], r98[3], r0[0], r0[1], r0[2], r0[3]);
}

static void book(fig_book *b, const map_facts *f)
{
    book_shape(b, f);
    if (f->alpha == 0.0) {
        fig_state(b, f->fig,
                  "for alpha = 0 the Euler line lies entirely inside the linear region (C_R >= "
                  "0.98 all along it)",
                  "inside", f->eu_min >= CI_CR_LINEAR,
                  "C_R along the Euler line, m in [0.01, 1e4]: %.4f to %.4f", f->eu_min, f->eu_max);
        return;
    }
    double ratio = f->v98[1] / f->v98_alpha0_m1;
    fig_state(b, f->fig,
              "for alpha = 0.05 the linear region shrinks at low m (at m = 1 the C_R = 0.98 "
              "velocity under half that at alpha = 0; none at m = 0.1)",
              "shrinks", ratio < 0.5 && !isfinite(f->v98[0]),
              "v(C_R = 0.98) at m = 1: %.3g against %.3g at alpha = 0; at m = 0.1: %.3g", f->v98[1],
              f->v98_alpha0_m1, f->v98[0]);
    fig_state(b, f->fig,
              "for alpha = 0.05 the Euler line may lie in the transition region (0 < C_R < "
              "0.98 somewhere on it)",
              "may lie in it", isfinite(f->eu_tr_lo),
              "C_R along the Euler line %.3f to %.3f; in the transition region for m in [%.3g, "
              "%.3g]",
              f->eu_min, f->eu_max, f->eu_tr_lo, f->eu_tr_hi);
}

static int draw(strbuf *svg, const ci_regions *r, double alpha, const char *title)
{
    fc_page pg;
    fc_page_start(&pg, 680, title);
    plot_area a = {0, 0, 0, 0, M_LO, M_HI, V_LO, V_HI, PLOT_LOG, PLOT_LOG, 0};
    fc_page_place(&pg, 380, &a);
    fc_area_open(&pg, &a);
    raster g = {&a, r, 4 * (r->grid_m - 1), 4 * (r->grid_v - 1)};
    shade(&pg.body, &g);
    plot_style lt = {"#1b6e1b", 2.2, NULL}, tc = {"#a3231a", 2.2, NULL}, eu = {"#222", 1.6, "7 5"};
    for (int k = 0; k < r->n_lt; k++)
        curve(&pg.body, &a, &r->lt[k], lt);
    for (int k = 0; k < r->n_tc; k++)
        curve(&pg.body, &a, &r->tc[k], tc);
    for (int k = 0; k < r->n_euler; k++)
        curve(&pg.body, &a, &r->euler[k], eu);
    if (name_regions(&pg.body, &g) != 0)
        pg.body.fail = 1;
    fc_area_close(&pg, &a, "mass parameter m", "velocity parameter v");
    const plot_key keys[] = {{"linear (C_R >= 0.98)", {NULL, 0, NULL}, PLOT_MARK_NONE, "#cfe8cf"},
                             {"transition", {NULL, 0, NULL}, PLOT_MARK_NONE, "#fbe3b4"},
                             {"collapse (C_R <= 0)", {NULL, 0, NULL}, PLOT_MARK_NONE, "#f4c7c3"},
                             {"C_R = 0.98", lt, PLOT_MARK_NONE, NULL},
                             {"C_R = 0", tc, PLOT_MARK_NONE, NULL},
                             {"Euler line: linear peak load = P_E", eu, PLOT_MARK_NONE, NULL}};
    fc_page_legend(&pg, keys, 6);
    char l0[240];
    snprintf(l0, sizeof l0,
             "e = 0.01, alpha = %g, N = 1: the first-order model's primary C_R on a %d x %d log "
             "grid (shading), its crossings refined to 0.1%% in m (curves); %ld solves.",
             alpha, r->grid_m, r->grid_v, r->solves);
    const char *lines[] = {l0, "Where the end grazes the wall C_R jumps across both levels at "
                               "once: there the two curves run together.  At large m the "
                               "lift-off velocity and the finite element C_R can stay near 1 "
                               "above them (Figs. 8-9)."};
    fc_page_caption(&pg, lines, 2);
    return fc_page_finish(&pg, svg, title);
}

static int make(fig_book *b, strbuf *svg, const char *fig, double alpha, const char *title)
{
    ci_regions_req rq;
    ci_regions_req_default(&rq);
    rq.e = 0.01;
    rq.alpha = alpha;
    rq.m_lo = M_LO;
    rq.m_hi = M_HI;
    rq.v_lo = V_LO;
    rq.v_hi = V_HI;
    rq.threads = 2;
    ci_regions r;
    memset(&r, 0, sizeof r);
    if (ci_regions_compute(&rq, &r, NULL) != CI_OK)
        return -1;
    map_facts f;
    memset(&f, 0, sizeof f);
    f.fig = fig;
    f.alpha = alpha;
    int rc = facts(&r, &f);
    if (rc == 0) {
        book(b, &f);
        rc = draw(svg, &r, alpha, title);
    }
    ci_regions_free(&r);
    return rc;
}

int fig_10(fig_book *b, strbuf *svg)
{
    return make(b, svg, "Fig. 10", 0.0,
                "Fig. 10: interaction curves and regions, alpha = 0, e = 0.01");
}

int fig_11(fig_book *b, strbuf *svg)
{
    return make(b, svg, "Fig. 11", 0.05,
                "Fig. 11: interaction curves and regions, alpha = 0.05, e = 0.01");
}
