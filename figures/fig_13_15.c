/* fig_13_15.c - Figs. 13 and 15: the first-order model against the finite
 * elements (docs/model.md, the finite element model), v = 1, e = 0.01,
 * alpha = 0, eps_E = 1e-3, 8 elements: u0, u0', f and P against tau, the
 * linear solution dashed.  Fig. 13 in the transition region (m = 6),
 * Fig. 15 in the collapse region at m = 15: the paper's caption says 14,
 * but its linear deformation phase 6.1 and contact 12.2 are (pi/2) v sqrt(m)
 * and pi v sqrt(m) at m = 15, not at 14 (5.9 and 11.8; docs/model.md, the
 * paper's results). */
#include "fig.h"

#include "panels.h"

#include <math.h>
#include <stdio.h>

#define EPS_E  1e-3
#define FE_EL  8
#define N_HIST 1001

/* The three solves of a comparison figure. */
typedef struct {
    ci_result fo, fe, lin;
} compare_runs;

static void runs_free(compare_runs *c)
{
    ci_result_free(&c->fo);
    ci_result_free(&c->fe);
    ci_result_free(&c->lin);
}

static int runs_solve(compare_runs *c, double m, double tau_hi)
{
    ci_params p = fig_params(m, 1.0, 0.01, 0.0, EPS_E);
    int ok = fig_solve(CI_MODEL_FIRST_ORDER, &p, N_HIST, tau_hi, 0, &c->fo) == CI_OK;
    ok &= fig_solve(CI_MODEL_FE, &p, N_HIST, tau_hi, FE_EL, &c->fe) == CI_OK;
    ok &= fig_solve(CI_MODEL_LINEAR, &p, N_HIST, tau_hi, 0, &c->lin) == CI_OK;
    /* every history drawn and every contact read below */
    ok &= c->fo.n_contacts > 0 && c->fe.n_contacts > 0 && c->lin.n_contacts > 0;
    return ok ? 0 : -1;
}

/* The largest |a - b| of the two histories' series over [t0, t1] (on a's
   samples, b interpolated). */
static double max_gap(const ci_result *a, const double *ya, const ci_result *b, const double *yb,
                      double t0, double t1)
{
    double g = 0.0;
    for (int i = 0; i < a->n_hist; i++)
        if (a->h_tau[i] >= t0 && a->h_tau[i] <= t1)
            g = fmax(g, fabs(ya[i] - panels_at(b->h_tau, yb, b->n_hist, a->h_tau[i])));
    return g;
}

/* The root mean square of the finite element P over [t0, t1], and of its
   difference from the first-order P there (rms_diff). */
static double rms_P(const compare_runs *c, double t0, double t1, double *rms_diff)
{
    double s = 0.0, sd = 0.0;
    int n = 0;
    for (int i = 0; i < c->fe.n_hist; i++) {
        double t = c->fe.h_tau[i];
        if (t < t0 || t > t1)
            continue;
        double d = c->fe.h_P[i] - panels_at(c->fo.h_tau, c->fo.h_P, c->fo.n_hist, t);
        s += c->fe.h_P[i] * c->fe.h_P[i];
        sd += d * d;
        n++;
    }
    *rms_diff = n ? sqrt(sd / n) : NAN;
    return n ? sqrt(s / n) : NAN;
}

static void fig13_agreement(fig_book *b, const compare_runs *c)
{
    const ci_result *fo = &c->fo, *fe = &c->fe;
    const char *F = "Fig. 13";
    fig_state(b, F,
              "first-order and finite elements: agreement excellent (C_R; a finite element C_R "
              "compares with the first-order lift-off velocity, docs/model.md)",
              "excellent", fe->cr_found && fabs(fe->cr_raw - fo->cr_liftoff) < 0.01,
              "FE %.4f, first-order lift-off %.4f (C_R from P1 %.4f): %+.4f (within 0.01)",
              fe->cr_raw, fo->cr_liftoff, fo->cr_raw, fe->cr_raw - fo->cr_liftoff);
    fig_state(b, F, "agreement excellent: the deformation phase", "excellent",
              fe->deformation_found && fabs(fe->tau_deformation / fo->tau_deformation - 1) < 0.01,
              "FE %.4f, first-order %.4f (within 1%%)", fe->tau_deformation, fo->tau_deformation);
    fig_state(b, F, "agreement excellent: the primary peak load", "excellent",
              fabs(fe->peak_load_primary / fo->peak_load_primary - 1) < 0.01,
              "FE %.4f, first-order %.4f (within 1%%)", fe->peak_load_primary,
              fo->peak_load_primary);
    const double T = fo->tau_liftoff;
    const double du = max_gap(fe, fe->h_u0, fo, fo->h_u0, 0.0, T);
    const double dv = max_gap(fe, fe->h_du0, fo, fo->h_du0, 0.0, T);
    fig_state(b, F, "agreement excellent: the mass motion through the primary contact", "excellent",
              du < 0.01 && dv < 0.01,
              "max |u0 FE - FO| %.4f, max |u0' FE - FO| %.4f over tau 0 to %.3f (within 0.01)", du,
              dv, T);
    fig_state(b, F, "both in the transition region", "transition",
              fo->region == CI_REGION_TRANSITION && fe->region == CI_REGION_TRANSITION,
              "FE %s, first-order %s", ci_region_name(fe->region), ci_region_name(fo->region));
}

static void fig13_waves(fig_book *b, const compare_runs *c)
{
    /* after the primary rebound: the first-order P is 0 until its next
       contact; the finite element P carries the axial waves */
    const ci_result *fo = &c->fo, *fe = &c->fe;
    const double t0 = fe->contacts[0].end, t1 = fo->n_contacts > 1 ? fo->contacts[1].start : t0;
    double d_after, d_contact;
    const double w = rms_P(c, t0, t1, &d_after);
    rms_P(c, 0.0, fmin(t0, fo->tau_liftoff), &d_contact);
    fig_state(b, "Fig. 13",
              "the axial wave motion dominates the finite element P after rebound (axial inertia "
              "is neglected in the first-order model)",
              "axial waves", t1 > t0 && w > 0.01 && w > 3.0 * d_contact,
              "rms FE P %.4f over tau %.2f-%.2f (first-order P = 0), rms(FE - FO) %.4f in the "
              "primary contact (need > 0.01, > 3x)",
              w, t0, t1, d_contact);
}

/* The mass velocity at the end of each contact of r (its lift-offs), as
   text. */
static void liftoff_velocities(const ci_result *r, char *out, size_t cap)
{
    int n = r->n_contacts < CI_MAX_CONTACTS ? r->n_contacts : CI_MAX_CONTACTS;
    size_t used = 0;
    out[0] = 0;
    for (int i = 0; i < n && used + 16 < cap; i++)
        used += (size_t)snprintf(out + used, cap - used, "%s%.2f", i ? " " : "",
                                 panels_at(r->h_tau, r->h_du0, r->n_hist, r->contacts[i].end));
}

static void fig15_phases(fig_book *b, const compare_runs *c)
{
    const ci_result *fo = &c->fo, *fe = &c->fe;
    const char *F = "Fig. 15";
    const double td15 = 0.5 * PANEL_PI * sqrt(15.0), td14 = 0.5 * PANEL_PI * sqrt(14.0);
    fig_state(b, F,
              "collapse region: the primary C_R is negative (the mass still moving "
              "towards the wall)",
              "negative", fo->cr_raw < 0.0 && fe->cr_found && fe->cr_raw < 0.0,
              "first-order %.4f, FE %.4f (%s, %s)", fo->cr_raw, fe->cr_raw,
              ci_region_name(fo->region), ci_region_name(fe->region));
    fig_state(b, F, "both analyses: the deformation phase about 8.3", "about 8.3",
              fabs(fo->tau_deformation - 8.3) < 0.05 && fe->deformation_found &&
                  fabs(fe->tau_deformation - 8.3) < 0.05,
              "first-order %.4f, FE %.4f (rounding to 8.3: within 0.05)", fo->tau_deformation,
              fe->tau_deformation);
    fig_state(b, F,
              "the linear deformation phase is 6.1 (the caption's m = 14 does not fit it; m = 15 "
              "does)",
              "6.1", fabs(td15 - 6.1) < 0.05 && fabs(td14 - 6.1) >= 0.05,
              "(pi/2) v sqrt(m) = %.4f at m = 15, %.4f at m = 14; the linear solve %.4f", td15,
              td14, c->lin.tau_deformation);
    char v_fo[128], v_fe[128];
    liftoff_velocities(fo, v_fo, sizeof v_fo);
    liftoff_velocities(fe, v_fe, sizeof v_fe);
    fig_state(b, F, "both analyses reveal a sequence of small rebounds (plateaus in u0)", "several",
              fo->rebounds >= 3 && fe->rebounds >= 3,
              "rebounds: first-order %d (u0' at lift-off %s), FE %d (%s)", fo->rebounds, v_fo,
              fe->rebounds, v_fe);
}

static void fig15_contact(fig_book *b, const compare_runs *c)
{
    const ci_result *fo = &c->fo, *fe = &c->fe;
    const char *F = "Fig. 15";
    const double tc15 = PANEL_PI * sqrt(15.0), tc14 = PANEL_PI * sqrt(14.0);
    fig_state(b, F, "the linear contact lasts 12.2 (the caption's m = 14 does not fit it)", "12.2",
              fabs(tc15 - 12.2) < 0.05 && fabs(tc14 - 12.2) >= 0.05,
              "pi v sqrt(m) = %.4f at m = 15, %.4f at m = 14; the linear solve %.4f", tc15, tc14,
              c->lin.contacts[0].end);
    const char *why =
        "every integrator of the first-order model gives 16.69 (rk4, paper, explicit, "
        "adaptive); the finite element value moves with the mesh (15.90 at 8 el/bay, "
        "15.22 at 16); m = 14 gives 16.08 (first-order) and 13.51 (finite elements, 8 el/bay; "
        "16.17 when the run is taken on to tau = 22: their late response is not converged)";
    fig_differs(b, F, "the duration of contact is about 18.0 (first-order)", "about 18.0",
                fo->separated == 1 && fabs(fo->tau_separation - 18.0) < 0.5, why,
                "%.3f (last lift-off, separation %s)", fo->tau_separation,
                fo->separated == 1 ? "proven" : "not proven");
    fig_differs(b, F, "the duration of contact is about 18.0 (finite elements)", "about 18.0",
                fabs(fe->tau_separation - 18.0) < 0.5, why,
                "%.3f (last lift-off, separation judged from the motion)", fe->tau_separation);
}

static int compare_draw(strbuf *svg, const compare_runs *c, const char *title, double tau_hi,
                        const char *const *cap)
{
    static const panel_kind kinds[] = {PANEL_U0, PANEL_DU0, PANEL_F, PANEL_P};
    const panel_series s[] = {{&c->fo, "first-order", {plot_colour(0), 2.6, NULL}},
                              {&c->fe, "finite elements (8 per bay)", {plot_colour(1), 1.0, NULL}},
                              {&c->lin, "linear", {"#555", 1.3, "6 4"}}};
    panel_history h = {title, kinds, 4,   tau_hi, s, 3, 0, "in contact (first-order)",
                       NULL,  0,     cap, 3};
    return panels_history(svg, &h);
}

static void caption_runs(char *out, size_t cap, const compare_runs *c)
{
    snprintf(out, cap,
             "C_R: first-order %.4f (lift-off velocity %.4f), FE %.4f; deformation phase: "
             "first-order %.3f, FE %.3f, linear %.3f; last lift-off: first-order %.3f, FE %.3f, "
             "linear %.3f; rebounds: first-order %d, FE %d; primary peak load: first-order %.4f, "
             "FE %.4f, linear %.4f.",
             c->fo.cr_raw, c->fo.cr_liftoff, c->fe.cr_raw, c->fo.tau_deformation,
             c->fe.tau_deformation, c->lin.tau_deformation, c->fo.tau_separation,
             c->fe.tau_separation, c->lin.tau_separation, c->fo.rebounds, c->fe.rebounds,
             c->fo.peak_load_primary, c->fe.peak_load_primary, c->lin.peak_load_primary);
}

static const char common_caption[] =
    "v = 1.0, e = 0.01, alpha = 0.0, N = 1, eps_E = 1e-3 (for the finite elements; axial-wave "
    "parameter w = pi v sqrt(eps_E) = 0.099). Blue: the first-order model (rk4, default "
    "options), its contact intervals shaded; red: corotational finite elements, 8 per bay "
    "(P the mean element axial force); dashed: the linear solution (docs/model.md).";

int fig_13(fig_book *b, strbuf *svg)
{
    compare_runs c = {{0}, {0}, {0}};
    if (runs_solve(&c, 6.0, 14.0) != 0) {
        runs_free(&c);
        return -1;
    }
    fig13_agreement(b, &c);
    fig13_waves(b, &c);
    char l1[] = "m = 6.0, in the transition region.", l3[640];
    caption_runs(l3, sizeof l3, &c);
    const char *const cap[] = {l1, common_caption, l3};
    int rc = compare_draw(
        svg, &c, "Fig. 13  First-order and finite element responses, transition region (m = 6)",
        14.0, cap);
    runs_free(&c);
    return rc;
}

int fig_15(fig_book *b, strbuf *svg)
{
    compare_runs c = {{0}, {0}, {0}};
    if (runs_solve(&c, 15.0, 22.0) != 0) {
        runs_free(&c);
        return -1;
    }
    fig15_phases(b, &c);
    fig15_contact(b, &c);
    char l1[] = "m = 15.0, in the collapse region. The paper's caption says m = 14, but the "
                "linear values it quotes, deformation phase 6.1 and contact 12.2, are (pi/2) v "
                "sqrt(m) and pi v sqrt(m) at m = 15 (at m = 14: 5.88 and 11.75).",
         l3[640];
    caption_runs(l3, sizeof l3, &c);
    const char *const cap[] = {l1, common_caption, l3};
    int rc = compare_draw(
        svg, &c, "Fig. 15  First-order and finite element responses, collapse region (m = 15)",
        22.0, cap);
    runs_free(&c);
    return rc;
}
