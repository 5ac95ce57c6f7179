/* fo_adaptive.c - the first-order model's converged reference: GSL's
 * embedded Runge-Kutta-Prince-Dormand 8(9) with step control, every event
 * located by re-stepping from the start of the accepted step (a one-step
 * method needs no history: ode.h). */
#include "core_int.h"
#include "fo_events.h"
#include "ode.h"
#include "roots.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>

typedef struct {
    const fo_sys *sy;
    int contact;
    long evals; /* right-hand side evaluations: the run's work (ci_meter) */
} ad_sys;

/* Right-hand side evaluations a run may spend per step of max_steps,
   rejected steps included (core/work.c bounds a run's work by as many). */
#define AD_EVALS_PER_STEP 100.0

/* y = (u0, f, u0', f', damping work) */
static int ad_rhs(double t, const double y[], double dy[], void *params)
{
    (void)t;
    ad_sys *as = params;
    double au, af;
    as->evals++;
    const fo_state x = {y[0], y[1], y[2], y[3]};
    if (fo_accel_state(as->sy, as->contact, &x, &au, &af))
        return GSL_EBADFUNC;
    dy[0] = y[2];
    dy[1] = y[3];
    dy[2] = au;
    dy[3] = af;
    dy[4] = as->sy->c_u * y[2] * y[2] + as->sy->c_f * y[3] * y[3];
    return GSL_SUCCESS;
}

/* The last accepted step, for the event evaluators. */
typedef struct {
    ode_solver *ode;
    const fo_sys *sy;
    double sign; /* for the switch function */
} ad_seg;

static void ad_eval(void *ctx, double tau, fo_state *x)
{
    const ad_seg *sg = ctx;
    double y[5];
    ode_at(sg->ode, tau, y);
    x->u0 = y[0];
    x->f = y[1];
    x->du0 = y[2];
    x->df = y[3];
}

static double ad_switch_g(double tau, void *ctx)
{
    const ad_seg *sg = ctx;
    double y[5];
    ode_at(sg->ode, tau, y);
    return sg->sign * fo_uR(sg->sy, y[0], y[1]);
}

ci_status fo_solve_adaptive(const ci_params *p, const ci_options *o, double tau_min_end,
                            ci_result *res, ci_error *err)
{
    fo_sys sy;
    rec_state rec;
    fo_state x;
    rec_point pt;
    ci_status st = fo_phase_begin(&(fo_job){p, o, tau_min_end, res, err}, &sy, &rec, &x, &pt);
    if (st != CI_OK)
        return st;
    ad_sys as = {&sy, 1, 0};
    gsl_odeiv2_system sys = {ad_rhs, NULL, 5, &as};
    ode_solver ode;
    st = ode_open(&ode, sys, gsl_odeiv2_control_y_new(o->tolerance, o->tolerance),
                  "options.integrator", err);
    if (st != CI_OK) {
        ci_result_free(res);
        return st;
    }
    double y[5] = {x.u0, x.f, x.du0, x.df, 0.0};
    double t = 0.0;
    double w2 = fo_omega2_max(&sy, 1, y[0], y[1]);
    res->step_limit = 2.0 / sqrt(w2);
    double h = 0.01 / sqrt(w2);
    const double cap = lin_tau_cap(p, tau_min_end);
    fo_phase ph = {1, 0, 0.0};
    long steps = 0;
    int cancel_countdown = 1;
    double hmax = 0.0;
    for (;;) {
        res->steps = steps; /* a failed run still reports its work (ci_meter) */
        if (core_cancel_tick(o, &cancel_countdown, CI_CANCEL_EVERY_SLOW)) {
            st = err_cancelled(err, "the adaptive solve", steps);
            goto out;
        }
        if (steps >= o->max_steps) {
            st = err_fail(err, CI_ELIMIT, "options.max_steps",
                          "the solve needs more than max_steps = %ld steps (at tau = %.6g)",
                          o->max_steps, t);
            goto out;
        }
        /* A stiff system (heavy damping) has its steps rejected over and
           over: the work stays bounded by max_steps all the same. */
        if ((double)as.evals > AD_EVALS_PER_STEP * (double)o->max_steps) {
            st = err_fail(err, CI_ELIMIT, "options.max_steps",
                          "the solve needs more than %g x max_steps = %ld right-hand side "
                          "evaluations (at tau = %.6g, %ld steps: rejected steps, a stiff system)",
                          AD_EVALS_PER_STEP, o->max_steps, t, steps);
            goto out;
        }
        ad_seg sg = {&ode, &sy, ph.contact ? 1.0 : -1.0};
        /* A step spans at most half a radian of the fastest mode, so no
           event function changes sign twice inside it. */
        w2 = fo_omega2_max(&sy, ph.contact, y[0], y[1]);
        double t1 = t;
        if ((st = ode_advance(&ode, &t1, 0.5 / sqrt(w2), &h, y, err)))
            goto out;
        steps++;
        if (t1 - t > hmax)
            hmax = t1 - t;
        double uR = fo_uR(&sy, y[0], y[1]);
        int crossing = ph.contact ? uR > 0.0 : uR < 0.0;
        double tb = t1;
        if (crossing) {
            double g0 = fmin(ad_switch_g(t, &sg), -1e-300);
            tb = roots_find(ad_switch_g, &sg, t, t1, g0, sg.sign * uR, 1e-14 * (1.0 + t1));
            ode_at(&ode, tb, y);
        }
        fo_state xa = {ode.y0[0], ode.y0[1], ode.y0[2], ode.y0[3]};
        fo_state xb = {y[0], y[1], y[2], y[3]};
        fo_segment seg = {&sy, &rec, ad_eval, &sg, ph.contact, t, tb, xa, xb};
        fo_segment_events(&seg);
        t = tb;
        if (crossing) {
            if ((st = fo_phase_switch(&sy, &rec, &ph, t, &xb, err))) {
                fo_point(&sy, !ph.contact, t, &xb, &pt); /* the last state reached: off the wall */
                goto out;
            }
            as.contact = ph.contact;
            ode_reset(&ode);
        }
        x = xb;
        fo_point(&sy, ph.contact, t, &x, &pt);
        rec_step(&rec, &pt, y[4]);
        if (fo_phase_done(&rec, &ph, t, tau_min_end, cap))
            break;
    }
    fo_phase_finish(&rec, &ph, t, &pt, steps, hmax, CI_INT_ADAPTIVE);
    st = CI_OK;
out:
    /* a model breakdown after the C_R moment keeps what was found */
    if (st != CI_OK)
        st = fo_phase_broke(&rec, st, &pt, steps, hmax, CI_INT_ADAPTIVE, err);
    if (o->meter) /* a failed run too */
        atomic_fetch_add_explicit(&o->meter->ad_evals, as.evals, memory_order_relaxed);
    if (st != CI_OK)
        ci_result_free(res);
    ode_close(&ode);
    return st;
}
