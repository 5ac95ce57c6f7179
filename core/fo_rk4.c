/* fo_rk4.c - the first-order model by the classical fourth-order Runge-Kutta
 * scheme (integrator "rk4"): the step a fraction of 1/omega_max set from the
 * accuracy target, the contact switch hit exactly by re-stepping the step
 * that crosses it to the root of uR, events located on the cubic Hermite
 * interpolant of the step (fourth order, as the scheme), exact free flight
 * for alpha = 0 without damping. */
#include "core_int.h"
#include "fo_limit.h"
#include "fo_run.h"

#include <math.h>

/* Accuracy target -> step as a fraction of 1/omega_max: the phase error per
 * radian of the fastest mode is (h omega)^4/120, so kappa ~ tol^(1/4); the
 * factor 2.2 keeps the worst C_R error of bench_solve's scenes below tol
 * (4.9e-5, 1.9e-5, 5.2e-7, 5.8e-9 at tol 1e-4, 3e-5, 1e-6, 1e-8).  At most
 * half a radian, so no event function changes sign twice in a step. */
static double rk4_kappa(double tol)
{
    double k = 2.2 * sqrt(sqrt(tol));
    return fmin(0.5, fmax(1e-3, k));
}

static inline int rk4_acc(const fo_sys *sy, int contact, const fo_state *x, double *au, double *af)
{
    if (contact && sy->c_u == 0.0 && sy->c_f == 0.0) {
        /* The common case, inline: fo_accel's undamped contact branch. */
        double P = ci_min0(fo_uR(sy, x->u0, x->f));
        double r1 = -P, r2 = 0.5 * sy->e - 0.5 * (1.0 + P) * x->f;
        *au = sy->ci11 * r1 + sy->ci12 * r2;
        *af = sy->ci12 * r1 + sy->ci22 * r2;
        return 0;
    }
    const fo_accel_at at = {*x, 0.0, x->df, 0.0}; /* fo_accel_state without its inline case */
    return fo_accel_solve(sy, contact, &at, au, af);
}

/* One step of length h from the run's state (r->x, accelerations r->au,
 * r->af there, phase r->ph.contact) to *xn; *dW gets the damping work over
 * it.  Returns -1 when a mass matrix is singular. */
static int rk4_step(const fo_run *r, double h, fo_state *xn, double *dW)
{
    const fo_sys *sy = &r->sy;
    const int contact = r->ph.contact;
    const fo_state *x = &r->x;
    const double au = r->au, af = r->af;
    const double h2 = 0.5 * h;
    fo_state s2 = {x->u0 + h2 * x->du0, x->f + h2 * x->df, x->du0 + h2 * au, x->df + h2 * af};
    double au2, af2, au3, af3, au4, af4;
    if (rk4_acc(sy, contact, &s2, &au2, &af2))
        return -1;
    fo_state s3 = {x->u0 + h2 * s2.du0, x->f + h2 * s2.df, x->du0 + h2 * au2, x->df + h2 * af2};
    if (rk4_acc(sy, contact, &s3, &au3, &af3))
        return -1;
    fo_state s4 = {x->u0 + h * s3.du0, x->f + h * s3.df, x->du0 + h * au3, x->df + h * af3};
    if (rk4_acc(sy, contact, &s4, &au4, &af4))
        return -1;
    const double h6 = h / 6.0;
    xn->u0 = x->u0 + h6 * (x->du0 + 2.0 * (s2.du0 + s3.du0) + s4.du0);
    xn->f = x->f + h6 * (x->df + 2.0 * (s2.df + s3.df) + s4.df);
    xn->du0 = x->du0 + h6 * (au + 2.0 * (au2 + au3) + au4);
    xn->df = x->df + h6 * (af + 2.0 * (af2 + af3) + af4);
    if (sy->c_u != 0.0 || sy->c_f != 0.0) {
#define RK4_PW(s) (sy->c_u * (s)->du0 * (s)->du0 + sy->c_f * (s)->df * (s)->df)
        *dW = h6 * (RK4_PW(x) + 2.0 * (RK4_PW(&s2) + RK4_PW(&s3)) + RK4_PW(&s4));
#undef RK4_PW
    } else {
        *dW = 0.0;
    }
    return 0;
}

/* The step length hh in (0, h] from the run's state that lands on uR = 0 (re-stepping: the switch
 * is exact for the scheme), to tol, on the far side (sign * uR >= 0) like
 * roots_find; *h gets it, *xn the state there (on entry: the full step's).
 * Newton on hh with the end state's uR' (the scheme's derivative in hh to
 * O(h^4)), kept inside the bracket: 3-4 re-steps where Illinois takes ~12.
 * Returns -1 when a mass matrix is singular. */
static int rk4_switch(const fo_run *r, double *h, double tol, fo_state *xn, double *dW)
{
    const fo_sys *sy = &r->sy;
    const double sign = r->ph.contact ? 1.0 : -1.0;
    double lo = 0.0, hi = *h, t = *h;
    fo_state xt = *xn, xhi = *xn;
    double dWt = *dW, dWhi = *dW;
    for (int it = 0; it < 60; it++) {
        double g = sign * fo_uR(sy, xt.u0, xt.f);
        double dg = sign * (xt.du0 + 0.5 * xt.f * xt.df);
        if (g >= 0.0) {
            hi = t;
            xhi = xt;
            dWhi = dWt;
        } else {
            lo = t;
        }
        if (hi - lo <= tol)
            break;
        double dt = -g / dg, tn = t + dt;
        if (fabs(dt) <= 0.5 * tol) {
            if (g >= 0.0)
                break; /* converged on the far side */
            tn = t + tol;
        }
        if (!(tn > lo && tn <= hi) || it % 8 == 7)
            tn = 0.5 * (lo + hi); /* keep a guaranteed rate */
        t = tn;
        if (rk4_step(r, t, &xt, &dWt))
            return -1;
    }
    *h = hi;
    *xn = xhi;
    *dW = dWhi;
    return 0;
}

static fo_step_rc rk4_singular(fo_run *r, double tau, double h)
{
    if (r->over_limit)
        return fo_run_diverged(r, tau, h);
    return fo_run_fail(r, err_fail(r->err, CI_EMODEL, "params.alpha",
                                   "the free-flight mass matrix became singular at tau = %.6g "
                                   "(alpha f reaches 1: the first-order model needs |alpha f| "
                                   "small)",
                                   tau));
}

/* Events inside the step from (r->tau, r->x) to (tau + h, xn), accelerations
 * aun, afn at its end; most steps hold none. */
static void rk4_events(fo_run *r, int crossing, double h, const fo_state *xn, double aun,
                       double afn)
{
    fo_segment sg = {&r->sy, &r->rec, fo_hermite_eval, NULL, r->ph.contact, r->tau, r->tau + h,
                     r->x,   *xn};
    if (crossing || !fo_step_quiet(&sg, r->gprev)) {
        fo_hermite hm = {r->tau, h, r->x, *xn, r->au, r->af, aun, afn};
        sg.ctx = &hm;
        fo_segment_events(&sg);
        r->refresh_g = 1;
    }
}

/* After a step that lands on the wall switch: the new phase, its
 * accelerations, the exact free flight where it applies. */
static fo_step_rc rk4_switched(fo_run *r, double h)
{
    fo_step_rc rc = fo_run_switch(r, r->tau, &r->x, r->tau, h);
    if (rc != FO_STEP_CONTINUE)
        return rc;
    /* New phase: accelerations of its equations at the switch state. */
    if (rk4_acc(&r->sy, r->ph.contact, &r->x, &r->au, &r->af))
        return rk4_singular(r, r->tau, h);
    return !r->ph.contact && r->exact_free ? fo_run_fly(r) : FO_STEP_CONTINUE;
}

/* The damped limit and rho at the run's state.  The eigenvalues (a
   quartic's roots) cost tens of steps: they are found again when the
   phase changes, omega_max^2 or f moves by 1%, or a fixed step nears the
   limit, where the limit must be the state's own (the automatic step stays
   below a fifth of it). */
static void rk4_damped(fo_run *r)
{
    const double f = r->x.f;
    if (r->contact_d == r->ph.contact && fabs(r->w2 - r->w2_d) <= 0.01 * r->w2_d &&
        fabs(f - r->f_d) <= 0.01 * (1.0 + fabs(r->f_d)) && r->fixed < 0.9 * r->hlim_d)
        return;
    r->hlim_d = fo_rk4_damped_limit(&r->sy, r->ph.contact, r->x.u0, f, r->w2, &r->rho_d);
    r->contact_d = r->ph.contact;
    r->w2_d = r->w2;
    r->f_d = f;
}

static fo_step_rc rk4_advance(fo_run *r)
{
    const fo_sys *sy = &r->sy;
    const int contact = r->ph.contact;
    r->w2 = fo_omega2_max(sy, contact, r->x.u0, r->x.f);
    double h = r->fixed > 0.0 ? r->fixed : r->kappa / sqrt(fmax(r->w2, r->w2_floor));
    if (r->damped_limit) {
        rk4_damped(r);
        /* A fast damped mode (|lambda| up to c/M) is resolved as omega_max
           is: kappa over the largest |lambda|, which also keeps the step
           inside the region (kappa <= 0.5). */
        if (r->fixed == 0.0)
            h = fmin(h, r->kappa / r->rho_d);
    }
    fo_step_rc rc = fo_run_limit(r, h);
    if (rc != FO_STEP_CONTINUE)
        return rc;
    fo_state xn;
    double dW;
    if (rk4_step(r, h, &xn, &dW))
        return rk4_singular(r, r->tau, h);
    double uRn = fo_uR(sy, xn.u0, xn.f);
    const int crossing = contact ? uRn > 0.0 : uRn < 0.0;
    /* Shorten the step to land on uR = 0: the switch is exact. */
    if (crossing && rk4_switch(r, &h, 1e-15 * (1.0 + r->tau), &xn, &dW))
        return rk4_singular(r, r->tau, h);
    double aun, afn; /* end accelerations of this phase: Hermite, next stage 1 */
    if (rk4_acc(sy, contact, &xn, &aun, &afn))
        return rk4_singular(r, r->tau + h, h);
    r->W += dW;
    if (h > r->hmax)
        r->hmax = h;
    r->steps++;
    rk4_events(r, crossing, h, &xn, aun, afn);
    r->tau += h;
    r->x = xn;
    r->au = aun;
    r->af = afn;
    r->h = h;
    return crossing ? rk4_switched(r, h) : FO_STEP_CONTINUE;
}

static int rk4_acc_fn(const fo_sys *sy, int contact, const fo_state *x, double *au, double *af)
{
    return rk4_acc(sy, contact, x, au, af);
}

static const fo_scheme rk4_scheme = {
    .limit_k = FO_RK4_LIMIT,
    .limit = "2.83/omega_max",
    .what = "the rk4 solve",
    .integ = CI_INT_RK4,
    .kappa = rk4_kappa,
    .acc = rk4_acc_fn,
    .step = rk4_advance,
    .damped = fo_rk4_damped_limit,
    .limit_damped = "min |R(h lambda)| = 1 over the damped modes",
};

ci_status fo_solve_rk4(const ci_params *p, const ci_options *o, double tau_min_end, ci_result *res,
                       ci_error *err)
{
    return fo_run_drive(&rk4_scheme, p, o, tau_min_end, res, err);
}
