/* ode.h - what the adaptive paths share (fo_adaptive.c, hoff.c): GSL's
 * Runge-Kutta-Prince-Dormand 8(9) with step control, and a second stepper
 * that re-steps from the start of the last accepted step to any time inside
 * it (a one-step method needs no history, so that single step is as
 * accurate as the accepted one): event location and history samples. */
#ifndef CI_ODE_H
#define CI_ODE_H

#include "ci_internal.h"

#include <gsl/gsl_odeiv2.h>

#define CI_ODE_DIM_MAX 8

typedef struct {
    gsl_odeiv2_system sys;
    gsl_odeiv2_step *step, *restep;
    gsl_odeiv2_control *ctl;
    gsl_odeiv2_evolve *ev;
    double t0, y0[CI_ODE_DIM_MAX]; /* start of the last accepted step */
} ci_ode;

/* Allocate the solver of sys (dimension <= CI_ODE_DIM_MAX) with the step
 * control ctl, which it takes over.  CI_ENOMEM (err names field) when an
 * allocation failed; then everything is freed. */
ci_status ci_ode_open(ci_ode *o, gsl_odeiv2_system sys, gsl_odeiv2_control *ctl, const char *field,
                      ci_error *err);
void ci_ode_close(ci_ode *o);

/* One accepted step from *t of at most hlim; *h is the proposed size (GSL
 * updates it), y the state.  CI_EMODEL (field "params") when the solver
 * fails or the state is no longer finite. */
ci_status ci_ode_advance(ci_ode *o, double *t, double hlim, double *h, double *y, ci_error *err);

/* The state y at tau within the last accepted step. */
void ci_ode_at(ci_ode *o, double tau, double *y);

/* Forget the step history after a switch of the right-hand side. */
void ci_ode_reset(ci_ode *o);

#endif
