/* auto.h - measured error bounds of the cheap models and the `auto` model
 * choice (docs/model.md, where each model holds).  Internal to core/.
 *
 * Every bound is on |C_R - C_R_FE|, C_R_FE the converged finite element
 * answer (for the first-order model its cr_liftoff, docs/model.md, what a solve reports), in the
 * C_R's own units (absolute).  The constants come from measurements listed
 * in auto.c; tests/test_auto.c checks the bounds against finite elements on
 * a sample of scenes.  Pure functions, no state. */
#ifndef AUTO_H
#define AUTO_H

#include "core_int.h"

/* Axial inertia (which both cheap models neglect) and the O(eps_E) terms:
   a w^2 + b / transits^2 + c eps_E, w = N pi v sqrt(eps_E), transits =
   sqrt(m) / (N sqrt(eps_E)).  Returns -1 when eps_E is unknown (0). */
double auto_axial_bound(const ci_params *p);

/* The linear solution against the first-order model: 0 for e = alpha = 0
   (exact), K e^2 / (1 - P)^2 for alpha = 0 below the Euler line (P = v
   sqrt(m) < 1), else HUGE_VAL (no measured bound).  Axial part excluded. */
double auto_linear_bound(const ci_params *p);

/* The first-order model from its own solve: the integrator's error (2 tol
   for the explicit and paper steppers at tolerance tol, 0 for adaptive
   below 1e-8), the O(alpha^2) terms (2 alpha^2/m), the alpha f coupling
   (0.15 alpha f_max, trusted up to alpha f_max = 0.1, HUGE_VAL beyond).
   Axial part excluded. */
double auto_fo_bound(const ci_params *p, ci_integrator integ, double tol, double f_max);

/* 1 when the options ask for damping (c_u or c_f nonzero): only the
   first-order model has it. */
int auto_damped(const ci_options *o);

/* The first-order model's integration error on C_R with damping, against
   the converged first-order answer (the finite element model has no
   damping, so no model error against it is claimed): 15 tol for rk4 at
   tolerance tol (measured, auto.c), tol for adaptive; HUGE_VAL (none) for
   explicit and paper, whose step does not resolve a fast damped mode
   (measured up to 150 tol). */
double auto_fo_damped_bound(ci_integrator integ, double tol);

/* Damping this many times faster than omega_max at impact (the largest
   damped |lambda|, in contact or off the wall) lies beyond where the
   damped bound was measured: auto_damped_stiff. */
#define AUTO_STIFF_RATIO 10.0

/* 1 when damping makes the system stiff beyond the measured range
   (AUTO_STIFF_RATIO). */
int auto_damped_stiff(const ci_params *p, const ci_options *o);

/* The integration error of a damped first-order C_R (cr, from a run with
   options run) measured after the fact where the bound was not: C_R again
   at tolerance tol/16 (rk4: the first run's error about 16/15 of the
   difference) or tol/100 (adaptive), no lower than 1e-13, and twice the
   difference, at least bound.  -1 when the second run cannot be made (CI_ELIMIT, ...). */
double auto_fo_damped_posterior(const ci_params *p, const ci_options *run, double cr, double bound);

/* auto with damping: the adaptive integrator's tolerance where the
   fixed-ratio one needs more than max_steps (heavy damping, a stiff
   system); its bound is auto_fo_damped_bound of it. */
#define AUTO_STIFF_TOL 1e-8

/* Elements per bay a target C_R error suggests (measured mesh error about
   K / n^2), even, in [4, CI_FE_AUTO_MAX]. */
int auto_fe_elements(double target);

/* Finite elements refined to a target: solves (cr_only) at n/2 and n from
   auto_fe_elements(target) and doubles n until |C_R(n) - C_R(n/2)| (a bound
   on the error of C_R(n) for any convergence order >= 1) <= target or n
   would exceed nmax.  *n_out, *est_out: the mesh and its estimate.  o is
   the caller's options (history and cr_only ignored). */
ci_status auto_fe_refine(const ci_params *p, const ci_options *o, double target, int nmax,
                         int *n_out, double *est_out, ci_error *err);

/* A warning decided before the result it goes into: its code and its
   text (an empty text: no warning). */
typedef struct {
    ci_warning_code code;
    char text[CI_WARNING_LEN];
} auto_warning;

/* A model choice: which model, how to run it and why.  A plain value (the
   texts are arrays), filled by auto_choose or auto_fe_mesh. */
typedef struct {
    ci_model model;
    ci_options run;  /* the options to run it with (tolerance, fe_elements) */
    double estimate; /* the error bound or estimate on C_R (absolute), -1: none */
    char reason[sizeof((ci_result *)NULL)->reason]; /* one sentence, the deciding numbers */
    auto_warning warn;                              /* empty, or why the target could not be met */
    int have_pass1;                                 /* 1: the caller's pass1 holds the first pass */
} auto_choice;

/* auto_fe_refine to target, the mesh put in c->run.fe_elements and its
   estimate in c->estimate; c->warn says so when the estimate stays above
   target (c's other members untouched). */
ci_status auto_fe_mesh(const ci_params *p, const ci_options *o, double target, auto_choice *c,
                       ci_error *err);

/* The auto choice: the cheapest model whose bound meets the target
   (o->accuracy, or CI_ACCURACY_DEFAULT): linear, then first-order, then
   finite elements when eps_E is known; with damping the first-order model
   (the only one with damping) and its integration bound, run by the
   adaptive integrator at AUTO_STIFF_TOL where the request's needs more
   than max_steps.  Fills all of *c.  The first-order
   bound needs that model's own run: when first_order is chosen, pass1
   holds its first pass (c->run with history 0, to o->tau_end) and
   c->have_pass1 = 1, so that the caller does not repeat it; otherwise
   pass1 owns nothing.  May run cr_only finite element solves. */
ci_status auto_choose(const ci_params *p, const ci_options *o, auto_choice *c, ci_result *pass1,
                      ci_error *err);

#endif
