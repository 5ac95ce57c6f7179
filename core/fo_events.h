/* fo_events.h - events inside one accepted step of the first-order model,
 * and the phases every first-order integrator goes through (begin at the
 * impact, switch at the wall, finish with the verdicts). */
#ifndef FO_EVENTS_H
#define FO_EVENTS_H

#include "core_int.h"

/* State at time tau inside the segment [ta, tb]. */
typedef void (*fo_eval_fn)(void *ctx, double tau, fo_state *x);

typedef struct {
    const fo_sys *sy;
    rec_state *rec;
    fo_eval_fn eval;
    void *ctx;
    int contact; /* phase of the whole segment */
    double ta, tb;
    fo_state xa, xb;
} fo_segment;

/* Locate the events of the segment in time order and report them, then the
 * history samples inside it, then the end point's load. */
void fo_segment_events(const fo_segment *sg);

/* A step ending here blew up (non-finite, or H a million times the impact's). */
static inline int fo_blown(const rec_state *r, double H, const fo_state *x)
{
    return !isfinite(H) || !isfinite(x->u0) || H > 1e6 * (r->H0 + 1.0);
}

/* CI_EUNSTABLE naming options.step: diverged at tau, step h against the
   stability limit `name` (its formula, e.g. "2/omega_max") = limit. */
ci_status fo_diverged(ci_error *err, double tau, double h, double limit, const char *name);

/* A fixed step above the stability limit at impact (res->step_limit, its
   formula `name`) is refused unless allow (res freed, CI_EUNSTABLE naming
   options.step); otherwise CI_OK. */
ci_status fo_refuse_step(ci_result *res, ci_error *err, double fixed, int allow, const char *name);

/* The verdict on a run forced past its stability limit (allow_unstable):
 * energy growth over 1% of the impact energy is divergence (res freed,
 * CI_EUNSTABLE naming options.step, the step and the limit, `limit` its
 * formula, e.g. "2/omega_max"); otherwise the numbers stand with a
 * warning (CI_OK). */
ci_status fo_forced_verdict(ci_result *res, ci_error *err, double step, double limit_seen,
                            const char *limit);

enum { FO_EV_P1, FO_EV_DU0, FO_EV_PEAK, FO_EV_COUNT };

/* The event functions; each fires where it crosses from < 0 to >= 0. */
static inline double fo_event_value(const fo_sys *sy, int contact, int kind, const fo_state *x)
{
    switch (kind) {
    case FO_EV_P1: { /* P1 = P + (f^2 - e^2)/4, 0 off the wall */
        if (!contact)
            return 0.0;
        double d = 0.25 * (x->f * x->f - sy->e * sy->e), uR = x->u0 + d;
        return (uR < 0.0 ? uR : 0.0) + d;
    }
    case FO_EV_DU0:
        return x->du0;
    default: /* dP/dtau in contact: u0' + f f'/2 */
        return x->du0 + 0.5 * x->f * x->df;
    }
}

/* Is event kind watched in this segment? */
static inline int fo_event_armed(const rec_state *rec, int contact, int kind)
{
    if (kind == FO_EV_P1)
        return contact && !rec->cr_done;
    if (kind == FO_EV_DU0)
        return !rec->res->deformation_found;
    return contact;
}

/* 1 when the segment holds no event and no history sample: the caller can
 * skip fo_segment_events and only track the end point's load.  ga holds the
 * event values at the start (from the previous step); gb receives them at
 * the end. */
static inline int fo_segment_quiet(const fo_segment *sg, const double ga[FO_EV_COUNT],
                                   double gb[FO_EV_COUNT])
{
    int quiet = 1;
    for (int k = 0; k < FO_EV_COUNT; k++) {
        gb[k] = fo_event_value(sg->sy, sg->contact, k, &sg->xb);
        if (ga[k] < 0.0 && gb[k] >= 0.0 && fo_event_armed(sg->rec, sg->contact, k))
            quiet = 0;
    }
    double ts;
    return quiet && !(rec_want_sample(sg->rec, &ts) && ts <= sg->tb);
}

/* A step with no event and no sample due (fo_segment_quiet): g (the event
 * values at its start) becomes those at its end and the end point's load is
 * tracked; returns 1.  Otherwise returns 0 and changes nothing: the caller
 * runs fo_segment_events. */
static inline int fo_step_quiet(const fo_segment *sg, double g[FO_EV_COUNT])
{
    double gb[FO_EV_COUNT];
    if (!fo_segment_quiet(sg, g, gb))
        return 0;
    for (int k = 0; k < FO_EV_COUNT; k++)
        g[k] = gb[k];
    if (sg->contact) {
        rec_point pq = {sg->tb, sg->xb.u0, sg->xb.du0, sg->xb.f, sg->xb.df, 0.0, 0.0, 1};
        pq.P = ci_min0(fo_uR(sg->sy, sg->xb.u0, sg->xb.f));
        rec_load(sg->rec, &pq);
    }
    return 1;
}

/* The event values of a state (to seed fo_segment_quiet). */
static inline void fo_event_values(const fo_sys *sy, int contact, const fo_state *x,
                                   double g[FO_EV_COUNT])
{
    for (int k = 0; k < FO_EV_COUNT; k++)
        g[k] = fo_event_value(sy, contact, k, x);
}

/* Where a first-order run stands between steps: the phase and the proof. */
typedef struct {
    int contact;    /* 1 while the end is on the wall */
    int have_proof; /* separation proven from tau_proof on */
    double tau_proof;
} fo_phase;

/* What a first-order run is asked (all borrowed): the scene, the options,
 * the least end time (dimensionless), the result it fills (the caller's)
 * and where a failure is told (may be NULL). */
typedef struct {
    const ci_params *p;
    const ci_options *o;
    double tau_min_end;
    ci_result *res;
    ci_error *err;
} fo_job;

/* Start a first-order run of job: the system, the recorder and the impact
 * state x0 (reported as the first point, pt0).  On failure job->res owns
 * nothing. */
ci_status fo_phase_begin(const fo_job *job, fo_sys *sy, rec_state *rec, fo_state *x0,
                         rec_point *pt0);

/* The wall switch at tau in state x: lift-off (then the separation bound)
 * or re-contact.  CI_EMODEL (err set) when the free-flight orbit reaches
 * alpha f = 1, where the model breaks down. */
ci_status fo_phase_switch(const fo_sys *sy, rec_state *rec, fo_phase *ph, double tau,
                          const fo_state *x, ci_error *err);
/* 1 when the run ends at tau: separation proven and tau >= tau_min_end, or
 * tau past the cap (with a warning). */
int fo_phase_done(rec_state *rec, const fo_phase *ph, double tau, double tau_min_end, double cap);
/* Close the result: separation, steps, model fields, then rec_finish. */
void fo_phase_finish(rec_state *rec, const fo_phase *ph, double tau, const rec_point *last,
                     long steps, double hmax, ci_integrator integ);
/* A run that failed with st at last, the last state it reached.  A
 * breakdown of the model (CI_EMODEL: alpha f reaching 1, a singular mass
 * matrix, a diverged solution) after the C_R moment keeps what was found
 * up to there: the result is closed at last with a warning naming the tau
 * and the cause (err's message), separation unknown (res->separated = -1),
 * and CI_OK is returned.  Any other failure, or one before the C_R moment,
 * returns st with the result untouched.  err may be NULL. */
ci_status fo_phase_broke(rec_state *rec, ci_status st, const rec_point *last, long steps,
                         double hmax, ci_integrator integ, const ci_error *err);

/* Cubic Hermite interpolation of a stepper's step: positions from positions
 * and velocities, velocities from velocities and accelerations. */
typedef struct {
    double ta, h;
    fo_state xa, xb;
    double aua, afa, aub, afb; /* accelerations at both ends */
} fo_hermite;
void fo_hermite_eval(void *ctx, double tau, fo_state *x);

#endif
