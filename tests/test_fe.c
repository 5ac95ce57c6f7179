/* test_fe.c - the nonlinear finite element model (docs/model.md, the finite element model):
 * the corotational element, the Euler load of a pinned column, the axial rod
 * benchmarks, the energy balance, agreement with the first-order model and
 * the refusals. */
#include "fe_beam.h"
#include "sv_oracle.h"
#include "testutil.h"

#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

TestSuite(fe, .init = tu_setup);

static ci_status fe_run(ci_params p, int ne, int geo, int history, ci_result *r, ci_error *e)
{
    ci_options o;
    ci_options_default(&o);
    o.history = history;
    o.fe_elements = ne;
    o.fe_geometric = geo;
    memset(e, 0, sizeof *e);
    return ci_solve(CI_MODEL_FE, &p, &o, r, e);
}

static double fmax6(const double f[6])
{
    double m = 0.0;
    for (int i = 0; i < 6; i++)
        m = fmax(m, fabs(f[i]));
    return m;
}

Test(fe, wrap)
{
    cr_assert_float_eq(fe_wrap(CI_PI_T), CI_PI_T, 1e-15);
    cr_assert_float_eq(fe_wrap(-CI_PI_T), CI_PI_T, 1e-15);
    cr_assert_float_eq(fe_wrap(3.0 * CI_PI_T + 0.25), -CI_PI_T + 0.25, 1e-13);
    cr_assert_float_eq(fe_wrap(-7.0), -7.0 + 2.0 * CI_PI_T, 1e-13);
}

/* (1) rigid translation and rotation (past pi, several turns) of a free element. */
Test(fe, element_rigid_motion_is_stress_free)
{
    fe_beam el;
    const double x1 = 0.2, y1 = -0.1, x2 = 0.2 + 0.125 * cos(0.4), y2 = -0.1 + 0.125 * sin(0.4);
    fe_beam_init(&el, (fe_xy){x1, y1}, (fe_xy){x2, y2}, (fe_section){1.0, 1e-5, 1.0, 1e-5}, 1);
    double f[6];
    fe_beam_out out;
    double q1[3] = {x1 + 3.0, y1 - 2.0, 0.0}, q2[3] = {x2 + 3.0, y2 - 2.0, 0.0};
    fe_beam_force(&el, q1, q2, f, &out);
    cr_assert(fmax6(f) < 1e-14, "translation force %g", fmax6(f));
    const double th[] = {0.3, 2.0, 3.0, CI_PI_T, 3.5, -3.5, 5.0, 7.0, -10.0, 20.0};
    for (int k = 0; k < 10; k++) {
        double c = cos(th[k]), s = sin(th[k]), dx = x2 - x1, dy = y2 - y1;
        double a1[3] = {x1, y1, th[k]};
        double a2[3] = {x1 + c * dx - s * dy, y1 + s * dx + c * dy, th[k]};
        for (int g = 0; g < 2; g++) {
            el.geometric = g;
            fe_beam_force(&el, a1, a2, f, &out);
            /* forces scale with EA = 1 and lengths of 0.1: rounding is ~1e-15 */
            cr_assert(fmax6(f) < 1e-12, "rotation %g: force %g (t1 %g, t2 %g)", th[k], fmax6(f),
                      out.t1, out.t2);
            cr_assert(out.U_axial + out.U_bend < 1e-24);
        }
    }
    /* a deformation does give a force: bending by an end rotation */
    el.geometric = 0;
    double b1[3] = {x1, y1, 0.01}, b2[3] = {x2, y2, 0.0};
    fe_beam_force(&el, b1, b2, f, &out);
    cr_assert_float_eq(out.M1, 4e-5 / 0.125 * 0.01, 1e-12);
    cr_assert_float_eq(out.M2, 2e-5 / 0.125 * 0.01, 1e-12);
}

/* Tangent of the transverse dofs of a straight pinned column of n elements
   compressed by the strain eps: is it positive definite? */
static int column_stable(int n, int geo, double r, double eps)
{
    enum { NMAX = 16 };
    fe_beam el[NMAX];
    double x[NMAX + 1], y[NMAX + 1], ph[NMAX + 1];
    for (int i = 0; i <= n; i++) {
        x[i] = (double)i / n * (1.0 - eps);
        y[i] = ph[i] = 0.0;
    }
    for (int k = 0; k < n; k++)
        fe_beam_init(&el[k], (fe_xy){(double)k / n, 0.0}, (fe_xy){(double)(k + 1) / n, 0.0},
                     (fe_section){1.0, r * r, 1.0, r * r}, geo);
    /* dofs: y_1..y_{n-1}, phi_0..phi_n */
    int nd = 2 * n;
    double K[2 * NMAX][2 * NMAX], Kd[2 * NMAX * 2 * NMAX];
    tu_fe_tangent(el, n, x, y, ph, 1e-7, Kd); /* row-major with stride nd */
    for (int i = 0; i < nd; i++)
        for (int j = 0; j < nd; j++)
            K[i][j] = Kd[i * nd + j];
    /* Cholesky of the symmetric part */
    for (int i = 0; i < nd; i++)
        for (int j = 0; j < i; j++)
            K[i][j] = K[j][i] = 0.5 * (K[i][j] + K[j][i]);
    for (int j = 0; j < nd; j++) {
        double s = K[j][j];
        for (int k = 0; k < j; k++)
            s -= K[j][k] * K[j][k];
        if (s <= 0.0)
            return 0;
        K[j][j] = sqrt(s);
        for (int i = j + 1; i < nd; i++) {
            double t = K[i][j];
            for (int k = 0; k < j; k++)
                t -= K[i][k] * K[j][k];
            K[i][j] = t / K[j][j];
        }
    }
    return 1;
}

static double euler_error(int n, int geo)
{
    const double r = 1e-3, PE = CI_PI_T * CI_PI_T * r * r; /* EA = 1, L = 1 */
    double lo = 0.5 * PE, hi = 1.5 * PE;
    cr_assert(column_stable(n, geo, r, lo) && !column_stable(n, geo, r, hi));
    for (int it = 0; it < 40; it++) {
        double mid = 0.5 * (lo + hi);
        if (column_stable(n, geo, r, mid))
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi) / PE - 1.0; /* N = -EA eps exactly for the straight column */
}

/* (2) Euler load of a pinned column (field notes: +0.05% at 4 elements with
   the geometric term, +0.75% at 2; chord only +1.3% at 8, +0.32% at 16). */
Test(fe, euler_load)
{
    double g4 = euler_error(4, 1), g2 = euler_error(2, 1);
    double c8 = euler_error(8, 0), c16 = euler_error(16, 0);
    cr_assert(g4 > 0.0 && g4 < 0.002, "geometric, 4 elements: %+.4f%%", 100 * g4);
    cr_assert(g2 > 0.004 && g2 < 0.011, "geometric, 2 elements: %+.4f%%", 100 * g2);
    cr_assert(c8 > 0.011 && c8 < 0.015, "chord only, 8 elements: %+.4f%%", 100 * c8);
    cr_assert(c16 > 0.002 && c16 < 0.0045, "chord only, 16 elements: %+.4f%%", 100 * c16);
}

/* (3) axial only: rod with a tail mass M against 2l/c + (M c/EA) ln 4, at
   128 elements (measured at M/m_c = 0.5: -1.1% at 64 elements, -0.35% at
   128, +0.05% at 256: the smeared stress jump at 2l/c converges slowly). */
Test(fe, rod_with_tail_mass)
{
    const double eps = 1e-3, v = 1.0;
    const double ratios[] = {0.25, 0.5, 0.75}; /* at 1.0 the rod re-touches within 2l/c */
    for (int k = 0; k < 3; k++) {
        ci_params p = {ratios[k] * CI_PI_T * CI_PI_T * eps, v, 0.0, 0.0, 1, eps};
        ci_result r;
        ci_error e;
        cr_assert_eq(fe_run(p, 128, 1, 0, &r, &e), CI_OK, "%s", e.message);
        double tscale = v * CI_PI_T * sqrt(eps); /* tau per l/c */
        double want = (2.0 + ratios[k] * log(4.0)) * tscale;
        cr_assert(r.cr_found);
        cr_assert(fabs(r.contacts[0].end - want) < 0.01 * want, "M/m_c %g: contact %.6g vs %.6g",
                  ratios[k], r.contacts[0].end, want);
        ci_result_free(&r);
    }
    /* a free rod leaves after 2l/c at v0 */
    ci_params p = {1e-6, v, 0.0, 0.0, 1, eps};
    ci_result r;
    ci_error e;
    cr_assert_eq(fe_run(p, 64, 1, 0, &r, &e), CI_OK, "%s", e.message);
    double want = 2.0 * v * CI_PI_T * sqrt(eps);
    cr_assert(fabs(r.contacts[0].end - want) < 0.01 * want, "free rod: contact %.6g vs %.6g",
              r.contacts[0].end, want);
    cr_assert(fabs(r.cr_raw - 1.0) < 0.05, "free rod leaves at %.4g v0", r.cr_raw);
    ci_result_free(&r);
}

/* (4) energy balance over a full impact (measured: 1.3e-4 at 8 elements). */
Test(fe, energy_balance)
{
    ci_params p = {6.0, 1.0, 0.01, 0.0, 1, 1e-3};
    ci_result r;
    ci_error e;
    cr_assert_eq(fe_run(p, 8, 1, 200, &r, &e), CI_OK, "%s", e.message);
    cr_assert(r.energy_drift < 0.005, "energy balance error %g", r.energy_drift);
    cr_assert(r.cr_found && r.region == CI_REGION_TRANSITION, "C_R %g", r.cr_raw);
    cr_assert_eq(r.model, CI_MODEL_FE);
    cr_assert_eq(r.n_hist, 200);
    cr_assert_float_eq(r.h_tau[199], r.tau_end, 1e-9 * r.tau_end);
    cr_assert(r.deformation_found && r.tau_deformation > 3.0 && r.tau_deformation < 4.5);
    double cr = r.cr_raw, tend = r.tau_end;
    ci_result_free(&r);
    ci_options o;
    ci_options_default(&o);
    o.history = 0;
    o.cr_only = 1; /* stops at the C_R moment with the same C_R */
    cr_assert_eq(ci_solve(CI_MODEL_FE, &p, &o, &r, &e), CI_OK, "%s", e.message);
    cr_assert_float_eq(r.cr_raw, cr, 1e-15);
    cr_assert(r.tau_end < tend);
}

/* (5) against the first-order model at eps_E = 1e-4 (measured at 16
   elements: C_R 0.7117 against cr_liftoff 0.7110, primary peak 2.4417
   against 2.4415). */
Test(fe, agrees_with_first_order)
{
    ci_params p = {6.0, 1.0, 0.01, 0.0, 1, 1e-4};
    ci_result r, f;
    ci_error e;
    cr_assert_eq(fe_run(p, 16, 1, 0, &r, &e), CI_OK, "%s", e.message);
    f = tu_reference(p);
    cr_assert(fabs(r.cr_raw - f.cr_liftoff) < 0.01, "C_R fe %.5f fo %.5f", r.cr_raw, f.cr_liftoff);
    cr_assert(fabs(r.peak_load_primary - f.peak_load_primary) < 0.005 * f.peak_load_primary,
              "peak fe %.5f fo %.5f", r.peak_load_primary, f.peak_load_primary);
    cr_assert(fabs(r.tau_cr - f.tau_liftoff) < 0.02 * f.tau_liftoff, "tau_cr fe %.5f fo %.5f",
              r.tau_cr, f.tau_liftoff);
    ci_result_free(&r);
    ci_result_free(&f);
}

/* Oblique impact (N = 1, alpha_bar = 0.05, eps_E = 1e-3: 57.7 degrees)
   against the first-order model.  Measured at 16 elements: C_R 0.0949
   against cr_liftoff 0.1024 (0.0935 at eps_E = 1e-4; 0.0943 at 32
   elements), primary peak 2.2181 against 2.2179.  The mass parameter of
   docs/model.md (nondimensional form) with cos^2(alpha) in the denominator is the one that
   agrees: the numerator form (m -> m / cos^4 alpha here) gives C_R -0.89. */
Test(fe, oblique_against_first_order)
{
    ci_params p = {6.0, 1.0, 0.01, 0.05, 1, 1e-3};
    ci_result r, f;
    ci_error e;
    cr_assert_eq(fe_run(p, 16, 1, 0, &r, &e), CI_OK, "%s", e.message);
    f = tu_reference(p);
    cr_assert(fabs(r.cr_raw - f.cr_liftoff) < 0.015, "C_R fe %.5f fo %.5f", r.cr_raw, f.cr_liftoff);
    cr_assert(fabs(r.peak_load_primary - f.peak_load_primary) < 0.005 * f.peak_load_primary,
              "peak fe %.5f fo %.5f", r.peak_load_primary, f.peak_load_primary);
    double c2 = 1.0 / (1.0 + p.alpha * p.alpha / p.eps_E); /* cos^2 alpha */
    ci_params q = p;
    q.m = p.m / (c2 * c2);
    cr_assert_eq(fe_run(q, 16, 1, 0, &r, &e), CI_OK, "%s", e.message);
    cr_assert(r.cr_raw < f.cr_liftoff - 0.5, "numerator form C_R %.4f", r.cr_raw);
}

Test(fe, mesh_convergence_of_cr)
{
    ci_params p = {6.0, 1.0, 0.01, 0.0, 1, 1e-3};
    double cr[3];
    const int ns[] = {8, 16, 32};
    for (int k = 0; k < 3; k++) {
        ci_result r;
        ci_error e;
        cr_assert_eq(fe_run(p, ns[k], 1, 0, &r, &e), CI_OK, "%s", e.message);
        cr[k] = r.cr_raw;
    }
    cr_assert(fabs(cr[1] - cr[2]) < 0.003 && fabs(cr[0] - cr[2]) < 0.006, "C_R %g %g %g", cr[0],
              cr[1], cr[2]);
}

/* Oblique impact on N > 1 bays: the joints held on the turning chord.  The
   first-order model depends on N only through s = (-1)^N; the finite
   elements must show the same parity (measured at 16 el/bay: N = 2 C_R
   0.432 against the first-order 0.437, N = 3 0.328 against N = 1's 0.332),
   with the energy balanced. */
Test(fe, oblique_multi_bay_parity)
{
    ci_params p = {6.0, 1.0, 0.01, 0.02, 1, 1e-4};
    ci_result r[4], f[3];
    ci_error e;
    for (int N = 1; N <= 3; N++) {
        p.N = N;
        cr_assert_eq(fe_run(p, 16, 1, 0, &r[N], &e), CI_OK, "N %d: %s", N, e.message);
        f[N - 1] = tu_reference(p);
        cr_log_info("alpha 0.02, N %d: FE C_R %.5f, first-order lift-off %.5f, energy balance "
                    "%.2e",
                    N, r[N].cr_raw, f[N - 1].cr_liftoff, r[N].energy_drift);
        cr_assert(fabs(r[N].cr_raw - f[N - 1].cr_liftoff) < 0.01, "N %d: %g vs %g", N, r[N].cr_raw,
                  f[N - 1].cr_liftoff);
        cr_assert(r[N].energy_drift < 0.005, "N %d energy balance %g", N, r[N].energy_drift);
    }
    /* the parity: N = 2 far from N = 1, N = 3 close to it */
    cr_assert(r[2].cr_raw - r[1].cr_raw > 0.05, "N 2 %g vs N 1 %g", r[2].cr_raw, r[1].cr_raw);
    cr_assert(fabs(r[3].cr_raw - r[1].cr_raw) < 0.01, "N 3 %g vs N 1 %g", r[3].cr_raw, r[1].cr_raw);
}

Test(fe, refusals)
{
    ci_result r;
    ci_error e;
    ci_params p = {6.0, 1.0, 0.01, 0.0, 1, 0.0};
    cr_assert_eq(fe_run(p, 8, 1, 0, &r, &e), CI_EINVAL);
    cr_assert_str_eq(e.field, "params.eps_E");
    p.eps_E = 1e-3;
    cr_assert_eq(fe_run(p, 1, 1, 0, &r, &e), CI_EINVAL);
    cr_assert_str_eq(e.field, "options.fe_elements");
    cr_assert_eq(fe_run(p, 300, 1, 0, &r, &e), CI_EINVAL);
    ci_options o;
    ci_options_default(&o);
    o.history = 0;
    o.step = 0.05; /* tau units; the critical step at 8 elements is about 0.0072 */
    cr_assert_eq(ci_solve(CI_MODEL_FE, &p, &o, &r, &e), CI_EUNSTABLE);
    cr_assert_str_eq(e.field, "options.step");
    cr_assert(strstr(e.message, "critical step") != NULL, "%s", e.message);
    o.allow_unstable = 1; /* run anyway: it blows up and says so */
    cr_assert_eq(ci_solve(CI_MODEL_FE, &p, &o, &r, &e), CI_EUNSTABLE);
    cr_assert(strstr(e.message, "diverged") != NULL, "%s", e.message);
    o.allow_unstable = 0;
    o.step = 0.0;
    o.max_steps = 100;
    cr_assert_eq(ci_solve(CI_MODEL_FE, &p, &o, &r, &e), CI_ELIMIT);
    cr_assert_str_eq(e.field, "options.max_steps");
    cr_assert_null(r.h_tau);
    /* a fixed step under the limit runs */
    o.max_steps = CI_STEPS_DEFAULT_MAX;
    o.step = 0.005;
    cr_assert_eq(ci_solve(CI_MODEL_FE, &p, &o, &r, &e), CI_OK, "%s", e.message);
    cr_assert(r.step_used <= 0.005 * (1 + 1e-12) && r.step_limit > 0.005);
    ci_result_free(&r);
}

/* Axial only, against the exact Saint-Venant solution (tests/sv_oracle.c,
 * method of characteristics) for tail-mass ratios from below 1 to above 10:
 * the finite element contact ends where the exact one does, within 1% at
 * 128 elements.  Where the exact end re-touches the wall within an axial
 * round trip 2l/c (ratios 10 and 20), the finite element model counts one
 * contact (the C_R rule of docs/model.md), so the exact contacts are merged the
 * same way before comparing. */
Test(fe, rod_impact_against_saint_venant)
{
    const double eps = 1e-3, v = 1.0, ratios[] = {0.5, 2.0, 5.0, 10.0, 20.0};
    for (int k = 0; k < 5; k++) {
        sv_rod rod = {1.0, 1.0, 1.0, 1.0, ratios[k], 1.0}; /* L, c, Z, A, M, v0 */
        sv_full *ex = sv_solve_full(&rod, 0.0);
        cr_assert_not_null(ex);
        double on[16], off[16];
        int n = sv_full_contacts(ex, on, off, 16);
        cr_assert(n >= 1);
        double end = off[0];
        for (int i = 1; i < n && on[i] - end < 2.0; i++)
            end = off[i];
        sv_full_free(ex);
        ci_params p = {ratios[k] * CI_PI_T * CI_PI_T * eps, v, 0.0, 0.0, 1, eps};
        ci_result r;
        ci_error e;
        cr_assert_eq(fe_run(p, 128, 1, 0, &r, &e), CI_OK, "%s", e.message);
        double tscale = v * CI_PI_T * sqrt(eps); /* tau per l/c */
        double want = end * tscale;
        cr_log_info("M/m_c %g: FE contact %.6g, exact %.6g (%+.3f%%)", ratios[k], r.contacts[0].end,
                    want, 100 * (r.contacts[0].end / want - 1));
        cr_assert(fabs(r.contacts[0].end - want) < 0.01 * want,
                  "M/m_c %g: contact %.6g vs exact %.6g (%+.2f%%)", ratios[k], r.contacts[0].end,
                  want, 100 * (r.contacts[0].end / want - 1));
        ci_result_free(&r);
    }
}
