/* fo_stepper.c - fixed-form explicit time marching of the first-order model:
 *   paper:    the recursion of Eqs. 29-31 as published (contact by the sign
 *             of uR at each step, u1'' lagged one step as a predictor);
 *   explicit: the same central-difference recursion with the free-flight
 *             accelerations solved exactly, the step chosen from the
 *             stability limit and the accuracy target, and the contact switch
 *             hit exactly by shortening the step that crosses it.
 * Both locate C_R, velocity zeros and load peaks inside the step (Hermite). */
#include "core_int.h"
#include "fo_run.h"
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

/* The end of a step from (r->tau, r->x) of length h: the damping work
 * (trapezoidal), the step count. */
static void st_accept(fo_run *r, double h, const fo_state *xn)
{
    const fo_sys *sy = &r->sy;
    const fo_state *x = &r->x;
    if (sy->c_u != 0.0 || sy->c_f != 0.0)
        r->W += 0.5 * h *
                (sy->c_u * (x->du0 * x->du0 + xn->du0 * xn->du0) +
                 sy->c_f * (x->df * x->df + xn->df * xn->df));
    if (h > r->hmax)
        r->hmax = h;
    r->steps++;
}

/* Events of the step from (r->tau, r->x) to (tau + h, xn) (accelerations
 * aun, afn there) that ends in phase new_contact; find_switch: the switch
 * lies inside the step (located on the Hermite interpolant), not at its end.
 * A switch is made here. */
static fo_step_rc st_events(fo_run *r, double h, const fo_state *xn, const double an[2],
                            int new_contact, int find_switch)
{
    const double tau = r->tau;
    const int contact = r->ph.contact;
    /* Most steps hold no event: track the load and go on. */
    fo_segment sg = {&r->sy, &r->rec, fo_hermite_eval, NULL, contact, tau, tau + h, r->x, *xn};
    if (new_contact == contact && fo_step_quiet(&sg, r->gprev))
        return FO_STEP_CONTINUE;
    r->refresh_g = 1;
    fo_hermite hm = {tau, h, r->x, *xn, r->au, r->af, an[0], an[1]};
    sg.ctx = &hm;
    double tau_switch = tau + h;
    if (find_switch && new_contact != contact) {
        herm_switch_ctx hc = {&r->sy, hm, contact ? 1.0 : -1.0};
        double g0 = fmin(herm_switch_g(tau, &hc), -1e-300);
        tau_switch = roots_find(herm_switch_g, &hc, tau, tau + h, g0,
                                fmax(herm_switch_g(tau + h, &hc), 0.0), 1e-14 * (1.0 + tau));
    }
    /* Events of the old phase up to the switch, then of the new one. */
    fo_state xs = *xn;
    if (tau_switch < tau + h)
        fo_hermite_eval(&hm, tau_switch, &xs);
    sg.tb = tau_switch;
    sg.xb = xs;
    fo_segment_events(&sg);
    if (new_contact == contact)
        return FO_STEP_CONTINUE;
    fo_step_rc rc = fo_run_switch(r, tau_switch, &xs, tau, h);
    if (rc != FO_STEP_CONTINUE)
        return rc;
    if (tau_switch < tau + h) {
        fo_segment sg2 = {&r->sy, &r->rec, fo_hermite_eval, &hm, r->ph.contact, tau_switch, tau + h,
                          xs,     *xn};
        fo_segment_events(&sg2);
    }
    return FO_STEP_CONTINUE;
}

/* Move the run to the end of the step. */
static void st_move(fo_run *r, double h, const fo_state *xn, const double an[2])
{
    r->tau += h;
    r->h = h;
    r->x = *xn;
    r->au = an[0];
    r->af = an[1];
}

static fo_step_rc st_singular(fo_run *r, double h, double f)
{
    if (r->over_limit)
        return fo_run_diverged(r, r->tau, h);
    return fo_run_fail(r, err_fail(r->err, CI_EMODEL, "params.alpha",
                                   "the free-flight mass matrix became singular at tau = %.6g "
                                   "(alpha f = %.3g reaches 1: the first-order model needs "
                                   "|alpha f| small)",
                                   r->tau, r->sy.a * f));
}

/* paper: one step of Eqs. 29-31 at the one step length, contact by the sign
 * of uR at its end. */
static fo_step_rc paper_step(fo_run *r)
{
    const fo_sys *sy = &r->sy;
    const fo_state x = r->x;
    r->w2 = fo_omega2_max(sy, r->ph.contact, x.u0, x.f);
    const double h = r->h_paper;
    fo_step_rc rc = fo_run_limit(r, h);
    if (rc != FO_STEP_CONTINUE)
        return rc;
    double u0n = x.u0 + h * x.du0 + 0.5 * h * h * r->au;
    double fn = x.f + h * x.df + 0.5 * h * h * r->af;
    double wu = x.du0 + 0.5 * h * r->au, wf = x.df + 0.5 * h * r->af, an[2];
    /* Eq. 30-31: contact mass matrix, F2 = e/2 + alpha v^2 u1''_{i}. */
    const fo_accel_at at = {{u0n, fn, wu, wf}, h, 0.0, sy->a * sy->v2 * r->u1dd};
    if (fo_accel(sy, 1, &at, &an[0], &an[1]))
        return st_singular(r, h, fn);
    fo_state xn = {u0n, fn, wu + 0.5 * h * an[0], wf + 0.5 * h * an[1]};
    st_accept(r, h, &xn);
    int new_contact = fo_uR(sy, u0n, fn) < 0.0;
    if ((rc = st_events(r, h, &xn, an, new_contact, 1)) != FO_STEP_CONTINUE)
        return rc;
    st_move(r, h, &xn, an);
    r->u1dd = new_contact ? 0.0 : an[0] + 0.5 * (xn.df * xn.df + xn.f * an[1]);
    return FO_STEP_CONTINUE;
}

/* explicit: the step length, fixed or from omega_max at the state. */
static double ex_step_length(fo_run *r)
{
    const int contact = r->ph.contact;
    if (r->fixed > 0.0) {
        r->w2 = fo_omega2_max(&r->sy, contact, r->x.u0, r->x.f);
        return r->fixed;
    }
    /* The automatic step follows omega_max, which changes little over a step
       of kappa/omega (kappa <= 0.5): this step uses the value of the
       previous state, so that its square root and division run beside the
       step instead of ahead of it. */
    if (r->h_auto == 0.0) {
        r->w2 = fo_omega2_max(&r->sy, contact, r->x.u0, r->x.f);
        r->h_auto = r->kappa / sqrt(r->w2);
    }
    double h = r->h_auto;
    r->w2 = fo_omega2_max(&r->sy, contact, r->x.u0, r->x.f);
    r->h_auto = r->kappa / sqrt(r->w2);
    return h;
}

/* explicit: after a step that lands on the switch, the accelerations of the
 * new phase's equations there, and the exact free flight where it applies. */
static fo_step_rc ex_switched(fo_run *r)
{
    r->h_auto = 0.0; /* new phase, new frequencies */
    if (fo_accel_state(&r->sy, r->ph.contact, &r->x, &r->au, &r->af)) {
        if (r->over_limit)
            return fo_run_diverged(r, r->tau, r->h);
        return fo_run_fail(r, err_fail(r->err, CI_EMODEL, "params.alpha",
                                       "singular mass matrix at tau = %.6g", r->tau));
    }
    return !r->ph.contact && r->exact_free ? fo_run_fly(r) : FO_STEP_CONTINUE;
}

/* explicit: one central-difference step with the free-flight accelerations
 * solved exactly, shortened to land on the switch. */
static fo_step_rc explicit_step(fo_run *r)
{
    const fo_sys *sy = &r->sy;
    const int contact = r->ph.contact;
    const fo_state x = r->x;
    const double au = r->au, af = r->af;
    double h = ex_step_length(r);
    fo_step_rc rc = fo_run_limit(r, h);
    if (rc != FO_STEP_CONTINUE)
        return rc;
    double u0n = x.u0 + h * x.du0 + 0.5 * h * h * au;
    double fn = x.f + h * x.df + 0.5 * h * h * af;
    double uRn = fo_uR(sy, u0n, fn);
    const int crossing = contact ? uRn > 0.0 : uRn < 0.0;
    if (crossing) {
        /* Shorten the step to land on uR = 0: the switch is exact. */
        switch_ctx sc = {sy, x, au, af, contact ? 1.0 : -1.0};
        double g0 = fmin(switch_g(0.0, &sc), -1e-300);
        h = roots_find(switch_g, &sc, 0.0, h, g0, switch_g(h, &sc), 1e-15 * (1.0 + r->tau));
        u0n = x.u0 + h * x.du0 + 0.5 * h * h * au;
        fn = x.f + h * x.df + 0.5 * h * h * af;
    }
    double wu = x.du0 + 0.5 * h * au, wf = x.df + 0.5 * h * af, an[2];
    fo_accel_at at = {{u0n, fn, wu, wf}, h, x.df + h * af, 0.0};
    int bad = fo_accel(sy, contact, &at, &an[0], &an[1]);
    if (!bad && !contact && sy->a != 0.0) { /* one corrector keeps order 2 */
        at.dfv = wf + 0.5 * h * an[1];
        bad = fo_accel(sy, 0, &at, &an[0], &an[1]);
    }
    if (bad)
        return st_singular(r, h, fn);
    fo_state xn = {u0n, fn, wu + 0.5 * h * an[0], wf + 0.5 * h * an[1]};
    st_accept(r, h, &xn);
    if ((rc = st_events(r, h, &xn, an, crossing ? !contact : contact, 0)) != FO_STEP_CONTINUE)
        return rc;
    st_move(r, h, &xn, an);
    return crossing ? ex_switched(r) : FO_STEP_CONTINUE;
}

/* Damping does not lower either limit: both take the damping at the new
   velocity, and a mode's recursion (1 + eta) z^2 - (2 - W^2) z + (1 - eta)
   = 0 (W = h omega, eta = h c/2) keeps |z| <= 1 exactly for W <= 2 at every
   eta >= 0 (docs/model.md, stability with damping): no damped limit. */
static const fo_scheme paper_scheme = {
    .limit_k = 2.0,
    .limit = "2/omega_max",
    .what = "the first-order solve",
    .integ = CI_INT_PAPER,
    .kappa = kappa_of,
    .acc = fo_accel_state,
    .step = paper_step,
    .damped = NULL,
    .limit_damped = NULL,
};

static const fo_scheme explicit_scheme = {
    .limit_k = 2.0,
    .limit = "2/omega_max",
    .what = "the first-order solve",
    .integ = CI_INT_EXPLICIT,
    .kappa = kappa_of,
    .acc = fo_accel_state,
    .step = explicit_step,
    .damped = NULL,
    .limit_damped = NULL,
};

ci_status fo_solve_stepper(const ci_params *p, const ci_options *o, double tau_min_end,
                           ci_result *res, ci_error *err)
{
    const fo_scheme *sc = o->integrator == CI_INT_PAPER ? &paper_scheme : &explicit_scheme;
    return fo_run_drive(sc, p, o, tau_min_end, res, err);
}
