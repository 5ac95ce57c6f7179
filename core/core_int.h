/* core_int.h - shared inside core/: the first-order system, the result
 * recorder every model drives, error helper.  Not part of the public API. */
#ifndef CORE_INT_H
#define CORE_INT_H

#include "colimpact/colimpact.h"

#include <stdarg.h>

#define CI_PI 3.14159265358979323846

/* min(0, x) without a libm call in hot loops (x is never NaN there). */
static inline double ci_min0(double x)
{
    return x < 0.0 ? x : 0.0;
}

ci_status err_fail(ci_error *err, ci_status st, const char *field, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* 1 when the caller has asked the run to stop (colimpact.h, ci_options.cancel). */
static inline int core_cancelled(const ci_options *o)
{
    return o->cancel && atomic_load_explicit(o->cancel, memory_order_relaxed) != 0;
}

/* The check of a loop, called once per step: reads the flag at the first
 * call and then every `every` calls.  *countdown starts at 1. */
static inline int core_cancel_tick(const ci_options *o, int *countdown, int every)
{
    if (--*countdown > 0)
        return 0;
    *countdown = every;
    return core_cancelled(o);
}

/* The error of a stopped run. */
ci_status err_cancelled(ci_error *err, const char *what, long steps);

/* ---- one point of a response, any model ------------------------------ */
typedef struct {
    double tau, u0, du0, f, df; /* state */
    double P, P1;               /* average and wall-end load (P1 = 0 off the wall) */
    int contact;
} rec_point;

/* ---- the result recorder (results.c) ---------------------------------- *
 * Integrators report events and accepted steps; the recorder turns them
 * into C_R, contacts, peaks, energies, histories.  One per solve. */
typedef struct {
    ci_result *res;
    double m, v, e, a, s; /* parameters, s = (-1)^N */
    double H0, H_ref;     /* initial energy; reference of the current phase */
    double hist_dt;       /* sample spacing; samples at k*hist_dt */
    int hist_next;        /* next sample index */
    int in_contact;
    int cr_done, liftoff_done;
    int drift_reset_on_contact; /* 1 when H is conserved only in contact */
    int cr_only;                /* the run ends at the C_R moment */
} rec_state;

/* Allocates the history for o->history samples over [0, tau_hist_end]. */
ci_status rec_init(rec_state *r, ci_result *res, const ci_params *p, const ci_options *o,
                   double tau_hist_end, ci_error *err);
void rec_energy_at(const rec_state *r, const rec_point *pt, ci_energy *out);
void rec_contact_start(rec_state *r, const rec_point *pt);
void rec_contact_end(rec_state *r, const rec_point *pt);   /* lift-off: P reaches 0 */
void rec_p1_zero(rec_state *r, const rec_point *pt);       /* P1 back to 0 from compression */
void rec_velocity_zero(rec_state *r, const rec_point *pt); /* u0' reaches 0 */
void rec_step(rec_state *r, const rec_point *pt, double damping_work);

/* Next sample time wanted (returns 0 when the history is complete). */
int rec_want_sample(const rec_state *r, double *tau);
void rec_sample(rec_state *r, const rec_point *pt);
void rec_finish(rec_state *r, const rec_point *last);
/* Records a warning: its code and its text (printf, cut at CI_WARNING_LEN);
   nothing once CI_MAX_WARNINGS are recorded. */
void rec_warn(ci_result *res, ci_warning_code code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Hot-loop pieces of the recorder, inline. */
#include <math.h>

/* H of a point (docs/model.md, the first-order model). */
static inline double rec_H(const rec_state *r, const rec_point *pt)
{
    double v2 = r->v * r->v, fe = pt->f - r->e;
    return v2 * (pt->du0 * (0.5 * r->m * pt->du0 + r->s * r->a * pt->df) + 0.25 * pt->df * pt->df) +
           0.25 * fe * fe + 0.5 * pt->P * pt->P;
}

static inline ci_contact *current_contact(rec_state *r)
{
    int i = r->res->n_contacts - 1;
    return (i >= 0 && i < CI_MAX_CONTACTS) ? &r->res->contacts[i] : NULL;
}

/* A load value to track the peaks of the contact, the response, the primary phase. */
static inline void rec_load(rec_state *r, const rec_point *pt)
{
    ci_result *res = r->res;
    double c = -pt->P;
    ci_contact *ct = current_contact(r);
    if (ct && c > ct->peak_load) {
        ct->peak_load = c;
        ct->tau_peak = pt->tau;
    }
    if (c > res->peak_load) {
        res->peak_load = c;
        res->tau_peak = pt->tau;
    }
    if (!r->cr_done && c > res->peak_load_primary) {
        res->peak_load_primary = c;
        res->tau_peak_primary = pt->tau;
    }
    if (!r->cr_done && fabs(pt->f) > res->f_max_primary)
        res->f_max_primary = fabs(pt->f);
}

/* Energy drift with H of the point already computed. */
static inline void rec_step_h(rec_state *r, int contact, double H, double damping_work)
{
    ci_result *res = r->res;
    res->damping_work = damping_work;
    if (r->drift_reset_on_contact && !contact)
        return; /* H is conserved only in contact when alpha != 0 */
    double d = fabs(H + damping_work - r->H_ref) / r->H0;
    if (d > res->energy_drift)
        res->energy_drift = d;
}

/* ---- first-order model (fo_model.c) ----------------------------------- */
typedef struct {
    double m, v, e, a, s, v2;
    double c_u, c_f;
    /* Contact mass matrix is constant: its inverse (used when undamped) and
       1/(2 det M) for the tangent frequencies, computed once. */
    double ci11, ci12, ci22, half_inv_det;
} fo_sys;

typedef struct {
    double u0, f, du0, df;
} fo_state;

void fo_sys_init(fo_sys *sy, const ci_params *p, const ci_options *o);
/* Wall-end position at zero load, uR = u0 + (f^2 - e^2)/4. */
static inline double fo_uR(const fo_sys *sy, double u0, double f)
{
    return u0 + 0.25 * (f * f - sy->e * sy->e);
}
/* Where fo_accel evaluates the equations: the state (positions u0, f; its
 * velocities are the w of the damping term), the step h of the implicit
 * damping q' = w + h/2 q'' (h = 0 gives q' = w), the flexural velocity dfv
 * of the free-flight f'^2 term, and extra2, added to the right-hand side of
 * the f equation (the paper's lagged alpha v^2 u1''). */
typedef struct {
    fo_state x;
    double h, dfv, extra2;
} fo_accel_at;
/* Accelerations *au, *af of the contact (contact=1) or free equations at a.
 * Returns -1 when the mass matrix is singular. */
int fo_accel_solve(const fo_sys *sy, int contact, const fo_accel_at *a, double *au, double *af);
/* fo_accel_solve, with the common case (undamped contact: the constant
 * mass matrix's inverse, no solve) inline, as the integrators call it per stage. */
static inline int fo_accel(const fo_sys *sy, int contact, const fo_accel_at *a, double *au,
                           double *af)
{
    if (contact && sy->c_u == 0.0 && sy->c_f == 0.0) {
        double P = ci_min0(fo_uR(sy, a->x.u0, a->x.f));
        double r1 = -P, r2 = 0.5 * sy->e - 0.5 * (1.0 + P) * a->x.f + a->extra2;
        *au = sy->ci11 * r1 + sy->ci12 * r2;
        *af = sy->ci12 * r1 + sy->ci22 * r2;
        return 0;
    }
    return fo_accel_solve(sy, contact, a, au, af);
}
/* fo_accel at a state itself: no damping step, dfv = f', no extra term. */
static inline int fo_accel_state(const fo_sys *sy, int contact, const fo_state *x, double *au,
                                 double *af)
{
    const fo_accel_at a = {*x, 0.0, x->df, 0.0};
    return fo_accel(sy, contact, &a, au, af);
}
/* Largest |omega^2| of the tangent system (contact or free). */
double fo_omega2_max(const fo_sys *sy, int contact, double u0, double f);
/* Energy H and the point (P, P1) of a state. */
void fo_point(const fo_sys *sy, int contact, double tau, const fo_state *x, rec_point *pt);
/* Permanent-separation bound at a lift-off: returns 1 and sets *tau_proof
 * when, from state x at tau on, the wall end provably never returns; 0 when
 * no proof (mass moving toward the wall, or model not covered); -1 when the
 * free-flight orbit reaches the singular point a f ~ 1. */
int fo_separation_bound(const fo_sys *sy, double tau, const fo_state *x, double *tau_proof);

/* ---- solvers ------------------------------------------------------------ */
ci_status lin_solve(const ci_params *p, const ci_options *o, double tau_min_end, ci_result *res,
                    ci_error *err);
ci_status fo_solve_stepper(const ci_params *p, const ci_options *o, double tau_min_end,
                           ci_result *res, ci_error *err);
ci_status fo_solve_rk4(const ci_params *p, const ci_options *o, double tau_min_end, ci_result *res,
                       ci_error *err);
ci_status fo_solve_adaptive(const ci_params *p, const ci_options *o, double tau_min_end,
                            ci_result *res, ci_error *err);

/* One run of one model (the first-order one by o->integrator) to at least
   tau_min_end, parameters and options already checked (dispatch.c). */
ci_status dispatch_run(ci_model model, const ci_params *p, const ci_options *o, double tau_min_end,
                       ci_result *res, ci_error *err);

/* Upper end of integration when separation cannot be proven. */
double lin_tau_cap(const ci_params *p, double tau_min_end);

#endif
