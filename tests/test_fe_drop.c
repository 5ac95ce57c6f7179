/* test_fe_drop.c - the drop-test scene of the finite element model
 * (options.fe_scene 1 and 2, core/fe_solve.h): a free rigid mass striking the
 * top of a resting column whose base is fixed (pinned or clamped).
 *
 * Exact reference (axial, e = 0): a rigid mass M at v0 striking the end of a
 * resting elastic rod of impedance Z = rho A c.  Until the first reflection
 * from the fixed base returns (t < 2L/c) the struck end sees a semi-infinite
 * rod, the end force is Z times the end velocity, and the mass obeys
 * M v' = -Z v: v = v0 e^{-t/T}, contact force F = Z v0 e^{-t/T}, T = M/Z.
 * In the solver's units (l = E = rho = A = 1: c = 1, Z = 1, m_c = 1)
 * M = m/((N pi)^2 eps_E), v0 = v N pi eps_E^1.5, tau = t v0/eps_E, and the
 * reported P1 = -F/eps_E, u0' = v/v0 (toward the base negative). */
#include "testutil.h"

#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

TestSuite(fe_drop, .init = tu_setup);

static ci_status drop_run(ci_params p, int scene, int ne, int history, double tau_end, ci_result *r,
                          ci_error *e)
{
    ci_options o;
    ci_options_default(&o);
    o.history = history;
    o.fe_elements = ne;
    o.fe_scene = scene;
    o.tau_end = tau_end;
    memset(e, 0, sizeof *e);
    return ci_solve(CI_MODEL_FE, &p, &o, r, e);
}

/* Axial only (e = 0), M/m_c = 2 at 128 elements: the contact force against
 * Z v0 e^{-t/T} over 0.2 <= t c/L <= 1.9 (measured: 0.21% worst; the first
 * few element transits ring, up to 7% at t = 0.05 L/c), the mass velocity
 * against -v0 e^{-t/T} over 0 < t c/L <= 1.9 (measured 5.0e-4 of v0), the
 * momentum bookkeeping (impulse of the recorded contact force, trapezoid on
 * the history, against the mass momentum change: measured 0.33%) and the
 * energy balance (kinetic + strain + contact dissipation against
 * m_a v0^2/2: measured 2.5e-5; to separation C_R 0.9255). */
Test(fe_drop, axial_first_transit_exact)
{
    const double eps = 1e-3, v = 1.0, M = 2.0;
    ci_params p = {M * CI_PI_T * CI_PI_T * eps, v, 0.0, 0.0, 1, eps};
    ci_result r;
    ci_error e;
    cr_assert_eq(drop_run(p, 1, 128, 4000, 2.2 * v * CI_PI_T * sqrt(eps), &r, &e), CI_OK, "%s",
                 e.message);
    const double tscale = v * CI_PI_T * sqrt(eps), v0 = v * CI_PI_T * eps * sqrt(eps);
    double worst = 0.0, worstv = 0.0, imp = 0.0, dp = 0.0;
    int used = 0;
    for (int i = 0; i < r.n_hist; i++) {
        double t = r.h_tau[i] / tscale;
        if (t > 1.9)
            break;
        if (i > 0) /* impulse of the contact force (trapezoid, in the solver's units) */
            imp += 0.5 * (r.h_P1[i] + r.h_P1[i - 1]) * -eps * (t - r.h_tau[i - 1] / tscale);
        dp = M * v0 * (r.h_du0[i] + 1.0); /* mass momentum change (upward) */
        worstv = fmax(worstv, fabs(r.h_du0[i] + exp(-t / M)));
        if (t < 0.2)
            continue;
        double F = -r.h_P1[i] * eps, want = v0 * exp(-t / M);
        worst = fmax(worst, fabs(F / want - 1.0));
        used++;
    }
    cr_log_info("drop axial M/m_c 2: force error %.3g, velocity error %.3g, impulse %.6g vs "
                "momentum change %.6g, energy balance %.3g",
                worst, worstv, imp, dp, r.energy_drift);
    cr_assert(used > 100, "%d samples", used);
    cr_assert(worst < 0.02, "contact force off Z v0 exp(-t/T) by %.3g", worst);
    cr_assert(worstv < 2e-3, "mass velocity off exp(-t/T) by %.3g", worstv);
    cr_assert(fabs(imp - dp) < 0.01 * dp, "impulse %.6g vs momentum change %.6g", imp, dp);
    cr_assert(r.energy_drift < 0.01, "energy balance error %g", r.energy_drift);
    cr_assert_eq(r.model, CI_MODEL_FE);
    ci_result_free(&r);

    /* to separation: one contact, the mass leaves upward, energy balance */
    cr_assert_eq(drop_run(p, 1, 128, 0, 0.0, &r, &e), CI_OK, "%s", e.message);
    cr_log_info("drop axial M/m_c 2: C_R %.5f, energy balance %.3g, contacts %d", r.cr_raw,
                r.energy_drift, r.n_contacts);
    cr_assert(r.cr_found && r.cr_raw > 0.5 && r.cr_raw <= 1.0, "C_R %g", r.cr_raw);
    cr_assert(r.energy_drift < 0.01, "energy balance error %g", r.energy_drift);
    cr_assert(r.damping_work >= 0.0);
    ci_result_free(&r);
}

/* Pinned against clamped base, m = 20, v = 1, e = 0.01, N = 1, 8 elements
 * (measured: primary peak 3.680 pinned, 4.072 clamped; C_R -0.367 pinned,
 * 0.775 clamped): the clamped column carries the higher load, both C_R in
 * [-1, 1]. */
Test(fe_drop, pinned_vs_clamped)
{
    ci_params p = {20.0, 1.0, 0.01, 0.0, 1, 1e-3};
    ci_result a, b;
    ci_error e;
    cr_assert_eq(drop_run(p, 1, 8, 0, 0.0, &a, &e), CI_OK, "%s", e.message);
    cr_assert_eq(drop_run(p, 2, 8, 0, 0.0, &b, &e), CI_OK, "%s", e.message);
    cr_log_info("drop m 20: pinned peak %.4f (primary %.4f) C_R %.4f; clamped peak %.4f "
                "(primary %.4f) C_R %.4f",
                a.peak_load, a.peak_load_primary, a.cr_raw, b.peak_load, b.peak_load_primary,
                b.cr_raw);
    cr_assert(b.peak_load_primary > 1.05 * a.peak_load_primary, "primary peak clamped %g pinned %g",
              b.peak_load_primary, a.peak_load_primary);
    cr_assert(b.peak_load > a.peak_load, "peak clamped %g pinned %g", b.peak_load, a.peak_load);
    cr_assert(a.cr_raw >= -1.0 && a.cr_raw <= 1.0, "pinned C_R %g", a.cr_raw);
    cr_assert(b.cr_raw >= -1.0 && b.cr_raw <= 1.0, "clamped C_R %g", b.cr_raw);
    cr_assert(a.energy_drift < 0.01 && b.energy_drift < 0.01, "energy %g %g", a.energy_drift,
              b.energy_drift);
    ci_result_free(&a);
    ci_result_free(&b);
}

/* The paper's scene is untouched: fe_scene 0 set explicitly gives the C_R of
 * a run that leaves the option at its default, bit for bit. */
Test(fe_drop, paper_scene_unchanged)
{
    ci_params p = {6.0, 1.0, 0.01, 0.0, 1, 1e-3};
    ci_options o;
    ci_options_default(&o);
    o.history = 0;
    ci_result a, b;
    ci_error e;
    memset(&e, 0, sizeof e);
    cr_assert_eq(ci_solve(CI_MODEL_FE, &p, &o, &a, &e), CI_OK, "%s", e.message);
    cr_assert_eq(drop_run(p, 0, 8, 0, 0.0, &b, &e), CI_OK, "%s", e.message);
    cr_assert(memcmp(&a.cr_raw, &b.cr_raw, sizeof a.cr_raw) == 0, "C_R %.17g vs %.17g", a.cr_raw,
              b.cr_raw);
    cr_assert(a.cr_raw > 0.0 && a.cr_raw < 1.0, "C_R %g", a.cr_raw);
    ci_result_free(&a);
    ci_result_free(&b);
    /* and the drop test is a different scene */
    cr_assert_eq(drop_run(p, 1, 8, 0, 0.0, &b, &e), CI_OK, "%s", e.message);
    cr_assert(b.cr_raw != a.cr_raw);
    ci_result_free(&b);
}

Test(fe_drop, refusals)
{
    ci_options o;
    ci_options_default(&o);
    ci_error e;
    memset(&e, 0, sizeof e);
    o.fe_scene = 3;
    cr_assert_eq(ci_options_check(&o, &e), CI_EINVAL);
    cr_assert_str_eq(e.field, "options.fe_scene");
    o.fe_scene = -1;
    cr_assert_eq(ci_options_check(&o, &e), CI_EINVAL);
    o.fe_scene = 2;
    cr_assert_eq(ci_options_check(&o, &e), CI_OK);
    ci_params p = {6.0, 1.0, 0.01, 0.05, 1, 1e-3};
    ci_result r;
    cr_assert_eq(drop_run(p, 1, 8, 0, 0.0, &r, &e), CI_ENOTIMPL);
    cr_assert_str_eq(e.field, "params.alpha");
}

/* Beyond the first transit.  With s(t) = (downward wave at the top)/Z, the
 * fixed base reflects it unchanged in stress, so the top force is
 * F = Z (s(t) + s(t - 2L/c)), the top velocity w = s(t) - s(t - 2L/c) and
 * M w' = -F.  On 0 < t < 2L/c: s = v0 e^{-t/T}.  On 2L/c < t < 4L/c, with
 * u = t - 2L/c (L/c = 1): s' + s/T = -2 v0/T e^{-u/T}, continuity of w
 * gives s = v0 e^{-u/T} (1 + e^{-2/T} - 2 u/T), so
 * F = Z v0 e^{-u/T} (2 + e^{-2/T} - 2 u/T), zero at
 * u_s = T (1 + e^{-2/T}/2), where the mass leaves at w = -2 v0 e^{-u_s/T}:
 * C_R = 2 exp(-(1 + e^{-2/T}/2)), valid when u_s < 2 (T < 1.77 L/c) and the
 * top does not catch the mass again within 2L/c.  M/m_c = 0.5 (T = L/(2c)):
 * contact 2.50458 L/c, C_R 0.72905; measured at 128 elements 2.49316 and
 * 0.72999 (-0.46%, +0.13%).  At M/m_c = 1 and 1.5 the top re-touches the
 * mass within 2L/c and the finite element model merges the contacts
 * (C_R 0.700 and 0.898 there, not this formula). */
Test(fe_drop, axial_second_transit_exact)
{
    const double eps = 1e-3, v = 1.0, M = 0.5, T = M;
    ci_params p = {M * CI_PI_T * CI_PI_T * eps, v, 0.0, 0.0, 1, eps};
    ci_result r;
    ci_error e;
    cr_assert_eq(drop_run(p, 1, 128, 0, 0.0, &r, &e), CI_OK, "%s", e.message);
    const double tscale = v * CI_PI_T * sqrt(eps);
    const double us = T * (1.0 + 0.5 * exp(-2.0 / T)), cr = 2.0 * exp(-us / T);
    double end = r.contacts[0].end / tscale;
    cr_log_info("drop axial M/m_c 0.5: contact %.5f L/c (exact %.5f), C_R %.5f (exact %.5f)", end,
                2.0 + us, r.cr_raw, cr);
    cr_assert_eq(r.n_contacts, 1);
    cr_assert(fabs(end - (2.0 + us)) < 0.01 * (2.0 + us), "contact %g vs %g", end, 2.0 + us);
    cr_assert(r.cr_found && fabs(r.cr_raw - cr) < 0.005 * cr, "C_R %g vs %g", r.cr_raw, cr);
    cr_assert(r.energy_drift < 0.01, "energy balance error %g", r.energy_drift);
    ci_result_free(&r);
}
