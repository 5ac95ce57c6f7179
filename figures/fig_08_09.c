/* fig_08_09.c - Figs. 8 and 9: the primary C_R against m for several v,
   e = 0.01, alpha = 0 (Fig. 8) and 0.05 (Fig. 9): first-order curves and
   finite element points (docs/model.md, the first-order model, the finite
   element model and the paper's results). */
#include "curves.h"
#include "fig.h"

#include <math.h>
#include <stdio.h>

#define NV     5
#define NM     97 /* 24 a decade over m in [0.1, 1000] */
#define NFE    5  /* finite element points per v */
#define M_LO   0.1
#define M_HI   1000.0
#define EPS_FE 1e-3 /* the finite elements' Euler strain */

static const double vs[NV] = {0.1, 0.3, 1.0, 3.0, 10.0};

/* One v: the first-order curve, its crossings, the finite element points. */
typedef struct {
    double cr[NM];
    double m98, m0; /* first crossings of 0.98 (down) and 0 */
    double m_fe[NFE], cr_fe[NFE], cr_fo[NFE], lift_fo[NFE];
} v_curve;

typedef struct {
    const char *fig, *name;
    double alpha;
    double ms[NM];
    v_curve c[NV];
} cr_m_fig;

/* The finite element points: NFE values of m, log-spaced over where C_R
   falls (from just below 1 to -0.5), padded by half a decade. */
static void fe_masses(const cr_m_fig *f, const v_curve *c, double *m)
{
    double a = M_LO, b = M_HI;
    for (int i = 0; i < NM; i++)
        if (c->cr[i] >= 0.995)
            a = f->ms[i];
    for (int i = NM - 1; i >= 0; i--)
        if (c->cr[i] <= -0.5)
            b = f->ms[i];
    a = fmax(M_LO, a / 1.5);
    b = fmin(M_HI, fmax(b * 1.5, 10.0 * a));
    fc_logspace(a, b, NFE, m);
}

static int compute_v(cr_m_fig *f, int k)
{
    v_curve *c = &f->c[k];
    ci_params base = fig_params(1.0, vs[k], 0.01, f->alpha, 0.0);
    ci_sweep_point pt[NM];
    if (fc_sweep(&base, CI_VARY_M, f->ms, NM, pt) != 0)
        return -1;
    fc_cr_of(pt, NM, c->cr);
    int at = 0;
    fc_cross_up(f->ms, c->cr, NM, CI_CR_LINEAR, 0, &at);
    if (c->cr[0] >= CI_CR_LINEAR)
        at = 0;
    c->m98 = fc_cross_down(f->ms, c->cr, NM, CI_CR_LINEAR, at, NULL);
    c->m0 = fc_cross_down(f->ms, c->cr, NM, 0.0, 0, NULL);
    fe_masses(f, c, c->m_fe);
    for (int j = 0; j < NFE; j++) {
        ci_params p = fig_params(c->m_fe[j], vs[k], 0.01, f->alpha, EPS_FE);
        if (fc_cr(CI_MODEL_FE, &p, 0, &c->cr_fe[j], NULL) != 0 ||
            fc_cr(CI_MODEL_FIRST_ORDER, &p, 0, &c->cr_fo[j], NULL) != 0 ||
            fc_cr(CI_MODEL_FIRST_ORDER, &p, 1, &c->lift_fo[j], NULL) != 0)
            return -1;
    }
    return 0;
}

static int draw(const cr_m_fig *f, strbuf *svg, const char *title)
{
    fc_page pg;
    fc_page_start(&pg, 680, title);
    plot_area a = {0, 0, 0, 0, M_LO, M_HI, -1.0, 1.05, PLOT_LOG, PLOT_LINEAR, 0};
    fc_page_place(&pg, 330, &a);
    fc_area_open(&pg, &a);
    plot_style grid = {"#888", 1.0, "5 4"};
    plot_hline(&pg.body, &a, CI_CR_LINEAR, grid);
    plot_hline(&pg.body, &a, 0.0, grid);
    for (int k = 0; k < NV; k++) {
        plot_style s = {plot_colour(k), 1.8, NULL};
        plot_line(&pg.body, &a, f->ms, f->c[k].cr, NM, s);
        plot_markers(&pg.body, &a, f->c[k].m_fe, f->c[k].lift_fo, NFE, PLOT_MARK_CROSS, "#000");
        plot_markers(&pg.body, &a, f->c[k].m_fe, f->c[k].cr_fe, NFE, PLOT_MARK_CIRCLE,
                     plot_colour(k));
    }
    fc_area_close(&pg, &a, "mass parameter m", "primary coefficient of restitution C_R");
    char lab[NV][32];
    plot_key keys[NV + 3];
    for (int k = 0; k < NV; k++) {
        snprintf(lab[k], sizeof lab[k], "v = %g", vs[k]);
        keys[k] = (plot_key){lab[k], {plot_colour(k), 1.8, NULL}, PLOT_MARK_NONE, NULL};
    }
    keys[NV] = (plot_key){"finite elements", {NULL, 0, NULL}, PLOT_MARK_CIRCLE, NULL};
    keys[NV + 1] =
        (plot_key){"first-order lift-off velocity", {NULL, 0, NULL}, PLOT_MARK_CROSS, NULL};
    keys[NV + 2] = (plot_key){"C_R = 0.98 and C_R = 0", grid, PLOT_MARK_NONE, NULL};
    fc_page_legend(&pg, keys, NV + 3);
    char l0[200];
    snprintf(l0, sizeof l0, "e = 0.01, alpha = %g, N = 1.  Lines: first-order model, %d m per v.",
             f->alpha, NM);
    const char *lines[] = {
        l0,
        "Circles: corotational finite elements, eps_E = 0.001, 32 elements per bay (C_R at "
        "lift-off of the wall node), five m per v where C_R falls.  At large m the "
        "first-order C_R (P1 back to zero) can lie far below the lift-off velocity, which "
        "the finite element C_R follows.",
        "C_R >= 0.98: linear region; 0 < C_R < 0.98: transition; C_R <= 0: collapse."};
    fc_page_caption(&pg, lines, 3);
    return fc_page_finish(&pg, svg, title);
}

/* The statements of Figs. 8 and 9. */
static void book(fig_book *b, const cr_m_fig *f)
{
    char t[128];
    int len = 0, ok = 1;
    for (int k = 0; k < NV; k++) {
        const v_curve *c = &f->c[k];
        int reach = 0;
        for (int i = 0; i < NM; i++)
            reach |= c->cr[i] >= CI_CR_LINEAR;
        ok &= isfinite(c->m0) && (!reach || isfinite(c->m98)) && (f->alpha > 0.0 || reach);
        len += snprintf(t + len, sizeof t - (size_t)len, "%sv %g: %.3g/%.3g", k ? "; " : "", vs[k],
                        c->m98, c->m0);
        if (len >= (int)sizeof t)
            len = (int)sizeof t - 1;
    }
    fig_state(b, f->fig,
              f->alpha == 0.0
                  ? "C_R against m shows two critical values, 0.98 (linear/transition) and 0 "
                    "(collapse): every curve crosses both (m at 0.98 / at 0)"
                  : "C_R against m shows two critical values, 0.98 and 0: every curve crosses 0, "
                    "and 0.98 where it reaches it (m at 0.98 / at 0; nan: C_R never >= 0.98)",
              "both levels crossed", ok, "%s", t);
    double d_lo = 0.0, d_lo_cr = 0.0, d_hi = 0.0, m_hi = 0.0, v_hi = 0.0, m_lo = 0.0, v_lo = 0.0;
    int n_lo = 0;
    for (int k = 0; k < NV; k++)
        for (int j = 0; j < NFE; j++) {
            const v_curve *c = &f->c[k];
            double d = fabs(c->cr_fe[j] - c->lift_fo[j]), dc = fabs(c->cr_fe[j] - c->cr_fo[j]);
            if (vs[k] <= 3.0 && c->m_fe[j] <= 30.0) {
                if (d > d_lo) {
                    d_lo = d;
                    m_lo = c->m_fe[j];
                    v_lo = vs[k];
                }
                d_lo_cr = fmax(d_lo_cr, dc);
                n_lo++;
            } else if (d > d_hi) {
                d_hi = d;
                m_hi = c->m_fe[j];
                v_hi = vs[k];
            }
        }
    fig_differs(
        b, f->fig,
        "first-order and finite element C_R agree very well (max |dC_R| at the finite "
        "element points with v <= 3 and m <= 30 within 0.03)",
        "very good", d_lo <= 0.03,
        "at alpha = 0.05 the largest difference, 0.0302 at m = 23.7, v = 0.3, is one of the "
        "models: the finite element C_R is 0.782 at 16, 32 and 64 el/bay and 0.781 at "
        "eps_E = 1e-4 (neither the mesh nor axial inertia), the first-order lift-off "
        "velocity 0.812",
        "%.4f (m = %.3g, v = %g) against the first-order lift-off velocity, %.3f against its "
        "C_R; %d points",
        d_lo, m_lo, v_lo, d_lo_cr, n_lo);
    fig_state(b, f->fig,
              "the first-order model may lose validity at high v or m (max |dC_R| at v = 10 or "
              "m > 30 over twice that at v <= 3, m <= 30)",
              "larger at high v or m", d_hi > 2.0 * d_lo,
              "%.3f (at m = %.3g, v = %g) against %.3f; first-order lift-off velocity", d_hi, m_hi,
              v_hi, d_lo);
}

static int make(fig_book *b, strbuf *svg, const char *fig, double alpha, const char *title)
{
    cr_m_fig f;
    f.fig = fig;
    f.alpha = alpha;
    fc_logspace(M_LO, M_HI, NM, f.ms);
    for (int k = 0; k < NV; k++)
        if (compute_v(&f, k) != 0)
            return -1;
    book(b, &f);
    return draw(&f, svg, title);
}

int fig_08(fig_book *b, strbuf *svg)
{
    return make(b, svg, "Fig. 8", 0.0,
                "Fig. 8: primary C_R against the mass parameter, alpha = 0, e = 0.01");
}

int fig_09(fig_book *b, strbuf *svg)
{
    return make(b, svg, "Fig. 9", 0.05,
                "Fig. 9: primary C_R against the mass parameter, alpha = 0.05, e = 0.01");
}
