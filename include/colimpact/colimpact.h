/*
 * colimpact.h - public API of the colimpact core.
 *
 * An elastic column of N bays with a mass at one end strikes a rigid wall.
 * The core solves the scene with one of three models: the linear solution
 * (closed form / exact modal), the first-order approximate nonlinear 2-DOF
 * model, or corotational beam finite elements; `auto` picks the cheapest
 * whose error bound meets the requested accuracy.  It reports C_R, the
 * response region, loads, phases, contacts, energies and warnings (each
 * with a stable code).  Sweeps are in sweep.h, region maps in regions.h,
 * Hoff's ultimate load in hoff.h.  Physics: docs/model.md.  Names:
 * api/openapi.yaml.
 *
 * Units.  Everything here is nondimensional as in docs/model.md unless a
 * name says otherwise: time tau, axial displacement u_bar, flexural
 * amplitude f_bar = f/r, loads in units of P_E (negative = compression in
 * histories; peak loads are reported as positive magnitudes of compression).
 * ci_physical holds SI units (Pa, kg/m^3, m^2, m^4, m, kg, m/s, degrees).
 *
 * Ownership.  The caller owns every struct it passes.  ci_solve() fills a
 * ci_result, which may own history arrays; release them with
 * ci_result_free().  The core keeps no global mutable state and does no I/O.
 * What a solve allocates is bounded: the history (CI_HISTORY_MAX samples),
 * and inside the call the finite element mesh and the adaptive solver's
 * work space, freed before it returns (region maps own more: regions.h).
 *
 * GSL.  The adaptive integrator, Hoff's load and rk4's damped step limit
 * call GSL, whose default error handler aborts the process.  An embedder
 * calls gsl_set_error_handler_off() once at start (it is process-wide, so
 * the library cannot do it): the core then reports GSL's failures as
 * ci_status codes.
 */
#ifndef COLIMPACT_H
#define COLIMPACT_H

#include <stdatomic.h>
#include <stddef.h>

#define CI_VERSION "0.1.0"
/* Bumped whenever a model's numbers may change: part of every cache key. */
#define CI_MODEL_VERSION_LINEAR "lin-1"
#define CI_MODEL_VERSION_FO     "fo-3"
#define CI_MODEL_VERSION_FE     "fe-3"

/* Hard limits (documented in api/openapi.yaml and the README). */
#define CI_HISTORY_MAX       100000 /* samples in a returned history */
#define CI_HISTORY_DEFAULT   400
#define CI_MAX_CONTACTS      64 /* contact intervals itemised in a result */
#define CI_MAX_WARNINGS      8
#define CI_WARNING_LEN       240
#define CI_STEPS_DEFAULT_MAX 2000000L /* time steps of one solve */
#define CI_STEPS_HARD_MAX    20000000L
#define CI_N_MAX             1000
#define CI_M_MAX             1e6
#define CI_M_MIN             1e-6
#define CI_V_MAX             1e3
#define CI_V_MIN             1e-6
#define CI_E_MAX             100.0
#define CI_TAU_END_MAX       1e6
#define CI_ALPHA_MAX         10.0
#define CI_TOLERANCE_DEFAULT 3e-5    /* rk4, explicit: target C_R error; adaptive: rtol */
#define CI_CR_LINEAR         0.98    /* region boundary linear / transition */
#define CI_ACCURACY_DEFAULT  0.01    /* auto: target |C_R error| when none is given */
#define CI_FE_AUTO_MAX       64      /* auto and fe-to-accuracy: most elements per bay tried */
#define CI_MAX_SECONDS_MAX   86400.0 /* options.max_seconds, at most */

/* Steps between two reads of ci_options.cancel in the loops whose steps
   cost tens of nanoseconds (rk4, explicit, paper, the linear scan); the
   finite element loops (microseconds a step) read it every step, the
   adaptive one every CI_CANCEL_EVERY_SLOW steps. */
#define CI_CANCEL_EVERY      256
#define CI_CANCEL_EVERY_SLOW 16

/* Status codes of every core call. */
typedef enum {
    CI_OK = 0,
    CI_EINVAL,    /* a parameter or option is invalid: err.field says which */
    CI_EUNSTABLE, /* the time step exceeds the stability limit (err names it) */
    CI_ELIMIT,    /* a work limit (steps, history) would be exceeded */
    CI_EMODEL,    /* valid input the model cannot answer (singular mass matrix, ...) */
    CI_ENOMEM,    /* the history could not be allocated */
    CI_ENOTIMPL,  /* model not available in this version */
    CI_ECANCELLED /* *options.cancel was set (deadline or client gone): stopped, no answer */
} ci_status;

/* Error detail: the field (JSON path-like name, e.g. "params.m") and why. */
typedef struct {
    ci_status status;
    char field[64];
    char message[256];
} ci_error;

/* Nondimensional parameters (docs/model.md, nondimensional form). */
typedef struct {
    double m;     /* mass parameter, > 0 */
    double v;     /* velocity parameter, > 0 */
    double e;     /* imperfection e_bar = e/r */
    double alpha; /* impact-angle parameter alpha_bar = sqrt(eps_E) tan(alpha), >= 0 */
    int N;        /* number of bays, >= 1; enters only through s = (-1)^N */
    double eps_E; /* Euler strain, 0 < eps_E < 1, or 0 when unknown */
} ci_params;

/* Physical input in SI units (docs/model.md, the scene). Give I or r (the other 0). */
typedef struct {
    double E;            /* Young's modulus, Pa */
    double rho;          /* density, kg/m^3 */
    double A;            /* cross-section area, m^2 */
    double I;            /* second moment of area, m^4 (0 if r given) */
    double r;            /* radius of gyration, m (0 if I given) */
    double L;            /* column length, m */
    int N;               /* bays */
    double mass;         /* attached mass m_a, kg */
    double v0;           /* impact speed, m/s */
    double angle_deg;    /* angle between column axis and wall normal, degrees, [0, 90) */
    double imperfection; /* imperfection amplitude e, m */
} ci_physical;

/* Conversion factors nondimensional -> SI, filled from a ci_physical. */
typedef struct {
    double time_s;                   /* seconds per unit tau: l eps_E / (v0 cos alpha) */
    double disp_m;                   /* metres per unit u_bar: l eps_E / cos alpha */
    double flex_m;                   /* metres per unit f_bar: r */
    double vel_ms;                   /* m/s per unit u_bar' : v0 */
    double load_N;                   /* newtons per unit P_bar: P_E */
    double r, c, m_c, eps_E, P_E, w; /* radius of gyration m, wave speed m/s,
                                        column mass kg, Euler strain, Euler load N,
                                        Hoff parameter w = v0 cos(alpha)/(c eps_E) */
} ci_scales;

typedef enum { CI_MODEL_AUTO = 0, CI_MODEL_LINEAR, CI_MODEL_FIRST_ORDER, CI_MODEL_FE } ci_model;
typedef enum { CI_INT_EXPLICIT = 0, CI_INT_PAPER, CI_INT_ADAPTIVE, CI_INT_RK4 } ci_integrator;
#define CI_INT_COUNT 4

/* The work a computation actually did, in the units of the estimate
 * (ci_estimate_work): every model run adds to it, from any thread (the
 * solves of a sweep or a region map share one meter), a run that fails
 * (cancelled, max_steps, unstable) the work it did until then.  Owned by
 * the caller, zeroed by ci_meter_reset(); ci_meter_seconds() prices it. */
typedef struct {
    atomic_llong runs;                   /* model runs: two for a solve with a history, and
                                            auto's trial runs */
    atomic_llong fo_steps[CI_INT_COUNT]; /* first-order steps, by ci_integrator (the free
                                            flight's scan steps included) */
    atomic_llong ad_evals;               /* adaptive: right-hand side evaluations (rejected
                                            steps and the events' re-steps included: what
                                            its time follows) */
    atomic_llong lin_steps;              /* linear model: scan steps */
    atomic_llong fe_elsteps;             /* finite elements: time steps x elements */
    atomic_llong fe_elements;            /* finite elements: elements set up, over the runs */
} ci_meter;

/* Solve options; ci_options_default() gives the documented defaults. */
typedef struct {
    ci_integrator integrator; /* first-order integrator, default rk4 */
    double step;              /* fixed step dtau; 0 = automatic (rk4, explicit, paper) */
    double tolerance;         /* accuracy target: rk4/explicit step control, adaptive rtol */
    double tau_end;           /* integrate at least to here; 0 = stop once separation is proven */
    int history;              /* samples in the history, 0 = none, <= CI_HISTORY_MAX */
    double c_u, c_f; /* viscous damping coefficients (docs/model.md, the first-order model), >= 0 */
    long max_steps;  /* refuse (CI_ELIMIT) a solve needing more steps */
    int allow_unstable;       /* 1: run an unstable step anyway and report divergence */
    int cr_only;              /* 1: stop at the C_R moment (sweeps, region boundaries): C_R,
                                 region and primary peak are final; the rest (deformation
                                 phase in collapse, contacts, separation) is not */
    int fe_elements;          /* finite elements per bay, [2, 256]; default 8 (0 = default) */
    int fe_geometric;         /* 1: local geometric term in the beam elements (default), 0: off */
    int fe_scene;             /* finite elements: 0 the paper's scene (default), 1 drop test on a
                                 pinned base, 2 drop test on a clamped base (core/fe_solve.h) */
    int fe_scaled_inertia;    /* finite elements: 1 raises the rotary inertia so that the axial
                                 limit governs the step (core/fe_beam.h); 0 the physical
                                 rho I l0/2 per element end (default) */
    double accuracy;          /* target |C_R error| (absolute), 0 = not given.  auto: the model
                                 choice (default CI_ACCURACY_DEFAULT); fe with fe_elements = 0:
                                 the mesh (elements per bay refined until met, at most
                                 CI_FE_AUTO_MAX; without it the default 8).  On the wire it is
                                 options.tolerance of an auto or fe request. */
    double max_seconds;       /* work budget, seconds of compute: 0 = none (the default).  The
                                 core does not time itself: ci_estimate_work() compares its
                                 estimate with it, and the caller that wants a deadline sets
                                 *cancel when it passes.  In [0, CI_MAX_SECONDS_MAX]. */
    const atomic_int *cancel; /* NULL: never.  Otherwise read (relaxed) in every long loop (fe
                                 every step, adaptive every CI_CANCEL_EVERY_SLOW steps, rk4,
                                 explicit, paper, the free flight's scan, linear scan every
                                 CI_CANCEL_EVERY), between the points of a sweep and the
                                 refinement tasks and Euler-line nodes of a region map: once
                                 nonzero the call stops within about a millisecond and returns
                                 CI_ECANCELLED (no result).  Owned by the
                                 caller, who may set it from another thread; not part of the
                                 question (cache keys ignore it). */
    ci_meter *meter;          /* NULL: none.  Otherwise every model run adds the work it did
                                 (ci_meter).  Owned by the caller; not part of the
                                 question. */
} ci_options;

typedef struct {
    double start, end; /* tau */
    double peak_load;  /* largest compression in the interval, units of P_E */
    double tau_peak;
} ci_contact;

/* Energy terms of H (docs/model.md, the first-order model), in units of E A l eps_E^2. */
typedef struct {
    double tau;
    double T_m; /* mass kinetic, m v^2 u0'^2 / 2 */
    double T_f; /* flexural kinetic, v^2 f'^2 / 4 */
    double T_c; /* inertial coupling, s alpha v^2 u0' f' */
    double U_f; /* flexural strain, (f - e)^2 / 4 */
    double U_a; /* axial strain, P^2 / 2 */
    double H;   /* sum */
} ci_energy;

typedef enum { CI_REGION_LINEAR = 0, CI_REGION_TRANSITION, CI_REGION_COLLAPSE } ci_region;

/* What a validity warning says, beside its text (ci_result.warning_codes):
 * stable names on the wire (ci_warning_name), one per distinct warning.
 * Values may be renumbered between versions; the names never change.
 * docs/model.md (Warnings) lists each with the models that raise it. */
typedef enum {
    CI_WARN_LINEAR_IGNORES_DAMPING = 0,  /* linear: c_u, c_f given but not modelled */
    CI_WARN_LINEAR_IGNORES_NONLINEARITY, /* linear with e or alpha != 0: flexure linearised */
    CI_WARN_ALPHA_NOT_SMALL,       /* alpha^2/m > 0.01: the O(alpha^2) terms neglected matter */
    CI_WARN_ALPHA_F_BEYOND_BOUND,  /* first-order, alpha f_max > 0.1: no C_R error bound */
    CI_WARN_AXIAL_WAVE_NOT_SMALL,  /* w = N pi v sqrt(eps_E) large: axial inertia matters */
    CI_WARN_FEW_AXIAL_TRANSITS,    /* under 5 axial wave transits per contact */
    CI_WARN_SEPARATION_NOT_PROVEN, /* linear, first-order: no bound excludes re-contact by
                                      the end of the run */
    CI_WARN_STEP_ABOVE_STABILITY_LIMIT, /* allow_unstable: the step exceeded the limit */
    CI_WARN_END_NEVER_LEFT_WALL,        /* no lift-off: C_R is the mass velocity at the end */
    CI_WARN_CONTACTS_TRUNCATED,         /* more than CI_MAX_CONTACTS contact intervals */
    CI_WARN_TOLERANCE_NOT_MET,          /* auto: no model meets the tolerance; the best one */
    CI_WARN_NO_ERROR_BOUND,             /* auto: no measured bound holds; first-order unverified */
    CI_WARN_FE_MESH_TOLERANCE_NOT_MET,  /* fe refined to a tolerance: not met at CI_FE_AUTO_MAX */
    CI_WARN_FE_MESH_TOO_COARSE_TO_BUCKLE, /* fe: too few elements per bay for the buckled shape */
    CI_WARN_FE_NO_GEOMETRIC_TERM_BUCKLES_LATE, /* fe without the geometric term, < 8 el/bay */
    CI_WARN_FE_ELEMENT_ROTATION_LARGE,   /* fe: elements turned over 0.5 rad on their chords */
    CI_WARN_FE_STOPPED_ELEMENT_ROTATION, /* fe: the run stopped, elements turned over 1 rad */
    CI_WARN_FE_LATE_RESPONSE_DIVERGED,   /* fe: energy balance lost after the C_R moment: stopped */
    CI_WARN_FE_ENERGY_BALANCE_OFF,       /* fe: energy balance off by more than 1% over the run */
    CI_WARN_FE_COLUMN_FOLDED,            /* fe: the column folded to half its length: stopped */
    CI_WARN_SEPARATION_NOT_REACHED,      /* fe: no sustained lift-off by the cap on tau */
    CI_WARN_CR_SEPARATION_NEAR_THRESHOLD, /* fe: the separation that gave C_R was barely 2l/c */
    CI_WARN_SHORT_SEPARATIONS_MERGED_NEAR_THRESHOLD, /* fe: short separations counted as
                                                        contact, one near 2l/c before C_R */
    CI_WARN_SHORT_SEPARATIONS_MERGED,                /* fe: short separations counted as contact */
    CI_WARN_SEPARATION_JUDGED_FROM_MOTION, /* fe: separation judged from the motion, no bound */
    CI_WARN_BREAKDOWN_AFTER_CR, /* first-order: the model broke down after the C_R moment; the
                                   answer stops there */
    CI_WARN_COUNT               /* the number of codes, not a code */
} ci_warning_code;

typedef struct {
    ci_model model;           /* the model that produced this result */
    ci_integrator integrator; /* for first_order */
    char reason[256];         /* why this model (auto) */

    double cr, cr_raw;              /* primary C_R clipped to [0,1], and raw */
    double tau_cr;                  /* when C_R was taken */
    int cr_by_p1;                   /* 1: P1 returned to zero first; 0: P reached zero */
    int cr_found;                   /* 0 if the end was never released (then cr_raw = final u0') */
    double cr_liftoff, tau_liftoff; /* u0' when P first reaches zero */
    ci_region region;

    double peak_load, tau_peak;                 /* over the whole response */
    double peak_load_primary, tau_peak_primary; /* before the C_R moment */
    double linear_peak_load;                    /* linear model's peak, same params */

    double tau_deformation; /* first zero of u0' (0 and flag unset if none) */
    int deformation_found;
    ci_contact contacts[CI_MAX_CONTACTS];
    int n_contacts;        /* all intervals, may exceed CI_MAX_CONTACTS */
    int rebounds;          /* lift-offs (one per contact interval that ended) */
    double tau_separation; /* start of the last free flight */
    int separated;         /* 1: separation proven permanent by a bound; 0: not proven;
                              -1: unknown, the model broke down first (breakdown_after_cr) */
    double tau_proof;      /* from here on the bound excludes re-contact */
    double final_velocity; /* u0' at the end */
    double tau_end;        /* where the integration stopped */

    ci_energy energy_initial, energy_rebound, energy_final;
    double energy_drift; /* max |H - H_ref| / H_0 over conservative phases */
    double damping_work; /* energy removed by damping */

    char warnings[CI_MAX_WARNINGS][CI_WARNING_LEN];
    ci_warning_code warning_codes[CI_MAX_WARNINGS]; /* warning_codes[i]: what warnings[i] says */
    int n_warnings;

    double error_estimate; /* estimated bound on |C_R error| against the converged finite element
                              answer (docs/model.md, where each model holds, core/auto.h); -1 =
                              unknown */
    double f_max_primary;  /* largest |f| before the C_R moment (first-order, linear) */
    int fe_elements;       /* finite elements per bay used (fe), 0 otherwise */

    long steps;        /* time steps (or ODE steps) taken */
    double step_used;  /* the largest dtau used */
    double step_limit; /* stability limit at impact: 2/omega_max (rk4: 2 sqrt 2/omega_max) */

    /* History: n_hist samples uniformly spaced in tau over [0, tau_end].
       Arrays owned by the result; NULL when n_hist == 0. */
    int n_hist;
    double *h_tau, *h_u0, *h_du0, *h_f, *h_P, *h_P1;
    unsigned char *h_contact;
} ci_result;

/* Defaults: rk4 integrator, automatic step, tolerance CI_TOLERANCE_DEFAULT,
   history CI_HISTORY_DEFAULT, no damping, max_steps CI_STEPS_DEFAULT_MAX. */
void ci_options_default(ci_options *opt);

/* Validate nondimensional parameters.  Returns CI_OK or CI_EINVAL with
   err->field ("params.<name>") and a reason.  err may be NULL. */
ci_status ci_params_check(const ci_params *p, ci_error *err);

/* Validate options (field names "options.<name>"). */
ci_status ci_options_check(const ci_options *opt, ci_error *err);

/* Physical SI input -> nondimensional parameters and SI scales.
   Validates every field ("physical.<name>").  p and sc may not be NULL. */
ci_status ci_physical_to_params(const ci_physical *ph, ci_params *p, ci_scales *sc, ci_error *err);

/* Solve the scene with the given model (AUTO picks one and says why in
   res->reason).  On CI_OK res is filled and may own history arrays.
   On failure res holds no allocation and err says why.  Thread-safe. */
ci_status ci_solve(ci_model model, const ci_params *p, const ci_options *opt, ci_result *res,
                   ci_error *err);

/* x as error messages quote it: the fewest significant digits that read
   back to exactly x (at least 6 for normal numbers, the layout of %g), so
   that a value past a limit never reads as the limit (%g writes 1000001 as
   1e+06); subnormal numbers keep only their shortest digits (1e-320).
   Writes into the caller's buf and returns it. */
#define CI_NUM_TEXT_LEN 32
const char *ci_num_text(double x, char buf[CI_NUM_TEXT_LEN]);

/* The estimated cost of a request (core/work.c says how it was measured). */
typedef struct {
    double seconds; /* estimated compute time, seconds of one core of the machine the
                       constants were measured on */
    double product; /* the dominant product: element-steps (fe), steps (first-order
                       rk4, explicit, paper; linear: scan steps), right-hand side
                       evaluations (adaptive), solves (regions), points (sweeps) */
    double solves;  /* the model runs it expects (1 for one solve, the points of a sweep,
                       the grid and refining solves of a map, at most): what a progress
                       report counts ci_meter.runs against */
    char field[64]; /* the request field that drives it ("options.fe_elements", "params.N",
                       "options.tolerance", "points", "grid", ...) */
    char what[256]; /* the product in words, for a refusal */
} ci_work;

/* Estimate what ci_solve(model, p, o) costs, before any work: units of
   work (first-order steps, adaptive evaluations, element-steps; the runs
   auto and a history make) times their measured prices (core/work.c),
   each run capped by o->max_steps.  Meant to be at least the work the
   solve does (ci_meter_seconds of it), see core/work.c for where it is
   not and by how much it is above.  p and o need not be checked (no
   allocation, no solve; microseconds).  Fills *w. */
void ci_estimate_work(ci_model model, const ci_params *p, const ci_options *o, ci_work *w);

/* CI_OK when w fits max_seconds (0 = no limit); otherwise CI_ELIMIT with
   err->field = w->field and a message naming the product and the limit. */
ci_status ci_work_check(const ci_work *w, double max_seconds, ci_error *err);

/* Zero every count of m. */
void ci_meter_reset(ci_meter *m);

/* The work counted in m priced as the estimate prices it (seconds of one
   core of the machine the constants were measured on): what
   ci_estimate_work would say if it knew the counts exactly.  Deterministic,
   unlike a wall time: ci_estimate_work(...).seconds >= ci_meter_seconds()
   of the same computation is the estimate's promise in units of work. */
double ci_meter_seconds(const ci_meter *m);

/* Release the history arrays of a result (safe on a zeroed result). */
void ci_result_free(ci_result *res);

/* Linear peak compressive load for the parameters, units of P_E
   (v sqrt(m) for alpha = 0).  Returns a negative value on failure. */
double ci_linear_peak_load(const ci_params *p);

/* Names used on the wire. */
const char *ci_region_name(ci_region r);
const char *ci_model_name(ci_model m);
const char *ci_integrator_name(ci_integrator i);
const char *ci_status_name(ci_status s);
/* The stable snake_case name of a warning code ("linear_ignores_damping"),
   a static string; "unknown" outside [0, CI_WARN_COUNT). */
const char *ci_warning_name(ci_warning_code c);

/* Region from a C_R value: >= 0.98 linear, <= 0 collapse, else transition. */
ci_region ci_region_of(double cr_raw);

#endif
