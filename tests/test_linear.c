/* test_linear.c - the linear solution against its closed form (alpha = 0)
 * and against its own differential equations (alpha != 0). */
#include "testutil.h"

#include <criterion/criterion.h>
#include <math.h>

TestSuite(linear, .init = tu_setup);

Test(linear, closed_form_alpha_zero)
{
    const double ms[] = {0.5, 6.0, 40.0}, vs[] = {0.1, 1.0, 5.0};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            ci_params p = {ms[i], vs[j], 0.01, 0.0, 1, 0.0};
            ci_result r = tu_solve(CI_MODEL_LINEAR, p, CI_INT_EXPLICIT, 0, 0, 2001);
            double T = p.v * sqrt(p.m);
            cr_assert(fabs(r.cr_raw - 1.0) < 1e-12, "C_R %.15g", r.cr_raw);
            cr_assert_eq(r.region, CI_REGION_LINEAR);
            cr_assert(fabs(r.contacts[0].end - CI_PI_T * T) < 1e-10 * T, "contact %.15g vs %.15g",
                      r.contacts[0].end, CI_PI_T * T);
            cr_assert(fabs(r.tau_deformation - 0.5 * CI_PI_T * T) < 1e-10 * T);
            cr_assert(fabs(r.peak_load - T) < 1e-12 * T, "peak %.15g vs %.15g", r.peak_load, T);
            cr_assert(fabs(r.linear_peak_load - T) < 1e-12 * T);
            cr_assert_eq(r.n_contacts, 1);
            cr_assert(r.separated);
            for (int k = 0; k < r.n_hist; k++) {
                double t = r.h_tau[k];
                double u = t < CI_PI_T * T ? -T * sin(t / T) : t - CI_PI_T * T;
                double du = t < CI_PI_T * T ? -cos(t / T) : 1.0;
                cr_assert(fabs(r.h_u0[k] - u) < 1e-9 * (1 + T), "u0(%g) = %.15g vs %.15g", t,
                          r.h_u0[k], u);
                cr_assert(fabs(r.h_du0[k] - du) < 1e-9, "u0'(%g)", t);
                cr_assert(fabs(r.h_f[k] - p.e) < 1e-12);
                cr_assert(fabs(r.h_P[k] - (t < CI_PI_T * T ? u : 0.0)) < 1e-9 * (1 + T));
            }
            ci_result_free(&r);
        }
}

/* The modal solution for alpha != 0 must satisfy the linearized equations
 * M q'' + K q = F in contact: check by central differences of the history. */
Test(linear, modal_solution_satisfies_equations)
{
    ci_params p = {6.0, 1.0, 0.01, 0.05, 1, 0.0};
    ci_result r = tu_solve(CI_MODEL_LINEAR, p, CI_INT_EXPLICIT, 0, 0, 20001);
    double s = -1.0, v2 = p.v * p.v, dt = r.h_tau[1] - r.h_tau[0], worst = 0.0;
    int checked = 0;
    for (int k = 1; k + 1 < r.n_hist; k++) {
        if (!r.h_contact[k - 1] || !r.h_contact[k] || !r.h_contact[k + 1])
            continue;
        double a_u = (r.h_u0[k + 1] - 2 * r.h_u0[k] + r.h_u0[k - 1]) / (dt * dt);
        double a_f = (r.h_f[k + 1] - 2 * r.h_f[k] + r.h_f[k - 1]) / (dt * dt);
        double r1 = p.m * v2 * a_u + s * p.alpha * v2 * a_f + r.h_u0[k];
        double r2 = s * p.alpha * v2 * a_u + 0.5 * v2 * a_f + 0.5 * r.h_f[k] - 0.5 * p.e;
        worst = fmax(worst, fmax(fabs(r1), fabs(r2)));
        checked++;
    }
    cr_assert(checked > 1000);
    cr_assert(worst < 1e-5, "residual %g", worst);
    /* alpha^2 << m: Eqs. 34-35 stay accurate (paper). */
    cr_assert(fabs(r.contacts[0].end - CI_PI_T * sqrt(p.m)) < 1e-2 * sqrt(p.m));
    cr_assert(fabs(r.cr_raw - 1.0) < 0.01, "C_R %g", r.cr_raw);
    cr_assert(r.energy_drift < 1e-12, "drift %g", r.energy_drift);
    ci_result_free(&r);
}

Test(linear, peak_load_function)
{
    ci_params p = {9.0, 2.0, 0.0, 0.0, 1, 0.0};
    cr_assert(fabs(ci_linear_peak_load(&p) - 6.0) < 1e-15);
    p.alpha = 0.05;
    double pk = ci_linear_peak_load(&p);
    cr_assert(pk > 0 && fabs(pk - 6.0) < 0.06, "peak %g", pk);
}
