/* fo_events.c - event location inside an accepted step of the first-order
 * model: P1 back to zero (C_R), mass velocity zero (deformation phase),
 * load extrema (peaks), and history samples.  The step is seen through an
 * evaluator, so the stepper (Hermite interpolant) and the adaptive path
 * (re-stepping the ODE) share the logic.  Also the phases of a run that
 * every first-order integrator shares: the impact state, the wall switch,
 * the finish, and the verdicts on a step past its stability limit. */
#include "fo_events.h"
#include "roots.h"

#include <math.h>

static double ev_value(const fo_segment *sg, int kind, double tau, const fo_state *x)
{
    (void)tau;
    return fo_event_value(sg->sy, sg->contact, kind, x);
}

typedef struct {
    const fo_segment *sg;
    int kind;
} ev_ctx;

static double ev_at(double tau, void *vctx)
{
    const ev_ctx *c = vctx;
    fo_state x;
    c->sg->eval(c->sg->ctx, tau, &x);
    return ev_value(c->sg, c->kind, tau, &x);
}

void fo_segment_events(const fo_segment *sg)
{
    rec_state *rec = sg->rec;
    double when[FO_EV_COUNT];
    int kind_of[FO_EV_COUNT], n = 0;
    for (int k = 0; k < FO_EV_COUNT; k++) {
        if (!fo_event_armed(rec, sg->contact, k))
            continue;
        double ga = ev_value(sg, k, sg->ta, &sg->xa), gb = ev_value(sg, k, sg->tb, &sg->xb);
        if (ga < 0.0 && gb >= 0.0) {
            ev_ctx c = {sg, k};
            when[n] = roots_find(ev_at, &c, sg->ta, sg->tb, ga, gb, 1e-14 * (1.0 + fabs(sg->tb)));
            kind_of[n] = k;
            n++;
        }
    }
    /* Process in time order: a peak after the C_R moment is not primary. */
    for (int i = 1; i < n; i++)
        for (int j = i; j > 0 && when[j] < when[j - 1]; j--) {
            double t = when[j];
            when[j] = when[j - 1];
            when[j - 1] = t;
            int k = kind_of[j];
            kind_of[j] = kind_of[j - 1];
            kind_of[j - 1] = k;
        }
    for (int i = 0; i < n; i++) {
        fo_state x;
        rec_point pt;
        sg->eval(sg->ctx, when[i], &x);
        fo_point(sg->sy, sg->contact, when[i], &x, &pt);
        if (kind_of[i] == FO_EV_P1)
            rec_p1_zero(rec, &pt);
        else if (kind_of[i] == FO_EV_DU0)
            rec_velocity_zero(rec, &pt);
        else
            rec_load(rec, &pt);
    }
    double ts;
    while (rec_want_sample(rec, &ts) && ts <= sg->tb) {
        fo_state x;
        rec_point pt;
        if (ts <= sg->ta)
            x = sg->xa;
        else
            sg->eval(sg->ctx, ts, &x);
        fo_point(sg->sy, sg->contact, ts, &x, &pt);
        rec_sample(rec, &pt);
    }
    rec_point pb;
    fo_point(sg->sy, sg->contact, sg->tb, &sg->xb, &pb);
    if (sg->contact)
        rec_load(rec, &pb);
}

void fo_hermite_eval(void *ctx, double tau, fo_state *x)
{
    const fo_hermite *hm = ctx;
    double t = (tau - hm->ta) / hm->h, h = hm->h;
    double t2 = t * t, t3 = t2 * t;
    double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + t, h01 = -2 * t3 + 3 * t2, h11 = t3 - t2;
    x->u0 = h00 * hm->xa.u0 + h10 * h * hm->xa.du0 + h01 * hm->xb.u0 + h11 * h * hm->xb.du0;
    x->f = h00 * hm->xa.f + h10 * h * hm->xa.df + h01 * hm->xb.f + h11 * h * hm->xb.df;
    x->du0 = h00 * hm->xa.du0 + h10 * h * hm->aua + h01 * hm->xb.du0 + h11 * h * hm->aub;
    x->df = h00 * hm->xa.df + h10 * h * hm->afa + h01 * hm->xb.df + h11 * h * hm->afb;
}

ci_status fo_phase_switch(const fo_sys *sy, rec_state *rec, fo_phase *ph, double tau,
                          const fo_state *x, ci_error *err)
{
    rec_point pt;
    fo_point(sy, ph->contact, tau, x, &pt);
    if (ph->contact) {
        rec_contact_end(rec, &pt);
        int b = fo_separation_bound(sy, tau, x, &ph->tau_proof);
        if (b < 0)
            return err_fail(err, CI_EMODEL, "params.alpha",
                            "after lift-off at tau = %.6g the flexural orbit reaches alpha f = 1, "
                            "where the first-order model breaks down",
                            tau);
        ph->have_proof = b;
    } else {
        rec_contact_start(rec, &pt);
        ph->have_proof = 0;
    }
    ph->contact = !ph->contact;
    return CI_OK;
}

int fo_phase_done(rec_state *rec, const fo_phase *ph, double tau, double tau_min_end, double cap)
{
    if (tau < tau_min_end)
        return 0;
    if (rec->cr_only && rec->cr_done)
        return 1;
    if (!ph->contact && ph->have_proof && tau >= ph->tau_proof)
        return 1;
    if (tau >= cap) {
        rec_warn(rec->res, CI_WARN_SEPARATION_NOT_PROVEN,
                 "separation not proven by tau = %.6g (%s at the end)", tau,
                 ph->contact ? "in contact" : "in free flight");
        return 1;
    }
    return 0;
}

void fo_phase_finish(rec_state *rec, const fo_phase *ph, double tau, const rec_point *last,
                     long steps, double hmax, ci_integrator integ)
{
    ci_result *res = rec->res;
    res->separated = !ph->contact && ph->have_proof && tau >= ph->tau_proof;
    res->tau_proof = ph->have_proof ? ph->tau_proof : 0.0;
    res->steps = steps;
    res->step_used = hmax;
    res->model = CI_MODEL_FIRST_ORDER;
    res->integrator = integ;
    rec_finish(rec, last);
}

ci_status fo_phase_broke(rec_state *rec, ci_status st, const rec_point *last, long steps,
                         double hmax, ci_integrator integ, const ci_error *err)
{
    if (st != CI_EMODEL || !rec->cr_done)
        return st;
    ci_result *res = rec->res;
    const fo_phase ph = {last->contact, 0, 0.0};
    fo_phase_finish(rec, &ph, last->tau, last, steps, hmax, integ);
    res->separated = -1;
    rec_warn(res, CI_WARN_BREAKDOWN_AFTER_CR,
             "first-order model broke down at tau = %.6g (after the C_R moment): %.125s; "
             "whether the mass comes back is unknown",
             last->tau, err ? err->message : "");
    return CI_OK;
}

ci_status fo_phase_begin(const fo_job *job, fo_sys *sy, rec_state *rec, fo_state *x0,
                         rec_point *pt0)
{
    const ci_params *p = job->p;
    fo_sys_init(sy, p, job->o);
    ci_status st = rec_init(rec, job->res, p, job->o, job->tau_min_end, job->err);
    if (st != CI_OK)
        return st;
    /* Impact (docs/model.md, the first-order model): u0 = 0, u0' = -1, f = e, f' = 2 alpha. */
    *x0 = (fo_state){0.0, p->e, -1.0, 2.0 * p->alpha};
    fo_point(sy, 1, 0.0, x0, pt0);
    rec_step(rec, pt0, 0.0);
    rec_load(rec, pt0);
    double ts;
    if (rec_want_sample(rec, &ts))
        rec_sample(rec, pt0);
    return CI_OK;
}

ci_status fo_forced_verdict(ci_result *res, ci_error *err, double step, double limit_seen,
                            const char *limit)
{
    if (res->energy_drift > 0.01) {
        double drift = res->energy_drift;
        ci_result_free(res);
        return err_fail(err, CI_EUNSTABLE, "options.step",
                        "the solution diverged (energy grew by %.3g of the impact energy): "
                        "step %g exceeds the stability limit %s = %.6g",
                        drift, step, limit, limit_seen);
    }
    rec_warn(res, CI_WARN_STEP_ABOVE_STABILITY_LIMIT,
             "step %g exceeded the stability limit %s = %.6g: results are not reliable", step,
             limit, limit_seen);
    return CI_OK;
}

ci_status fo_diverged(ci_error *err, double tau, double h, double limit, const char *name)
{
    return err_fail(err, CI_EUNSTABLE, "options.step",
                    "the solution diverged at tau = %.6g: step %g exceeds the stability "
                    "limit %s = %.6g",
                    tau, h, name, limit);
}

ci_status fo_refuse_step(ci_result *res, ci_error *err, double fixed, int allow, const char *name)
{
    double limit = res->step_limit;
    if (!(fixed > limit) || allow)
        return CI_OK;
    ci_result_free(res);
    return err_fail(err, CI_EUNSTABLE, "options.step",
                    "step %g exceeds the stability limit %s = %.6g at impact", fixed, name, limit);
}
