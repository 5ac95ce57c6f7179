/* test_rk4.c - the fourth-order Runge-Kutta first-order integrator (the
 * default): exact for e = alpha = 0 to its accuracy, observed order 4
 * against the adaptive reference, event times, damping, the stability limit
 * 2 sqrt 2 / omega_max, and the default's accuracy over the bench's scenes. */
#include "testutil.h"

#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

TestSuite(rk4, .init = tu_setup);

Test(rk4, is_the_default)
{
    ci_options o;
    ci_options_default(&o);
    cr_assert_eq(o.integrator, CI_INT_RK4);
    cr_assert_str_eq(ci_integrator_name(CI_INT_RK4), "rk4");
}

/* e = alpha = 0: the linear solution, C_R = 1, contact pi v sqrt(m), at the
 * default accuracy target (the contact time carries the phase error
 * (h omega)^4/120 per radian, 6e-6 at the default step; to 1e-5 at tolerance
 * 1e-8 in first_order::reduces_to_linear_without_imperfection). */
Test(rk4, reduces_to_linear_at_default_tolerance)
{
    const double ms[] = {1.0, 6.0, 50.0}, vs[] = {0.3, 1.0, 3.0};
    for (int i = 0; i < 3; i++) {
        ci_params p = {ms[i], vs[i], 0.0, 0.0, 1, 0.0};
        ci_result r = tu_solve(CI_MODEL_FIRST_ORDER, p, CI_INT_RK4, 0, 0, 0);
        double T = p.v * sqrt(p.m);
        cr_assert(fabs(r.cr_raw - 1.0) < 1e-5, "m=%g: C_R %.10f", p.m, r.cr_raw);
        cr_assert(fabs(r.contacts[0].end - CI_PI_T * T) < 3e-5 * T, "contact %.10f vs %.10f",
                  r.contacts[0].end, CI_PI_T * T);
        cr_assert(fabs(r.peak_load - T) < 1e-5 * T, "peak %.10f vs %.10f", r.peak_load, T);
        cr_assert_eq(r.n_contacts, 1);
        cr_assert(r.separated);
        cr_assert_eq(r.integrator, CI_INT_RK4);
    }
}

/* Least-squares slope of log2 err against the halving index. */
static double ls_order(const double *err, int n)
{
    double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
    for (int i = 0; i < n; i++) {
        double y = -log2(err[i]);
        sx += i;
        sy += y;
        sxx += (double)i * i;
        sxy += i * y;
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

/* C_R and primary peak against the adaptive reference at halving fixed
 * steps 0.16 .. 0.02: fourth order.  The order is the least-squares slope
 * over the four steps: the step cut short at each contact switch makes the
 * error of one step size against the next irregular (its sign can change). */
static void check_order(ci_params p)
{
    ci_result ref = tu_reference(p);
    double ec[4], ep[4], h = 0.16;
    for (int i = 0; i < 4; i++, h /= 2) {
        ci_result r = tu_solve(CI_MODEL_FIRST_ORDER, p, CI_INT_RK4, h, 0, 0);
        ec[i] = fabs(r.cr_raw - ref.cr_raw);
        ep[i] = fabs(r.peak_load_primary - ref.peak_load_primary);
    }
    double oc = ls_order(ec, 4), op = ls_order(ep, 4);
    cr_assert(oc > 3.5 && oc < 4.5, "m=%g alpha=%g: C_R order %.3f (errors %g .. %g)", p.m, p.alpha,
              oc, ec[0], ec[3]);
    cr_assert(op > 3.5 && op < 4.5, "m=%g alpha=%g: peak order %.3f (errors %g .. %g)", p.m,
              p.alpha, op, ep[0], ep[3]);
    cr_assert(ec[3] < 1e-8, "C_R error %g at h = 0.02", ec[3]);
}

Test(rk4, fourth_order_normal)
{
    check_order((ci_params){6, 1, 0.01, 0.0, 1, 0});
}
Test(rk4, fourth_order_oblique)
{
    check_order((ci_params){6, 1, 0.01, 0.05, 1, 0});
}
Test(rk4, fourth_order_collapse)
{
    check_order((ci_params){15, 1, 0.01, 0.0, 1, 0});
}

/* Event times (C_R moment, velocity zero, lift-off, primary peak) agree with
 * the reference's, and converge with the step at fourth order. */
Test(rk4, event_location)
{
    const ci_params ps[] = {{6, 1, 0.01, 0.0, 1, 0}, {6, 1, 0.01, 0.05, 1, 0}};
    for (int i = 0; i < 2; i++) {
        ci_result ref = tu_reference(ps[i]);
        double prev = 0.0;
        for (double h = 0.08; h > 0.015; h /= 2) {
            ci_result r = tu_solve(CI_MODEL_FIRST_ORDER, ps[i], CI_INT_RK4, h, 0, 0);
            double d =
                fmax(fmax(fabs(r.tau_cr - ref.tau_cr), fabs(r.tau_liftoff - ref.tau_liftoff)),
                     fabs(r.tau_deformation - ref.tau_deformation));
            cr_assert(d < 1e-5, "case %d h=%g: event time error %g", i, h, d);
            /* the load peak is flat: its time is known to sqrt(load error) */
            cr_assert(fabs(r.tau_peak_primary - ref.tau_peak_primary) < 1e-3, "case %d: %g vs %g",
                      i, r.tau_peak_primary, ref.tau_peak_primary);
            cr_assert_eq(r.cr_by_p1, ref.cr_by_p1);
            cr_assert_eq(r.n_contacts, ref.n_contacts);
            if (prev > 0.0)
                cr_assert(prev / d > 8.0, "case %d h=%g: event error %g -> %g", i, h, prev, d);
            prev = d;
        }
    }
}

/* Damping is integrated with the motion: C_R and the damping work agree with
 * the reference.  (Not the drift: for damped oblique impact the reference's
 * own drift is 6e-4.) */
Test(rk4, damping_matches_reference)
{
    ci_params p = {6, 1, 0.01, 0.05, 1, 0};
    ci_options o;
    ci_options_default(&o);
    o.history = 0;
    o.c_u = 0.05;
    o.c_f = 0.02;
    ci_result a, b;
    ci_error e;
    cr_assert_eq(ci_solve(CI_MODEL_FIRST_ORDER, &p, &o, &a, &e), CI_OK, "%s", e.message);
    o.integrator = CI_INT_ADAPTIVE;
    o.tolerance = 1e-12;
    cr_assert_eq(ci_solve(CI_MODEL_FIRST_ORDER, &p, &o, &b, &e), CI_OK, "%s", e.message);
    cr_assert(fabs(a.cr_raw - b.cr_raw) < 1e-4, "%.8f vs %.8f", a.cr_raw, b.cr_raw);
    cr_assert(fabs(a.damping_work - b.damping_work) < 1e-5 * b.damping_work, "%g vs %g",
              a.damping_work, b.damping_work);
}

/* The stability limit 2 sqrt 2 / omega_max: named when a step above it is
 * refused; forced, the step diverges and is reported as divergence. */
Test(rk4, unstable_step_is_an_error)
{
    ci_params p = {6, 1, 0.01, 0.0, 1, 0};
    ci_result re = tu_solve(CI_MODEL_FIRST_ORDER, p, CI_INT_EXPLICIT, 0.01, 0, 0);
    ci_result r0 = tu_solve(CI_MODEL_FIRST_ORDER, p, CI_INT_RK4, 0.01, 0, 0);
    double lim = r0.step_limit;
    cr_assert(fabs(lim - sqrt(2.0) * re.step_limit) < 1e-12 * lim, "limit %g vs %g", lim,
              re.step_limit);
    ci_options o;
    ci_options_default(&o);
    o.history = 0;
    o.step = 1.1 * lim;
    ci_result r;
    ci_error e;
    ci_status st = ci_solve(CI_MODEL_FIRST_ORDER, &p, &o, &r, &e);
    cr_assert_eq(st, CI_EUNSTABLE);
    cr_assert_str_eq(e.field, "options.step");
    cr_assert(strstr(e.message, "stability limit") != NULL, "%s", e.message);
    char lims[32];
    snprintf(lims, sizeof lims, "%.6g", lim);
    cr_assert(strstr(e.message, lims) != NULL, "limit %s not named in: %s", lims, e.message);
    /* below the limit it runs */
    o.step = 0.3 * lim;
    cr_assert_eq(ci_solve(CI_MODEL_FIRST_ORDER, &p, &o, &r, &e), CI_OK, "%s", e.message);
    /* forced above it, oblique (free flight stepped too): divergence */
    ci_params po = p;
    po.alpha = 0.05;
    o.allow_unstable = 1;
    o.step = 2.0 * lim;
    o.tau_end = 100.0;
    st = ci_solve(CI_MODEL_FIRST_ORDER, &po, &o, &r, &e);
    cr_assert_eq(st, CI_EUNSTABLE, "forced unstable step gave %d", st);
    cr_assert(strstr(e.message, "diverged") != NULL, "%s", e.message);
}

/* Histories: the samples sit on the solution (P = min(0, uR) in contact, the
 * end off the wall in free flight), with exact free flight (alpha = 0) and
 * stepped free flight (alpha != 0), and the history run answers as the
 * history-free one. */
Test(rk4, histories_are_consistent)
{
    const ci_params ps[] = {{8, 1, 0.01, 0.0, 1, 0}, {8, 1, 0.01, 0.05, 1, 0}};
    for (int i = 0; i < 2; i++) {
        ci_params p = ps[i];
        ci_result r = tu_solve(CI_MODEL_FIRST_ORDER, p, CI_INT_RK4, 0, 0, 400);
        ci_result r0 = tu_solve(CI_MODEL_FIRST_ORDER, p, CI_INT_RK4, 0, 0, 0);
        cr_assert_eq(r.cr_raw, r0.cr_raw);
        cr_assert_eq(r.n_hist, 400);
        cr_assert(fabs(r.h_tau[399] - r.tau_end) < 1e-9 * r.tau_end);
        int n_free = 0;
        for (int k = 0; k < r.n_hist; k++) {
            double uR = r.h_u0[k] + 0.25 * (r.h_f[k] * r.h_f[k] - p.e * p.e);
            if (r.h_contact[k]) {
                cr_assert(fabs(r.h_P[k] - fmin(0.0, uR)) < 1e-12);
            } else {
                cr_assert(r.h_P[k] == 0.0 && uR > -1e-9, "free at tau %g with uR %g", r.h_tau[k],
                          uR);
                n_free++;
            }
            if (k > 0)
                cr_assert(r.h_tau[k] > r.h_tau[k - 1]);
        }
        cr_assert(n_free > 0 && n_free < r.n_hist, "case %d: %d free samples", i, n_free);
        ci_result_free(&r);
    }
}

/* Large v and m: in compression the flexural tangent frequency passes
 * through zero near buckling and kappa/omega_max alone grew to 10 (C_R
 * 4.5e-4 and 3.2e-3 off here); the step is held to kappa over half the
 * impact omega_max. */
Test(rk4, near_buckling_the_step_stays_bounded)
{
    const ci_params ps[] = {{25.6573, 6.15334, 0.01, 0.0, 1, 0},
                            {94.9319, 6.15334, 0.01, 0.0, 1, 0}};
    for (int i = 0; i < 2; i++) {
        ci_result ref = tu_reference(ps[i]);
        ci_result r = tu_solve(CI_MODEL_FIRST_ORDER, ps[i], CI_INT_RK4, 0, 0, 0);
        cr_assert(fabs(r.cr_raw - ref.cr_raw) < 1e-4, "m=%g: C_R %.8f vs %.8f", ps[i].m, r.cr_raw,
                  ref.cr_raw);
        cr_assert_eq(r.region, ref.region);
        /* kappa / (omega_0 / 2) = 0.115 step_limit (step_limit = 2 sqrt 2 / omega_0);
           without the bound the largest step was 0.56 step_limit */
        cr_assert(r.step_used < 0.2 * r.step_limit, "m=%g: step %g, limit at impact %g", ps[i].m,
                  r.step_used, r.step_limit);
    }
}
