/* test_first_order.c - the first-order model: reduction to the linear
 * solution, convergence order of the paper and explicit integrators against
 * the adaptive reference, energy drift, stability limit, separation proof. */
#include "testutil.h"
#include "fo_events.h"

#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

TestSuite(first_order, .init = tu_setup);

static const ci_integrator ALL[] = {CI_INT_PAPER, CI_INT_EXPLICIT, CI_INT_ADAPTIVE, CI_INT_RK4};
#define N_ALL 4

Test(first_order, reduces_to_linear_without_imperfection)
{
    const double ms[] = {1.0, 6.0, 50.0}, vs[] = {0.3, 1.0, 3.0};
    for (int k = 0; k < N_ALL; k++)
        for (int i = 0; i < 3; i++) {
            ci_params p = {ms[i], vs[i], 0.0, 0.0, 1, 0.0};
            ci_result r = tu_solve(CI_MODEL_FIRST_ORDER, p, ALL[k], 0, 1e-8, 0);
            double T = p.v * sqrt(p.m);
            cr_assert(fabs(r.cr_raw - 1.0) < 1e-5, "%s m=%g: C_R %.10f", ci_integrator_name(ALL[k]),
                      p.m, r.cr_raw);
            cr_assert(fabs(r.contacts[0].end - CI_PI_T * T) < 1e-5 * T, "contact %.10f vs %.10f",
                      r.contacts[0].end, CI_PI_T * T);
            cr_assert(fabs(r.peak_load - T) < 1e-5 * T);
            cr_assert_eq(r.n_contacts, 1);
            cr_assert(r.separated);
        }
}

/* C_R and primary peak load against the adaptive reference at halving
 * fixed steps: both integrators are second order. */
static void check_order(ci_params p, ci_integrator integ)
{
    ci_result ref = tu_reference(p);
    double ec[4], ep[4], h = 0.04;
    for (int i = 0; i < 4; i++, h /= 2) {
        ci_result r = tu_solve(CI_MODEL_FIRST_ORDER, p, integ, h, 0, 0);
        ec[i] = fabs(r.cr_raw - ref.cr_raw);
        ep[i] = fabs(r.peak_load_primary - ref.peak_load_primary);
    }
    for (int i = 0; i < 3; i++) {
        double oc = tu_order(ec[i], ec[i + 1]), op = tu_order(ep[i], ep[i + 1]);
        cr_assert(oc > 1.8 && oc < 2.2, "%s alpha=%g: C_R order %.3f (errors %g, %g)",
                  ci_integrator_name(integ), p.alpha, oc, ec[i], ec[i + 1]);
        cr_assert(op > 1.8 && op < 2.2, "%s alpha=%g: peak order %.3f", ci_integrator_name(integ),
                  p.alpha, op);
    }
    cr_assert(ec[3] < 1e-5);
}

Test(first_order, second_order_paper_normal)
{
    check_order((ci_params){6, 1, 0.01, 0.0, 1, 0}, CI_INT_PAPER);
}
Test(first_order, second_order_paper_oblique)
{
    check_order((ci_params){6, 1, 0.01, 0.05, 1, 0}, CI_INT_PAPER);
}
Test(first_order, second_order_explicit_normal)
{
    check_order((ci_params){6, 1, 0.01, 0.0, 1, 0}, CI_INT_EXPLICIT);
}
Test(first_order, second_order_explicit_oblique)
{
    check_order((ci_params){6, 1, 0.01, 0.05, 1, 0}, CI_INT_EXPLICIT);
}
Test(first_order, second_order_explicit_collapse)
{
    check_order((ci_params){15, 1, 0.01, 0.0, 1, 0}, CI_INT_EXPLICIT);
}

/* The adaptive path converges with its tolerance: it is the reference. */
Test(first_order, adaptive_converges_with_tolerance)
{
    ci_params p = {10.1, 1.0, 0.01, 0.05, 2, 0.0};
    ci_result a = tu_solve(CI_MODEL_FIRST_ORDER, p, CI_INT_ADAPTIVE, 0, 1e-9, 0);
    ci_result b = tu_solve(CI_MODEL_FIRST_ORDER, p, CI_INT_ADAPTIVE, 0, 1e-12, 0);
    cr_assert(fabs(a.cr_raw - b.cr_raw) < 1e-7, "%.12f vs %.12f", a.cr_raw, b.cr_raw);
    cr_assert(b.energy_drift < 1e-9, "drift %g", b.energy_drift);
}

/* H drift (docs/model.md, the first-order model): bounded and shrinking with the step. */
Test(first_order, energy_drift_shrinks_with_step)
{
    const ci_params ps[] = {
        {6, 1, 0.01, 0.0, 1, 0}, {15, 1, 0.01, 0.0, 1, 0}, {6, 1, 0.01, 0.05, 1, 0}};
    for (int i = 0; i < 3; i++) {
        double prev = 0.0;
        for (double h = 0.04; h > 0.004; h /= 2) {
            ci_result r = tu_solve(CI_MODEL_FIRST_ORDER, ps[i], CI_INT_EXPLICIT, h, 0, 0);
            cr_assert(r.energy_drift < 2e-3, "drift %g at h=%g", r.energy_drift, h);
            if (prev > 0.0)
                cr_assert(prev / r.energy_drift > 3.0, "drift %g -> %g at h=%g", prev,
                          r.energy_drift, h);
            prev = r.energy_drift;
        }
    }
}

/* The stability limit: a step above it is refused with the limit named; a
 * step below runs; forced, a step above diverges and says so. */
Test(first_order, unstable_step_is_an_error)
{
    ci_params p = {6, 1, 0.01, 0.0, 1, 0};
    ci_result r0 = tu_solve(CI_MODEL_FIRST_ORDER, p, CI_INT_PAPER, 0.01, 0, 0);
    double lim = r0.step_limit;
    cr_assert(lim > 0.1 && lim < 10.0, "limit %g", lim);
    for (int k = 0; k < 2; k++) {
        ci_options o;
        ci_options_default(&o);
        o.history = 0;
        o.integrator = k ? CI_INT_EXPLICIT : CI_INT_PAPER;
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
        /* forced: it blows up and is reported as divergence, never as numbers
           (oblique, so that free flight is stepped too) */
        ci_params po = p;
        po.alpha = 0.05;
        o.allow_unstable = 1;
        o.step = 2.0 * lim;
        o.tau_end = 100.0;
        st = ci_solve(CI_MODEL_FIRST_ORDER, &po, &o, &r, &e);
        cr_assert_eq(st, CI_EUNSTABLE, "forced unstable step gave %d", st);
        cr_assert(strstr(e.message, "diverged") != NULL, "%s", e.message);
    }
    /* Below the limit at impact the paper scheme runs; the limit shrinks as
       f grows, and the run refuses once the step exceeds the running limit. */
    ci_options o;
    ci_options_default(&o);
    o.history = 0;
    o.integrator = CI_INT_PAPER;
    o.step = 0.3 * lim;
    ci_result r;
    ci_error e;
    cr_assert_eq(ci_solve(CI_MODEL_FIRST_ORDER, &p, &o, &r, &e), CI_OK, "%s", e.message);
}

/* Permanent separation is proven: running far beyond the proof finds no
 * further contact. */
Test(first_order, separation_proof_holds)
{
    const ci_params ps[] = {{4.5, 1, 0.01, 0, 1, 0},
                            {10.1, 1, 0.01, 0, 1, 0},
                            {6, 1, 0.01, 0.05, 1, 0},
                            {6, 1, 0.01, 0.05, 2, 0},
                            {30, 0.3, 0.01, 0, 1, 0}};
    for (int i = 0; i < 5; i++) {
        ci_result a = tu_reference(ps[i]);
        cr_assert(a.separated, "case %d not separated", i);
        cr_assert(a.tau_proof >= a.tau_separation);
        ci_options o;
        ci_options_default(&o);
        o.history = 0;
        o.integrator = CI_INT_ADAPTIVE;
        o.tolerance = 1e-12;
        o.tau_end = 4.0 * a.tau_proof + 50.0;
        ci_result b;
        ci_error e;
        cr_assert_eq(ci_solve(CI_MODEL_FIRST_ORDER, &ps[i], &o, &b, &e), CI_OK);
        cr_assert_eq(b.n_contacts, a.n_contacts, "case %d: %d contacts after the proof", i,
                     b.n_contacts - a.n_contacts);
        cr_assert(b.tau_end >= o.tau_end);
    }
}

/* rk4 (the default) and explicit at their default tolerance agree with the
   reference to 1e-4 in C_R and primary peak, with its region and its
   separation verdict, on 29 scenes. */
Test(first_order, default_tolerance_accuracy)
{
    const double ms[] = {1, 4.5, 6, 10, 30}, vs[] = {0.3, 1, 3}, as[] = {0, 0.05};
    const ci_integrator ig[] = {CI_INT_RK4, CI_INT_EXPLICIT};
    for (int ia = 0; ia < 2; ia++)
        for (int iv = 0; iv < 3; iv++)
            for (int im = 0; im < 5; im++) {
                ci_params p = {ms[im], vs[iv], 0.01, as[ia], 1, 0};
                if (ms[im] == 30 && vs[iv] == 3 && as[ia] > 0)
                    continue; /* reaches alpha f ~ 1: the model's own limit (see below) */
                ci_result ref = tu_reference(p);
                for (int g = 0; g < 2; g++) {
                    ci_result r = tu_solve(CI_MODEL_FIRST_ORDER, p, ig[g], 0, 0, 0);
                    const char *name = ci_integrator_name(ig[g]);
                    cr_assert(fabs(r.cr_raw - ref.cr_raw) < 1e-4, "%s m=%g v=%g a=%g: %.8f vs %.8f",
                              name, p.m, p.v, p.alpha, r.cr_raw, ref.cr_raw);
                    cr_assert_eq(r.region, ref.region, "%s", name);
                    cr_assert_eq(r.separated, ref.separated, "%s", name);
                    cr_assert(fabs(r.peak_load_primary - ref.peak_load_primary) <
                                  1e-4 * ref.peak_load_primary,
                              "%s m=%g v=%g a=%g: primary peak %.8f vs %.8f", name, p.m, p.v,
                              p.alpha, r.peak_load_primary, ref.peak_load_primary);
                }
            }
}

/* Where the flexural orbit reaches alpha f ~ 1 the model breaks down.  It
 * can only happen in free flight, which starts at the first lift-off, at or
 * after the C_R moment (the contact mass matrix is constant and regular for
 * 2 alpha^2 < m): what was found up to there stands, with a warning naming
 * the tau, separation unknown, and the C_R of the run that stops at the C_R
 * moment.  Never numbers past the breakdown. */
Test(first_order, breakdown_after_cr_keeps_the_answer)
{
    ci_params p = {30, 3, 0.01, 0.05, 1, 0};
    for (int k = 0; k < N_ALL; k++) {
        const char *name = ci_integrator_name(ALL[k]);
        ci_options o;
        ci_options_default(&o);
        o.history = 50;
        o.integrator = ALL[k];
        ci_result r, c;
        ci_error e;
        ci_status st = ci_solve(CI_MODEL_FIRST_ORDER, &p, &o, &r, &e);
        cr_assert_eq(st, CI_OK, "%s gave %d: %s", name, st, e.message);
        cr_assert(tu_has_code(&r, CI_WARN_BREAKDOWN_AFTER_CR), "%s: no warning", name);
        cr_assert_eq(r.separated, -1, "%s", name);
        cr_assert(r.cr_found && r.tau_cr <= r.tau_end, "%s", name);
        cr_assert(r.n_contacts >= 1 && r.rebounds >= 1, "%s", name);
        char at[64];
        snprintf(at, sizeof at, "tau = %.6g", r.tau_end);
        int named = 0;
        for (int i = 0; i < r.n_warnings; i++)
            named |= r.warning_codes[i] == CI_WARN_BREAKDOWN_AFTER_CR &&
                     strstr(r.warnings[i], at) != NULL;
        cr_assert(named, "%s: the warning does not name %s", name, at);
        cr_assert(r.n_hist >= 2 && r.n_hist <= 50, "%s: %d samples", name, r.n_hist);
        cr_assert(r.h_tau[r.n_hist - 1] <= r.tau_end * (1 + 1e-12), "%s", name);
        o.history = 0;
        o.cr_only = 1;
        cr_assert_eq(ci_solve(CI_MODEL_FIRST_ORDER, &p, &o, &c, &e), CI_OK);
        cr_assert_eq(r.cr_raw, c.cr_raw, "%s: %.17g vs the C_R-only run's %.17g", name, r.cr_raw,
                     c.cr_raw);
        cr_assert_eq(r.region, c.region);
        cr_assert_eq(r.peak_load_primary, c.peak_load_primary);
        ci_result_free(&r);
    }
}

/* The rule's other side, on the recorder itself (no first-order run fails
 * that way before lift-off): a breakdown before the C_R moment, or a
 * failure that is not the model's, stays the failure. */
Test(first_order, breakdown_before_cr_is_an_error)
{
    ci_params p = {30, 3, 0.01, 0.05, 1, 0};
    ci_options o;
    ci_options_default(&o);
    o.history = 0;
    ci_result res;
    rec_state rec;
    ci_error e = {.message = "a breakdown"};
    cr_assert_eq(rec_init(&rec, &res, &p, &o, 10.0, &e), CI_OK);
    rec_point pt = {.tau = 1.0, .du0 = -0.5, .contact = 1};
    cr_assert_eq(fo_phase_broke(&rec, CI_EMODEL, &pt, 10, 0.1, CI_INT_RK4, &e), CI_EMODEL);
    rec.cr_done = 1;
    cr_assert_eq(fo_phase_broke(&rec, CI_ELIMIT, &pt, 10, 0.1, CI_INT_RK4, &e), CI_ELIMIT);
    cr_assert_eq(fo_phase_broke(&rec, CI_ECANCELLED, &pt, 10, 0.1, CI_INT_RK4, &e), CI_ECANCELLED);
    cr_assert_eq(res.n_warnings, 0);
    cr_assert_eq(fo_phase_broke(&rec, CI_EMODEL, &pt, 10, 0.1, CI_INT_RK4, &e), CI_OK);
    cr_assert_eq(res.separated, -1);
    ci_result_free(&res);
}

Test(first_order, histories_are_consistent)
{
    ci_params p = {8, 1, 0.01, 0.0, 1, 0};
    ci_result r = tu_solve(CI_MODEL_FIRST_ORDER, p, CI_INT_EXPLICIT, 0, 0, 400);
    cr_assert_eq(r.n_hist, 400);
    cr_assert(fabs(r.h_tau[399] - r.tau_end) < 1e-9 * r.tau_end);
    for (int k = 0; k < r.n_hist; k++) {
        double uR = r.h_u0[k] + 0.25 * (r.h_f[k] * r.h_f[k] - p.e * p.e);
        if (r.h_contact[k])
            cr_assert(fabs(r.h_P[k] - fmin(0.0, uR)) < 1e-12);
        else
            cr_assert(r.h_P[k] == 0.0 && uR > -1e-9, "free at tau %g with uR %g", r.h_tau[k], uR);
        cr_assert(r.h_P[k] <= 0.0);
    }
    ci_result_free(&r);
}

/* cr_only stops at the C_R moment with the same C_R and primary peak as the
 * full solve, for every integrator and the linear
 * model, in fewer steps. */
Test(first_order, cr_only_matches_full_solve)
{
    const ci_params ps[] = {
        {6, 1, 0.01, 0, 1, 0}, {15, 1, 0.01, 0, 1, 0}, {6, 1, 0.01, 0.05, 2, 0}};
    for (int i = 0; i < 3; i++)
        for (int k = 0; k <= N_ALL; k++) {
            ci_options o;
            ci_options_default(&o);
            o.history = 0;
            ci_model model = k == N_ALL ? CI_MODEL_LINEAR : CI_MODEL_FIRST_ORDER;
            if (k < N_ALL)
                o.integrator = ALL[k];
            ci_result full, part;
            ci_error e;
            cr_assert_eq(ci_solve(model, &ps[i], &o, &full, &e), CI_OK, "%s", e.message);
            o.cr_only = 1;
            cr_assert_eq(ci_solve(model, &ps[i], &o, &part, &e), CI_OK, "%s", e.message);
            cr_assert_eq(part.cr_raw, full.cr_raw, "case %d/%d: %.15g vs %.15g", i, k, part.cr_raw,
                         full.cr_raw);
            cr_assert_eq(part.peak_load_primary, full.peak_load_primary);
            cr_assert_eq(part.region, full.region);
            cr_assert(part.steps < full.steps || full.n_contacts == 1, "case %d/%d", i, k);
            cr_assert(part.tau_end <= full.tau_end);
        }
}
