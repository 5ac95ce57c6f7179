/* fo_rk4.c - the first-order model by the classical fourth-order Runge-Kutta
 * scheme (integrator "rk4"): the step a fraction of 1/omega_max set from the
 * accuracy target, the contact switch hit exactly by re-stepping the step
 * that crosses it to the root of uR, events located on the cubic Hermite
 * interpolant of the step (fourth order, as the scheme), exact free flight
 * for alpha = 0 without damping. */
#include "ci_internal.h"
#include "fo_events.h"
#include "fo_free.h"

#include <math.h>

/* RK4 is stable on the imaginary axis up to |h omega| = 2 sqrt 2. */
#define RK4_LIMIT 2.8284271247461903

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
    return fo_accel(sy, contact, x->u0, x->f, x->du0, x->df, 0.0, x->df, 0.0, au, af);
}

/* One step of length h from x (accelerations au, af there) to *xn; *dW gets
 * the damping work over it.  Returns -1 when a mass matrix is singular. */
static int rk4_step(const fo_sys *sy, int contact, const fo_state *x, double au, double af,
                    double h, fo_state *xn, double *dW)
{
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

/* The step length hh in (0, h] that lands on uR = 0 (re-stepping: the switch
 * is exact for the scheme), to tol, on the far side (sign * uR >= 0) like
 * ci_root; *h gets it, *xn the state there (on entry: the full step's).
 * Newton on hh with the end state's uR' (the scheme's derivative in hh to
 * O(h^4)), kept inside the bracket: 3-4 re-steps where Illinois takes ~12.
 * Returns -1 when a mass matrix is singular. */
static int rk4_switch(const fo_sys *sy, int contact, const fo_state *x, double au, double af,
                      double *h, double tol, fo_state *xn, double *dW)
{
    const double sign = contact ? 1.0 : -1.0;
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
        if (rk4_step(sy, contact, x, au, af, t, &xt, &dWt))
            return -1;
    }
    *h = hi;
    *xn = xhi;
    *dW = dWhi;
    return 0;
}

static ci_status rk4_singular(ci_error *err, int over_limit, double tau, double h, double limit)
{
    return over_limit ? fo_diverged(err, tau, h, limit, "2.83/omega_max")
                      : ci_fail(err, CI_EMODEL, "params.alpha",
                                "the free-flight mass matrix became singular at tau = %.6g "
                                "(alpha f reaches 1: the first-order model needs |alpha f| small)",
                                tau);
}

ci_status fo_solve_rk4(const ci_params *p, const ci_options *o, double tau_min_end, ci_result *res,
                       ci_error *err)
{
    fo_sys sy;
    ci_rec rec;
    fo_state x;
    ci_point pt;
    ci_status st = fo_run_begin(p, o, tau_min_end, &sy, &rec, res, &x, &pt, err);
    if (st != CI_OK)
        return st;
    fo_phase ph = {1, 0, 0.0};
    int contact = 1;
    double tau = 0.0, au, af, W = 0.0;
    if (rk4_acc(&sy, 1, &x, &au, &af)) {
        ci_result_free(res);
        return ci_fail(err, CI_EMODEL, "params.alpha", "singular mass matrix at impact");
    }
    double w2 = fo_omega2_max(&sy, 1, x.u0, x.f);
    res->step_limit = RK4_LIMIT / sqrt(w2);
    const double fixed = o->step;
    if ((st = fo_refuse_step(res, err, fixed, o->allow_unstable, "2.83/omega_max")))
        return st;
    const double kappa = rk4_kappa(o->tolerance);
    const int exact_free = p->alpha == 0.0 && o->c_u == 0.0 && o->c_f == 0.0;
    const double cap = ci_tau_cap(p, tau_min_end);
    const double lim2 = RK4_LIMIT * RK4_LIMIT;
    /* Near buckling (P -> -1) the flexural tangent frequency passes through
       zero while the motion still changes on the unloaded time scale: the
       automatic step never exceeds kappa over half the impact omega_max
       (without it, kappa/omega_max reached 10 at m = 95, v = 6, and C_R was
       3e-3 off). */
    const double w2_floor = 0.25 * w2;
    int over_limit = 0, refresh_g = 0;
    double limit_seen = 0.0, gprev[FO_EV_COUNT], hmax = 0.0;
    fo_event_values(&sy, 1, &x, gprev);
    long steps = 0;
    int cancel_countdown = 1;
    for (;;) {
        res->steps = steps; /* a failed run still reports its work (ci_meter) */
        if (ci_cancel_tick(o, &cancel_countdown, CI_CANCEL_EVERY)) {
            ci_result_free(res);
            return ci_fail_cancelled(err, "the rk4 solve", steps);
        }
        if (steps >= o->max_steps) {
            ci_result_free(res);
            return ci_fail(err, CI_ELIMIT, "options.max_steps",
                           "the solve needs more than max_steps = %ld steps (stopped at tau = "
                           "%.6g of at least %.6g)",
                           o->max_steps, tau, ph.have_proof ? ph.tau_proof : cap);
        }
        w2 = fo_omega2_max(&sy, contact, x.u0, x.f);
        double h = fixed > 0.0 ? fixed : kappa / sqrt(fmax(w2, w2_floor));
        if (h * h * w2 > lim2) {
            if (!o->allow_unstable) {
                ci_result_free(res);
                return ci_fail(err, CI_EUNSTABLE, "options.step",
                               "step %g exceeds the stability limit 2.83/omega_max = %.6g "
                               "reached at tau = %.6g",
                               h, RK4_LIMIT / sqrt(w2), tau);
            }
            if (!over_limit) { /* forced past the limit: any failure is divergence */
                over_limit = 1;
                limit_seen = RK4_LIMIT / sqrt(w2);
            }
        }
        fo_state xn;
        double dW;
        if (rk4_step(&sy, contact, &x, au, af, h, &xn, &dW)) {
            ci_result_free(res);
            return rk4_singular(err, over_limit, tau, h, limit_seen);
        }
        double uRn = fo_uR(&sy, xn.u0, xn.f);
        const int crossing = contact ? uRn > 0.0 : uRn < 0.0;
        if (crossing) {
            /* Shorten the step to land on uR = 0: the switch is exact. */
            if (rk4_switch(&sy, contact, &x, au, af, &h, 1e-15 * (1.0 + tau), &xn, &dW)) {
                ci_result_free(res);
                return rk4_singular(err, over_limit, tau, h, limit_seen);
            }
        }
        double aun, afn; /* end accelerations of this phase: Hermite, next stage 1 */
        if (rk4_acc(&sy, contact, &xn, &aun, &afn)) {
            ci_result_free(res);
            return rk4_singular(err, over_limit, tau + h, h, limit_seen);
        }
        W += dW;
        if (h > hmax)
            hmax = h;
        steps++;
        fo_segment sg = {&sy, &rec, fo_hermite_eval, NULL, contact, tau, tau + h, x, xn};
        if (crossing || !fo_step_quiet(&sg, gprev)) { /* an event (most steps hold none) */
            fo_hermite hm = {tau, h, x, xn, au, af, aun, afn};
            sg.ctx = &hm;
            fo_segment_events(&sg);
            refresh_g = 1;
        }
        tau += h;
        x = xn;
        au = aun;
        af = afn;
        if (crossing) {
            if ((st = fo_phase_switch(&sy, &rec, &ph, tau, &x, err))) {
                ci_result_free(res);
                return over_limit ? fo_diverged(err, tau, h, limit_seen, "2.83/omega_max") : st;
            }
            contact = ph.contact;
            /* New phase: accelerations of its equations at the switch state. */
            if (rk4_acc(&sy, contact, &x, &au, &af)) {
                ci_result_free(res);
                return rk4_singular(err, over_limit, tau, h, limit_seen);
            }
            int back = !contact && exact_free
                           ? fo_free_fly(&sy, &rec, o, &tau, &x,
                                         ph.have_proof ? fmax(ph.tau_proof, tau_min_end) : cap,
                                         &steps)
                           : 0;
            if (back < 0) {
                ci_result_free(res);
                res->steps = steps;
                return fo_fly_failed(err, back, o, tau, "the rk4 solve", steps);
            }
            if (back) {
                fo_phase_switch(&sy, &rec, &ph, tau, &x, err); /* re-contact: cannot fail */
                contact = ph.contact;
                rk4_acc(&sy, 1, &x, &au, &af);
            }
        }
        fo_point(&sy, contact, tau, &x, &pt);
        if (refresh_g) { /* after an event step or a switch */
            fo_event_values(&sy, contact, &x, gprev);
            refresh_g = 0;
        }
        double H = rec_H(&rec, &pt);
        rec_step_h(&rec, contact, H, W);
        if (fo_blown(&rec, H, &x))
            return fo_blowup(res, err, tau, fixed, RK4_LIMIT / sqrt(w2), over_limit, h, limit_seen,
                             "2.83/omega_max");
        if ((ph.have_proof || tau >= cap || (rec.cr_only && rec.cr_done)) &&
            fo_phase_done(&rec, &ph, tau, tau_min_end, cap))
            break;
    }
    /* Forced past the limit: energy growth is divergence. */
    if (over_limit && (st = fo_forced_verdict(res, err, fixed, limit_seen, "2.83/omega_max")))
        return st;
    fo_phase_finish(&rec, &ph, tau, &pt, steps, hmax, CI_INT_RK4);
    return CI_OK;
}
