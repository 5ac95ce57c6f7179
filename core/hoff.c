/* hoff.c - Hoff's constant-rate problem (hoff.h): the flexural equation
 * with the end driven at u0 = -tau, integrated with GSL's rk8pd and step
 * control until dP/dtau = -1 + f f'/2 turns from negative to >= 0; the
 * maximum is then located by re-stepping from the start of the accepted
 * step (a one-step method needs no history, so one step of any length
 * inside the accepted one is as accurate as the step itself), as in
 * fo_adaptive.c. */
#include "colimpact/hoff.h"

#include "core_int.h"
#include "ode.h"
#include "roots.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>

typedef struct {
    double e, v2; /* imperfection, v^2 */
} hoff_sys;

/* P = u0 + (f^2 - e^2)/4 with u0 = -tau. */
static double hoff_P(const hoff_sys *hs, double tau, double f)
{
    return -tau + 0.25 * (f * f - hs->e * hs->e);
}

/* y = (f, f'):  v^2/2 f'' = e/2 - (1 + P) f/2. */
static int hoff_rhs(double t, const double y[], double dy[], void *params)
{
    const hoff_sys *hs = params;
    double P = hoff_P(hs, t, y[0]);
    dy[0] = y[1];
    dy[1] = (hs->e - (1.0 + P) * y[0]) / hs->v2;
    return GSL_SUCCESS;
}

/* dP/dtau = u0' + f f'/2 = -1 + f f'/2: the event (a maximum of compression
   where it turns from < 0 to >= 0). */
static double hoff_dP(const double y[2])
{
    return -1.0 + 0.5 * y[0] * y[1];
}

/* Largest |omega| of the tangent flexural equation: d f''/df = -(1 + P + f^2/2)/v^2. */
static double hoff_omega(const hoff_sys *hs, double tau, const double y[2])
{
    double k = 1.0 + hoff_P(hs, tau, y[0]) + 0.5 * y[0] * y[0];
    return sqrt(fabs(k) / hs->v2);
}

static double hoff_event_at(double tau, void *ctx)
{
    double y[2];
    ode_at(ctx, tau, y);
    return hoff_dP(y);
}

static ci_status hoff_check(const ci_params *p, double tol, ci_error *err)
{
    /* Reuse the parameter checks for v, e, alpha; m, N and eps_E are ignored. */
    ci_params q = {CI_M_MAX, p->v, p->e, p->alpha, 1, 0.0};
    ci_status st = ci_params_check(&q, err);
    if (st != CI_OK)
        return st;
    if (!isfinite(tol) || tol < 1e-13 || tol > 1e-3)
        return err_fail(err, CI_EINVAL, "tol", "tol = %g must be in [1e-13, 1e-3]", tol);
    if (p->e == 0.0 && p->alpha == 0.0)
        return err_fail(err, CI_EMODEL, "params.e",
                        "with e = alpha = 0 the column stays straight (f = 0) and the load "
                        "-P = tau grows without bound: no ultimate load; give e != 0 or alpha > 0");
    if (p->e * p->alpha >= 1.0)
        return err_fail(err, CI_EMODEL, "params.alpha",
                        "e alpha = %g >= 1: the flexural motion shortens the column faster than "
                        "the end advances, so it is never compressed",
                        p->e * p->alpha);
    return CI_OK;
}

ci_status ci_hoff_ultimate(const ci_params *p, double tol, ci_hoff *out, ci_error *err)
{
    ci_status st = hoff_check(p, tol, err);
    if (st != CI_OK)
        return st;
    hoff_sys hs = {p->e, p->v * p->v};
    gsl_odeiv2_system sys = {hoff_rhs, NULL, 2, &hs};
    /* Absolute error scaled by the size of f (and of f', about f/v). */
    double fs = fabs(p->e) + 2.0 * p->alpha * p->v;
    const double scale[2] = {fs, fs / p->v};
    ode_solver ode;
    st = ode_open(&ode, sys, gsl_odeiv2_control_scaled_new(tol, tol, 1.0, 0.0, scale, 2), "tol",
                  err);
    if (st != CI_OK)
        return st;
    /* Impact: f = e, f' = 2 alpha; the time scale of the passage through
       the Euler load is v^(2/3) (the Airy equation f'' = (tau - 1) f / v^2). */
    double y[2] = {p->e, 2.0 * p->alpha}, t = 0.0;
    const double h_airy = 0.25 * cbrt(hs.v2);
    double h = fmin(h_airy, 0.01 / fmax(hoff_omega(&hs, t, y), 1e-300));
    long steps = 0;
    for (;;) {
        if (steps >= CI_HOFF_STEPS_MAX) {
            st = err_fail(err, CI_ELIMIT, "params.v",
                          "Hoff's problem needs more than %ld steps (at tau = %.6g)",
                          CI_HOFF_STEPS_MAX, t);
            goto out;
        }
        if (t >= CI_HOFF_TAU_MAX) {
            st = err_fail(err, CI_EMODEL, "params.e",
                          "no maximum of compression by tau = %g (load %.6g P_E): the "
                          "imperfection e = %g (and alpha = %g) is too small to end the "
                          "linear load growth in time",
                          CI_HOFF_TAU_MAX, -hoff_P(&hs, t, y[0]), p->e, p->alpha);
            goto out;
        }
        /* A step spans at most half a radian of the flexural mode, so dP/dtau
           cannot cross zero twice inside it. */
        double hlim = fmin(h_airy, 0.5 / fmax(hoff_omega(&hs, t, y), 1e-300));
        hlim = fmin(hlim, CI_HOFF_TAU_MAX - t);
        double t1 = t;
        if ((st = ode_advance(&ode, &t1, hlim, &h, y, err)))
            goto out;
        steps++;
        double g1 = hoff_dP(y);
        if (g1 >= 0.0) {
            double g0 = fmin(hoff_dP(ode.y0), -1e-300);
            double tp = roots_find(hoff_event_at, &ode, t, t1, g0, g1, 1e-14 * (1.0 + t1));
            double yp[2];
            ode_at(&ode, tp, yp);
            out->peak_load = -hoff_P(&hs, tp, yp[0]);
            out->tau_peak = tp;
            out->f_peak = yp[0];
            out->steps = steps;
            st = CI_OK;
            goto out;
        }
        t = t1;
    }
out:
    ode_close(&ode);
    return st;
}
