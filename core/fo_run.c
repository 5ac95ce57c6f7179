/* fo_run.c - the driver shared by the fixed-form integrators of the
 * first-order model (fo_stepper.c, fo_rk4.c): the impact state and the
 * limits, the checks before each step, the bookkeeping after it, the
 * verdict at the end; one cleanup exit. */
#include "fo_run.h"
#include "fo_free.h"

#include <math.h>

/* The limit's name in messages. */
static const char *fo_run_limit_name(const fo_run *r)
{
    return r->damped_limit ? r->sc->limit_damped : r->sc->limit;
}

fo_step_rc fo_run_diverged(fo_run *r, double tau, double h)
{
    return fo_run_fail(r, fo_diverged(r->err, tau, h, r->limit_seen, fo_run_limit_name(r)));
}

double fo_run_hlim(const fo_run *r)
{
    return r->damped_limit ? r->hlim_d : r->sc->limit_k / sqrt(r->w2);
}

fo_step_rc fo_run_limit(fo_run *r, double h)
{
    const double k = r->sc->limit_k;
    if (r->damped_limit ? !(h > r->hlim_d) : !(h * h * r->w2 > k * k))
        return FO_STEP_CONTINUE;
    if (!r->o->allow_unstable)
        return fo_run_fail(r, err_fail(r->err, CI_EUNSTABLE, "options.step",
                                       "step %g exceeds the stability limit %s = %.6g reached at "
                                       "tau = %.6g",
                                       h, fo_run_limit_name(r), fo_run_hlim(r), r->tau));
    if (!r->over_limit) { /* forced past the limit: any failure is divergence */
        r->over_limit = 1;
        r->limit_seen = fo_run_hlim(r);
    }
    return FO_STEP_CONTINUE;
}

fo_step_rc fo_run_switch(fo_run *r, double tau, const fo_state *x, double tau_err, double h)
{
    ci_status st = fo_phase_switch(&r->sy, &r->rec, &r->ph, tau, x, r->err);
    if (st == CI_OK)
        return FO_STEP_CONTINUE;
    fo_point(&r->sy, !r->ph.contact, tau, x, &r->pt); /* the last state reached: off the wall */
    return r->over_limit ? fo_run_diverged(r, tau_err, h) : fo_run_fail(r, st);
}

fo_step_rc fo_run_fly(fo_run *r)
{
    const fo_phase *ph = &r->ph;
    double stop = ph->have_proof ? fmax(ph->tau_proof, r->tau_min_end) : r->cap;
    int back = fo_free_fly(&r->sy, &r->rec, r->o, &r->tau, &r->x, stop, &r->steps);
    if (back < 0) {
        r->res->steps = r->steps;
        return fo_run_fail(r, fo_fly_failed(r->err, back, r->o, r->tau, r->sc->what, r->steps));
    }
    if (back) {
        fo_phase_switch(&r->sy, &r->rec, &r->ph, r->tau, &r->x,
                        r->err); /* re-contact: cannot fail */
        r->sc->acc(&r->sy, 1, &r->x, &r->au, &r->af);
    }
    return FO_STEP_CONTINUE;
}

/* The impact state, its accelerations and the stability limit there. */
static ci_status fo_run_open(fo_run *r)
{
    const ci_options *o = r->o;
    const fo_job job = {r->p, o, r->tau_min_end, r->res, r->err};
    ci_status st = fo_phase_begin(&job, &r->sy, &r->rec, &r->x, &r->pt);
    if (st != CI_OK)
        return st;
    r->ph = (fo_phase){1, 0, 0.0};
    r->tau = 0.0;
    r->W = 0.0;
    if (r->sc->acc(&r->sy, 1, &r->x, &r->au, &r->af))
        return err_fail(r->err, CI_EMODEL, "params.alpha", "singular mass matrix at impact");
    r->w2 = fo_omega2_max(&r->sy, 1, r->x.u0, r->x.f);
    r->damped_limit = r->sc->damped && (o->c_u != 0.0 || o->c_f != 0.0);
    r->contact_d = -1; /* nothing cached */
    if (r->damped_limit)
        r->hlim_d = r->sc->damped(&r->sy, 1, r->x.u0, r->x.f, r->w2, NULL);
    r->res->step_limit = fo_run_hlim(r);
    r->fixed = o->step;
    if ((st = fo_refuse_step(r->res, r->err, r->fixed, o->allow_unstable, fo_run_limit_name(r))))
        return st;
    r->kappa = r->sc->kappa(o->tolerance);
    r->exact_free = r->p->alpha == 0.0 && o->c_u == 0.0 && o->c_f == 0.0;
    r->cap = lin_tau_cap(r->p, r->tau_min_end);
    /* The paper's scheme runs at one step, from the impact frequency when not given. */
    r->h_paper = r->fixed > 0.0 ? r->fixed : r->kappa / sqrt(r->w2);
    /* Near buckling (P -> -1) the flexural tangent frequency passes through
       zero while the motion still changes on the unloaded time scale: rk4's
       automatic step never exceeds kappa over half the impact omega_max. */
    r->w2_floor = 0.25 * r->w2;
    r->h_auto = 0.0;
    r->u1dd = 0.0;
    r->over_limit = 0;
    r->blown = 0;
    r->limit_seen = 0.0;
    r->refresh_g = 0;
    r->hmax = 0.0;
    r->h = 0.0;
    r->steps = 0;
    r->cancel_countdown = 1;
    fo_event_values(&r->sy, 1, &r->x, r->gprev); /* the first step's quiet test reads them */
    return CI_OK;
}

/* Before a step: cancellation and the step budget. */
static fo_step_rc fo_run_tick(fo_run *r)
{
    const ci_options *o = r->o;
    r->res->steps = r->steps; /* a failed run still reports its work (ci_meter) */
    if (core_cancel_tick(o, &r->cancel_countdown, CI_CANCEL_EVERY))
        return fo_run_fail(r, err_cancelled(r->err, r->sc->what, r->steps));
    if (r->steps >= o->max_steps)
        return fo_run_fail(r, err_fail(r->err, CI_ELIMIT, "options.max_steps",
                                       "the solve needs more than max_steps = %ld steps (stopped "
                                       "at tau = %.6g of at least %.6g)",
                                       o->max_steps, r->tau,
                                       r->ph.have_proof ? r->ph.tau_proof : r->cap));
    return FO_STEP_CONTINUE;
}

/* A step that blew up at r->tau: a fixed step over the limit
   there, or any step once forced past it (over_limit, limit_seen), is
   divergence; otherwise a model error. */
static ci_status fo_run_blowup(fo_run *r)
{
    const double limit_now = fo_run_hlim(r);
    const char *name = fo_run_limit_name(r);
    if (r->fixed > 0.0 && r->fixed > limit_now)
        return fo_diverged(r->err, r->tau, r->fixed, limit_now, name);
    return r->over_limit ? fo_diverged(r->err, r->tau, r->h, r->limit_seen, name)
                         : err_fail(r->err, CI_EMODEL, "params",
                                    "the solution diverged at tau = %.6g", r->tau);
}

/* After a step: the point, the energy, blow-up, the end of the run. */
static fo_step_rc fo_run_after(fo_run *r)
{
    const int contact = r->ph.contact;
    fo_point(&r->sy, contact, r->tau, &r->x, &r->pt);
    if (r->refresh_g) { /* after an event step or a switch */
        fo_event_values(&r->sy, contact, &r->x, r->gprev);
        r->refresh_g = 0;
    }
    double H = rec_H(&r->rec, &r->pt);
    rec_step_h(&r->rec, contact, H, r->W);
    if (fo_blown(&r->rec, H, &r->x)) {
        r->blown = 1;
        return fo_run_fail(r, fo_run_blowup(r));
    }
    if ((r->ph.have_proof || r->tau >= r->cap || (r->rec.cr_only && r->rec.cr_done)) &&
        fo_phase_done(&r->rec, &r->ph, r->tau, r->tau_min_end, r->cap))
        return FO_STEP_STOP;
    return FO_STEP_CONTINUE;
}

/* The end of a run that stopped: the verdict on a forced run, the result. */
static ci_status fo_run_close(fo_run *r)
{
    /* Forced past the limit: energy growth is divergence. */
    if (r->over_limit) {
        ci_status st =
            fo_forced_verdict(r->res, r->err, r->fixed, r->limit_seen, fo_run_limit_name(r));
        if (st != CI_OK)
            return st;
    }
    fo_phase_finish(&r->rec, &r->ph, r->tau, &r->pt, r->steps, r->hmax, r->sc->integ);
    return CI_OK;
}

ci_status fo_run_drive(const fo_scheme *sc, const ci_params *p, const ci_options *o,
                       double tau_min_end, ci_result *res, ci_error *err)
{
    fo_run r = {.sc = sc, .p = p, .o = o, .tau_min_end = tau_min_end, .res = res, .err = err};
    ci_status st = fo_run_open(&r);
    if (st == CI_OK) {
        fo_step_rc rc;
        do {
            rc = fo_run_tick(&r);
            if (rc == FO_STEP_CONTINUE)
                rc = sc->step(&r);
            if (rc == FO_STEP_CONTINUE)
                rc = fo_run_after(&r);
        } while (rc == FO_STEP_CONTINUE);
        st = rc == FO_STEP_ERROR ? r.st : fo_run_close(&r);
        /* a model breakdown after the C_R moment keeps what was found (r.pt
           is the last state reached; not after a blow-up, whose last state
           and samples are not the model's) */
        if (rc == FO_STEP_ERROR && !r.over_limit && !r.blown)
            st = fo_phase_broke(&r.rec, st, &r.pt, r.steps, r.hmax, sc->integ, err);
    }
    /* rec_init cleared res first, so a failure at any point frees it safely */
    if (st != CI_OK)
        ci_result_free(res);
    return st;
}
