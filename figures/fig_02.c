/* fig_02.c - Fig. 2: the linear impact response, u0, u0' and P against tau
 * (docs/model.md, the linear solution) at m = 4, v = 1, e = alpha = 0,
 * where the linear solution is exact: a deformation and a restitution
 * phase of equal duration (pi/2) v sqrt(m), the mass leaving at u0' = +1
 * (C_R = 1), the peak load v sqrt(m) Euler loads. */
#include "fig.h"

#include "panels.h"

#include <math.h>
#include <stdio.h>

#define FIG "Fig. 2"

static void statements(fig_book *b, const ci_params *p, const ci_result *r)
{
    const double vm = p->v * sqrt(p->m), td = 0.5 * PANEL_PI * vm;
    const double tc = r->n_contacts > 0 ? r->contacts[0].end : NAN, tr = tc - r->tau_deformation;
    fig_state(b, FIG,
              "the linear solution: a deformation and a restitution phase of equal duration",
              "equal, (pi/2) v sqrt(m) each", fabs(tr - r->tau_deformation) < 1e-3 * td,
              "deformation %.4f, restitution %.4f ((pi/2) v sqrt(m) = %.4f; equal to 1e-3)",
              r->tau_deformation, tr, td);
    fig_state(b, FIG, "the deformation phase lasts (pi/2) v sqrt(m)", "3.1416 at m = 4, v = 1",
              r->deformation_found && fabs(r->tau_deformation - td) < 1e-3 * td,
              "%.4f (to 1e-3 of %.4f)", r->tau_deformation, td);
    fig_state(b, FIG, "the rebound velocity equals the impact velocity: C_R = 1", "1",
              r->cr_found && fabs(r->cr_raw - 1.0) < 1e-3, "%.5f (to 1e-3)", r->cr_raw);
    fig_state(b, FIG, "peak axial load v sqrt(m) Euler loads (above P_E when v sqrt(m) > 1)",
              "2 at m = 4, v = 1", fabs(r->peak_load - vm) < 1e-3 * vm, "%.5f (to 1e-3 of %.4f)",
              r->peak_load, vm);
    const double flex = r->energy_rebound.T_f + r->energy_rebound.U_f, T0 = r->energy_initial.H;
    fig_state(b, FIG, "at rebound the kinetic and strain energies of flexure vanish", "0",
              T0 > 0.0 && fabs(flex) < 1e-9 * T0, "T_f + U_f = %.2g of the impact energy %.4g",
              T0 > 0.0 ? flex / T0 : NAN, T0);
}

int fig_02(fig_book *b, strbuf *svg)
{
    ci_params p = fig_params(4.0, 1.0, 0.0, 0.0, 0.0);
    const double tau_hi = 8.0;
    ci_result r;
    if (fig_solve(CI_MODEL_LINEAR, &p, 801, tau_hi, 0, &r) != CI_OK)
        return -1;
    if (r.n_contacts < 1) {
        ci_result_free(&r);
        return -1;
    }
    statements(b, &p, &r);
    const double vx[2] = {r.tau_deformation, r.n_contacts > 0 ? r.contacts[0].end : 0.0};
    char l1[320];
    snprintf(l1, sizeof l1,
             "The linear solution (docs/model.md, the linear solution) at m = %g, v = %g, e = 0, "
             "alpha = 0, where it is exact: u0 = -v sqrt(m) sin(tau / (v sqrt(m))) and P = u0 "
             "while in contact, f = e.",
             p.m, p.v);
    char l2[320];
    snprintf(l2, sizeof l2,
             "Deformation phase %.4f and restitution phase %.4f (dotted lines: their ends), both "
             "(pi/2) v sqrt(m); C_R = %.4f; peak load %.4f = v sqrt(m) Euler loads.",
             r.tau_deformation, r.contacts[0].end - r.tau_deformation, r.cr_raw, r.peak_load);
    const char *const cap[] = {l1, l2};
    static const panel_kind kinds[] = {PANEL_U0, PANEL_DU0, PANEL_P};
    const panel_series s[] = {{&r, "linear solution", {plot_colour(0), 1.8, NULL}}};
    panel_history h = {"Fig. 2  Linear impact response of a column (m = 4, v = 1)",
                       kinds,
                       3,
                       tau_hi,
                       s,
                       1,
                       0,
                       "in contact",
                       vx,
                       2,
                       cap,
                       2};
    int rc = panels_history(svg, &h);
    ci_result_free(&r);
    return rc;
}
