/* ode.c - rk8pd with step control and re-stepping (see ode.h). */
#include "ode.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <string.h>

ci_status ode_open(ode_solver *o, gsl_odeiv2_system sys, gsl_odeiv2_control *ctl, const char *field,
                   ci_error *err)
{
    memset(o, 0, sizeof *o);
    o->sys = sys;
    o->ctl = ctl;
    if (sys.dimension <= ODE_DIM_MAX) {
        o->step = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, sys.dimension);
        o->restep = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, sys.dimension);
        o->ev = gsl_odeiv2_evolve_alloc(sys.dimension);
    }
    if (!o->step || !o->restep || !o->ctl || !o->ev) {
        ode_close(o);
        return err_fail(err, CI_ENOMEM, field, "cannot allocate the ODE solver");
    }
    return CI_OK;
}

void ode_close(ode_solver *o)
{
    if (o->ev)
        gsl_odeiv2_evolve_free(o->ev);
    if (o->ctl)
        gsl_odeiv2_control_free(o->ctl);
    if (o->step)
        gsl_odeiv2_step_free(o->step);
    if (o->restep)
        gsl_odeiv2_step_free(o->restep);
    memset(o, 0, sizeof *o);
}

ci_status ode_advance(ode_solver *o, double *t, double hlim, double *h, double *y, ci_error *err)
{
    size_t n = o->sys.dimension;
    o->t0 = *t;
    memcpy(o->y0, y, n * sizeof *y);
    if (*h > hlim)
        *h = hlim;
    double t1 = *t;
    int gs = gsl_odeiv2_evolve_apply(o->ev, o->ctl, o->step, &o->sys, &t1, *t + hlim, h, y);
    int finite = 1;
    for (size_t i = 0; i < n; i++)
        finite &= isfinite(y[i]) != 0;
    if (gs != GSL_SUCCESS || !finite)
        return err_fail(err, CI_EMODEL, "params", "the ODE solver failed at tau = %.6g (%s)", *t,
                        gs != GSL_SUCCESS ? gsl_strerror(gs) : "non-finite state");
    *t = t1;
    return CI_OK;
}

void ode_at(ode_solver *o, double tau, double *y)
{
    size_t n = o->sys.dimension;
    double yerr[ODE_DIM_MAX];
    memcpy(y, o->y0, n * sizeof *y);
    if (tau == o->t0)
        return;
    gsl_odeiv2_step_reset(o->restep);
    gsl_odeiv2_step_apply(o->restep, o->t0, tau - o->t0, y, yerr, NULL, NULL, &o->sys);
}

void ode_reset(ode_solver *o)
{
    gsl_odeiv2_evolve_reset(o->ev);
    gsl_odeiv2_step_reset(o->step);
}
