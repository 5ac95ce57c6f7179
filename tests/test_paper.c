/* test_paper.c - the source paper's statements that the first-order model
 * can show (docs/model.md, the paper's results), on the adaptive reference and on the
 * default explicit integrator. */
#include "testutil.h"

#include <criterion/criterion.h>
#include <math.h>

TestSuite(paper, .init = tu_setup);

/* Figs. 4-7: v = 1, e = 0.01, alpha = 0: transition region; the column
 * leaves for good after 1, 1 (a faint second touch allowed), 2, 3 rebounds. */
Test(paper, figs_4_to_7_rebounds_and_region)
{
    const double ms[] = {4.5, 6.0, 8.0, 10.1};
    const int rebounds[] = {1, 1, 2, 3};
    for (int k = 0; k < 2; k++)
        for (int i = 0; i < 4; i++) {
            ci_params p = {ms[i], 1.0, 0.01, 0.0, 1, 0};
            ci_result r =
                k ? tu_reference(p) : tu_solve(CI_MODEL_FIRST_ORDER, p, CI_INT_EXPLICIT, 0, 0, 0);
            cr_assert_eq(r.region, CI_REGION_TRANSITION, "m=%g C_R %g", ms[i], r.cr_raw);
            cr_assert(r.separated);
            int faint = 0; /* contacts whose peak is under 5% of the first */
            for (int c = 1; c < r.n_contacts; c++)
                faint += r.contacts[c].peak_load < 0.05 * r.contacts[0].peak_load;
            if (ms[i] == 6.0)
                cr_assert(r.rebounds == 1 || (r.rebounds == 2 && faint == 1),
                          "m=6: %d rebounds, %d faint", r.rebounds, faint);
            else
                cr_assert_eq(r.rebounds, rebounds[i], "m=%g: %d rebounds", ms[i], r.rebounds);
            /* the deformation phase is nearly the linear one */
            double td_lin = 0.5 * CI_PI_T * sqrt(ms[i]);
            cr_assert(fabs(r.tau_deformation - td_lin) < 0.02 * td_lin);
        }
}

/* Peak load in the transition region equals the linear one: to a few
 * tenths of a percent well inside, a few percent low near collapse. */
Test(paper, transition_peak_load_is_linear)
{
    const double ms[] = {4.5, 6.0, 8.0, 10.1}, tol[] = {0.005, 0.005, 0.02, 0.05};
    for (int i = 0; i < 4; i++) {
        ci_params p = {ms[i], 1.0, 0.01, 0.0, 1, 0};
        ci_result r = tu_reference(p);
        double lin = r.linear_peak_load, d = (lin - r.peak_load_primary) / lin;
        cr_assert(fabs(lin - sqrt(ms[i])) < 1e-12);
        cr_assert(d >= 0.0 && d < tol[i], "m=%g: peak %.5f vs linear %.5f (%.2f%%)", ms[i],
                  r.peak_load_primary, lin, 100 * d);
    }
}

/* Fig. 15, m = 15, v = 1, e = 0.01: collapse; deformation phase about 8.3
 * against the linear 6.1; several small rebounds; primary C_R negative;
 * contact longer than the linear 12.2 (the paper reads about 18). */
Test(paper, fig_15_collapse)
{
    ci_params p = {15.0, 1.0, 0.01, 0.0, 1, 0};
    for (int k = 0; k < 2; k++) {
        ci_result r =
            k ? tu_reference(p) : tu_solve(CI_MODEL_FIRST_ORDER, p, CI_INT_EXPLICIT, 0, 0, 0);
        cr_assert_eq(r.region, CI_REGION_COLLAPSE);
        cr_assert(r.cr_raw < 0.0);
        cr_assert(fabs(r.tau_deformation - 8.3) < 0.1, "deformation phase %g", r.tau_deformation);
        cr_assert(fabs(0.5 * CI_PI_T * sqrt(15.0) - 6.1) <= 0.05); /* the paper's 6.1, rounded */
        cr_assert(r.rebounds >= 3, "%d rebounds", r.rebounds);
        cr_assert(r.tau_separation > 15.5 && r.tau_separation < 19.0, "contact %g",
                  r.tau_separation);
        /* peak below the linear value, above P_E */
        cr_assert(r.peak_load_primary < r.linear_peak_load && r.peak_load_primary > 1.0);
    }
}

/* alpha = 0.05 shrinks the linear region at low m; e then matters little. */
Test(paper, oblique_impact_lowers_restitution)
{
    ci_params p0 = {4.5, 1.0, 0.01, 0.0, 1, 0}, p1 = {4.5, 1.0, 0.01, 0.05, 1, 0};
    ci_result r0 = tu_reference(p0), r1 = tu_reference(p1);
    cr_assert(r1.cr_raw < r0.cr_raw - 0.1, "%g vs %g", r1.cr_raw, r0.cr_raw);
    ci_params p2 = {4.5, 1.0, 0.0, 0.05, 1, 0};
    ci_result r2 = tu_reference(p2);
    cr_assert(fabs(r2.cr_raw - r1.cr_raw) < 0.1, "e=0 %g vs e=0.01 %g", r2.cr_raw, r1.cr_raw);
}

/* C_R comes from P1 and lies 0.01 to 0.04 below the lift-off velocity in
 * the transition region (docs/model.md, what a solve reports). */
Test(paper, cr_below_liftoff_velocity)
{
    const double ms[] = {4.5, 6.0, 8.0, 10.1};
    for (int i = 0; i < 4; i++) {
        ci_params p = {ms[i], 1.0, 0.01, 0.0, 1, 0};
        ci_result r = tu_reference(p);
        double d = r.cr_liftoff - r.cr_raw;
        cr_assert(r.cr_by_p1);
        cr_assert(d > 0.005 && d < 0.045, "m=%g: lift-off %g, C_R %g", ms[i], r.cr_liftoff,
                  r.cr_raw);
        /* energy at rebound: T_m + T_f + U_f (+ coupling) = T_I, P = 0 */
        cr_assert(fabs(r.energy_rebound.H - r.energy_initial.H) < 1e-8);
        cr_assert(r.energy_rebound.U_a < 1e-20);
    }
}
