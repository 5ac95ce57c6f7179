/*
 * hoff.h - the ultimate dynamic load: Hoff's constant-rate problem, the
 * m -> infinity limit of the first-order model (docs/model.md, the first-order model).
 *
 * The mass end is driven at constant rate, u0 = -tau (so u0'' = 0); the wall
 * end stays on the wall while P < 0; the flexural amplitude obeys the
 * contact equation with u0'' = 0,
 *
 *     v^2/2 f'' = e/2 - (1 + P) f/2,   P = u0 + (f^2 - e^2)/4 = -tau + (f^2 - e^2)/4,
 *     f(0) = e, f'(0) = 2 alpha.
 *
 * The ultimate load is the first maximum of compression -P, where
 * dP/dtau = -1 + f f'/2 crosses zero from below.  The linear load (-P = tau)
 * grows without bound; the first-order primary peak load approaches this
 * value as m grows (Fig. 14 of the paper).  Units as in colimpact.h: time
 * tau, f in units of r, loads in units of P_E.
 */
#ifndef CI_HOFF_H
#define CI_HOFF_H

#include "colimpact/colimpact.h"

/* The search for the maximum gives up (CI_EMODEL, field "params.e") past
   this tau, and (CI_ELIMIT) after this many ODE steps. */
#define CI_HOFF_TAU_MAX   1e4
#define CI_HOFF_STEPS_MAX 2000000L

/* The answer: the ultimate load and where it occurs. */
typedef struct {
    double peak_load; /* first maximum of compression -P, units of P_E (> 0) */
    double tau_peak;  /* tau of the maximum (the end has moved u0 = -tau_peak) */
    double f_peak;    /* flexural amplitude f/r there */
    long steps;       /* accepted ODE steps up to the maximum */
} ci_hoff;

/* Solve Hoff's constant-rate problem for p->v, p->e, p->alpha (p->m, p->N,
 * p->eps_E are ignored: N enters the first-order model only through
 * s alpha u0'', which vanishes here) with GSL's Runge-Kutta-Prince-Dormand
 * 8(9), relative tolerance tol in [1e-13, 1e-3] (absolute tolerance tol
 * times the scale of f), and locate the maximum by re-stepping from the start
 * of the accepted step that contains it.
 *
 * Returns CI_OK and fills *out; or CI_EINVAL ("params.v", "params.e",
 * "params.alpha", "tol") for bad input; CI_EMODEL with field "params.e" when
 * there is no maximum: e = alpha = 0 (f stays 0, the load grows linearly
 * without bound) or none found by tau = CI_HOFF_TAU_MAX (imperfection too
 * small), and with field "params.alpha" when e alpha >= 1 (the end is never
 * compressed); CI_ELIMIT past CI_HOFF_STEPS_MAX steps; CI_ENOMEM if the ODE
 * solver cannot be allocated.  err may be NULL.  The caller owns p, out and
 * err; the call frees what it allocates (the GSL stepper) before returning,
 * keeps no state and does no I/O.  Thread-safe.  Call
 * gsl_set_error_handler_off() once in the application first. */
ci_status ci_hoff_ultimate(const ci_params *p, double tol, ci_hoff *out, ci_error *err);

#endif
