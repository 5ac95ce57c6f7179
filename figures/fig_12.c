/* fig_12.c - Fig. 12: the primary C_R against v for alpha from 0 to 0.05,
   m = 10, e = 0 (with alpha = 0.05, e = 0.01 beside it: the paper's
   comparison with Fig. 9); docs/model.md, the first-order model and the
   paper's results. */
#include "curves.h"
#include "fig.h"

#include <math.h>
#include <stdio.h>

#define NA   5
#define NVS  150 /* v = 0.01 ... 1.5 */
#define MASS 10.0

static const double alphas[NA] = {0.0, 0.01, 0.02, 0.03, 0.05};

typedef struct {
    double v[NVS];
    double cr[NA + 1][NVS]; /* [NA]: alpha = 0.05, e = 0.01 */
    double v98[NA + 1], v0[NA + 1];
} fig12_data;

static int compute(fig12_data *d)
{
    for (int i = 0; i < NVS; i++)
        d->v[i] = 0.01 * (i + 1);
    for (int k = 0; k <= NA; k++) {
        ci_params base = fig_params(MASS, 1.0, k < NA ? 0.0 : 0.01, k < NA ? alphas[k] : 0.05, 0.0);
        ci_sweep_point pt[NVS];
        if (fc_sweep(&base, CI_VARY_V, d->v, NVS, pt) != 0)
            return -1;
        fc_cr_of(pt, NVS, d->cr[k]);
        d->v98[k] = fc_cross_down(d->v, d->cr[k], NVS, CI_CR_LINEAR, 0, NULL);
        d->v0[k] = fc_cross_down(d->v, d->cr[k], NVS, 0.0, 0, NULL);
    }
    return 0;
}

static int draw(const fig12_data *d, strbuf *svg, const char *title)
{
    fc_page pg;
    fc_page_start(&pg, 680, title);
    plot_area a = {0, 0, 0, 0, 0.0, 1.5, -1.0, 1.05, PLOT_LINEAR, PLOT_LINEAR, 0};
    fc_page_place(&pg, 330, &a);
    fc_area_open(&pg, &a);
    plot_style grid = {"#888", 1.0, "5 4"};
    plot_hline(&pg.body, &a, CI_CR_LINEAR, grid);
    plot_hline(&pg.body, &a, 0.0, grid);
    for (int k = 0; k < NA; k++)
        plot_line(&pg.body, &a, d->v, d->cr[k], NVS, (plot_style){plot_colour(k), 1.8, NULL});
    plot_style e1 = {plot_colour(NA - 1), 1.6, "6 3"};
    plot_line(&pg.body, &a, d->v, d->cr[NA], NVS, e1);
    fc_area_close(&pg, &a, "velocity parameter v", "primary coefficient of restitution C_R");
    char lab[NA][32];
    plot_key keys[NA + 2];
    for (int k = 0; k < NA; k++) {
        snprintf(lab[k], sizeof lab[k], "alpha = %g", alphas[k]);
        keys[k] = (plot_key){lab[k], {plot_colour(k), 1.8, NULL}, PLOT_MARK_NONE, NULL};
    }
    keys[NA] = (plot_key){"alpha = 0.05, e = 0.01 (Fig. 9's case)", e1, PLOT_MARK_NONE, NULL};
    keys[NA + 1] = (plot_key){"C_R = 0.98 and C_R = 0", grid, PLOT_MARK_NONE, NULL};
    fc_page_legend(&pg, keys, NA + 2);
    const char *lines[] = {"m = 10, e = 0 (dashed: e = 0.01), N = 1: the first-order model, v "
                           "from 0.01 to 1.5 in steps of 0.01.",
                           "With e = alpha = 0 the column stays straight: C_R = 1, the linear "
                           "answer."};
    fc_page_caption(&pg, lines, 2);
    return fc_page_finish(&pg, svg, title);
}

static void book(fig_book *b, const fig12_data *d)
{
    double dev = 0.0;
    for (int i = 0; i < NVS; i++)
        dev = fmax(dev, fabs(d->cr[0][i] - 1.0));
    fig_state(b, "Fig. 12",
              "when both e and alpha are zero only the linear solution (C_R = 1) "
              "is possible",
              "C_R = 1", dev < 1e-4, "max |C_R - 1| = %.1e over v in [0.01, 1.5]", dev);
    int i06 = 59; /* v = 0.6 */
    double drop = d->cr[0][i06] - d->cr[1][i06];
    fig_state(b, "Fig. 12",
              "the response is very sensitive to alpha even for very small alpha (alpha = 0 to "
              "0.01 moves C_R by over 0.2 at v = 0.6, and alpha = 0.01 collapses)",
              "very sensitive", drop > 0.2 && isfinite(d->v0[1]),
              "C_R(v = 0.6) = %.3f, %.3f, %.3f, %.3f, %.3f for alpha = 0 ... 0.05; C_R = 0 at v "
              "= %.3f (alpha 0.01)",
              d->cr[0][i06], d->cr[1][i06], d->cr[2][i06], d->cr[3][i06], d->cr[4][i06], d->v0[1]);
    double s1 = (d->v0[1] - d->v0[2]) / 0.01, s2 = (d->v0[3] - d->v0[4]) / 0.02;
    fig_state(b, "Fig. 12",
              "as alpha increases the response becomes less sensitive to alpha (the collapse "
              "velocity moves less per unit alpha)",
              "less sensitive", s1 > s2,
              "dv(C_R = 0)/dalpha: %.2f over 0.01-0.02, %.2f over 0.03-0.05 (v0 %.3f %.3f %.3f "
              "%.3f)",
              -s1, -s2, d->v0[1], d->v0[2], d->v0[3], d->v0[4]);
    double dmax = 0.0;
    for (int i = 0; i < NVS; i++)
        dmax = fmax(dmax, fabs(d->cr[NA][i] - d->cr[NA - 1][i]));
    double r0 = d->v0[NA] / d->v0[NA - 1] - 1.0, r98 = d->v98[NA] / d->v98[NA - 1] - 1.0;
    fig_state(b, "Fig. 12",
              "Fig. 12 (alpha 0.05, e 0, m 10) against Fig. 9 (alpha 0.05, e 0.01, m 10): e "
              "has little effect when alpha = 0.05 (C_R = 0.98 and 0 velocities within 10%)",
              "little effect", fabs(r0) < 0.1 && fabs(r98) < 0.1,
              "e 0 / 0.01: v(0.98) %.3f / %.3f (%+.1f%%), v(0) %.3f / %.3f (%+.1f%%); max |dC_R| "
              "%.3f",
              d->v98[NA - 1], d->v98[NA], 100 * r98, d->v0[NA - 1], d->v0[NA], 100 * r0, dmax);
}

int fig_12(fig_book *b, strbuf *svg)
{
    fig12_data d;
    if (compute(&d) != 0)
        return -1;
    book(b, &d);
    return draw(&d, svg, "Fig. 12: primary C_R against v for alpha from 0 to 0.05, m = 10, e = 0");
}
