/* test_damping.c - the step limits with damping (core/fo_limit.c,
 * docs/model.md, stability with damping): rk4's stability region along a
 * ray, the eigenvalues of the damped system, the limit against the
 * linearised scheme itself, the undamped limit unchanged; the explicit
 * scheme's limit unchanged by damping; the damped requests of the issue
 * answered by rk4 and auto within their estimates; a fixed step above the
 * damped limit refused naming options.step. */
#include "fo_limit.h"
#include "testutil.h"

#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

TestSuite(damping, .init = tu_setup);

/* |R| on the boundary the ray finds is 1; below it the region holds, past
   it up to |z| = 3.5 it does not (one crossing: bisection and Newton in
   [2.6, 3] find the boundary). */
Test(damping, rk4_ray_is_the_region_boundary)
{
    for (int i = 0; i <= 720; i++) {
        double th = 0.5 * CI_PI_T + 0.5 * CI_PI_T * i / 720.0;
        double t = fo_rk4_ray(th), c = cos(th), s = sin(th);
        cr_assert(fabs(fo_rk4_amp(t * c, t * s) - 1.0) < 1e-12, "theta %.6f: |R| = %.17g", th,
                  fo_rk4_amp(t * c, t * s));
        for (int k = 1; k <= 200; k++) {
            double tk = t * k / 200.0;
            cr_assert(fo_rk4_amp(tk * c, tk * s) <= 1.0 + 1e-12, "inside at %.6f, %.6f", th, tk);
            double to = t + (3.5 - t) * k / 200.0;
            cr_assert(fo_rk4_amp(to * c, to * s) > 1.0, "outside at %.6f, %.6f", th, to);
        }
    }
    cr_assert(fabs(fo_rk4_ray(0.5 * CI_PI_T) - FO_RK4_LIMIT) < 1e-14, "%.17g",
              fo_rk4_ray(0.5 * CI_PI_T));
    /* the real axis: 1 + z + z^2/2 + z^3/6 + z^4/24 = 1 at z = -2.785293563405282 */
    cr_assert(fabs(fo_rk4_ray(CI_PI_T) - 2.785293563405282) < 1e-13, "%.17g", fo_rk4_ray(CI_PI_T));
}

static double det_pencil(const fo_sys *sy, int contact, double u0, double f, double x, double y,
                         double *scale)
{
    double M[2][2], K[2][2];
    fo_tangent(sy, contact, u0, f, M, K);
    /* entries of lambda^2 M + lambda C + K in complex arithmetic by hand */
    double l2r = x * x - y * y, l2i = 2.0 * x * y;
    double ar[2][2], ai[2][2];
    const double C[2] = {sy->c_u, sy->c_f};
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            double c = i == j ? C[i] : 0.0;
            ar[i][j] = l2r * M[i][j] + x * c + K[i][j];
            ai[i][j] = l2i * M[i][j] + y * c;
        }
    double dr =
        ar[0][0] * ar[1][1] - ai[0][0] * ai[1][1] - (ar[0][1] * ar[1][0] - ai[0][1] * ai[1][0]);
    double di =
        ar[0][0] * ai[1][1] + ai[0][0] * ar[1][1] - (ar[0][1] * ai[1][0] + ai[0][1] * ar[1][0]);
    double r2 = x * x + y * y;
    *scale = (M[0][0] * M[1][1] + fabs(M[0][1] * M[1][0])) * r2 * r2 +
             (C[0] + C[1]) * (M[0][0] + M[1][1]) * r2 * sqrt(r2) + 10.0 * r2 + 10.0;
    return hypot(dr, di);
}

/* The four roots solve det(lambda^2 M + lambda C + K) = 0, and decoupled
   (alpha = 0, f = 0: no K12) they are each mode's -c/2M +- sqrt(...). */
Test(damping, eigenvalues_are_the_pencil_roots)
{
    const double cs[] = {0.0, 1e-3, 0.3, 10.0, 1e3};
    for (int a = 0; a < 5; a++)
        for (int b = 0; b < 5; b++)
            for (int contact = 0; contact <= 1; contact++) {
                ci_params p = {6.0, 1.0, 0.3, contact ? 0.2 : 0.1, 1, 0.0};
                ci_options o;
                ci_options_default(&o);
                o.c_u = cs[a];
                o.c_f = cs[b];
                fo_sys sy;
                fo_sys_init(&sy, &p, &o);
                double re[4], im[4], scale;
                cr_assert_eq(fo_damped_eigen(&sy, contact, -0.2, 0.5, re, im), 0);
                for (int i = 0; i < 4; i++) {
                    double d = det_pencil(&sy, contact, -0.2, 0.5, re[i], im[i], &scale);
                    cr_assert(d < 1e-10 * scale, "c %g %g: root %g%+gi: |det| %g (scale %g)", cs[a],
                              cs[b], re[i], im[i], d, scale);
                }
            }
    ci_params p = {6.0, 1.0, 0.0, 0.0, 1, 0.0};
    ci_options o;
    ci_options_default(&o);
    o.c_u = 10.0;
    o.c_f = 10.0;
    fo_sys sy;
    fo_sys_init(&sy, &p, &o);
    double re[4], im[4];
    cr_assert_eq(fo_damped_eigen(&sy, 1, -0.1, 0.0, re, im), 0);
    /* mass mode 6 l^2 + 10 l + 1, flexural 0.5 l^2 + 10 l + 0.45 */
    const double want[4] = {(-10.0 + sqrt(100.0 - 24.0)) / 12.0, (-10.0 - sqrt(76.0)) / 12.0,
                            (-10.0 + sqrt(100.0 - 0.9)) / 1.0, (-10.0 - sqrt(99.1)) / 1.0};
    for (int k = 0; k < 4; k++) {
        int hit = 0;
        for (int i = 0; i < 4; i++)
            hit |= fabs(re[i] - want[k]) < 1e-12 * (1.0 + fabs(want[k])) && fabs(im[i]) < 1e-12;
        cr_assert(hit, "no root at %.15g", want[k]);
    }
}

/* The 4x4 amplification matrix of one linearised rk4 step I + hJ + ... +
   (hJ)^4/24, J = [[0, I], [-M^-1 K, -M^-1 C]]. */
static void rk4_amp_matrix(const fo_sys *sy, int contact, double u0, double f, double h,
                           double A[4][4])
{
    double M[2][2], K[2][2];
    fo_tangent(sy, contact, u0, f, M, K);
    double det = M[0][0] * M[1][1] - M[0][1] * M[1][0];
    double Mi[2][2] = {{M[1][1] / det, -M[0][1] / det}, {-M[1][0] / det, M[0][0] / det}};
    double J[4][4] = {{0}}, T[4][4], P[4][4];
    J[0][2] = J[1][3] = 1.0;
    const double C[2] = {sy->c_u, sy->c_f};
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            J[2 + i][j] = -(Mi[i][0] * K[0][j] + Mi[i][1] * K[1][j]);
            J[2 + i][2 + j] = -Mi[i][j] * C[j];
        }
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            A[i][j] = i == j;
            P[i][j] = i == j;
        }
    for (int k = 1; k <= 4; k++) { /* P = (hJ)^k / k!, A += P */
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++) {
                double s = 0.0;
                for (int l = 0; l < 4; l++)
                    s += P[i][l] * J[l][j];
                T[i][j] = s * h / k;
            }
        memcpy(P, T, sizeof P);
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++)
                A[i][j] += P[i][j];
    }
}

/* The spectral radius of A, estimated as the worst over a few starting
   vectors of (|A^2n x| / |A^n x|)^(1/n): the polynomial growth of a
   Jordan block (the free mass drifting, a double root at the explicit
   limit) does not count, geometric growth does. */
static double growth(const double A[4][4], int n)
{
    double worst = 0.0;
    for (int s = 0; s < 4; s++) {
        double x[4] = {s == 0 ? 1.0 : 0.3, s == 1 ? 1.0 : -0.2, s == 2 ? 1.0 : 0.1,
                       s == 3 ? 1.0 : 0.7};
        double at_n = 0.0, lg = 0.0; /* log of the norm, renormalised as it goes */
        for (int k = 1; k <= 2 * n; k++) {
            double y[4], nn = 0.0;
            for (int i = 0; i < 4; i++) {
                y[i] = A[i][0] * x[0] + A[i][1] * x[1] + A[i][2] * x[2] + A[i][3] * x[3];
                nn += y[i] * y[i];
            }
            nn = sqrt(nn);
            lg += log(nn);
            for (int i = 0; i < 4; i++)
                x[i] = y[i] / nn;
            if (k == n)
                at_n = lg;
        }
        double rho = exp((lg - at_n) / n);
        if (rho > worst)
            worst = rho;
    }
    return worst;
}

/* The limit is the linearised scheme's own: just below it no mode grows
   over 4000 steps, 2% above it one does, for coupled, non-proportional,
   under- and overdamped modes in both phases. */
Test(damping, rk4_limit_is_the_linearised_schemes)
{
    const double cs[] = {0.0, 0.05, 1.0, 30.0};
    const double ms[] = {0.5, 6.0}, vs[] = {0.3, 1.0};
    for (int a = 0; a < 4; a++)
        for (int b = 0; b < 4; b++)
            for (int im = 0; im < 2; im++)
                for (int contact = 0; contact <= 1; contact++) {
                    if (a == 0 && b == 0)
                        continue;
                    ci_params p = {ms[im], vs[im], 0.1, 0.05, 2, 0.0};
                    ci_options o;
                    ci_options_default(&o);
                    o.c_u = cs[a];
                    o.c_f = cs[b];
                    fo_sys sy;
                    fo_sys_init(&sy, &p, &o);
                    double u0 = -0.3, f = 0.4, w2 = fo_omega2_max(&sy, contact, u0, f), rho;
                    double h = fo_rk4_damped_limit(&sy, contact, u0, f, w2, &rho), A[4][4];
                    rk4_amp_matrix(&sy, contact, u0, f, h * (1.0 - 1e-9), A);
                    double g_in = growth(A, 2000);
                    rk4_amp_matrix(&sy, contact, u0, f, h * 1.02, A);
                    double g_out = growth(A, 2000);
                    cr_assert(g_in < 1.0 + 1e-3, "c %g %g m %g contact %d: grows %.9g below h = %g",
                              cs[a], cs[b], ms[im], contact, g_in, h);
                    cr_assert(g_out > 1.01, "c %g %g m %g contact %d: only %.9g above h = %g",
                              cs[a], cs[b], ms[im], contact, g_out, h);
                    /* rho: the fastest mode, whose ray is at least 2.6156 long */
                    cr_assert(h * rho >= 2.6155 && h * rho <= 2.9602, "h rho %g", h * rho);
                }
}

/* Without damping the limit is today's 2 sqrt 2 / omega_max to the bit;
   with damping going to zero the damped limit goes to it. */
Test(damping, zero_damping_gives_the_undamped_limit)
{
    ci_params p = {6.0, 1.0, 0.01, 0.0, 1, 0.0};
    ci_options o;
    ci_options_default(&o);
    o.history = 0;
    ci_result r;
    cr_assert_eq(ci_solve(CI_MODEL_FIRST_ORDER, &p, &o, &r, NULL), CI_OK);
    fo_sys sy;
    fo_sys_init(&sy, &p, &o);
    double w2 = fo_omega2_max(&sy, 1, 0.0, p.e);
    cr_assert(r.step_limit == FO_RK4_LIMIT / sqrt(w2), "%.17g vs %.17g", r.step_limit,
              FO_RK4_LIMIT / sqrt(w2));
    ci_result_free(&r);
    o.c_u = o.c_f = 1e-9;
    fo_sys_init(&sy, &p, &o);
    double h = fo_rk4_damped_limit(&sy, 1, 0.0, p.e, w2, NULL);
    cr_assert(fabs(h * sqrt(w2) / FO_RK4_LIMIT - 1.0) < 1e-6, "%.17g", h * sqrt(w2));
}

/* The explicit and paper schemes take the damping at the new velocity; the
   linearised step's amplification over (q, v). */
static void explicit_amp_matrix(const fo_sys *sy, double u0, double f, double h, double A[4][4])
{
    double M[2][2], K[2][2];
    fo_tangent(sy, 1, u0, f, M, K);
    const double C[2] = {sy->c_u, sy->c_f};
    for (int col = 0; col < 4; col++) {
        double q[2] = {col == 0, col == 1}, v[2] = {col == 2, col == 3}, a[2], a1[2], q1[2], r[2];
        double det = M[0][0] * M[1][1] - M[0][1] * M[1][0];
        for (int i = 0; i < 2; i++)
            r[i] = -(K[i][0] * q[0] + K[i][1] * q[1]) - C[i] * v[i];
        a[0] = (M[1][1] * r[0] - M[0][1] * r[1]) / det;
        a[1] = (M[0][0] * r[1] - M[1][0] * r[0]) / det;
        for (int i = 0; i < 2; i++)
            q1[i] = q[i] + h * v[i] + 0.5 * h * h * a[i];
        /* (M + h/2 C) a1 = -K q1 - C (v + h/2 a) */
        double B[2][2] = {{M[0][0] + 0.5 * h * C[0], M[0][1]}, {M[1][0], M[1][1] + 0.5 * h * C[1]}};
        for (int i = 0; i < 2; i++)
            r[i] = -(K[i][0] * q1[0] + K[i][1] * q1[1]) - C[i] * (v[i] + 0.5 * h * a[i]);
        double dB = B[0][0] * B[1][1] - B[0][1] * B[1][0];
        a1[0] = (B[1][1] * r[0] - B[0][1] * r[1]) / dB;
        a1[1] = (B[0][0] * r[1] - B[1][0] * r[0]) / dB;
        A[0][col] = q1[0];
        A[1][col] = q1[1];
        A[2][col] = v[0] + 0.5 * h * (a[0] + a1[0]);
        A[3][col] = v[1] + 0.5 * h * (a[1] + a1[1]);
    }
}

/* Damping does not lower the explicit limit 2/omega_max: a mode's
   recursion (1 + eta) z^2 - (2 - W^2) z + (1 - eta) keeps |z| <= 1 for W <=
   2 at any eta >= 0; checked here on the coupled, non-proportionally damped
   linearised system, and just above 2/omega_max a mode grows. */
Test(damping, explicit_limit_is_unchanged_by_damping)
{
    const double cs[] = {0.0, 0.05, 1.0, 30.0, 1e4};
    for (int a = 0; a < 5; a++)
        for (int b = 0; b < 5; b++) {
            ci_params p = {6.0, 1.0, 0.1, 0.05, 2, 0.0};
            ci_options o;
            ci_options_default(&o);
            o.c_u = cs[a];
            o.c_f = cs[b];
            fo_sys sy;
            fo_sys_init(&sy, &p, &o);
            double u0 = -0.3, f = 0.4, w = sqrt(fo_omega2_max(&sy, 1, u0, f)), A[4][4];
            explicit_amp_matrix(&sy, u0, f, 2.0 / w * (1.0 - 1e-6), A);
            double g_in = growth(A, 2000);
            cr_assert(g_in < 1.0 + 1e-3, "c %g %g: grows %.9g below 2/omega_max", cs[a], cs[b],
                      g_in);
            explicit_amp_matrix(&sy, u0, f, 2.0 / w * 1.05, A);
            double g_out = growth(A, 2000);
            cr_assert(g_out > 1.0 + 1e-4, "c %g %g: only %.9g above 2/omega_max", cs[a], cs[b],
                      g_out);
        }
}

static ci_result solve_ok(ci_model model, const ci_params *p, const ci_options *o)
{
    ci_result r;
    ci_error e = {0};
    ci_status st = ci_solve(model, p, o, &r, &e);
    cr_assert_eq(st, CI_OK, "%s: %s", e.field, e.message);
    return r;
}

static double adaptive_cr(const ci_params *p, const ci_options *o)
{
    ci_options q = *o;
    q.integrator = CI_INT_ADAPTIVE;
    q.tolerance = 1e-10;
    q.history = 0;
    ci_result r = solve_ok(CI_MODEL_FIRST_ORDER, p, &q);
    double cr = r.cr_raw;
    ci_result_free(&r);
    return cr;
}

/* The issue's requests: c_u = c_f = 10 at m = 6, v = 1, e = 0.01 (rk4 used to
   diverge at its undamped step 0.3256); auto at m = 14.94, v = 0.1945, e =
   0, zeta_u 0.40, zeta_f 0.07 (auto used to answer linear, C_R 1, estimate
   0 against the damped 0.25).  Both now within their estimate of adaptive. */
Test(damping, issue_requests_answered_within_estimate)
{
    ci_params p = {6.0, 1.0, 0.01, 0.0, 1, 0.0};
    ci_options o;
    ci_options_default(&o);
    o.history = 0;
    o.c_u = o.c_f = 10.0;
    double ref = adaptive_cr(&p, &o);
    ci_result r = solve_ok(CI_MODEL_FIRST_ORDER, &p, &o);
    cr_assert_eq(r.integrator, CI_INT_RK4);
    cr_assert(r.error_estimate > 0.0 && fabs(r.cr_raw - ref) <= r.error_estimate,
              "rk4 %.12g vs %.12g, estimate %g", r.cr_raw, ref, r.error_estimate);
    cr_assert(r.step_limit < 0.3256, "the damped limit %g", r.step_limit);
    ci_result_free(&r);
    r = solve_ok(CI_MODEL_AUTO, &p, &o);
    cr_assert(fabs(r.cr_raw - ref) <= r.error_estimate, "auto %.12g vs %.12g", r.cr_raw, ref);
    ci_result_free(&r);

    ci_params q = {14.94, 0.1945, 0.0, 0.0, 1, 0.0};
    ci_options_default(&o);
    o.history = 0;
    o.c_u = 2.0 * 0.40 * q.v * sqrt(q.m);
    o.c_f = 0.07 * q.v;
    ref = adaptive_cr(&q, &o);
    cr_assert(ref < 0.3, "the damped answer %g", ref);
    r = solve_ok(CI_MODEL_AUTO, &q, &o);
    cr_assert_eq(r.model, CI_MODEL_FIRST_ORDER, "auto chose %s", ci_model_name(r.model));
    cr_assert(r.error_estimate > 0.0 && fabs(r.cr_raw - ref) <= r.error_estimate,
              "auto %.12g vs %.12g, estimate %g", r.cr_raw, ref, r.error_estimate);
    cr_assert(strstr(r.reason, "damping") != NULL, "%s", r.reason);
    ci_result_free(&r);
    r = solve_ok(CI_MODEL_FIRST_ORDER, &q, &o);
    cr_assert(fabs(r.cr_raw - ref) <= r.error_estimate, "rk4 %.12g vs %.12g", r.cr_raw, ref);
    ci_result_free(&r);
    /* the linear model ignores damping: no estimate claimed */
    r = solve_ok(CI_MODEL_LINEAR, &q, &o);
    cr_assert_eq(r.error_estimate, -1.0);
    cr_assert(tu_has_code(&r, CI_WARN_LINEAR_IGNORES_DAMPING));
    ci_result_free(&r);
}

/* A fixed step above the damped limit is refused naming options.step, at
   impact and where the limit falls during the run (forced: the
   divergence names it too). */
Test(damping, fixed_step_above_damped_limit_names_step)
{
    ci_params p = {6.0, 1.0, 0.01, 0.0, 1, 0.0};
    ci_options o;
    ci_options_default(&o);
    o.history = 0;
    o.c_u = o.c_f = 10.0;
    o.step = 0.3256;
    ci_result r;
    ci_error e = {0};
    cr_assert_eq(ci_solve(CI_MODEL_FIRST_ORDER, &p, &o, &r, &e), CI_EUNSTABLE);
    cr_assert_str_eq(e.field, "options.step");
    o.allow_unstable = 1;
    ci_status st = ci_solve(CI_MODEL_FIRST_ORDER, &p, &o, &r, &e);
    cr_assert_eq(st, CI_EUNSTABLE, "%s", ci_status_name(st));
    cr_assert_str_eq(e.field, "options.step");
    /* just below the limit it answers */
    o.allow_unstable = 0;
    o.step = 0.0;
    ci_result a = solve_ok(CI_MODEL_FIRST_ORDER, &p, &o);
    o.step = 0.5 * a.step_limit;
    ci_result_free(&a);
    a = solve_ok(CI_MODEL_FIRST_ORDER, &p, &o);
    ci_result_free(&a);
}
