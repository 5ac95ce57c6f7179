/* fig_03.c - Fig. 3: the drop test on a clamped column (docs/model.md, the
 * finite element model, its last paragraph: a free mass strikes a resting
 * column whose far end is fixed; options.fe_scene 2, clamped base), the
 * axial strain while the mass is in contact.  The paper sets its finite
 * element midpoint strain beside test data (its ref. 22) that is not
 * available here: the figure shows the computation only and says so.
 *
 * The finite element history has no midpoint strain series: P is the mean
 * element axial force over P_E and P1 the contact force on the top over
 * P_E (core/fe_solve.h), so the figure plots the mean axial strain -P eps_E
 * and the strain at the struck end -P1 eps_E (compression positive).  With
 * the mass m/(pi^2 eps_E) = 304 times the column's, a contact lasts about
 * 55 axial transits and the strain is nearly uniform along the column; the
 * midpoint strain differs from the mean by the axial-wave ripple, which the
 * end strain shows at its largest.
 *
 * The statement booked is the paper's reason for the comparison: apart from
 * the clamped base the drop test and the paper's scene (a pinned column
 * striking the wall) are very similar while mass and column end are in
 * contact.  The parameters are in the linear region, where that holds; in
 * the transition region the clamped column (about twice the Euler load of
 * the pinned one) stays linear while the pinned one does not (at m = 6,
 * v = 1 the contacts last 7.70 and 6.33). */
#include "fig.h"

#include "panels.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FIG    "Fig. 3"
#define EPS_E  1e-3
#define FE_EL  8
#define N_HIST 1001
#define MICRO  1e6

static ci_status scene_solve(const ci_params *p, int scene, ci_result *r)
{
    ci_options o;
    fig_options(&o, N_HIST, 0.0, FE_EL);
    o.fe_scene = scene; /* the one option fig_solve does not take */
    memset(r, 0, sizeof *r);
    return ci_solve(CI_MODEL_FE, p, &o, r, NULL);
}

/* The strain series of the figure, microstrain, compression positive. */
typedef struct {
    double *drop_mean, *drop_end, *wall_mean, *lin_tau, *lin;
    int n_lin;
} strains;

static void strains_free(strains *s)
{
    free(s->drop_mean);
    free(s->drop_end);
    free(s->wall_mean);
    free(s->lin_tau);
    free(s->lin);
}

static int strains_fill(strains *s, const ci_params *p, const ci_result *drop,
                        const ci_result *wall, double tau_hi)
{
    const double vm = p->v * sqrt(p->m);
    s->n_lin = 401;
    s->drop_mean = malloc((size_t)drop->n_hist * sizeof(double));
    s->drop_end = malloc((size_t)drop->n_hist * sizeof(double));
    s->wall_mean = malloc((size_t)wall->n_hist * sizeof(double));
    s->lin_tau = malloc((size_t)s->n_lin * sizeof(double));
    s->lin = malloc((size_t)s->n_lin * sizeof(double));
    if (!s->drop_mean || !s->drop_end || !s->wall_mean || !s->lin_tau || !s->lin)
        return -1;
    for (int i = 0; i < drop->n_hist; i++) {
        s->drop_mean[i] = -drop->h_P[i] * p->eps_E * MICRO;
        s->drop_end[i] = drop->h_contact[i] ? -drop->h_P1[i] * p->eps_E * MICRO : NAN;
    }
    for (int i = 0; i < wall->n_hist; i++)
        s->wall_mean[i] = -wall->h_P[i] * p->eps_E * MICRO;
    for (int i = 0; i < s->n_lin; i++) { /* the linear solution: P = u0 in contact */
        double t = tau_hi * i / (s->n_lin - 1);
        s->lin_tau[i] = t;
        s->lin[i] = t < PANEL_PI * vm ? vm * sin(t / vm) * p->eps_E * MICRO : 0.0;
    }
    return 0;
}

/* The largest gap between the two scenes' mean strains over the drop
   test's contact, relative to its peak strain. */
static double strain_gap(const ci_result *drop, const ci_result *wall, const strains *s)
{
    double g = 0.0, peak = 0.0, end = drop->contacts[0].end;
    for (int i = 0; i < drop->n_hist && drop->h_tau[i] <= end; i++) {
        double w = panels_at(wall->h_tau, s->wall_mean, wall->n_hist, drop->h_tau[i]);
        g = fmax(g, fabs(s->drop_mean[i] - w));
        peak = fmax(peak, fabs(s->drop_mean[i]));
    }
    return peak > 0.0 ? g / peak : NAN;
}

static void statement(fig_book *b, const ci_result *drop, const ci_result *wall, const strains *s)
{
    const double c0 = drop->contacts[0].end, c1 = wall->contacts[0].end;
    const double p0 = drop->peak_load_primary, p1 = wall->peak_load_primary;
    const double gap = strain_gap(drop, wall, s);
    fig_state(b, FIG,
              "apart from the clamped base the drop test and the paper's scene are very similar "
              "while the mass and the column end are in contact (why the paper compares them)",
              "very similar",
              fabs(c0 / c1 - 1.0) < 0.01 && fabs(p0 / p1 - 1.0) < 0.01 && gap < 0.05,
              "contact %.3f vs %.3f, peak %.4f vs %.4f, mean strain %.1f%% apart (need 1%%, 1%%, "
              "5%%)",
              c0, c1, p0, p1, 100.0 * gap);
}

static void draw(strbuf *svg, const ci_params *p, const ci_result *drop, const ci_result *wall,
                 const strains *s, double tau_hi)
{
    const plot_style st_mean = {plot_colour(0), 2.0, NULL}, st_end = {"#9ecae1", 0.8, NULL};
    const plot_style st_wall = {plot_colour(1), 1.3, "6 3"}, st_lin = {"#555", 1.2, "2 3"};
    const panel_curve c[] = {{drop->h_tau, s->drop_end, drop->n_hist, st_end},
                             {s->lin_tau, s->lin, s->n_lin, st_lin},
                             {wall->h_tau, s->wall_mean, wall->n_hist, st_wall},
                             {drop->h_tau, s->drop_mean, drop->n_hist, st_mean}};
    const double vx[] = {drop->contacts[0].end};
    const panel_def d = {"axial strain against tau, the mass in contact shaded",
                         "tau",
                         "axial strain (1e-6, compression > 0)",
                         0.0,
                         tau_hi,
                         c,
                         4,
                         drop->contacts,
                         1,
                         PANEL_CONTACT_FILL,
                         vx,
                         1};
    const plot_key k[] = {
        {"drop test, clamped base: mean axial strain -P eps_E", st_mean, PLOT_MARK_NONE, NULL},
        {"drop test: strain at the struck end, -P1 eps_E", st_end, PLOT_MARK_NONE, NULL},
        {"the paper's scene (pinned column on the wall): mean strain", st_wall, PLOT_MARK_NONE,
         NULL},
        {"linear solution", st_lin, PLOT_MARK_NONE, NULL},
        {"mass in contact (drop test)", {NULL, 0.0, NULL}, PLOT_MARK_NONE, PANEL_CONTACT_FILL}};
    char l1[400], l3[400];
    snprintf(
        l1, sizeof l1,
        "Finite elements (%d per bay, the drop-test scene of docs/model.md, the finite element "
        "model): a free mass strikes the top of a resting column whose base is clamped; m = "
        "%g, v = %g, e = %g, alpha = 0, N = 1, eps_E = %g (mass %.0f times the column's). "
        "Contact ends at tau = %.3f (dotted line), C_R %.4f.",
        FE_EL, p->m, p->v, p->e, p->eps_E, p->m / (PANEL_PI * PANEL_PI * p->eps_E),
        drop->contacts[0].end, drop->cr_raw);
    const char *l2 =
        "The paper sets its finite element midpoint axial strain beside test data (its "
        "ref. 22) over the contact. That test data is not available here: the figure "
        "shows the computation only, not a comparison with the test.";
    snprintf(l3, sizeof l3,
             "Plotted: the mean axial strain of the elements (the finite element history holds no "
             "midpoint series; with about sqrt(m)/sqrt(eps_E) = %.0f axial transits per contact "
             "the strain is nearly uniform along the column and the midpoint strain differs from "
             "the mean by the axial-wave ripple, at its largest in the struck-end strain).",
             sqrt(p->m / p->eps_E));
    const char *const cap[] = {l1, l2, l3};
    const panel_layout lay = {
        820.0, 300.0, "Fig. 3  Drop test on a clamped column: axial strain while in contact",
        &d,    1,     1,
        k,     5,     cap,
        3};
    panels_draw(svg, &lay);
}

int fig_03(fig_book *b, strbuf *svg)
{
    ci_params p = fig_params(3.0, 1.0, 0.01, 0.0, EPS_E);
    ci_result drop, wall;
    if (scene_solve(&p, 2, &drop) != CI_OK)
        return -1;
    if (scene_solve(&p, 0, &wall) != CI_OK || drop.n_contacts < 1 || wall.n_contacts < 1 ||
        drop.n_hist < 2 || wall.n_hist < 2) {
        ci_result_free(&drop);
        ci_result_free(&wall);
        return -1;
    }
    const double tau_hi = 1.05 * drop.contacts[0].end;
    strains s = {NULL, NULL, NULL, NULL, NULL, 0};
    int rc = strains_fill(&s, &p, &drop, &wall, tau_hi);
    if (rc == 0) {
        statement(b, &drop, &wall, &s);
        draw(svg, &p, &drop, &wall, &s, tau_hi);
    }
    strains_free(&s);
    ci_result_free(&drop);
    ci_result_free(&wall);
    return rc;
}
