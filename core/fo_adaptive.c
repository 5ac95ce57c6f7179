/* fo_adaptive.c - the first-order model's converged reference: GSL's
 * embedded Runge-Kutta-Prince-Dormand 8(9) with step control, every event
 * located by re-stepping from the start of the accepted step (a one-step
 * method needs no history, so a single step of any length inside the
 * accepted one is as accurate as the step itself). */
#include "ci_internal.h"
#include "fo_events.h"
#include "roots.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>

typedef struct {
    const fo_sys *sy;
    int contact;
} ad_sys;

/* y = (u0, f, u0', f', damping work) */
static int ad_rhs(double t, const double y[], double dy[], void *params)
{
    (void)t;
    const ad_sys *as = params;
    double au, af;
    if (fo_accel(as->sy, as->contact, y[0], y[1], y[2], y[3], 0.0, y[3], 0.0, &au, &af))
        return GSL_EBADFUNC;
    dy[0] = y[2];
    dy[1] = y[3];
    dy[2] = au;
    dy[3] = af;
    dy[4] = as->sy->c_u * y[2] * y[2] + as->sy->c_f * y[3] * y[3];
    return GSL_SUCCESS;
}

typedef struct {
    gsl_odeiv2_step *st;
    gsl_odeiv2_system *sys;
    double t0;
    double y0[5];
    const fo_sys *sy;
    double sign; /* for the switch function */
} ad_seg;

static void ad_state(ad_seg *sg, double tau, double y[5])
{
    double yerr[5];
    for (int i = 0; i < 5; i++)
        y[i] = sg->y0[i];
    if (tau == sg->t0)
        return;
    gsl_odeiv2_step_reset(sg->st);
    gsl_odeiv2_step_apply(sg->st, sg->t0, tau - sg->t0, y, yerr, NULL, NULL, sg->sys);
}

static void ad_eval(void *ctx, double tau, fo_state *x)
{
    double y[5];
    ad_state(ctx, tau, y);
    x->u0 = y[0];
    x->f = y[1];
    x->du0 = y[2];
    x->df = y[3];
}

static double ad_switch_g(double tau, void *ctx)
{
    ad_seg *sg = ctx;
    double y[5];
    ad_state(sg, tau, y);
    return sg->sign * fo_uR(sg->sy, y[0], y[1]);
}

ci_status fo_solve_adaptive(const ci_params *p, const ci_options *o, double tau_min_end,
                            ci_result *res, ci_error *err)
{
    fo_sys sy;
    ci_rec rec;
    fo_state x;
    ci_point pt;
    ci_status st = fo_run_begin(p, o, tau_min_end, &sy, &rec, res, &x, &pt, err);
    if (st != CI_OK)
        return st;
    ad_sys as = {&sy, 1};
    gsl_odeiv2_system sys = {ad_rhs, NULL, 5, &as};
    gsl_odeiv2_step *step = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, 5);
    gsl_odeiv2_step *step2 = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, 5);
    gsl_odeiv2_control *ctl = gsl_odeiv2_control_y_new(o->tolerance, o->tolerance);
    gsl_odeiv2_evolve *ev = gsl_odeiv2_evolve_alloc(5);
    if (!step || !step2 || !ctl || !ev) {
        st = ci_fail(err, CI_ENOMEM, "options.integrator", "cannot allocate the ODE solver");
        goto out;
    }
    double y[5] = {x.u0, x.f, x.du0, x.df, 0.0};
    double t = 0.0;
    double w2 = fo_omega2_max(&sy, 1, y[0], y[1]);
    res->step_limit = 2.0 / sqrt(w2);
    double h = 0.01 / sqrt(w2);
    const double cap = ci_tau_cap(p, tau_min_end);
    fo_phase ph = {1, 0, 0.0};
    long steps = 0;
    double hmax = 0.0;
    for (;;) {
        if (steps >= o->max_steps) {
            st = ci_fail(err, CI_ELIMIT, "options.max_steps",
                         "the solve needs more than max_steps = %ld steps (at tau = %.6g)",
                         o->max_steps, t);
            goto out;
        }
        ad_seg sg = {step2, &sys, t, {0}, &sy, ph.contact ? 1.0 : -1.0};
        for (int i = 0; i < 5; i++)
            sg.y0[i] = y[i];
        /* A step spans at most half a radian of the fastest mode, so no
           event function changes sign twice inside it. */
        w2 = fo_omega2_max(&sy, ph.contact, y[0], y[1]);
        double hlim = 0.5 / sqrt(w2);
        if (h > hlim)
            h = hlim;
        double t1 = t;
        int gs = gsl_odeiv2_evolve_apply(ev, ctl, step, &sys, &t1, t + hlim, &h, y);
        steps++;
        if (gs != GSL_SUCCESS || !isfinite(y[0]) || !isfinite(y[1])) {
            st = ci_fail(err, CI_EMODEL, "params", "the ODE solver failed at tau = %.6g (%s)", t,
                         gsl_strerror(gs));
            goto out;
        }
        if (t1 - t > hmax)
            hmax = t1 - t;
        double uR = fo_uR(&sy, y[0], y[1]);
        int crossing = ph.contact ? uR > 0.0 : uR < 0.0;
        double tb = t1;
        if (crossing) {
            double g0 = fmin(ad_switch_g(t, &sg), -1e-300);
            tb = ci_root(ad_switch_g, &sg, t, t1, g0, sg.sign * uR, 1e-14 * (1.0 + t1));
            ad_state(&sg, tb, y);
        }
        fo_state xa = {sg.y0[0], sg.y0[1], sg.y0[2], sg.y0[3]};
        fo_state xb = {y[0], y[1], y[2], y[3]};
        fo_segment seg = {&sy, &rec, ad_eval, &sg, ph.contact, t, tb, xa, xb};
        fo_segment_events(&seg);
        t = tb;
        if (crossing) {
            if ((st = fo_phase_switch(&sy, &rec, &ph, t, &xb, err)))
                goto out;
            as.contact = ph.contact;
            gsl_odeiv2_evolve_reset(ev);
            gsl_odeiv2_step_reset(step);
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
    if (st != CI_OK)
        ci_result_free(res);
    if (ev)
        gsl_odeiv2_evolve_free(ev);
    if (ctl)
        gsl_odeiv2_control_free(ctl);
    if (step)
        gsl_odeiv2_step_free(step);
    if (step2)
        gsl_odeiv2_step_free(step2);
    return st;
}
