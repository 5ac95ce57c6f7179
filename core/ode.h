/* ode.h - what the adaptive paths share (fo_adaptive.c, hoff.c): GSL's
 * Runge-Kutta-Prince-Dormand 8(9) with step control, and a second stepper
 * that re-steps from the start of the last accepted step to any time inside
 * it (a one-step method needs no history, so that single step is as
 * accurate as the accepted one): event location and history samples. */
#ifndef ODE_H
#define ODE_H

#include "core_int.h"

#include <gsl/gsl_odeiv2.h>

#define ODE_DIM_MAX 8

typedef struct {
    gsl_odeiv2_system sys;
    gsl_odeiv2_step *step, *restep;
    gsl_odeiv2_control *ctl;
    gsl_odeiv2_evolve *ev;
    double t0, y0[ODE_DIM_MAX]; /* start of the last accepted step */
} ode_solver;

/* Allocate the solver of sys (dimension <= ODE_DIM_MAX) with the step
 * control ctl, which it takes over.  CI_ENOMEM (err names field) when an
 * allocation failed; then everything is freed. */
ci_status ode_open(ode_solver *o, gsl_odeiv2_system sys, gsl_odeiv2_control *ctl, const char *field,
                   ci_error *err);
void ode_close(ode_solver *o);

/* One accepted step from *t of at most hlim; *h is the proposed size (GSL
 * updates it), y the state.  CI_EMODEL (field "params") when the solver
 * fails or the state is no longer finite. */
ci_status ode_advance(ode_solver *o, double *t, double hlim, double *h, double *y, ci_error *err);

/* The state y at tau within the last accepted step. */
void ode_at(ode_solver *o, double tau, double *y);

/* Forget the step history after a switch of the right-hand side. */
void ode_reset(ode_solver *o);

#endif
