/* fo_run.h - one run of a fixed-form integrator of the first-order model:
 * the context every step function takes first, and the driver that opens
 * the run, steps it until a step stops or fails, and closes it. */
#ifndef FO_RUN_H
#define FO_RUN_H

#include "fo_events.h"

/* What a step tells the driver. */
typedef enum { FO_STEP_CONTINUE, FO_STEP_STOP, FO_STEP_ERROR } fo_step_rc;

typedef struct fo_run fo_run;

/* A fixed-form scheme: its stability limit, names and step function. */
typedef struct {
    double limit_k;              /* stability limit: step limit_k / omega_max */
    const char *limit;           /* its formula in messages, e.g. "2/omega_max" */
    const char *what;            /* the solve in messages, e.g. "the rk4 solve" */
    ci_integrator integ;         /* reported in the result */
    double (*kappa)(double tol); /* accuracy target -> step times omega_max */
    /* Accelerations at a state (0, or -1 when the mass matrix is singular). */
    int (*acc)(const fo_sys *sy, int contact, const fo_state *x, double *au, double *af);
    /* One step from (r->tau, r->x) to the next accepted state. */
    fo_step_rc (*step)(fo_run *r);
    /* The limit at a state once damping is given (w2: omega_max^2 there), or
       NULL where damping does not lower limit_k / omega_max (docs/model.md,
       stability with damping); limit_damped names it in messages. */
    double (*damped)(const fo_sys *sy, int contact, double u0, double f, double w2, double *rho);
    const char *limit_damped;
} fo_scheme;

/* The run: inputs (borrowed), the model, the recorder, the state at tau
 * (dimensionless time) with its accelerations, and the step bookkeeping.
 * Lives on the driver's stack; res is the caller's, freed on failure. */
struct fo_run {
    const fo_scheme *sc;
    const ci_params *p;
    const ci_options *o;
    double tau_min_end;
    ci_result *res;
    ci_error *err;
    ci_status st; /* the status of a step that returned FO_STEP_ERROR */

    fo_sys sy;
    rec_state rec;
    fo_phase ph; /* ph.contact: the phase of the state */
    double tau;
    fo_state x;
    double au, af; /* accelerations at x in its phase */
    rec_point pt;  /* the point of x, the last one reported */

    double fixed;     /* options.step, 0 for automatic */
    double kappa;     /* automatic step times omega_max */
    double cap;       /* end of integration without a separation proof */
    int exact_free;   /* free flight solved exactly (alpha = 0, undamped) */
    double w2;        /* omega_max^2 the last step was checked against */
    int damped_limit; /* the limit is the scheme's damped one (sc->damped, damping given) */
    double hlim_d;    /* that limit at the state of w2 (damped_limit only) */
    double h;         /* the last step's length */
    double W;         /* damping work so far */
    double hmax;      /* longest step */
    long steps;       /* steps taken (the run's work) */
    int cancel_countdown;
    int over_limit;            /* forced past the stability limit (allow_unstable) */
    double limit_seen;         /* the limit when it was first passed */
    int blown;                 /* the run stopped on a blown-up state */
    double gprev[FO_EV_COUNT]; /* event values at x (fo_step_quiet) */
    int refresh_g;             /* gprev to recompute after this step */

    /* the schemes' own state */
    double h_auto;   /* explicit: the next automatic step, 0 to recompute */
    double h_paper;  /* paper: its one step */
    double u1dd;     /* paper: the lagged wall-end acceleration */
    double w2_floor; /* rk4: the automatic step's omega_max^2 floor */
    /* rk4 with damping: the damped modes' largest |lambda| (rho_d, with
       hlim_d), found at a state of phase contact_d, omega_max^2 w2_d and
       amplitude f_d, kept while the state's are close (fo_rk4.c) */
    double rho_d, w2_d, f_d;
    int contact_d;
};

/* Run scheme sc on (p, o) to at least tau_min_end into res; on failure res
 * is freed (or owns nothing) and err says why. */
ci_status fo_run_drive(const fo_scheme *sc, const ci_params *p, const ci_options *o,
                       double tau_min_end, ci_result *res, ci_error *err);

/* A failed step: keep st for the driver. */
static inline fo_step_rc fo_run_fail(fo_run *r, ci_status st)
{
    r->st = st;
    return FO_STEP_ERROR;
}

/* Divergence of a run forced past its limit, at tau with step h. */
fo_step_rc fo_run_diverged(fo_run *r, double tau, double h);

/* The stability limit at the state the last step was checked against:
 * limit_k / omega_max, or the damped limit (r->hlim_d). */
double fo_run_hlim(const fo_run *r);

/* Check step h against the limit at r->w2 (with damping r->hlim_d, set by
 * the step at the same state): refused unless allow_unstable, where the
 * first pass is remembered (over_limit, limit_seen). */
fo_step_rc fo_run_limit(fo_run *r, double h);

/* The wall switch at tau in state x (the step from r->tau of length h);
 * a failure is divergence (at tau_err) once the run is over its limit. */
fo_step_rc fo_run_switch(fo_run *r, double tau, const fo_state *x, double tau_err, double h);

/* After a lift-off: the exact free flight to the re-contact (or the end),
 * then the contact accelerations there. */
fo_step_rc fo_run_fly(fo_run *r);

#endif
