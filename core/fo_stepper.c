/* fo_stepper.c - fixed-form explicit time marching of the first-order model:
 *   paper:    the recursion of Eqs. 29-31 as published (contact by the sign
 *             of uR at each step, u1'' lagged one step as a predictor);
 *   explicit: the same central-difference recursion with the free-flight
 *             accelerations solved exactly, the step chosen from the
 *             stability limit and the accuracy target, and the contact switch
 *             hit exactly by shortening the step that crosses it.
 * Both locate C_R, velocity zeros and load peaks inside the step (Hermite). */
#include "ci_internal.h"
#include "fo_events.h"
#include "fo_free.h"
#include "roots.h"

#include <math.h>

typedef struct {
    const fo_sys *sy;
    fo_state x;
    double au, af;
    double sign; /* +1: crossing out of contact, -1: into contact */
} switch_ctx;

/* uR along the scheme's position update q + t q' + t^2/2 q'' (exact for any t). */
static double switch_g(double t, void *vctx)
{
    const switch_ctx *c = vctx;
    double u0 = c->x.u0 + t * c->x.du0 + 0.5 * t * t * c->au;
    double f = c->x.f + t * c->x.df + 0.5 * t * t * c->af;
    return c->sign * fo_uR(c->sy, u0, f);
}

/* Accuracy target -> step as a fraction of 1/omega_max. */
static double kappa_of(double tol)
{
    double k = 4.0 * sqrt(tol);
    return fmin(0.5, fmax(1e-4, k));
}

typedef struct {
    const fo_sys *sy;
    fo_hermite hm;
    double sign;
} herm_switch_ctx;

static double herm_switch_g(double tau, void *vctx)
{
    const herm_switch_ctx *c = vctx;
    fo_state x;
    fo_hermite_eval((void *)&c->hm, tau, &x);
    return c->sign * fo_uR(c->sy, x.u0, x.f);
}

ci_status fo_solve_stepper(const ci_params *p, const ci_options *o, double tau_min_end,
                           ci_result *res, ci_error *err)
{
    const int paper = o->integrator == CI_INT_PAPER;
    fo_sys sy;
    ci_rec rec;
    fo_state x;
    ci_point pt;
    ci_status st = fo_run_begin(p, o, tau_min_end, &sy, &rec, res, &x, &pt, err);
    if (st != CI_OK)
        return st;
    fo_phase ph = {1, 0, 0.0};
    int contact = 1; /* mirrors ph.contact */
    double tau = 0.0, au, af, W = 0.0;
    if (fo_accel(&sy, 1, x.u0, x.f, x.du0, x.df, 0.0, x.df, 0.0, &au, &af)) {
        ci_result_free(res);
        return ci_fail(err, CI_EMODEL, "params.alpha", "singular mass matrix at impact");
    }
    double w2 = fo_omega2_max(&sy, 1, x.u0, x.f);
    res->step_limit = 2.0 / sqrt(w2);
    const double fixed = o->step;
    if ((st = fo_refuse_step(res, err, fixed, o->allow_unstable, "2/omega_max")))
        return st;
    const double kappa = kappa_of(o->tolerance);
    const int undamped = o->c_u == 0.0 && o->c_f == 0.0;
    const int exact_free = p->alpha == 0.0 && undamped;
    /* The paper's scheme runs at one step, from the impact frequency when not given. */
    const double h_paper = fixed > 0.0 ? fixed : kappa / sqrt(w2);
    const double cap = ci_tau_cap(p, tau_min_end);

    int over_limit = 0;
    double h_auto = 0.0;
    double gprev[FO_EV_COUNT];
    fo_event_values(&sy, 1, &x, gprev); /* the first step's quiet test reads them */
    int refresh_g = 0;
    double limit_seen = 0.0;
    double u1dd = 0.0; /* paper: lagged wall-end acceleration */
    long steps = 0;
    int cancel_countdown = 1;
    double hmax = 0.0;
    for (;;) {
        res->steps = steps; /* a failed run still reports its work (ci_meter) */
        if (ci_cancel_tick(o, &cancel_countdown, CI_CANCEL_EVERY)) {
            ci_result_free(res);
            return ci_fail_cancelled(err, "the first-order solve", steps);
        }
        if (steps >= o->max_steps) {
            ci_result_free(res);
            return ci_fail(err, CI_ELIMIT, "options.max_steps",
                           "the solve needs more than max_steps = %ld steps (stopped at tau = "
                           "%.6g of at least %.6g)",
                           o->max_steps, tau, ph.have_proof ? ph.tau_proof : cap);
        }
        double h;
        if (paper || fixed > 0.0) {
            w2 = fo_omega2_max(&sy, contact, x.u0, x.f);
            h = paper ? h_paper : fixed;
        } else {
            /* The automatic step follows omega_max, which changes little over
               a step of kappa/omega (kappa <= 0.5): this step uses the value
               of the previous state, so that its square root and division
               run beside the step instead of ahead of it. */
            if (h_auto == 0.0) {
                w2 = fo_omega2_max(&sy, contact, x.u0, x.f);
                h_auto = kappa / sqrt(w2);
            }
            h = h_auto;
            w2 = fo_omega2_max(&sy, contact, x.u0, x.f);
            h_auto = kappa / sqrt(w2);
        }
        if (h * h * w2 > 4.0 && o->allow_unstable && !over_limit) {
            over_limit = 1; /* forced past the limit: any failure is divergence */
            limit_seen = 2.0 / sqrt(w2);
        }
        if (h * h * w2 > 4.0 && !o->allow_unstable) {
            ci_result_free(res);
            return ci_fail(err, CI_EUNSTABLE, "options.step",
                           "step %g exceeds the stability limit 2/omega_max = %.6g reached at "
                           "tau = %.6g",
                           h, 2.0 / sqrt(w2), tau);
        }
        double u0n = x.u0 + h * x.du0 + 0.5 * h * h * au;
        double fn = x.f + h * x.df + 0.5 * h * h * af;
        double uRn = fo_uR(&sy, u0n, fn);
        int crossing = contact ? uRn > 0.0 : uRn < 0.0;
        if (crossing && !paper) {
            /* Shorten the step to land on uR = 0: the switch is exact. */
            switch_ctx sc = {&sy, x, au, af, contact ? 1.0 : -1.0};
            double g0 = fmin(switch_g(0.0, &sc), -1e-300);
            h = ci_root(switch_g, &sc, 0.0, h, g0, switch_g(h, &sc), 1e-15 * (1.0 + tau));
            u0n = x.u0 + h * x.du0 + 0.5 * h * h * au;
            fn = x.f + h * x.df + 0.5 * h * h * af;
        }
        double wu = x.du0 + 0.5 * h * au, wf = x.df + 0.5 * h * af, aun, afn;
        int rc;
        if (paper) {
            /* Eq. 30-31: contact mass matrix, F2 = e/2 + alpha v^2 u1''_{i}. */
            rc = fo_accel(&sy, 1, u0n, fn, wu, wf, h, 0.0, sy.a * sy.v2 * u1dd, &aun, &afn);
        } else {
            double dfv = x.df + h * af;
            rc = fo_accel(&sy, contact, u0n, fn, wu, wf, h, dfv, 0.0, &aun, &afn);
            if (!contact && sy.a != 0.0)
                for (int k = 0; k < 1 && !rc; k++) { /* one corrector keeps order 2 */
                    dfv = wf + 0.5 * h * afn;
                    rc = fo_accel(&sy, 0, u0n, fn, wu, wf, h, dfv, 0.0, &aun, &afn);
                }
        }
        if (rc) {
            ci_result_free(res);
            return over_limit
                       ? fo_diverged(err, tau, h, limit_seen, "2/omega_max")
                       : ci_fail(err, CI_EMODEL, "params.alpha",
                                 "the free-flight mass matrix became singular at tau = %.6g "
                                 "(alpha f = %.3g reaches 1: the first-order model needs |alpha f| "
                                 "small)",
                                 tau, sy.a * fn);
        }
        fo_state xn = {u0n, fn, wu + 0.5 * h * aun, wf + 0.5 * h * afn};
        if (!undamped)
            W += 0.5 * h *
                 (sy.c_u * (x.du0 * x.du0 + xn.du0 * xn.du0) +
                  sy.c_f * (x.df * x.df + xn.df * xn.df));
        if (h > hmax)
            hmax = h;
        steps++;

        int new_contact = contact;
        if (paper)
            new_contact = fo_uR(&sy, u0n, fn) < 0.0;
        else if (crossing)
            new_contact = !contact;
        /* Most steps hold no event: track the load and go on. */
        fo_segment sg = {&sy, &rec, fo_hermite_eval, NULL, contact, tau, tau + h, x, xn};
        if (new_contact == contact && fo_step_quiet(&sg, gprev))
            goto step_done;
        refresh_g = 1;
        fo_hermite hm = {tau, h, x, xn, au, af, aun, afn};
        sg.ctx = &hm;
        double tau_switch = tau + h;
        if (paper && new_contact != contact) {
            herm_switch_ctx hc = {&sy, hm, contact ? 1.0 : -1.0};
            double g0 = fmin(herm_switch_g(tau, &hc), -1e-300);
            tau_switch = ci_root(herm_switch_g, &hc, tau, tau + h, g0,
                                 fmax(herm_switch_g(tau + h, &hc), 0.0), 1e-14 * (1.0 + tau));
        }
        /* Events of the old phase up to the switch, then of the new one. */
        fo_state xs = xn;
        if (tau_switch < tau + h)
            fo_hermite_eval(&hm, tau_switch, &xs);
        sg.tb = tau_switch;
        sg.xb = xs;
        fo_segment_events(&sg);
        if (new_contact != contact) {
            if ((st = fo_phase_switch(&sy, &rec, &ph, tau_switch, &xs, err))) {
                ci_result_free(res);
                return over_limit ? fo_diverged(err, tau, h, limit_seen, "2/omega_max") : st;
            }
            contact = ph.contact;
            if (tau_switch < tau + h) {
                fo_segment sg2 = {&sy, &rec, fo_hermite_eval, &hm, contact, tau_switch, tau + h,
                                  xs,  xn};
                fo_segment_events(&sg2);
            }
        }
    step_done:
        tau += h;
        if (!paper && crossing) {
            h_auto = 0.0; /* new phase, new frequencies */
            /* New phase: accelerations of the new equations at the switch state. */
            if (fo_accel(&sy, contact, xn.u0, xn.f, xn.du0, xn.df, 0.0, xn.df, 0.0, &aun, &afn)) {
                ci_result_free(res);
                return over_limit ? fo_diverged(err, tau, h, limit_seen, "2/omega_max")
                                  : ci_fail(err, CI_EMODEL, "params.alpha",
                                            "singular mass matrix at tau = %.6g", tau);
            }
        }
        if (paper)
            u1dd = new_contact ? 0.0 : aun + 0.5 * (xn.df * xn.df + xn.f * afn);
        x = xn;
        au = aun;
        af = afn;
        int back = !paper && crossing && !contact && exact_free
                       ? fo_free_fly(&sy, &rec, o, &tau, &x,
                                     ph.have_proof ? fmax(ph.tau_proof, tau_min_end) : cap, &steps)
                       : 0;
        if (back < 0) {
            ci_result_free(res);
            res->steps = steps;
            return fo_fly_failed(err, back, o, tau, "the first-order solve", steps);
        }
        if (back) {
            fo_phase_switch(&sy, &rec, &ph, tau, &x, err); /* re-contact: cannot fail */
            contact = ph.contact;
            fo_accel(&sy, 1, x.u0, x.f, x.du0, x.df, 0.0, x.df, 0.0, &au, &af);
        }
        fo_point(&sy, contact, tau, &x, &pt);
        if (refresh_g) { /* after an event step or a switch */
            fo_event_values(&sy, contact, &x, gprev);
            refresh_g = 0;
        }
        double H = rec_H(&rec, &pt);
        rec_step_h(&rec, contact, H, W);
        if (fo_blown(&rec, H, &x))
            return fo_blowup(res, err, tau, fixed, 2.0 / sqrt(w2), over_limit, h, limit_seen,
                             "2/omega_max");
        if ((ph.have_proof || tau >= cap || (rec.cr_only && rec.cr_done)) &&
            fo_phase_done(&rec, &ph, tau, tau_min_end, cap))
            break;
    }
    /* Forced past the limit: energy growth is divergence. */
    if (over_limit && (st = fo_forced_verdict(res, err, fixed, limit_seen, "2/omega_max")))
        return st;
    fo_phase_finish(&rec, &ph, tau, &pt, steps, hmax, o->integrator);
    return CI_OK;
}
