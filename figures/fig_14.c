/* fig_14.c - Fig. 14: the primary peak load (before the C_R moment)
   against m for a low and a high v, e = 0.01, alpha = 0: the linear
   solution, the first-order model (solid in the linear region, dotted in
   the transition region, dashed in collapse), finite element points and
   Hoff's ultimate load, the m -> infinity limit (docs/model.md, the
   first-order model, the finite element model and the paper's results). */
#include "colimpact/hoff.h"
#include "curves.h"
#include "fig.h"

#include <math.h>
#include <stdio.h>

#define NV   2
#define NM   151 /* 25 a decade over m in [0.01, 1e4] */
#define NFE  9
#define NEPS 2

static const double vs[NV] = {1.0, 10.0};
static const double m_fe[NFE] = {0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0, 1000.0, 1e4};
static const double eps_fe[NEPS] = {0.01, 0.001}; /* the paper does not state its eps_E */

typedef struct {
    double ms[NM];
    double cr[NV][NM], peak[NV][NM], lin[NV][NM];
    double hoff[NV];
    double fe[NV][NEPS][NFE], fo[NV][NFE], fo_cr[NV][NFE]; /* primary peaks at m_fe */
} fig14_data;

static int compute(fig14_data *d)
{
    fc_logspace(0.01, 1e4, NM, d->ms);
    for (int k = 0; k < NV; k++) {
        ci_params base = fig_params(1.0, vs[k], 0.01, 0.0, 0.0);
        ci_sweep_point pt[NM];
        if (fc_sweep(&base, CI_VARY_M, d->ms, NM, pt) != 0)
            return -1;
        for (int i = 0; i < NM; i++) {
            d->cr[k][i] = pt[i].cr_raw;
            d->peak[k][i] = pt[i].peak_load_primary;
            d->lin[k][i] = pt[i].linear_peak_load;
        }
        ci_hoff h;
        if (ci_hoff_ultimate(&base, 1e-10, &h, NULL) != CI_OK)
            return -1;
        d->hoff[k] = h.peak_load;
        for (int j = 0; j < NFE; j++) {
            ci_params p = fig_params(m_fe[j], vs[k], 0.01, 0.0, 0.0);
            if (fc_cr(CI_MODEL_FIRST_ORDER, &p, 0, &d->fo_cr[k][j], &d->fo[k][j]) != 0)
                return -1;
            for (int q = 0; q < NEPS; q++) {
                double cr;
                p.eps_E = eps_fe[q];
                if (fc_cr(CI_MODEL_FE, &p, 0, &cr, &d->fe[k][q][j]) != 0)
                    return -1;
            }
        }
    }
    return 0;
}

static int draw(const fig14_data *d, strbuf *svg, const char *title)
{
    fc_page pg;
    fc_page_start(&pg, 680, title);
    plot_area a = {0, 0, 0, 0, 0.01, 1e4, 0.1, 1000.0, PLOT_LOG, PLOT_LOG, 0};
    fc_page_place(&pg, 380, &a);
    fc_area_open(&pg, &a);
    plot_style lin = {"#777", 1.2, NULL};
    double hx[2] = {0.01, 1e4};
    for (int k = 0; k < NV; k++) {
        const char *c = plot_colour(k);
        double hy[2] = {d->hoff[k], d->hoff[k]};
        plot_line(&pg.body, &a, hx, hy, 2, (plot_style){c, 1.0, "8 3 2 3"});
        plot_line(&pg.body, &a, d->ms, d->lin[k], NM, lin);
        fc_line_by_region(&pg.body, &a, d->ms, d->peak[k], d->cr[k], NM, c);
        plot_markers(&pg.body, &a, m_fe, d->fe[k][0], NFE, PLOT_MARK_DOT, c);
        plot_markers(&pg.body, &a, m_fe, d->fe[k][1], NFE, PLOT_MARK_SQUARE, c);
        char t[32];
        snprintf(t, sizeof t, "v = %g", vs[k]);
        plot_text(&pg.body, plot_px(&a, 0.012), plot_py(&a, d->hoff[k]) - 6, 11, "start", c, t);
    }
    fc_area_close(&pg, &a, "mass parameter m", "primary peak load P / P_E");
    const plot_key keys[] = {
        {"first-order, v = 1", {plot_colour(0), 2.0, NULL}, PLOT_MARK_NONE, NULL},
        {"first-order, v = 10", {plot_colour(1), 2.0, NULL}, PLOT_MARK_NONE, NULL},
        {"linear region", {"#000", 2.0, NULL}, PLOT_MARK_NONE, NULL},
        {"transition", {"#000", 2.0, "2 3"}, PLOT_MARK_NONE, NULL},
        {"collapse", {"#000", 2.0, "7 4"}, PLOT_MARK_NONE, NULL},
        {"linear solution v sqrt(m)", lin, PLOT_MARK_NONE, NULL},
        {"Hoff's ultimate load", {"#000", 1.0, "8 3 2 3"}, PLOT_MARK_NONE, NULL},
        {"finite elements, eps_E = 0.01", {NULL, 0, NULL}, PLOT_MARK_DOT, NULL},
        {"finite elements, eps_E = 0.001", {NULL, 0, NULL}, PLOT_MARK_SQUARE, NULL}};
    fc_page_legend(&pg, keys, 9);
    const char *lines[] = {
        "e = 0.01, alpha = 0, N = 1: the largest compression before the C_R moment (the average "
        "axial load), first-order model at 151 m per v; finite elements 32 per bay.",
        "The paper does not state the finite elements' eps_E; axial inertia, which the "
        "first-order model neglects, grows with it (w = pi v sqrt(eps_E))."};
    fc_page_caption(&pg, lines, 2);
    return fc_page_finish(&pg, svg, title);
}

/* max over the finite element points of v index k, eps index q of
   fo/fe - 1 (signed = 1) or |fo/fe - 1|; *at its m. */
static double fe_dev(const fig14_data *d, int k, int q, int signed_dev, double *at)
{
    double w = signed_dev ? -INFINITY : 0.0;
    for (int j = 0; j < NFE; j++) {
        double r = d->fo[k][j] / d->fe[k][q][j] - 1.0;
        if (!signed_dev)
            r = fabs(r);
        if (r > w) {
            w = r;
            *at = m_fe[j];
        }
    }
    return w;
}

static void book_models(fig_book *b, const fig14_data *d)
{
    double m1 = 0, m2 = 0, m3 = 0, m4 = 0;
    double lo1 = fe_dev(d, 0, 0, 0, &m1), lo2 = fe_dev(d, 0, 1, 0, &m2);
    double from1[NEPS] = {0.0, 0.0}; /* the same from m = 1 on */
    for (int q = 0; q < NEPS; q++)
        for (int j = 0; j < NFE; j++)
            if (m_fe[j] >= 1.0)
                from1[q] = fmax(from1[q], fabs(d->fo[0][j] / d->fe[0][q][j] - 1.0));
    fig_differs(b, "Fig. 14",
                "for low v (v = 1) the nonlinear solutions agree excellently (max |first-order / "
                "finite elements - 1| within 5%)",
                "excellent", lo1 < 0.05 && lo2 < 0.05,
                "only at m = 0.1 and eps_E = 0.01, where a contact lasts about 3 axial transits "
                "(the few_axial_transits warning): the axial inertia the first-order model "
                "neglects; from m = 1 on within 3.3%",
                "%.1f%% (m = %g) at eps_E 0.01, %.1f%% (m = %g) at 0.001; from m = 1 on %.1f%%, "
                "%.1f%%",
                100 * lo1, m1, 100 * lo2, m2, 100 * from1[0], 100 * from1[1]);
    double hi1 = fe_dev(d, 1, 0, 1, &m3), hi2 = fe_dev(d, 1, 1, 1, &m4);
    fig_state(b, "Fig. 14",
              "for v = 10 the first-order solution is as much as 15% higher than the finite "
              "elements (axial inertia): max within 10-20% at eps_E = 0.01, less at 0.001",
              "15%", hi1 > 0.10 && hi1 < 0.20 && hi2 < hi1,
              "+%.1f%% (m = %g) at eps_E = 0.01; +%.1f%% (m = %g) at eps_E = 0.001", 100 * hi1, m3,
              100 * hi2, m4);
    int reduce = 1;
    for (int k = 0; k < NV; k++)
        for (int j = 0; j < NFE; j++)
            if (d->fo_cr[k][j] <= 0.0) {
                double l = vs[k] * sqrt(m_fe[j]);
                reduce &= d->fo[k][j] < l && d->fe[k][0][j] < l && d->fe[k][1][j] < l;
            }
    int last = NFE - 1;
    double l1 = vs[0] * sqrt(m_fe[last]), l10 = vs[1] * sqrt(m_fe[last]);
    reduce &= d->fo[0][last] < 0.5 * l1 && d->fe[0][0][last] < 0.5 * l1;
    reduce &= d->fo[1][last] < 0.5 * l10 && d->fe[1][0][last] < 0.5 * l10;
    fig_state(b, "Fig. 14",
              "both nonlinear solutions predict a reduction of the peak load from the linear one "
              "(below it at every collapse point, under half at m = 1e4)",
              "reduction", reduce,
              "at m = 1e4, v = 1: first-order %.3g, finite elements %.3g, linear %.3g; v = 10: "
              "%.3g, %.3g, %.3g",
              d->fo[0][last], d->fe[0][0][last], l1, d->fo[1][last], d->fe[1][0][last], l10);
}

static void book_limits(fig_book *b, const fig14_data *d)
{
    int i3 = NM - 26, i4 = NM - 1; /* m = 1000 and 1e4 */
    double g[NV], gfe[NV];
    for (int k = 0; k < NV; k++) {
        g[k] = d->peak[k][i4] / d->peak[k][i3] - 1.0;
        gfe[k] = d->fe[k][0][NFE - 1] / d->fe[k][0][NFE - 2] - 1.0;
    }
    fig_state(b, "Fig. 14",
              "as m grows the nonlinear solutions approach ultimate values while the linear one "
              "grows without bound (m = 1000 to 1e4: under 1% against x3.16)",
              "ultimate values",
              fabs(g[0]) < 0.01 && fabs(g[1]) < 0.01 && fabs(gfe[0]) < 0.01 && fabs(gfe[1]) < 0.01,
              "first-order %+.2f%% (v 1), %+.2f%% (v 10); finite elements eps_E 0.01 %+.2f%%, "
              "%+.2f%%",
              100 * g[0], 100 * g[1], 100 * gfe[0], 100 * gfe[1]);
    double pmin = INFINITY, red = 0.0, m_red = 0.0, v_red = 0.0;
    for (int k = 0; k < NV; k++)
        for (int i = 0; i < NM; i++) {
            if (d->cr[k][i] <= 0.0)
                pmin = fmin(pmin, d->peak[k][i]);
            else if (1.0 - d->peak[k][i] / d->lin[k][i] > red) {
                red = 1.0 - d->peak[k][i] / d->lin[k][i];
                m_red = d->ms[i];
                v_red = vs[k];
            }
        }
    fig_state(b, "Fig. 14",
              "the peak load is greater than one: the ultimate dynamic collapse load exceeds the "
              "static Euler load",
              "> 1", pmin > 1.0 && d->hoff[0] > 1.0 && d->hoff[1] > 1.0,
              "smallest first-order primary peak in collapse %.3f; Hoff's ultimate load %.3f (v = "
              "1), %.3f (v = 10)",
              pmin, d->hoff[0], d->hoff[1]);
    fig_state(b, "Fig. 14",
              "no substantial reduction from the linear peak unless m and v lie in the collapse "
              "region (under 10% wherever C_R > 0)",
              "none before collapse", red < 0.10,
              "largest reduction with C_R > 0: %.1f%% (m = %.3g, v = %g)", 100 * red, m_red, v_red);
    double h0 = d->peak[0][i4] / d->hoff[0] - 1.0, h1 = d->peak[1][i4] / d->hoff[1] - 1.0;
    fig_state(b, "Fig. 14",
              "the first-order primary peak approaches Hoff's ultimate load as m -> inf (within "
              "0.1% at m = 1e4)",
              "Hoff's load", fabs(h0) < 1e-3 && fabs(h1) < 1e-3,
              "m = 1e4: %.4f against %.4f (v = 1), %.4f against %.4f (v = 10)", d->peak[0][i4],
              d->hoff[0], d->peak[1][i4], d->hoff[1]);
}

int fig_14(fig_book *b, strbuf *svg)
{
    fig14_data d;
    if (compute(&d) != 0)
        return -1;
    book_models(b, &d);
    book_limits(b, &d);
    return draw(&d, svg,
                "Fig. 14: primary peak load against the mass parameter, v = 1 and 10, e = 0.01");
}
