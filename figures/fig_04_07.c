/* fig_04_07.c - Figs. 4-7: the response in the transition region,
 * v = 1, e = 0.01, alpha = 0 and m = 4.5, 6.0, 8.0, 10.1 (docs/model.md,
 * the paper's results): u0, u0', f and P against tau, the first-order
 * model solid (its contact intervals shaded), the linear solution dashed.
 * The statements booked: the region, the rebounds before the column leaves
 * for good, the deformation phase against the linear one, the restitution
 * phase and the rebound velocity below the linear ones, the primary peak
 * load against the linear one, the flexural energy left after separation. */
#include "fig.h"

#include "panels.h"

#include <math.h>
#include <stdio.h>

#define TAU_HI 16.0 /* the common tau axis of the four figures */
#define N_HIST 801

/* One of the four figures: its number, m, the rebounds the paper counts
   and the peak load tolerance (relative, below the linear peak). */
typedef struct {
    const char *fig;
    double m;
    int rebounds;
    double peak_tol;
    const char *peak_said;
} transition_case;

/* Contacts after the first whose peak load is under 5% of the first's. */
static int faint_contacts(const ci_result *r)
{
    int n = r->n_contacts < CI_MAX_CONTACTS ? r->n_contacts : CI_MAX_CONTACTS, faint = 0;
    for (int c = 1; c < n; c++)
        faint += r->contacts[c].peak_load < 0.05 * r->contacts[0].peak_load;
    return faint;
}

static void rebound_statement(fig_book *b, const transition_case *tc, const ci_result *r)
{
    static const char *const words[] = {"none", "one rebound", "two rebounds", "three rebounds"};
    char said[160], paper[64];
    snprintf(said, sizeof said, "the column leaves the wall for good after %s%s",
             words[tc->rebounds], tc->m == 6.0 ? " (6.0 may show a faint second touch)" : "");
    snprintf(paper, sizeof paper, "%d%s", tc->rebounds, tc->m == 6.0 ? " (+1 faint)" : "");
    const int faint = faint_contacts(r);
    int ok = r->separated == 1 && r->rebounds == tc->rebounds;
    if (tc->m == 6.0 && r->separated == 1 && r->rebounds == 2 && faint == 1)
        ok = 1;
    fig_state(b, tc->fig, said, paper, ok,
              "%d rebounds (%d faint: peak under 5%% of the first), separation %s at tau %.3f",
              r->rebounds, faint, r->separated == 1 ? "proven" : "NOT proven", r->tau_separation);
}

static void phase_statements(fig_book *b, const transition_case *tc, const ci_result *r)
{
    const double lin = 0.5 * PANEL_PI * sqrt(tc->m); /* each linear phase, v = 1 */
    const double td = r->tau_deformation, tr = r->tau_liftoff - td;
    fig_state(b, tc->fig, "the duration of the deformation phase is nearly equal to the linear one",
              "nearly equal", r->deformation_found && fabs(td - lin) < 0.02 * lin,
              "%.4f against the linear %.4f (%+.2f%%; within 2%%)", td, lin,
              100.0 * (td / lin - 1.0));
    fig_state(b, tc->fig,
              "the restitution phase before the primary rebound and the rebound velocity are "
              "reduced from the linear ones",
              "reduced", r->cr_found && tr < lin && r->cr_raw < 1.0,
              "restitution (deformation end to lift-off) %.4f against %.4f; C_R %.4f against 1", tr,
              lin, r->cr_raw);
}

static void load_energy_statements(fig_book *b, const transition_case *tc, const ci_result *r)
{
    const double lin = r->linear_peak_load, d = (lin - r->peak_load_primary) / lin;
    fig_state(b, tc->fig, "the peak axial load equals the linear one", tc->peak_said,
              d >= 0.0 && d < tc->peak_tol,
              "primary peak %.4f against the linear %.4f: %.2f%% low (within %.1f%%)",
              r->peak_load_primary, lin, 100.0 * d, 100.0 * tc->peak_tol);
    const ci_energy *e0 = &r->energy_initial, *e1 = &r->energy_final;
    const double flex = e1->T_f + e1->U_f + e1->T_c, lost = e0->H - e1->T_m;
    fig_state(b, tc->fig,
              "considerable flexural vibration continues after separation; the flexural energy is "
              "most of the difference between the impact and final kinetic energies",
              "most", flex > 0.05 * e0->H && lost > 0.0 && flex > 0.5 * lost,
              "flexural energy at tau %.1f: %.3f of the impact energy, %.4f of T_I - T_m", e1->tau,
              flex / e0->H, lost > 0.0 ? flex / lost : NAN);
}

static int transition_figure(fig_book *b, strbuf *svg, const transition_case *tc)
{
    ci_params p = fig_params(tc->m, 1.0, 0.01, 0.0, 0.0);
    ci_result fo, lin;
    if (fig_solve(CI_MODEL_FIRST_ORDER, &p, N_HIST, TAU_HI, 0, &fo) != CI_OK)
        return -1;
    if (fig_solve(CI_MODEL_LINEAR, &p, N_HIST, TAU_HI, 0, &lin) != CI_OK) {
        ci_result_free(&fo);
        return -1;
    }
    fig_state(b, tc->fig, "the response lies in the transition region", "0 < C_R < 0.98",
              fo.region == CI_REGION_TRANSITION, "C_R %.4f (%s)", fo.cr_raw,
              ci_region_name(fo.region));
    rebound_statement(b, tc, &fo);
    phase_statements(b, tc, &fo);
    load_energy_statements(b, tc, &fo);

    char title[128], l1[320], l2[320];
    snprintf(title, sizeof title, "%s  Column response in the transition region (m = %.1f)",
             tc->fig, tc->m);
    snprintf(l1, sizeof l1,
             "m = %.1f, v = 1.0, e = 0.01, alpha = 0.0 (N = 1). Solid: the first-order model "
             "(rk4, default options), its contact intervals shaded; dashed: the linear solution "
             "(docs/model.md, the first-order model and the linear solution).",
             tc->m);
    snprintf(l2, sizeof l2,
             "First-order: C_R = %.4f (linear 1), deformation phase %.3f (linear %.3f), primary "
             "lift-off at tau %.3f (linear %.3f), %d rebound%s before the column leaves for good "
             "at tau %.3f; primary peak load %.4f (linear %.4f).",
             fo.cr_raw, fo.tau_deformation, lin.tau_deformation, fo.tau_liftoff, lin.tau_liftoff,
             fo.rebounds, fo.rebounds == 1 ? "" : "s", fo.tau_separation, fo.peak_load_primary,
             fo.linear_peak_load);
    const char *const cap[] = {l1, l2};
    static const panel_kind kinds[] = {PANEL_U0, PANEL_DU0, PANEL_F, PANEL_P};
    const panel_series s[] = {{&fo, "first-order", {plot_colour(0), 1.6, NULL}},
                              {&lin, "linear", {"#555", 1.3, "6 4"}}};
    panel_history h = {title, kinds, 4,   TAU_HI, s, 2, 0, "in contact (first-order)",
                       NULL,  0,     cap, 2};
    int rc = panels_history(svg, &h);
    ci_result_free(&fo);
    ci_result_free(&lin);
    return rc;
}

static const char few_tenths[] = "equal (a few tenths of a percent)";
static const char few_percent[] = "equal (a few percent low near collapse)";

int fig_04(fig_book *b, strbuf *svg)
{
    const transition_case tc = {"Fig. 4", 4.5, 1, 0.005, few_tenths};
    return transition_figure(b, svg, &tc);
}

int fig_05(fig_book *b, strbuf *svg)
{
    const transition_case tc = {"Fig. 5", 6.0, 1, 0.005, few_tenths};
    return transition_figure(b, svg, &tc);
}

int fig_06(fig_book *b, strbuf *svg)
{
    const transition_case tc = {"Fig. 6", 8.0, 2, 0.02, few_percent};
    return transition_figure(b, svg, &tc);
}

int fig_07(fig_book *b, strbuf *svg)
{
    const transition_case tc = {"Fig. 7", 10.1, 3, 0.05, few_percent};
    return transition_figure(b, svg, &tc);
}
