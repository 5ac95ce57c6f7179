/* fe_run.c - the one driver of both finite element scenes (fe_int.h): run
 * start, step size, guards, the contact watch and run end; the scene's
 * contact law (fe_law) supplies what differs.  Kick-drift-kick central
 * differences, dt = FE_SAFETY times the smallest element critical step at
 * the current lengths, re-evaluated every step. */
#include "fe_int.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* After a force evaluation at tau with end-to-end extent `span` (reference
   span0): returns 1 when the run must stop (folded, or rotations far out of
   range). */
static int fe_run_guard_step(fe_guard *g, const fe_mesh *me, double tau, double span, double span0)
{
    if (me->tmax > g->tmax)
        g->tmax = me->tmax;
    if (g->tau_rot == 0.0 && me->tmax > FE_ROT_LIMIT)
        g->tau_rot = tau;
    if (me->tmax > FE_ROT_STOP) {
        g->tau_stop = tau;
        return 1;
    }
    if (span < FE_FOLD_LIMIT * span0) {
        g->tau_fold = tau;
        return 1;
    }
    return 0;
}

/* Energy E against the impact energy E0 at tau: 0 fine (the balance error
   g->drift, and g->drift_cr before the C_R moment, kept); 1 diverged after
   the C_R moment (stop, keep what came before, warn); 2 diverged before it
   (an error: nothing of the answer is known). */
static int fe_run_guard_energy(fe_guard *g, const rec_state *rec, double E, double E0, double tau)
{
    if (isfinite(E) && E <= FE_DIVERGED * E0) {
        double dr = fabs(E - E0) / E0;
        if (dr > g->drift)
            g->drift = dr;
        if (!rec->cr_done)
            g->drift_cr = g->drift;
        return 0;
    }
    if (rec->cr_done) {
        g->tau_div = tau;
        return 1;
    }
    return 2;
}

static void fe_run_guard_warn(const fe_guard *g, ci_result *res)
{
    if (g->tau_rot > 0.0)
        rec_warn(res, CI_WARN_FE_ELEMENT_ROTATION_LARGE,
                 "from tau = %.6g elements turn up to %.3g rad against their chords (limit "
                 "%.2g): options.fe_elements is too coarse for this deformation, so the "
                 "response from there on is not mesh-converged%s",
                 g->tau_rot, g->tmax, FE_ROT_LIMIT,
                 res->cr_found && res->tau_cr < g->tau_rot
                     ? " (C_R and the primary peak come before it)"
                     : "");
    if (g->tau_stop > 0.0)
        rec_warn(res, CI_WARN_FE_STOPPED_ELEMENT_ROTATION,
                 "the run stopped at tau = %.6g where elements turned more than %.2g rad "
                 "against their chords (refine options.fe_elements to follow it further)",
                 g->tau_stop, FE_ROT_STOP);
    if (g->tau_div > 0.0)
        rec_warn(res, CI_WARN_FE_LATE_RESPONSE_DIVERGED,
                 "the late response diverged at tau = %.6g (energy balance off by more than "
                 "%.0f%%), after the C_R moment: the run stops there, what came before stands",
                 g->tau_div, 100.0 * (FE_DIVERGED - 1.0));
    if (g->drift > FE_DRIFT_WARN && g->tau_div == 0.0)
        rec_warn(res, CI_WARN_FE_ENERGY_BALANCE_OFF,
                 "energy balance off by %.2g%% of the impact energy over the run (%.2g%% up to "
                 "the C_R moment): the response after the primary rebound (later contacts, "
                 "final velocity) is not converged",
                 100.0 * g->drift, 100.0 * g->drift_cr);
    if (g->tau_fold > 0.0)
        rec_warn(res, CI_WARN_FE_COLUMN_FOLDED,
                 "the column folded to %.2g of its length by tau = %.6g: the model has no "
                 "self-contact, so the response is followed no further (what came before "
                 "stands)",
                 FE_FOLD_LIMIT, g->tau_fold);
}

static rec_point fe_run_lerp(const rec_point *a, const rec_point *b, double ts)
{
    rec_point q = *b;
    double w = b->tau > a->tau ? (ts - a->tau) / (b->tau - a->tau) : 1.0;
    q.tau = ts;
    q.u0 = a->u0 + w * (b->u0 - a->u0);
    q.du0 = a->du0 + w * (b->du0 - a->du0);
    q.f = a->f + w * (b->f - a->f);
    q.df = a->df + w * (b->df - a->df);
    q.P = a->P + w * (b->P - a->P);
    q.P1 = a->P1 + w * (b->P1 - a->P1);
    q.contact = w < 0.5 ? a->contact : b->contact;
    return q;
}

/* Report the step r->prev -> r->pt ending at r->t (step dt) with the end
 * in contact (now) or not.  Returns 1 when a lift-off starts at this step
 * (the scene then fills r->w.lift_en); *confirmed = 1 when one is confirmed. */
static int fe_run_watch_step(fe_run *r, double dt, int now, int *confirmed)
{
    fe_watch *w = &r->w;
    rec_state *rec = &r->rec;
    const rec_point *prev = &r->prev, *pt = &r->pt;
    const double t = r->t, t_round = r->t_round;
    int started = 0;
    double ts;
    if (prev->du0 < 0.0 && pt->du0 >= 0.0)
        rec_velocity_zero(rec, pt);
    if (w->contact && !now) { /* the end leaves */
        if (rec->in_contact && !w->pending) {
            w->pending = 1;
            w->lift = *prev;
            w->t_lift = t - dt;
            started = 1;
        }
    } else if (!w->contact && now) { /* it comes back */
        if (w->pending) {
            w->pending = 0;
            w->micro++;
            if (!rec->cr_done && (t - w->t_lift) / t_round > w->micro_max)
                w->micro_max = (t - w->t_lift) / t_round;
        } else {
            if (w->t_cr_lift >= 0.0 && w->cr_sep == 0.0)
                w->cr_sep = (t - w->t_cr_lift) / t_round;
            rec_contact_start(rec, pt);
        }
    }
    w->contact = now;
    if (now)
        rec_load(rec, pt);
    *confirmed = 0;
    if (w->pending && t - w->t_lift > t_round) {
        w->pending = 0;
        *confirmed = 1;
        int first = !rec->cr_done;
        rec_p1_zero(rec, &w->lift);
        rec_contact_end(rec, &w->lift);
        if (first) {
            r->res->energy_rebound = w->lift_en;
            w->t_cr_lift = w->t_lift;
        }
    }
    while (rec_want_sample(rec, &ts) && ts <= pt->tau) {
        rec_point q = fe_run_lerp(prev, pt, ts);
        rec_sample(rec, &q);
    }
    return started;
}

/* The start of a run: a fixed step (o->step in tau, r->dt_fixed in time, 0
 * for the automatic one) above the critical step at impact is refused
 * unless allow_unstable; the recorder; res->step_limit. */
static ci_status fe_run_begin(fe_run *r)
{
    const fe_mesh *me = &r->me;
    const fe_units *un = &r->un;
    const ci_options *o = r->o;
    r->dt_fixed = o->step > 0.0 ? o->step / un->tscale : 0.0;
    if (r->dt_fixed > me->dtc && !o->allow_unstable)
        return err_fail(r->err, CI_EUNSTABLE, "options.step",
                        "options.step = %g exceeds the critical step %.6g (tau units) of this "
                        "mesh at impact",
                        o->step, me->dtc * un->tscale);
    ci_status st = rec_init(&r->rec, r->res, r->p, o, r->tau_min_end, r->err);
    if (st == CI_OK)
        r->res->step_limit = me->dtc * un->tscale;
    return st;
}

/* The next step *dt: FE_SAFETY times the critical step now, or the fixed
 * one (refused once the shortening elements bring the critical step below
 * it, unless allow_unstable); max_steps; the cancel flag (every step: a step
 * costs microseconds, the read a nanosecond).  r->hmax follows the largest. */
static ci_status fe_run_step_size(fe_run *r, double *dt)
{
    const fe_mesh *me = &r->me;
    const ci_options *o = r->o;
    const double tau = r->pt.tau;
    if (core_cancelled(o))
        return err_cancelled(r->err, "the finite element solve", r->steps);
    if (r->steps >= o->max_steps)
        return err_fail(r->err, CI_ELIMIT, "options.max_steps",
                        "the finite element solve needs more than max_steps = %ld steps "
                        "(stopped at tau = %.6g)",
                        o->max_steps, tau);
    *dt = FE_SAFETY * me->dtc;
    if (r->dt_fixed > 0.0) {
        if (r->dt_fixed > me->dtc && !o->allow_unstable)
            return err_fail(r->err, CI_EUNSTABLE, "options.step",
                            "options.step = %g exceeds the critical step %.6g (tau units) "
                            "reached at tau = %.6g as the elements shortened",
                            o->step, me->dtc * r->un.tscale, tau);
        *dt = r->dt_fixed;
    }
    if (*dt > r->hmax)
        r->hmax = *dt;
    return CI_OK;
}

/* The end of a run (stopped after the point r->pt): a divergence before the
 * C_R moment (divergent == 2) is the error; otherwise the result's
 * bookkeeping and the warnings of the guard and the mesh. */
static ci_status fe_run_end(fe_run *r)
{
    const fe_mesh *me = &r->me;
    const double tscale = r->un.tscale;
    ci_result *res = r->res;
    if (r->divergent == 2)
        return err_fail(r->err, CI_EUNSTABLE, r->dt_fixed > 0.0 ? "options.step" : "model",
                        "the finite element solution diverged at tau = %.6g (step %.6g against "
                        "the critical step %.6g, tau units)",
                        r->pt.tau, r->hmax * tscale, me->dtc * tscale);
    res->steps = r->steps;
    res->fe_elements = me->n;
    res->step_used = r->hmax * tscale;
    res->model = CI_MODEL_FE;
    res->separated = 0; /* no bound proves it for the finite element model */
    rec_finish(&r->rec, &r->pt);
    fe_run_guard_warn(&r->guard, res);
    fe_mesh_warn(res, me->n, r->o->fe_geometric);
    res->energy_drift = r->guard.drift;
    return CI_OK;
}

/* A run past the cap stops with a warning (returns 1). */
static int fe_run_past_cap(ci_result *res, double tau, double cap, double tau_min_end)
{
    if (tau < cap || tau < tau_min_end)
        return 0;
    rec_warn(res, CI_WARN_SEPARATION_NOT_REACHED,
             "separation not reached by tau = %.6g (the finite element model stops at this cap)",
             tau);
    return 1;
}

/* The merged separations, and whether C_R hangs on the threshold: one that
 * came within 25% of 2l/c before the C_R moment means a small change of mesh
 * or step can move C_R to the next lift-off. */
static void fe_run_watch_warn(const fe_watch *w, ci_result *res, const char *what)
{
    if (w->cr_sep > 0.0 && w->cr_sep < 1.25)
        rec_warn(res, CI_WARN_CR_SEPARATION_NEAR_THRESHOLD,
                 "the separation that gave C_R lasted only %.2f of the axial round trip 2l/c "
                 "before the end came back: so near the threshold that a small change of mesh "
                 "or step can merge it into the contact and take C_R at a later lift-off",
                 w->cr_sep);
    if (w->micro == 0)
        return;
    if (w->micro_max > 0.75)
        rec_warn(res, CI_WARN_SHORT_SEPARATIONS_MERGED_NEAR_THRESHOLD,
                 "%ld short separations %s (under the axial round trip 2l/c) were counted as "
                 "part of the contact; one before the C_R moment lasted %.2f of 2l/c, so near "
                 "the threshold that a small change of mesh or step can move C_R to the next "
                 "lift-off",
                 w->micro, what, w->micro_max);
    else
        rec_warn(res, CI_WARN_SHORT_SEPARATIONS_MERGED,
                 "%ld short separations %s (under the axial round trip 2l/c) were counted as "
                 "part of the contact",
                 w->micro, what);
}

/* After the run's start: the scene's impact (and first point), the
 * bookkeeping from zero, the first sample. */
static void fe_run_start(fe_run *r, const fe_law *law)
{
    r->cap = lin_tau_cap(r->p, r->tau_min_end);
    r->t_round = 2.0; /* 2 l / c */
    r->t = 0.0;
    r->hmax = 0.0;
    r->steps = 0;
    r->divergent = 0;
    memset(&r->guard, 0, sizeof r->guard);
    memset(&r->w, 0, sizeof r->w);
    r->w.t_cr_lift = -1.0;
    r->w.contact = 1;
    law->impact(r);
    double ts;
    if (rec_want_sample(&r->rec, &ts))
        rec_sample(&r->rec, &r->pt);
}

/* Whether the run ends after the point just reported: C_R found for a
 * cr_only request, the end apart for good (law->apart), or the cap. */
static int fe_run_done(fe_run *r, const fe_law *law, int confirmed)
{
    const fe_watch *w = &r->w;
    if (confirmed && r->o->cr_only && r->pt.tau >= r->tau_min_end)
        return 1;
    if (!r->rec.in_contact && !w->pending && !w->contact && r->pt.tau >= r->tau_min_end &&
        r->t - w->t_lift > r->t_round && law->apart(r)) {
        r->res->tau_separation = w->lift.tau;
        return 1;
    }
    return fe_run_past_cap(r->res, r->pt.tau, r->cap, r->tau_min_end);
}

/* One kick-drift-kick step; *stop = 1 when the run ends after it. */
static ci_status fe_run_step(fe_run *r, const fe_law *law, int *stop)
{
    double dt = 0.0, force, E;
    ci_status st = fe_run_step_size(r, &dt);
    if (st)
        return st;
    double Rimp = law->drift(r, dt);
    r->t += dt;
    r->steps++;
    fe_mesh_forces(&r->me);
    const double tau = r->t * r->un.tscale;
    if (fe_run_guard_step(&r->guard, &r->me, tau, r->me.x[r->me.nn - 1] - r->me.x[0], r->un.xL0)) {
        *stop = 1;
        return CI_OK;
    }
    int now = law->settle(r, dt, &force, &E);
    if ((r->divergent = fe_run_guard_energy(&r->guard, &r->rec, E, r->E0, tau)) != 0) {
        *stop = 1;
        return CI_OK;
    }
    r->prev = r->pt;
    law->point(r, force + Rimp, now);
    int confirmed;
    if (fe_run_watch_step(r, dt, now, &confirmed))
        law->lift(r);
    *stop = fe_run_done(r, law, confirmed);
    return CI_OK;
}

/* begin / step / end, with one cleanup exit */
ci_status fe_run_solve(fe_run *r, const fe_law *law)
{
    int begun = 0;
    r->blk = NULL;
    ci_status st = law->setup(r);
    if (st == CI_OK && (st = fe_run_begin(r)) == CI_OK) {
        begun = 1;
        fe_run_start(r, law);
        int stop = 0;
        while (st == CI_OK && !stop)
            st = fe_run_step(r, law, &stop);
        if (st == CI_OK)
            st = fe_run_end(r);
    }
    ci_result *res = r->res;
    if (st == CI_OK) {
        law->finish(r);
        fe_run_watch_warn(&r->w, res, law->what);
        if (res->n_warnings < CI_MAX_WARNINGS && !r->rec.in_contact)
            rec_warn(res, CI_WARN_SEPARATION_JUDGED_FROM_MOTION, "%s", law->apart_note);
    } else if (begun) {
        ci_result_free(res);
        res->steps = r->steps; /* a failed run still reports its work (ci_meter) */
        res->fe_elements = r->me.n;
    }
    free(r->blk);
    return st;
}
