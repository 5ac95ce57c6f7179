/* test_fe_paper.c - the finite element model (docs/model.md, the finite element model) against
 * the paper's first-order pictures (docs/model.md, the paper's results): the Fig. 13 histories in
 * the transition region, the Fig. 15 collapse, and the convergence of the finite element C_R with
 * the time step and the mesh.  Every tolerance below is a few times a measured value, quoted beside
 * it. */
#include "testutil.h"

#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

TestSuite(fe_paper, .init = tu_setup);

/* Finite element solve: ne elements per bay, fixed step (0 = automatic). */
static ci_status fe_run(ci_params p, int ne, double step, int cr_only, int history, ci_result *r,
                        ci_error *e)
{
    ci_options o;
    ci_options_default(&o);
    o.history = history;
    o.fe_elements = ne;
    o.fe_geometric = 1;
    o.step = step;
    o.cr_only = cr_only;
    o.max_steps = CI_STEPS_HARD_MAX;
    memset(e, 0, sizeof *e);
    return ci_solve(CI_MODEL_FE, &p, &o, r, e);
}

/* The first-order reference: adaptive at tolerance 1e-10. */
static ci_result fo_reference(ci_params p, int history)
{
    return tu_solve(CI_MODEL_FIRST_ORDER, p, CI_INT_ADAPTIVE, 0.0, 1e-10, history);
}

static double fe_cr(ci_params p, int ne, double step)
{
    ci_result r;
    ci_error e;
    cr_assert_eq(fe_run(p, ne, step, 1, 0, &r, &e), CI_OK, "ne %d step %g: %s", ne, step,
                 e.message);
    cr_assert(r.cr_found, "ne %d step %g: no C_R", ne, step);
    double cr = r.cr_raw;
    ci_result_free(&r);
    return cr;
}

/* Linear interpolation of the samples (x, y) at t (x increasing). */
static double interp(const double *x, const double *y, int n, double t)
{
    if (t <= x[0])
        return y[0];
    if (t >= x[n - 1])
        return y[n - 1];
    int lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (x[mid] <= t)
            lo = mid;
        else
            hi = mid;
    }
    double w = (t - x[lo]) / (x[hi] - x[lo]);
    return y[lo] + w * (y[hi] - y[lo]);
}

/* (1) Fig. 13: m = 6, v = 1, e = 0.01, alpha = 0, eps_E = 1e-4, 16 elements
   per bay.  Measured over the first contact (0 to the first-order lift-off
   6.3694, 264 finite element samples): max |u0_FE - u0_FO| = 2.0e-4,
   max |u0'_FE - u0'_FO| = 7.4e-4; deformation phase 3.8493 against 3.8491;
   primary peak 2.44172 against 2.44154; 2 rebounds in both.  The wall force
   P1 carries the axial waves: std(P1_FE - P_FO) = 0.0168 against
   std(P_FE - P_FO) = 0.0013 for the average force. */
Test(fe_paper, fig13_histories_match_first_order)
{
    ci_params p = {6.0, 1.0, 0.01, 0.0, 1, 1e-4};
    ci_result r, f;
    ci_error e;
    cr_assert_eq(fe_run(p, 16, 0.0, 0, 400, &r, &e), CI_OK, "%s", e.message);
    f = fo_reference(p, 400);
    cr_assert_eq(r.n_hist, 400);
    cr_assert_eq(f.n_hist, 400);

    const double T = f.tau_liftoff;
    double du = 0.0, dv = 0.0, s1 = 0.0, s1q = 0.0, s0 = 0.0, s0q = 0.0;
    int n = 0;
    for (int i = 0; i < r.n_hist && r.h_tau[i] <= T; i++) {
        double t = r.h_tau[i];
        du = fmax(du, fabs(r.h_u0[i] - interp(f.h_tau, f.h_u0, f.n_hist, t)));
        dv = fmax(dv, fabs(r.h_du0[i] - interp(f.h_tau, f.h_du0, f.n_hist, t)));
        double Pf = interp(f.h_tau, f.h_P, f.n_hist, t);
        double a = r.h_P1[i] - Pf, b = r.h_P[i] - Pf;
        s1 += a;
        s1q += a * a;
        s0 += b;
        s0q += b * b;
        n++;
    }
    cr_assert(n > 100, "%d samples in the first contact", n);
    double sd1 = sqrt(fmax(0.0, s1q / n - (s1 / n) * (s1 / n)));
    double sd0 = sqrt(fmax(0.0, s0q / n - (s0 / n) * (s0 / n)));
    cr_log_info("fig13: %d samples to tau %.4f: max|du0| %.3g, max|du0'| %.3g, "
                "std(P1_FE - P_FO) %.4g, std(P_FE - P_FO) %.4g",
                n, T, du, dv, sd1, sd0);
    cr_log_info("fig13: deformation %.5f / %.5f, peak %.5f / %.5f, rebounds %d / %d (FE / FO)",
                r.tau_deformation, f.tau_deformation, r.peak_load_primary, f.peak_load_primary,
                r.rebounds, f.rebounds);
    cr_assert(du < 1e-3, "max |u0_FE - u0_FO| = %g", du);
    cr_assert(dv < 3e-3, "max |u0'_FE - u0'_FO| = %g", dv);

    cr_assert(r.deformation_found && f.deformation_found);
    cr_assert(fabs(r.tau_deformation - f.tau_deformation) < 0.01 * f.tau_deformation,
              "deformation phase fe %.5f fo %.5f", r.tau_deformation, f.tau_deformation);
    cr_assert(fabs(r.peak_load_primary - f.peak_load_primary) < 0.01 * f.peak_load_primary,
              "primary peak fe %.5f fo %.5f", r.peak_load_primary, f.peak_load_primary);
    cr_assert_eq(r.rebounds, f.rebounds, "rebounds fe %d fo %d", r.rebounds, f.rebounds);
    cr_assert(r.region == CI_REGION_TRANSITION && f.region == CI_REGION_TRANSITION);

    /* the axial waves ride on the wall force, not on the average force */
    cr_assert(sd1 > 0.005, "std(P1_FE - P_FO) = %g", sd1);
    cr_assert(sd1 > 4.0 * sd0, "std(P1_FE - P_FO) %g vs std(P_FE - P_FO) %g", sd1, sd0);
    ci_result_free(&r);
    ci_result_free(&f);
}

/* (2) Fig. 15: m = 15, v = 1, e = 0.01, eps_E = 1e-4, 16 elements.  Measured:
   FE C_R -0.1763 (first-order cr_liftoff -0.1768, C_R -0.1974), deformation
   phase 8.2931 (first order 8.2921), primary peak 3.46158 against 3.46079. */
Test(fe_paper, fig15_collapse)
{
    ci_params p = {15.0, 1.0, 0.01, 0.0, 1, 1e-4};
    ci_result r, f;
    ci_error e;
    cr_assert_eq(fe_run(p, 16, 0.0, 0, 0, &r, &e), CI_OK, "%s", e.message);
    f = fo_reference(p, 0);
    cr_log_info("fig15: C_R fe %.5f fo %.5f (lift-off %.5f); deformation fe %.5f fo %.5f; "
                "peak fe %.5f fo %.5f",
                r.cr_raw, f.cr_raw, f.cr_liftoff, r.tau_deformation, f.tau_deformation,
                r.peak_load_primary, f.peak_load_primary);
    cr_assert(r.cr_found && r.cr_raw < 0.0, "FE C_R %g", r.cr_raw);
    cr_assert_eq(r.region, CI_REGION_COLLAPSE);
    cr_assert_eq(f.region, CI_REGION_COLLAPSE);
    cr_assert(r.deformation_found);
    cr_assert(fabs(r.tau_deformation - 8.29) < 0.02 * 8.29, "deformation phase %.5f",
              r.tau_deformation);
    cr_assert(fabs(r.peak_load_primary - f.peak_load_primary) < 0.01 * f.peak_load_primary,
              "primary peak fe %.5f fo %.5f", r.peak_load_primary, f.peak_load_primary);
    ci_result_free(&r);
    ci_result_free(&f);
}

/* (3a) C_R against the time step at 8 elements per bay, m = 6, eps_E = 1e-3:
   steps h0, h0/2, h0/4 with h0 = 0.9 x the critical step (0.00708), against
   h0/64.  Measured errors 3.99e-4, 2.16e-4, 6.43e-5 (all of one sign):
   observed orders 0.89 then 1.75, not the 2 of central differences: the C_R moment is taken at a
   step (tau_cr moves by several steps), so event timing mixes first order in.
   The order is not stable (against h0/1024 at 0.8, 0.7, 0.5 x critical:
   0.42/1.27, 0.28/1.39, 1.50/1.77; at eps_E = 1e-4 the errors sit at a 1e-5 floor and
   change sign), so only the shrinking of the error is asserted. */
Test(fe_paper, cr_converges_with_the_step)
{
    ci_params p = {6.0, 1.0, 0.01, 0.0, 1, 1e-3};
    ci_result r;
    ci_error e;
    cr_assert_eq(fe_run(p, 8, 0.0, 1, 0, &r, &e), CI_OK, "%s", e.message);
    cr_assert(r.step_limit > 0.0 && r.step_used <= r.step_limit);
    double h0 = 0.9 * r.step_limit;
    ci_result_free(&r);
    double ref = fe_cr(p, 8, h0 / 64.0), err[3];
    for (int k = 0; k < 3; k++)
        err[k] = fabs(fe_cr(p, 8, h0 / (1 << k)) - ref);
    double o1 = tu_order(err[0], err[1]), o2 = tu_order(err[1], err[2]);
    cr_log_info("step: h0 %.6g, C_R ref %.8f, errors %.3e %.3e %.3e, orders %.2f %.2f", h0, ref,
                err[0], err[1], err[2], o1, o2);
    cr_assert(err[0] < 1e-3, "error at h0 %g", err[0]);
    cr_assert(err[1] < err[0] && err[2] < err[1], "errors %g %g %g", err[0], err[1], err[2]);
    cr_assert(err[2] < 0.5 * err[0], "errors %g %g", err[0], err[2]);
}

/* (3b) C_R against the mesh, Fig. 13 case (eps_E = 1e-4), automatic step.
   Measured C_R 0.714029, 0.711723, 0.711195 at 8, 16, 32 elements:
   differences 2.31e-3, 5.28e-4, observed order 2.13 (1.93 at eps_E = 1e-3;
   the next difference, to 64 elements, 1.54e-4, gives 1.78). */
Test(fe_paper, cr_converges_with_the_mesh)
{
    ci_params p = {6.0, 1.0, 0.01, 0.0, 1, 1e-4};
    const int ns[] = {8, 16, 32};
    double cr[3];
    for (int k = 0; k < 3; k++)
        cr[k] = fe_cr(p, ns[k], 0.0);
    double d1 = fabs(cr[0] - cr[1]), d2 = fabs(cr[1] - cr[2]), ord = tu_order(d1, d2);
    cr_log_info("mesh: C_R %.6f %.6f %.6f, differences %.3e %.3e, order %.2f", cr[0], cr[1], cr[2],
                d1, d2, ord);
    cr_assert(d1 < 0.005 && d2 < 0.5 * d1, "differences %g %g", d1, d2);
    cr_assert(ord > 1.5 && ord < 2.7, "observed order %g", ord);
}
