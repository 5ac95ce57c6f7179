/* test_fe_checks.c - the corotational element of fe_beam.h against exact and
 * benchmark solutions (field notes "Exact and benchmark solutions"): the
 * simply supported bending frequencies with the lumped mass, a cantilever
 * rolled up by an end moment, and Mattiasson's elastica.  Statics by Newton
 * iterations with the central finite-difference tangent of the assembled
 * internal force, under load increments.  Units: L = EI = 1. */
#include "fe_beam.h"
#include "testutil.h"

#include <criterion/criterion.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_permutation.h>
#include <gsl/gsl_sort_vector.h>
#include <gsl/gsl_vector.h>
#include <math.h>
#include <string.h>

TestSuite(fe_checks, .init = tu_setup);

enum { NEL_MAX = 32 };

/* ---- 1. simply supported frequencies ---------------------------------- */

/* First two bending frequencies of a simply supported straight beam of n
   elements, L = 1, EI = 1, rho A = 1, rho I = rI: stiffness by central
   differences of fe_beam_force at the reference state, lumped mass and
   rotary inertia of fe_beam.h, dofs y_1..y_{n-1}, phi_0..phi_n. */
static void ss_frequencies(int n, double rI, double w[2])
{
    fe_beam el[NEL_MAX];
    double x[NEL_MAX + 1], y[NEL_MAX + 1], ph[NEL_MAX + 1];
    for (int i = 0; i <= n; i++) {
        x[i] = (double)i / n;
        y[i] = ph[i] = 0.0;
    }
    for (int k = 0; k < n; k++)
        fe_beam_init(&el[k], (fe_xy){x[k], 0.0}, (fe_xy){x[k + 1], 0.0},
                     (fe_section){1.0, 1.0, 1.0, rI}, 1);
    const int nd = 2 * n;
    gsl_matrix *K = gsl_matrix_calloc((size_t)nd, (size_t)nd);
    gsl_matrix *M = gsl_matrix_calloc((size_t)nd, (size_t)nd);
    double Kd[2 * NEL_MAX * 2 * NEL_MAX];
    tu_fe_tangent(el, n, x, y, ph, 1e-6, Kd);
    for (int i = 0; i < nd; i++)
        for (int j = 0; j < nd; j++)
            gsl_matrix_set(K, (size_t)i, (size_t)j, Kd[i * nd + j]);
    for (int i = 0; i < nd; i++)
        for (int j = 0; j < i; j++) {
            double s = 0.5 * (gsl_matrix_get(K, (size_t)i, (size_t)j) +
                              gsl_matrix_get(K, (size_t)j, (size_t)i));
            gsl_matrix_set(K, (size_t)i, (size_t)j, s);
            gsl_matrix_set(K, (size_t)j, (size_t)i, s);
        }
    for (int k = 0; k < n; k++) {
        double m = fe_beam_node_mass(&el[k]), J = fe_beam_node_inertia(&el[k]);
        /* translational mass on the free y dofs (the pinned ends carry none) */
        if (k >= 1)
            *gsl_matrix_ptr(M, (size_t)(k - 1), (size_t)(k - 1)) += m;
        if (k + 1 <= n - 1)
            *gsl_matrix_ptr(M, (size_t)k, (size_t)k) += m;
        *gsl_matrix_ptr(M, (size_t)(n - 1 + k), (size_t)(n - 1 + k)) += J;
        *gsl_matrix_ptr(M, (size_t)(n + k), (size_t)(n + k)) += J;
    }
    gsl_vector *ev = gsl_vector_alloc((size_t)nd);
    gsl_eigen_gensymm_workspace *ws = gsl_eigen_gensymm_alloc((size_t)nd);
    cr_assert_eq(gsl_eigen_gensymm(K, M, ev, ws), GSL_SUCCESS);
    gsl_sort_vector(ev);
    for (int i = 0; i < 2; i++)
        w[i] = sqrt(gsl_vector_get(ev, (size_t)i));
    gsl_eigen_gensymm_free(ws);
    gsl_vector_free(ev);
    gsl_matrix_free(K);
    gsl_matrix_free(M);
}

/* Exact: the simply supported Rayleigh beam (rotary inertia rho I, which
   fe_beam.h lumps at the nodes), omega_k = b^2 sqrt(EI/(rho A)) /
   sqrt(1 + r^2 b^2), b = k pi/L; with r^2 = 1e-6 it lies 4.9e-6 (k = 1) and
   2.0e-5 (k = 2) under the Euler-Bernoulli (k pi/L)^2 sqrt(EI/(rho A)).
   Order: the textbook expectation for a lumped (diagonal) mass is second
   order, but measured here it is fourth (probably because the condensed
   Hermite stiffness is nodally exact on this uniform mesh; not proven here): mode 1 errors
   -7.2588e-3, -3.0506e-4, -1.7130e-5, -1.0811e-6 at 2, 4, 8, 16 elements (orders 4.57, 4.15, 3.99);
   mode 2 -7.2575e-3, -3.0499e-4, -1.7134e-5 at 4, 8, 16 (orders 4.57, 4.15), from below.  Against
   Euler-Bernoulli at 16 elements: -6.0e-6 and -3.7e-5 (the rotary-inertia shift dominates).  The
   second mode needs at least two translational dofs (n >= 4): with n = 2 the second eigenvalue is a
   rotary-inertia mode (omega 4000). */
Test(fe_checks, simply_supported_frequencies)
{
    const int ns[] = {2, 4, 8, 16};
    const double r2 = 1e-6; /* rho I / rho A = r^2 */
    double err[2][4], eb_err[2] = {0.0, 0.0};
    for (int m = 0; m < 4; m++) {
        double w[2];
        ss_frequencies(ns[m], r2, w);
        for (int k = 0; k < 2; k++) {
            double b2 = (k + 1) * (k + 1) * CI_PI_T * CI_PI_T, eb = b2; /* (k pi/L)^2 */
            double ex = eb / sqrt(1.0 + r2 * b2);                       /* Rayleigh beam */
            err[k][m] = w[k] / ex - 1.0;
            cr_log_info("n = %2d, mode %d: omega %.8g, exact %.8g (Euler-Bernoulli %.8g), error "
                        "%+.4e (against Euler-Bernoulli %+.4e)",
                        ns[m], k + 1, w[k], ex, eb, err[k][m], w[k] / eb - 1.0);
            if (m == 3)
                eb_err[k] = w[k] / eb - 1.0;
        }
    }
    for (int k = 0; k < 2; k++)
        for (int m = k; m < 3; m++) {
            double p = tu_order(fabs(err[k][m]), fabs(err[k][m + 1]));
            cr_log_info("mode %d, n = %d -> %d: observed order %.4f", k + 1, ns[m], ns[m + 1], p);
            cr_assert(p > 3.8 && p < 4.8, "mode %d, n %d -> %d: order %.4f", k + 1, ns[m],
                      ns[m + 1], p);
            if (m == 2) /* the finest pair */
                cr_assert(p > 3.8 && p < 4.3, "mode %d, n 8 -> 16: order %.4f", k + 1, p);
        }
    for (int k = 0; k < 2; k++)
        for (int m = k; m < 4; m++)
            cr_assert(err[k][m] < 0.0, "mode %d, n %d: error %+.3e (lumped: from below)", k + 1,
                      ns[m], err[k][m]);
    cr_assert(fabs(err[0][3]) < 2e-6, "mode 1 at 16 elements: %+.4e", err[0][3]);
    cr_assert(fabs(err[1][3]) < 3e-5, "mode 2 at 16 elements: %+.4e", err[1][3]);
    /* and against the Euler-Bernoulli (k pi/L)^2 sqrt(EI/(rho A)) itself */
    cr_assert(fabs(eb_err[0]) < 1e-5 && fabs(eb_err[1]) < 5e-5,
              "Euler-Bernoulli at 16 elements: %+.4e, %+.4e", eb_err[0], eb_err[1]);
}

/* ---- statics: cantilever along x, clamped at the origin --------------- */

typedef struct {
    int n;
    fe_beam el[NEL_MAX];
    double q[NEL_MAX + 1][3]; /* node 0 clamped */
} cantilever;

static void cant_init(cantilever *c, int n, double EA, int geo)
{
    c->n = n;
    for (int i = 0; i <= n; i++) {
        c->q[i][0] = (double)i / n;
        c->q[i][1] = c->q[i][2] = 0.0;
    }
    for (int k = 0; k < n; k++)
        fe_beam_init(&c->el[k], (fe_xy){(double)k / n, 0.0}, (fe_xy){(double)(k + 1) / n, 0.0},
                     (fe_section){EA, 1.0, 1.0, 1e-6}, geo);
}

/* internal force on the free dofs (nodes 1..n, 3 each) */
static void cant_force(const cantilever *c, double *f)
{
    memset(f, 0, sizeof(double) * (size_t)(3 * c->n));
    for (int k = 0; k < c->n; k++) {
        double fe[6];
        fe_beam_force(&c->el[k], c->q[k], c->q[k + 1], fe, NULL);
        for (int a = 0; a < 3; a++) {
            if (k >= 1)
                f[3 * (k - 1) + a] += fe[a];
            f[3 * k + a] += fe[3 + a];
        }
    }
}

/* Newton on f_int(q) = F (F on the free dofs), FD tangent; returns the
   final residual norm. */
static double cant_newton(cantilever *c, const double *F)
{
    const int nd = 3 * c->n;
    double f[3 * NEL_MAX], fp[3 * NEL_MAX], fmn[3 * NEL_MAX];
    gsl_matrix *K = gsl_matrix_alloc((size_t)nd, (size_t)nd);
    gsl_vector *r = gsl_vector_alloc((size_t)nd), *dq = gsl_vector_alloc((size_t)nd);
    gsl_permutation *pm = gsl_permutation_alloc((size_t)nd);
    const double h = 1e-7;
    double res = 0.0;
    for (int it = 0; it < 50; it++) {
        cant_force(c, f);
        res = 0.0;
        for (int i = 0; i < nd; i++) {
            gsl_vector_set(r, (size_t)i, F[i] - f[i]);
            res = fmax(res, fabs(F[i] - f[i]));
        }
        if (res < 1e-10)
            break;
        for (int j = 0; j < nd; j++) {
            double *qj = &c->q[1 + j / 3][j % 3], save = *qj;
            *qj = save + h;
            cant_force(c, fp);
            *qj = save - h;
            cant_force(c, fmn);
            *qj = save;
            for (int i = 0; i < nd; i++)
                gsl_matrix_set(K, (size_t)i, (size_t)j, (fp[i] - fmn[i]) / (2.0 * h));
        }
        int sg;
        gsl_linalg_LU_decomp(K, pm, &sg);
        gsl_linalg_LU_solve(K, pm, r, dq);
        double step = 0.0;
        for (int j = 0; j < nd; j++) {
            c->q[1 + j / 3][j % 3] += gsl_vector_get(dq, (size_t)j);
            step = fmax(step, fabs(gsl_vector_get(dq, (size_t)j)));
        }
        if (step < 1e-13) { /* converged to rounding: the residual left is the force rounding */
            cant_force(c, f);
            res = 0.0;
            for (int i = 0; i < nd; i++)
                res = fmax(res, fabs(F[i] - f[i]));
            break;
        }
    }
    gsl_permutation_free(pm);
    gsl_vector_free(dq);
    gsl_vector_free(r);
    gsl_matrix_free(K);
    return res;
}

/* ---- 2. end moment ----------------------------------------------------- */

/* Pure end moment M = phi EI/L at 16 elements (geometric term on: its
   bowing term makes the chord of a uniformly bent element the arc chord to
   second order), 32 load increments per 2 pi.  EA = 1e6 EI/L^2.  Measured
   tip position errors, phi = pi/2: 1.1e-5, 7.0e-7, 4.4e-8 at 4, 8, 16
   elements; phi = pi: 1.3e-4, 7.9e-6, 4.9e-7 (fourth order); phi = 2 pi:
   the tip 3e-16 from the root, tip rotation 2 pi to 1e-9, every element
   end moment M within 1.1e-12, |N| under 1e-9.  Chord only (geometric 0)
   the error at 16 elements is 3.6e-4 at pi/2: not checked here. */
Test(fe_checks, end_moment_rolls_up)
{
    const int n = 16;
    cantilever c;
    cant_init(&c, n, 1e6, 1);
    double F[3 * NEL_MAX];
    const double targets[] = {0.5 * CI_PI_T, CI_PI_T, 2.0 * CI_PI_T};
    const int steps[] = {8, 8, 16}; /* increments from the previous target */
    double phi = 0.0;
    for (int t = 0; t < 3; t++) {
        double from = phi;
        for (int s = 1; s <= steps[t]; s++) {
            phi = from + (targets[t] - from) * s / steps[t];
            memset(F, 0, sizeof F);
            F[3 * n - 1] = phi; /* EI = L = 1 */
            double res = cant_newton(&c, F);
            cr_assert(res < 1e-6, "phi %g: Newton residual %g", phi, res);
        }
        double xt = c.q[n][0], yt = c.q[n][1], rt = c.q[n][2];
        double xe = sin(phi) / phi, ye = (1.0 - cos(phi)) / phi;
        double dev = 0.0, Nmax = 0.0;
        for (int k = 0; k < n; k++) {
            fe_beam_out o;
            double fe[6];
            fe_beam_force(&c.el[k], c.q[k], c.q[k + 1], fe, &o);
            dev = fmax(dev, fmax(fabs(-o.M1 - phi), fabs(o.M2 - phi)));
            Nmax = fmax(Nmax, fabs(o.N));
        }
        cr_log_info("phi %.6f: tip (%.8f, %.8f) rot %.8f; exact (%.8f, %.8f); "
                    "error %.3e; max |M - phi EI/L| %.3e, max |N| %.3e",
                    phi, xt, yt, rt, xe, ye, hypot(xt - xe, yt - ye), dev, Nmax);
        cr_assert(hypot(xt - xe, yt - ye) < 1e-6, "phi %g: tip (%.6f, %.6f) vs (%.6f, %.6f)", phi,
                  xt, yt, xe, ye);
        cr_assert(fabs(rt - phi) < 1e-9, "phi %g: tip rotation %.10f", phi, rt);
        cr_assert(dev < 1e-7 * phi, "phi %g: element moment off by %g", phi, dev);
    }
    /* the closed circle: the tip is back at the root */
    cr_assert(hypot(c.q[n][0], c.q[n][1]) < 1e-10, "circle: tip at (%.3e, %.3e)", c.q[n][0],
              c.q[n][1]);
}

/* ---- 3. Mattiasson's elastica ----------------------------------------- */

/* Tip load P = k EI/L^2, fixed direction (+y, perpendicular to the
   undeformed axis), 8 elements, geometric term on, EA = 1e6 EI/L^2 (axial
   strain under 1e-5), 10 increments per unit of k.  u/L = 1 - x_tip/L,
   v/L = y_tip/L, tip angle = tip rotation.  Largest error of the three
   (k = 10, v/L) measured: 4.5e-4 at 4 elements, 2.3e-5 at 8, 6.9e-6 at 32
   (the reference is rounded to 5e-6).  Asserted: 1e-3 as the benchmark,
   and 5e-5 at this mesh. */
Test(fe_checks, mattiasson_elastica)
{
    const int n = 8;
    const double ks[] = {1.0, 2.0, 5.0, 10.0};
    const double ref[4][3] = {{0.05643, 0.30172, 0.46135},
                              {0.16064, 0.49346, 0.78175},
                              {0.38763, 0.71379, 1.21537},
                              {0.55500, 0.81061, 1.43029}};
    cantilever c;
    cant_init(&c, n, 1e6, 1);
    double F[3 * NEL_MAX];
    double k = 0.0;
    for (int t = 0; t < 4; t++) {
        double from = k;
        int steps = (int)(10.0 * (ks[t] - from) + 0.5);
        for (int s = 1; s <= steps; s++) {
            k = from + (ks[t] - from) * s / steps;
            memset(F, 0, sizeof F);
            F[3 * n - 2] = k;
            double res = cant_newton(&c, F);
            cr_assert(res < 1e-6, "k %g: Newton residual %g", k, res);
        }
        double u = 1.0 - c.q[n][0], v = c.q[n][1], th = c.q[n][2];
        cr_log_info("k %4.1f: u/L %.6f (%.5f, %+.2e), v/L %.6f (%.5f, %+.2e), "
                    "angle %.6f (%.5f, %+.2e)",
                    k, u, ref[t][0], u - ref[t][0], v, ref[t][1], v - ref[t][1], th, ref[t][2],
                    th - ref[t][2]);
        cr_assert(fabs(u - ref[t][0]) < 1e-3, "k %g: u/L %.6f vs %.5f", k, u, ref[t][0]);
        cr_assert(fabs(v - ref[t][1]) < 1e-3, "k %g: v/L %.6f vs %.5f", k, v, ref[t][1]);
        cr_assert(fabs(th - ref[t][2]) < 1e-3, "k %g: angle %.6f vs %.5f", k, th, ref[t][2]);
        double worst = fmax(fabs(u - ref[t][0]), fmax(fabs(v - ref[t][1]), fabs(th - ref[t][2])));
        cr_assert(worst < 5e-5, "k %g: error %.2e at %d elements", k, worst, n);
    }
}
