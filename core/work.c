/* work.c - the cost of a request before any work (colimpact.h
 * ci_estimate_work, sweep.h ci_sweep_estimate, regions.h ci_regions_estimate)
 * and the price of the work one did (ci_meter_seconds).
 *
 * An estimate is units of work times a measured price per unit, the units
 * those the core counts in ci_options.meter: first-order steps (rk4,
 * explicit, paper), adaptive right-hand side evaluations, linear scan
 * steps, finite element element-steps, and runs.  So the estimate can be
 * checked against the work a computation did in the same units,
 * deterministically (tests/test_budget.c), and the prices separately
 * against the clock (`build/bench_estimate calibrate`).
 *
 * Units (each piece's constants below say what they were fitted on):
 *  - first-order: the radians of the fastest mode at impact (fo_omega2_max)
 *    over the scene's time scales (fo_scales_of: the contact pi P sqrt(1 +
 *    e^2/2), P = v sqrt(m); the C_R moment; the whole response, past the
 *    Euler load 2.5 m/(m+2) P^2, the mass stopped by a buckled column and
 *    pushed back), over the step fraction kappa of the integrator, times
 *    the growth past the Euler load (f grows, then the wall end chatters:
 *    A/kappa + B per radian, more chatter at a coarse step), plus stepped
 *    free flights to tau_end or the proof, the closed-form flight's scan,
 *    damping (no proof: to the cap); adaptive in evaluations (a fixed part
 *    for the events, 30 a radian, more below tolerance 1e-10).  A history
 *    adds a second pass, as long as the first or up to twice when the first
 *    ended unproven at the cap (solve.c).  Not modelled, estimated at
 *    max_steps: |e| > 2, stepped free flights near a singular mass matrix
 *    or with alpha^2/m > 0.01 (the model's own validity warning).
 *  - finite elements: elements x the first-order duration (plus an axial
 *    round trip for C_R, which past the Euler load may come at the end of
 *    the long contact) over the critical step of one element, shortened by
 *    the impact strain; not modelled past a strain of 0.4 or eps_E > 0.05.
 *  - to a tolerance (fe, and auto when first-order's bound may fail): the
 *    mesh doublings.  How many cannot be known before: where the mesh error
 *    is known small (m >= 6, eps_E <= 1e-3) the K/n^2 prediction and one
 *    more doubling; elsewhere every doubling up to CI_FE_AUTO_MAX (safe, but
 *    16-270 x the typical refinement, which stops at once in 70% of 2360
 *    random requests: see fe_refine).
 *  - sweeps: the points' cr_only estimates; maps: the grid's solves at the
 *    mean over a 16 x 16 sample, the refinement's up to 33 (gm + gv) + 660
 *    solves (their number depends on where the curves run) at the mean
 *    where they run; the threads as 1 + 0.7 (threads - 1).
 *
 * Measured (`build/bench_estimate random 1500 SEED 0.3`, seeds 4-7: 6000
 * random requests over the whole box of the API, each estimated at most
 * 0.3 s; estimate / metered work): median 3.5-3.9, 1% quantile 1.1; under
 * 1 in 6 of them (0.1%): adaptive at tolerance 2e-12 with v ~ 2e-6 (0.59,
 * 0.69), a 1612-point adaptive sweep at 1.6e-12 near 2 alpha^2 = m
 * (0.95), region maps of boxes spanning 10 decades of m on 5 x 5 and 8 x 14
 * grids (0.88, 0.95: their curves run through the dearest solves), finite
 * elements at v = 141 (0.97).  The high end is the corners estimated at
 * max_steps (1e4-6e4 x).  Over the practical box (m 0.01-1e4, v 0.01-30,
 * |e| <= 1, alpha^2/m <= 0.01, 1000 requests, test_budget.c) every
 * estimate covers its work (lowest 1.07).
 *
 * The probe set (`build/bench_estimate`; `build/bench_estimate big` adds the
 * 400 x 400 map; gcc -O2, the 2-core build machine shared with other jobs
 * at a load of 5-9, so the measure is the process's CPU time, what other
 * processes take not counted; best of 5 batches under 50 ms), before this
 * calibration (the wall time, the machine less loaded) and after, estimate
 * / measured, and after in units of work (estimate / metered):
 *
 *   request                                  before   after   units
 *   auto default (m 6, v 1, history 400)       3.05    3.15    3.84
 *   rk4 m 6 v 1 / m 0.01 v 0.03             3.6/5.9 3.6/3.0 2.8/2.1
 *   rk4 m 1000 v 30 (collapse, 34 ms)          0.00    4.50    3.34
 *   rk4 m 15 v 1 / m 30 v 3 (collapse)     3.3/0.35 5.5/5.1 4.3/4.0
 *   rk4 m 6 v 0.01 e 100 (not modelled)        0.00     292     319
 *   rk4 alpha 0.05, tau_end 1e4                0.01    1.34    1.30
 *   rk4 damped, tau_end 1e3                    0.06    4.14    4.24
 *   explicit m 30 v 3                          0.15    4.54    3.44
 *   adaptive m 6 v 1 / m 30 v 3 1e-10      4.5/0.27 5.1/3.3 4.4/2.8
 *   adaptive m 1e4 v 1 tol 1e-10 (1.5 s)    stopped    2.58    2.18
 *   linear m 6 v 1                             6.17    2.45    1.56
 *   fe m 6 v 1, 8 / 16 / 32 el/bay          1.4-1.5 2.8-3.3     2.2
 *   fe N 100, 8 el/bay (2 s)                   0.93    1.45    1.25
 *   fe m 30 v 3, 16 el/bay (collapse)          0.14    2.02    1.79
 *   fe m 30 v 3, N 4, 16 el/bay                0.14    1.82    1.67
 *   fe m 1000 v 1, 8 el/bay (collapse)         0.06    1.73    1.66
 *   fe to tolerance 0.01 (m 6, v 1)            1.76    17.9    11.6
 *   auto eps_E 1e-3, first-order answers        778    3.15    2.80
 *   auto m 1 v 3 eps_E 5e-3 (fe refined)       6.24     331     306
 *   auto eps_E 0.5 (fuzz/slow)              stopped refused (29.6 s estimated)
 *   sweep 100 m rk4 / 200 explicit 1e-8    16.7/4.1 3.3/2.7 2.6/2.6
 *   sweep 2 auto v 601 (fuzz/slow)          stopped    73.7    47.5
 *   map default box 61 x 25 (classify's)       14.7    3.21    3.53
 *   map widest box 20 x 20                     4.32    1.15    1.15
 *   map widest box 60 x 60, 2 threads          6.07    1.49    1.42
 *   map widest box 400 x 400, 2 threads   113 s est    2.34    1.94
 *   map m 1..100 v 0.1..10, 20 x 20           23.9    7.44    6.39
 *
 * ("stopped": the run passed 20 x its estimate + 1 s; the 400 x 400 map:
 * 28.4 s estimated on 2 threads, 21.1 s of wall and 20.6 s of CPU time
 * measured.)  Cheap requests stay cheap: a default solve 74 us estimated
 * (23 us measured), a 16-point sweep 1.2 ms, the default map 0.37 s (0.11
 * s of CPU on one thread): on their side of a 20 ms short / long line but
 * the map, which is long anyway.
 *
 * Where it is not within 3 x and why: region maps (the refinement's count
 * depends on where the curves run, not known before: 4 x on the default
 * map, 6-7 x on small boxes and grids, its grid count exact); finite
 * elements to a tolerance and auto that may refine (the doublings are not
 * known before, all counted outside the measured region); first-order
 * collapse (the chatter after the C_R moment varies by 5 x between scenes:
 * its envelope); adaptive (events cost 1000-3000 evaluations and vary);
 * the corners not modelled (max_steps).
 *
 * The prices are of one core of the machine they were measured on; a
 * server's budget is seconds of that core.  The deadline (ci_options.cancel)
 * stops what the estimate misjudges, and a loaded machine's slowness. */
#include "core_int.h"
#include "auto.h"
#include "fe_beam.h"
#include "fe_solve.h"
#include "fo_limit.h"
#include "colimpact/regions.h"
#include "colimpact/sweep.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Prices: seconds per unit of work, `build/bench_estimate calibrate` (a
   least-squares fit of the time of 10-36 solves per model against their
   metered units, in relative error) on the 2-core build machine, raised to
   its worst scene (time / fit 1.07-1.38, linear 2.0: its fixed part). */
#define WK_RUN_S         2e-6   /* per model run: set-up, recorder (fit 0.8-1.5 us) */
#define WK_RK4_NS        100e-9 /* per rk4 step (fit 87 ns, worst 1.11) */
#define WK_EXPL_NS       65e-9  /* per explicit step (60 ns, 1.07) */
#define WK_PAPER_NS      75e-9  /* per paper step (56 ns, 1.38) */
#define WK_ADAPT_EVAL_NS 36e-9  /* per adaptive right-hand side evaluation (32.5 ns, 1.07) */
#define WK_LIN_NS        100e-9 /* per linear scan step (82 ns; 1.25 us a run, worst 2.0) */
#define WK_FE_NS_ELSTEP  105e-9 /* per element-step (92 ns, 1.15; 5.5 us a run) */
#define WK_FE_SETUP_S    0.2e-6 /* per element of a run: mesh, allocation */
#define WK_SAMPLE_S      50e-9  /* per history sample */
/* A fixed step holding events (the wall end chattering: a contact every
   few steps, each located by root finding) costs more: 220-480 ns an rk4
   or explicit step measured at e = 100 or m = 3e4, e = 15 (x 2.5-5); a
   run not modelled at max_steps may chatter throughout (1.6 us a step
   seen: x 20). */
#define WK_CHATTER_PRICE      3.0
#define WK_CHATTER_UNMODELLED 20.0
#define WK_CHATTER_E                                                                               \
    0.3 /* |e| over it: chatter (at e = 0.01 collapse steps cost                                   \
           107-115 ns: the plain price) */

/* First-order durations (fo_scales_of), in tau: the linear contact x
   WK_T_LINEAR; the C_R moment past the Euler load 1.5 + 2.5/P + 8 v^(2/3)
   + 0.4 v (the buckling time scale v^(2/3) of Hoff's problem, measured up
   to v = 900); the whole response past it WK_T_RESP_P2 x m/(m + 2) x P^2
   (the mass stopped by a column at its Euler load after m v^2 / 2 and
   pushed back; measured 0.3 P^2 at m = 1 to 2.0 P^2 at m = 1e5). */
#define WK_T_LINEAR     1.3
#define WK_T_TRANSITION 1.6 /* past the Euler load the contact lasts longer */
#define WK_T_CR_V23     8.0
#define WK_T_CR_V       0.4
#define WK_T_RESP_P2    2.2
#define WK_COLLAPSE_M0  2.0
/* Fixed-step integrators (fo_steps): WK_FO_C1 steps per radian of the
   impact frequency over the step fraction kappa, WK_FO_S0 more (the
   events); past the Euler load before C_R x max(1, WK_PRE_V v^WK_PRE_VP),
   after it (fo_collapse_growth) x min(max(1, WK_POST_C m^WK_POST_MP)
   min(P, WK_POST_PMAX)^(1/4), WK_POST_RAMP (P - 1.5)) x (WK_POST_B (1 +
   (kappa / WK_CHATTER_K)^3) + WK_POST_A / kappa): steps = A/kappa + B, B
   the chatter of the wall end (fits of 5 scenes over tolerances 1e-10 ..
   1e-2: A 1.4-7.3, B 9-67 per impact radian), more of it at a coarse
   step; a light mass (m < WK_LIGHT_M) bounces off like a linear one. */
#define WK_FO_C1       1.5
#define WK_FO_S0       20.0
#define WK_FO_FLY      1.1 /* stepped free flight: x its frequency at impact */
#define WK_PAPER_PROOF 8.0 /* paper, alpha != 0: its flight to the proof, x T1 (6.2 seen) */
#define WK_FO_SCAN     5.0 /* closed-form free flight: scan steps per octave of its length */
#define WK_PRE_V       1.1
#define WK_PRE_VP      0.4
#define WK_POST_C      0.8
#define WK_POST_MP     0.28
#define WK_POST_PMAX   300.0
#define WK_POST_RAMP   2.0
#define WK_POST_A      0.49
#define WK_POST_B      3.7
#define WK_CHATTER_K   0.3
#define WK_LIGHT_M     0.3
/* Not modelled (max_steps is the estimate): |e| over WK_FO_E_MAX (the
   crooked column chatters from the start: up to 1e5 x the steps of a
   straight one, or as few), a stepped free flight whose mass matrix comes
   within WK_FO_FREE_MARGIN of singular (fo_free_margin: alpha f or alpha^2
   / m not small) or with alpha^2 / m past WK_FO_ALPHA2M, and a whole
   response whose contact mass matrix is past WK_FO_CONTACT_MARGIN (a
   cr_only run there: as the contact x 1 / (1 - 2 alpha^2 / m)). */
#define WK_FO_E_MAX       2.0
#define WK_FO_FREE_MARGIN 0.3
/* alpha^2 / m over it (the model's own validity warning): the stepped
   flight to the proof may last 60 contacts (light masses) */
#define WK_FO_ALPHA2M 0.01
/* 2 alpha^2 / m over it: the contact mass matrix near singular */
#define WK_FO_CONTACT_MARGIN 0.25
/* Adaptive (right-hand side evaluations): WK_AD_EVALS0 a run (events
   located by re-stepping), WK_AD_PER_RAD a radian (the half-radian step
   limit: 2 steps of 13 evaluations; measured 21-30 from 1e-4 to 1e-10,
   61-77 at 1e-12 .. 3e-12),
   WK_AD_CHATTER a radian of chatter past the Euler load, x WK_AD_DAMPED
   damped (up to a contact a radian); at most WK_AD_EVALS_STEP a step. */
#define WK_AD_EVALS0     3200.0
#define WK_AD_EVALS0_CR  1500.0 /* stopped at the C_R moment: fewer events */
#define WK_AD_PER_RAD    30.0
#define WK_AD_TOL        1e-10 /* below it the accuracy takes more steps: x (tol / 1e-10)^(-1/4) */
#define WK_AD_CHATTER    170.0
#define WK_AD_DAMPED     15.0
#define WK_AD_SAMPLE     14.0  /* evaluations per history sample (a re-step, 13) */
#define WK_AD_EVALS_STEP 100.0 /* fo_adaptive.c stops a run past as many a step of max_steps */
/* Evaluations per unit of tau times the fastest damped |lambda| (a stiff
   run, its steps rejected until stable): 34 measured at c_f = 21000, v =
   0.354, m = 0.126 (1.4e9 evaluations to tau = 122). */
#define WK_AD_STIFF 40.0
/* Finite elements (fe_steps): the first-order duration x WK_FE_T +
   WK_FE_TAU_EXTRA, at least WK_FE_TAU_ROUNDS axial round trips; the step
   of an unstrained element x WK_FE_DT_MARGIN x (1 - WK_FE_STRAIN_K
   strain)^2, the impact strain w eps_E shortening the elements (not
   modelled past WK_FE_STRAIN_MAX: crushed at once). */
#define WK_FE_T            1.15 /* the elastic column carries the mass back: 2.26 P^2 seen (fo 2.0) */
#define WK_FE_TAU_EXTRA    5.0
#define WK_FE_TAU_ROUNDS   10.0
#define WK_FE_DT_MARGIN    0.9
#define WK_FE_STRAIN_K     1.2
#define WK_FE_STRAIN_MAX   0.4
#define WK_FE_EPS_MAX      0.05 /* a squat block, not a column: not modelled */
#define WK_FE_DROP_LIGHT_M 0.1
#define WK_MESH_K          0.2 /* fe to a tolerance: the mesh error K / n^2 (fe_refine) */

static void work_set(ci_work *w, double seconds, double product, const char *field, const char *fmt,
                     ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

static void work_set(ci_work *w, double seconds, double product, const char *field, const char *fmt,
                     ...)
{
    va_list ap;
    w->seconds = seconds;
    w->product = product;
    w->solves = 1.0;
    snprintf(w->field, sizeof w->field, "%s", field);
    va_start(ap, fmt);
    vsnprintf(w->what, sizeof w->what, fmt, ap);
    va_end(ap);
}

/* The time scales of a first-order scene (tau) and its fastest
   frequencies at impact (rad per tau): what its step counts follow. */
typedef struct {
    double P;      /* v sqrt(m): the linear peak load */
    double Ke;     /* sqrt(1 + e^2/2): a crooked column is softer axially, its contact longer */
    double w_hi;   /* the fastest mode in contact at impact */
    double w_free; /* the fastest mode in free flight at impact */
    double T1;     /* the first contact: pi P Ke */
    double T_cr;   /* to the C_R moment */
    double T_resp; /* to the end of the response (separation proven, or the cap) */
    double cap;    /* lin_tau_cap */
} fo_scales;

static void fo_scales_of(const ci_params *p, const ci_options *o, fo_scales *s)
{
    fo_sys sy;
    fo_sys_init(&sy, p, o);
    s->P = p->v * sqrt(p->m);
    s->Ke = sqrt(1.0 + 0.5 * p->e * p->e);
    s->w_hi = sqrt(fo_omega2_max(&sy, 1, 0.0, p->e));
    s->w_free = sqrt(fo_omega2_max(&sy, 0, 0.0, p->e));
    s->T1 = CI_PI * s->P * s->Ke;
    s->cap = lin_tau_cap(p, o->tau_end);
    double mf = p->m / (p->m + WK_COLLAPSE_M0);
    if (s->P < 2.0) {
        s->T_cr = WK_T_LINEAR * s->T1;
    } else {
        double hoff = 1.5 + 2.5 / s->P + WK_T_CR_V23 * cbrt(p->v * p->v) + WK_T_CR_V * p->v;
        s->T_cr = fmin(WK_T_LINEAR * s->T1, hoff * s->Ke);
    }
    s->T_resp = s->P <= 1.0
                    ? WK_T_LINEAR * s->T1
                    : fmax(WK_T_TRANSITION * s->T1, WK_T_RESP_P2 * mf * s->P * s->P * s->Ke);
    s->T_resp = fmin(s->T_resp, s->cap);
    s->T_cr = fmin(s->T_cr, s->T_resp);
}

/* The step fraction of the fixed-step integrators (fo_rk4.c rk4_kappa,
   fo_stepper.c kappa_of). */
static double fo_kappa(ci_integrator ig, double tol)
{
    if (ig == CI_INT_RK4)
        return fmin(0.5, fmax(1e-3, 2.2 * sqrt(sqrt(tol))));
    return fmin(0.5, fmax(1e-4, 4.0 * sqrt(tol)));
}

/* How much faster than at impact the response runs past the Euler load, a
   full run (f grows, then the wall end chatters): with the mass, and the
   load over Euler's up to WK_POST_PMAX; near the Euler load only a little. */
static double fo_collapse_growth(const ci_params *p, const fo_scales *sc)
{
    double mm =
        fmax(1.0, WK_POST_C * pow(p->m, WK_POST_MP)) * sqrt(sqrt(fmin(sc->P, WK_POST_PMAX)));
    return fmax(0.0, fmin(mm, WK_POST_RAMP * (sc->P - 1.5)));
}

/* Steps per radian of the impact frequency of a fixed-step integrator at
   step fraction k: 1/k while the frequency stays near its impact value;
   past the Euler load (P > 1) f grows and with it the frequency (before
   C_R, by about v^0.4), then the wall end chatters against the wall (more
   events the heavier the mass, more of them again at a coarse step). */
static double fo_per_radian(const ci_params *p, const fo_scales *sc, double k, int cr_only)
{
    double per = 1.0 / k;
    if (sc->P <= 1.0)
        return per;
    /* a light mass bounces off like a linear one: the growth in proportion
       to m / (m + WK_LIGHT_M) */
    double heavy = p->m / (p->m + WK_LIGHT_M);
    double grow = fmax(1.0, WK_PRE_V * pow(p->v, WK_PRE_VP)) / k;
    if (!cr_only) { /* the chatter after C_R, or f's growth if more */
        double mm = fo_collapse_growth(p, sc);
        double chatter = 1.0 + pow(k / WK_CHATTER_K, 3.0);
        grow = fmax(grow, mm * (WK_POST_B * chatter + WK_POST_A / k));
    }
    return fmax(per, (1.0 - heavy) / k + heavy * grow);
}

/* How far the free-flight mass matrix is from singular along the flight:
   its determinant shrinks as 1 - alpha f (f up to about |e| + 3) and, for
   odd N, by 4 alpha^2 / m; the stepped flight's frequency rises as its
   inverse square root.  1 for alpha = 0. */
static double fo_free_margin(const ci_params *p)
{
    double d = 1.0 - p->alpha * (fabs(p->e) + 3.0);
    if (p->N % 2 == 1)
        d -= 4.0 * p->alpha * p->alpha / p->m;
    return d;
}

/* The damped modes' largest |lambda| at impact, in contact and off the
   wall (fo_limit.h): what a fast damped mode asks of a step; 0 when
   undamped or not defined. */
static double fo_damped_rho(const ci_params *p, const ci_options *o)
{
    if ((o->c_u == 0.0 && o->c_f == 0.0) || !(2.0 * p->alpha * p->alpha < p->m) ||
        !(p->m > 0.0 && p->v > 0.0))
        return 0.0;
    fo_sys sy;
    fo_sys_init(&sy, p, o);
    double rho_max = 0.0;
    for (int contact = 0; contact <= 1; contact++) {
        double rho, w2 = fo_omega2_max(&sy, contact, 0.0, p->e);
        fo_rk4_damped_limit(&sy, contact, 0.0, p->e, w2, &rho);
        if (rho > rho_max)
            rho_max = rho;
    }
    return isfinite(rho_max) ? rho_max : 0.0;
}

/* What a fast damped mode asks of a run to T_end (0 where nothing): rk4
   holds its step to kappa / |lambda|; adaptive has its steps rejected
   until they are stable, WK_AD_STIFF evaluations a unit of tau |lambda|. */
static double fo_stiff_steps(const ci_params *p, const ci_options *o, double T_end, double kappa)
{
    if (o->integrator == CI_INT_ADAPTIVE)
        return WK_AD_STIFF * T_end * fo_damped_rho(p, o);
    if (o->integrator == CI_INT_RK4 && kappa > 0.0)
        return T_end * fo_damped_rho(p, o) / kappa + WK_FO_S0;
    return 0.0;
}

/* Steps of one first-order run (adaptive: evaluations); *chatter gets 1
   where a crooked column's wall end chatters (a step holds events then:
   up to 5 x its time measured), 2 where the run is not modelled
   (max_steps: chattering throughout, up to 20 x). */
static double fo_steps(const ci_params *p, const ci_options *o, int *chatter, double *end)
{
    double tol = o->tolerance > 0.0 ? o->tolerance : CI_TOLERANCE_DEFAULT, s;
    fo_scales sc;
    fo_scales_of(p, o, &sc);
    const int damped = o->c_u != 0.0 || o->c_f != 0.0;
    const int exact_free = p->alpha == 0.0 && !damped && o->integrator != CI_INT_PAPER;
    /* Outside what was measured the run is bounded only by max_steps: a
       column crooked by more than WK_FO_E_MAX radii of gyration chatters
       against the wall from the start; near 2 alpha^2 = m the free-flight
       mass matrix nears singular and its frequency has no bound. */
    const double most = o->integrator == CI_INT_ADAPTIVE ? WK_AD_EVALS_STEP * (double)o->max_steps
                                                         : (double)o->max_steps;
    /* cr_only ends at the C_R moment, but not before tau_end; damping can
       draw the contact out and stall the mass (no bound proves the
       separation then: the run goes to the cap) */
    const int cr_only = o->cr_only && o->tau_end <= sc.T_cr && !damped;
    *chatter = 2;
    *end = sc.cap;
    const double margin = fo_free_margin(p);
    const int fly_unknown =
        !cr_only && !exact_free &&
        (margin < WK_FO_FREE_MARGIN || p->alpha * p->alpha > WK_FO_ALPHA2M * p->m);
    if (fabs(p->e) > WK_FO_E_MAX || fly_unknown ||
        (!cr_only && 2.0 * p->alpha * p->alpha > WK_FO_CONTACT_MARGIN * p->m))
        return most;
    /* the stepped free flight and, near 2 alpha^2 = m, the contact run faster */
    const double fly_x = exact_free ? 1.0 : 1.0 / margin;
    const double contact_x = 1.0 / (1.0 - 2.0 * p->alpha * p->alpha / p->m);
    *chatter = fabs(p->e) > WK_CHATTER_E;
    double T = cr_only      ? sc.T_cr
               : damped     ? sc.cap
               : o->cr_only ? fmin(sc.T_resp, o->tau_end)
                            : sc.T_resp;
    double T_end = fmin(fmax(T, o->tau_end), sc.cap);
    *end = T_end;
    /* the closed-form free flight scans ahead in a few steps a flight */
    double scan = exact_free ? WK_FO_SCAN * log2(2.0 + T_end / fmax(sc.T1, 1e-300)) : 0.0;
    if (o->step > 0.0 && o->integrator != CI_INT_ADAPTIVE) {
        s = T_end / o->step + WK_FO_S0;
    } else if (o->integrator == CI_INT_ADAPTIVE) {
        /* right-hand side evaluations (13 a step of rk8pd), the half-radian
           step limit or the accuracy's more steps a radian, events and
           their re-steps a fixed part; past the Euler load as the
           fixed-step ones; free flight always stepped */
        double per = WK_AD_PER_RAD * fmax(1.0, pow(WK_AD_TOL / tol, 0.25)), grow = 1.0;
        if (damped) /* the damped wall end chatters: up to a contact a radian */
            per *= WK_AD_DAMPED;
        if (sc.P > 1.0) {
            double heavy = p->m / (p->m + WK_LIGHT_M);
            grow = fmax(1.0, WK_PRE_V * pow(p->v, WK_PRE_VP));
            if (!cr_only)
                grow = fmax(grow, 1.0 + heavy * fo_collapse_growth(p, &sc) * WK_AD_CHATTER / per);
        }
        s = (cr_only ? WK_AD_EVALS0_CR : WK_AD_EVALS0) +
            (1.0 + fabs(p->e)) * contact_x * T * sc.w_hi * per * grow +
            WK_FO_FLY * fly_x * (T_end - T) * sc.w_free * per;
        s = fmax(s, fo_stiff_steps(p, o, T_end, 0.0));
        /* max_steps bounds the steps, 13 evaluations and more each */
        return fmin(s, most);
    } else if (o->integrator == CI_INT_PAPER) {
        /* one step throughout, from the impact frequency; with alpha the
           flight to the proof may last WK_PAPER_PROOF contacts */
        if (p->alpha != 0.0 && !cr_only)
            T_end = fmin(fmax(T_end, WK_PAPER_PROOF * sc.T1), sc.cap);
        s = WK_FO_C1 * contact_x * T_end * sc.w_hi / fo_kappa(o->integrator, tol) + WK_FO_S0;
    } else {
        double k = fo_kappa(o->integrator, tol);
        /* free flight past the response: in closed form (a scan of a few
           steps), or stepped at its frequency (rk4: at least half the
           impact one, its floor) */
        double w_fly = o->integrator == CI_INT_RK4 ? fmax(sc.w_free, 0.5 * sc.w_hi) : sc.w_free;
        double fly = exact_free ? 0.0 : WK_FO_FLY * fly_x * (T_end - T) * w_fly / k;
        /* a crooked column (e ~ 1) chatters more, in proportion to 1 + |e| */
        s = WK_FO_C1 * (1.0 + fabs(p->e)) * contact_x * T * sc.w_hi *
                fo_per_radian(p, &sc, k, cr_only) +
            fly + scan + WK_FO_S0;
        s = fmax(s, fo_stiff_steps(p, o, T_end, k));
    }
    return fmin(s, (double)o->max_steps);
}

/* Time steps of one finite element run at n elements per bay: its
   duration over the critical step of one unstrained element (the solver's
   bound; shorter as elements shorten).  The duration as the first-order
   model's (fo_scales_of), at least WK_FE_TAU_ROUNDS axial round trips, and
   for C_R an axial round trip longer (the lift-off must last that long). */
static double fe_steps(const ci_params *p, const ci_options *o, int n, double *end)
{
    const double eps = p->eps_E > 0.0 && p->eps_E < 1.0 ? p->eps_E : 1e-3;
    const double Npi = p->N * CI_PI, r = sqrt(eps) / Npi;
    const double ca = cos(atan(p->alpha / sqrt(eps)));
    const double L = ca / ((double)p->N * n), tscale = p->v * Npi * sqrt(eps);
    fe_beam el;
    fe_beam_init(&el, (fe_xy){0.0, 0.0}, (fe_xy){L, 0.0}, (fe_section){1.0, r * r, 1.0, r * r},
                 o->fe_geometric);
    if (o->fe_scaled_inertia)
        fe_beam_scale_inertia(&el);
    double dt = o->step > 0.0 ? o->step : FE_SAFETY * fe_beam_dt_crit(&el, L, 0.0) * tscale;
    /* The impact strain v0/c = w eps_E shortens the elements, and with
       them the critical step (axial as the length, bending as its
       square); past WK_FE_STRAIN_MAX the column is crushed at once and
       the steps have no bound but max_steps. */
    double strain = p->N * CI_PI * p->v * eps * sqrt(eps);
    *end = lin_tau_cap(p, o->tau_end);
    if (strain > WK_FE_STRAIN_MAX || eps > WK_FE_EPS_MAX || fabs(p->e) > WK_FO_E_MAX)
        return (double)o->max_steps;
    if (o->step == 0.0) /* and the contact shortens them a little more */
        dt *= WK_FE_DT_MARGIN * (1.0 - WK_FE_STRAIN_K * strain) * (1.0 - WK_FE_STRAIN_K * strain);
    fo_scales sc;
    fo_scales_of(p, o, &sc);
    const double round = 2.0 * tscale; /* 2 l / c */
    /* past the Euler load an elastic column buckles and carries the mass
       back: C_R can come at the end of that long contact */
    double tau = o->cr_only && o->tau_end <= sc.T_cr && sc.P <= 1.0 ? sc.T_cr + round : sc.T_resp;
    tau = fmax(WK_FE_T * tau + WK_FE_TAU_EXTRA, WK_FE_TAU_ROUNDS * round);
    /* a light mass on the drop test leaves too slowly to be judged gone
       (C_R 1e-4 at m = 6e-5): to the cap */
    if (o->fe_scene != 0 && p->m < WK_FE_DROP_LIGHT_M && !(o->cr_only && sc.P <= 1.0))
        tau = sc.cap;
    tau = fmin(fmax(tau, o->tau_end), sc.cap);
    *end = tau;
    double steps = tau / dt;
    return fmin(steps, (double)o->max_steps);
}

/* Seconds and element-steps of one finite element run. */
static double fe_run(const ci_params *p, const ci_options *o, int n, double *elsteps, double *end)
{
    double el = (double)p->N * n, s = el * fe_steps(p, o, n, end);
    if (elsteps)
        *elsteps += s;
    return WK_RUN_S + el * WK_FE_SETUP_S + s * WK_FE_NS_ELSTEP;
}

/* Scan steps of one linear run (linear.c: a twentieth of the shortest
   period of the phase a step): the contact, then the free flight to the
   proof (at once: the mass leaves at full speed) or to tau_end. */
static double lin_steps(const ci_params *p, const ci_options *o, double *end)
{
    ci_params q = *p;
    q.e = 0.0; /* the linear stiffness: no flexural coupling */
    fo_sys sy;
    fo_sys_init(&sy, &q, o);
    double wc = sqrt(fo_omega2_max(&sy, 1, 0.0, 0.0)), wf = sqrt(fo_omega2_max(&sy, 0, 0.0, 0.0));
    double T1 = WK_T_LINEAR * CI_PI * p->v * sqrt(p->m);
    double T_end = o->cr_only ? T1 : fmin(fmax(T1, o->tau_end), lin_tau_cap(p, o->tau_end));
    *end = T_end;
    /* near singular the free flight's frequency rises with f */
    double margin = fo_free_margin(p);
    *end = lin_tau_cap(p, o->tau_end);
    if ((!o->cr_only && margin < WK_FO_FREE_MARGIN) ||
        2.0 * p->alpha * p->alpha > WK_FO_CONTACT_MARGIN * p->m)
        return (double)o->max_steps;
    double near = 1.0 / margin;
    double s = (T1 * wc + WK_FO_FLY * near * (T_end - T1) * wf) / (0.1 * CI_PI) + WK_FO_S0;
    return fmin(s, (double)o->max_steps);
}

/* The work of one run of one model, added to *wk: seconds, and its units
   (steps, evaluations or element-steps) to *units. */
typedef struct {
    double seconds, units;
} wk_sum;

static void run_fo(const ci_params *p, const ci_options *o, wk_sum *wk, double *end)
{
    int chatter;
    double e_;
    double s = fo_steps(p, o, &chatter, end ? end : &e_);
    if (o->integrator == CI_INT_ADAPTIVE) /* each sample a re-step of the step holding it */
        s += WK_AD_SAMPLE * o->history;
    double price = o->integrator == CI_INT_ADAPTIVE ? WK_ADAPT_EVAL_NS
                   : o->integrator == CI_INT_RK4    ? WK_RK4_NS
                   : o->integrator == CI_INT_PAPER  ? WK_PAPER_NS
                                                    : WK_EXPL_NS;
    if (o->integrator != CI_INT_ADAPTIVE) /* the adaptive events are evaluations, counted */
        price *= chatter == 2 ? WK_CHATTER_UNMODELLED : chatter ? WK_CHATTER_PRICE : 1.0;
    wk->seconds += WK_RUN_S + s * price;
    wk->units += s;
}

static void run_lin(const ci_params *p, const ci_options *o, wk_sum *wk, double *end)
{
    double e_;
    double s = lin_steps(p, o, end ? end : &e_);
    wk->seconds += WK_RUN_S + s * WK_LIN_NS;
    wk->units += s;
}

static void run_fe(const ci_params *p, const ci_options *o, int n, wk_sum *wk, double *end)
{
    double units = 0.0, e_;
    wk->seconds += fe_run(p, o, n, &units, end ? end : &e_);
    wk->units += units;
}

/* The passes of ci_solve: a run without history finds the end, then, with
   a history, a second one samples it (cr_only or not); first says whether
   the first pass is to be counted (auto may have run it already). */
static void passes_fo(const ci_params *p, const ci_options *o, int first, wk_sum *wk)
{
    ci_options q = *o;
    q.history = 0;
    double end;
    run_fo(p, &q, first ? wk : &(wk_sum){0.0, 0.0}, &end);
    /* the second goes on to at least the first's end, and from there to
       its own cap if unproven: up to twice the first (solve.c) */
    q.history = o->history;
    q.tau_end = fmax(o->tau_end, end);
    if (o->history > 0)
        run_fo(p, &q, wk, NULL);
}

static void passes_lin(const ci_params *p, const ci_options *o, wk_sum *wk)
{
    ci_options q = *o;
    double end;
    run_lin(p, o, wk, &end);
    q.tau_end = fmax(o->tau_end, end);
    if (o->history > 0)
        run_lin(p, &q, wk, NULL);
}

static void passes_fe(const ci_params *p, const ci_options *o, int n, wk_sum *wk)
{
    ci_options q = *o;
    double end;
    run_fe(p, o, n, wk, &end);
    q.tau_end = fmax(o->tau_end, end);
    if (o->history > 0)
        run_fe(p, &q, n, wk, NULL);
}

/* The meshes a tolerance makes fe try (auto_fe_refine): n/2 and n, then
   doublings while C_R moves more than the target, all cr_only.  With
   C_R(n) - C_R(inf) ~ K / n^2 two meshes differ by 3K / n^2.  Where the
   mesh error is known small (m >= 6, eps_E <= 1e-3: K = WK_MESH_K, auto.c)
   the doubling stops once 3K / n^2 is under the target, one more counted
   (K up to 4 WK_MESH_K then): measured on 2360 random requests (m
   0.1-1000, v 0.03-30, eps_E 1e-4-0.02, N 1-5, tolerance 1e-3-0.05), the
   493 there needed K <= 0.6.  Elsewhere K reached 9.6 (light masses, eps_E
   over 0.01: C_R jumps with the mesh), so every doubling up to
   CI_FE_AUTO_MAX is counted: how far it goes cannot be known before.
   *n_answer gets the last mesh. */
static void fe_refine(const ci_params *p, const ci_options *o, double target, wk_sum *wk,
                      int *n_answer)
{
    ci_options q = *o;
    q.history = 0;
    q.cr_only = 1;
    q.accuracy = 0.0;
    const int known = p->m >= 6.0 && p->eps_E > 0.0 && p->eps_E <= 1e-3 && o->fe_scene == 0;
    int n = auto_fe_elements(target), extra = 1;
    run_fe(p, &q, n / 2 >= 2 ? n / 2 : 2, wk, NULL);
    run_fe(p, &q, n, wk, NULL);
    while (2 * n <= CI_FE_AUTO_MAX &&
           (!known || 3.0 * WK_MESH_K / ((double)n * n) > target || extra-- > 0)) {
        n *= 2;
        run_fe(p, &q, n, wk, NULL);
    }
    *n_answer = n;
}

/* What ci_solve runs for auto (auto.c auto_choose), as far as it can be
   known before: with damping the first-order answer; linear when its
   bound meets the target; else the
   first-order run whose bound decides (exact for alpha = 0; for alpha > 0
   the bound needs the run's f_max, so finite elements are counted when
   they may follow); else finite elements refined to the target (eps_E
   given) or the first-order answer run again: both counted.  *fo_part
   gets the first-order and linear runs, *n the last finite element mesh
   (0: none). */
static void auto_plan(const ci_params *p, const ci_options *o, wk_sum *wk, wk_sum *fo_part, int *n)
{
    const double target = o->accuracy > 0.0 ? o->accuracy : CI_ACCURACY_DEFAULT;
    const double ax = auto_axial_bound(p), axk = ax < 0.0 ? 0.0 : ax;
    *n = 0;
    if (o->fe_scene != 0) {
        fe_refine(p, o, target, wk, n);
        passes_fe(p, o, *n, wk);
        return;
    }
    if (!auto_damped(o) && auto_linear_bound(p) + axk <= target) {
        passes_lin(p, o, fo_part);
        wk->seconds += fo_part->seconds;
        return;
    }
    ci_options q = *o;
    if (q.integrator != CI_INT_ADAPTIVE && q.tolerance > 0.1 * target)
        q.tolerance = 0.1 * target;
    passes_fo(p, &q, 1, fo_part); /* the deciding run is the answer's first pass if chosen */
    if (auto_damped(o)) {         /* first-order, the only model with damping: its first pass */
        ci_work one;
        ci_estimate_work(CI_MODEL_FIRST_ORDER, p, &q, &one);
        if (q.integrator != CI_INT_ADAPTIVE && q.step == 0.0 && one.product >= q.max_steps) {
            q.integrator = CI_INT_ADAPTIVE; /* stiff: over max_steps, adaptive then */
            q.tolerance = AUTO_STIFF_TOL;
            passes_fo(p, &q, 1, fo_part);
        }
        wk->seconds += fo_part->seconds;
        return;
    }
    double fob = q.step > 0.0 ? HUGE_VAL /* a fixed step: no bound (auto.c fo_decide) */
                              : auto_fo_bound(p, q.integrator, q.tolerance, 0.0); /* f_max 0 */
    if (!(p->alpha == 0.0 && fob + axk <= target)) { /* not first-order surely */
        if (ax >= 0.0) {
            fe_refine(p, o, target, wk, n);
            passes_fe(p, o, *n, wk);
        }
        /* or the first-order answer after all (its bound met, or no model
           better): its first pass again, the deciding run not reused */
        passes_fo(p, &q, 1, fo_part);
    }
    wk->seconds += fo_part->seconds;
}

void ci_estimate_work(ci_model model, const ci_params *p, const ci_options *o, ci_work *w)
{
    const int passes = o->history > 0 ? 2 : 1;
    const char *two = passes > 1 ? " (2 passes: history)" : "";
    wk_sum wk = {o->history > 0 ? (double)o->history * WK_SAMPLE_S : 0.0, 0.0};
    if (model == CI_MODEL_LINEAR) {
        passes_lin(p, o, &wk);
        work_set(w, wk.seconds, wk.units, o->tau_end > 0.0 ? "options.tau_end" : "params",
                 "linear solution: %.3g scan steps%s", wk.units, two);
        return;
    }
    if (model == CI_MODEL_FE) {
        int n = o->fe_elements ? o->fe_elements : FE_ELEMENTS_DEFAULT;
        if (o->fe_elements == 0 && o->accuracy > 0.0) {
            fe_refine(p, o, o->accuracy, &wk, &n);
            passes_fe(p, o, n, &wk);
            work_set(w, wk.seconds, wk.units, "options.tolerance",
                     "finite elements to the tolerance %.2g: meshes up to %d el/bay x %d bays, "
                     "%.3g element-steps",
                     o->accuracy, n, p->N, wk.units);
            return;
        }
        passes_fe(p, o, n, &wk);
        work_set(w, wk.seconds, wk.units,
                 n > FE_ELEMENTS_DEFAULT ? "options.fe_elements" : "params.N",
                 "%d elements/bay x %d bays = %d elements x %.3g steps%s = %.3g element-steps", n,
                 p->N, n * p->N, wk.units / passes / ((double)n * p->N),
                 passes > 1 ? " x 2 passes (history)" : "", wk.units);
        return;
    }
    if (model == CI_MODEL_FIRST_ORDER) {
        passes_fo(p, o, 1, &wk);
        work_set(w, wk.seconds, wk.units,
                 o->step > 0.0                         ? "options.step"
                 : o->tolerance < CI_TOLERANCE_DEFAULT ? "options.tolerance"
                 : o->tau_end > 0.0                    ? "options.tau_end"
                                                       : "params.m",
                 "first-order %s: %.3g %s%s", ci_integrator_name(o->integrator), wk.units,
                 o->integrator == CI_INT_ADAPTIVE ? "right-hand side evaluations" : "steps", two);
        return;
    }
    wk_sum fo_part = {0.0, 0.0};
    int n;
    auto_plan(p, o, &wk, &fo_part, &n);
    const double target = o->accuracy > 0.0 ? o->accuracy : CI_ACCURACY_DEFAULT;
    if (n > 0) {
        work_set(w, wk.seconds, wk.units, o->accuracy > 0.0 ? "options.tolerance" : "params.N",
                 "auto to the tolerance %.2g: first-order %.3g steps, then finite element "
                 "meshes up to %d el/bay x %d bays, %.3g element-steps",
                 target, fo_part.units, n, p->N, wk.units);
        return;
    }
    work_set(w, wk.seconds, fo_part.units, o->accuracy > 0.0 ? "options.tolerance" : "params.m",
             "auto to the tolerance %.2g: first-order %.3g steps", target, fo_part.units);
}

ci_status ci_work_check(const ci_work *w, double max_seconds, ci_error *err)
{
    if (!(max_seconds > 0.0) || w->seconds <= max_seconds)
        return CI_OK;
    /* The product in words is cut, not the end that names the field. */
    char head[160], tail[96];
    snprintf(head, sizeof head,
             "estimated %.3g s of work exceeds the limit of %g s (options.max_seconds, at most "
             "the server's --max-request-seconds): ",
             w->seconds, max_seconds);
    snprintf(tail, sizeof tail, "; %s drives it", w->field);
    int room = (int)sizeof err->message - 1 - (int)strlen(head) - (int)strlen(tail);
    int len = (int)strlen(w->what);
    int cut = len > room;
    if (cut)
        len = room > 3 ? room - 3 : 0;
    return err_fail(err, CI_ELIMIT, w->field, "%s%.*s%s%s", head, len, w->what, cut ? "..." : "",
                    tail);
}

/* Threads: the second and later ones add WK_SPEEDUP of one (sweeps and
   maps measured 1.65-1.8 x on 2 threads), WK_THREAD_S each to start. */
#define WK_SPEEDUP  0.7
#define WK_THREAD_S 50e-6

static double speedup(int threads)
{
    return 1.0 + WK_SPEEDUP * (threads > 1 ? threads - 1 : 0);
}

void ci_sweep_estimate(const ci_sweep_req *rq, ci_work *w)
{
    const ci_model model = rq->model;
    const int n = rq->n;
    int threads = rq->threads;
    ci_options o = *rq->opt;
    o.history = 0;
    o.cr_only = 1;
    double s = 0.0, per_max = 0.0;
    for (int i = 0; i < n; i++) {
        ci_params p = *rq->base;
        if (rq->vary == CI_VARY_M)
            p.m = rq->values[i];
        else
            p.v = rq->values[i];
        ci_work one;
        ci_estimate_work(model, &p, &o, &one);
        s += one.seconds;
        per_max = fmax(per_max, one.seconds);
    }
    if (threads < 1)
        threads = 1;
    /* the slowest point bounds it from below whatever the threads */
    double t = fmax(s / speedup(threads), per_max) + threads * WK_THREAD_S;
    work_set(w, t, n, "points",
             "%d points x %s solves (%.3g s each on average, the slowest %.3g s) on %d "
             "thread(s)",
             n, ci_model_name(model), s / (n > 0 ? n : 1), per_max, threads);
    w->solves = n;
}

/* Region maps: the refinement of the crossings takes up to WK_RG_C1 solves
   per node of the two axes (gm + gv) plus WK_RG_C2 (the added points of
   long segments), x (1 + log2(1e-3 / tol_m) / 4), at least WK_RG_TOL_MIN
   of it (measured on 450 random maps: at most 2.2 x (15 (gm + gv) + 300),
   0 where no boundary crosses the box: their count depends on where the
   curves run, unknown before); the Euler line for alpha != 0 about
   WK_RG_EULER linear peak loads per node of m. */
#define WK_RG_C1      33.0
#define WK_RG_C2      660.0
#define WK_RG_TOL_MIN 0.3
#define WK_RG_SAMPLE  16
#define WK_RG_BAND_HI 150.0
#define WK_RG_EULER   60.0
#define WK_LINPEAK_S  3e-6 /* a linear peak load at alpha != 0: a linear run */
static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

void ci_regions_estimate(const ci_regions_req *rq, ci_work *w)
{
    int gm = rq->grid_m, gv = rq->grid_v;
    double per_m = CI_REGIONS_NODES_PER_DECADE_M, per_v = CI_REGIONS_NODES_PER_DECADE_V;
    if (!gm) {
        gm = (int)ceil(per_m * log10(rq->m_hi / rq->m_lo)) + 1;
        gm = gm < CI_REGIONS_GRID_DEFAULT_MIN ? CI_REGIONS_GRID_DEFAULT_MIN : gm;
        gm = gm > CI_REGIONS_GRID_MAX ? CI_REGIONS_GRID_MAX : gm;
    }
    if (!gv) {
        gv = (int)ceil(per_v * log10(rq->v_hi / rq->v_lo)) + 1;
        gv = gv < CI_REGIONS_GRID_DEFAULT_MIN ? CI_REGIONS_GRID_DEFAULT_MIN : gv;
        gv = gv > CI_REGIONS_GRID_MAX ? CI_REGIONS_GRID_MAX : gv;
    }
    ci_options o = rq->solve;
    o.history = 0;
    o.cr_only = 1;
    if (o.tolerance == 0.0)
        o.tolerance = o.integrator == CI_INT_ADAPTIVE ? CI_REGIONS_TOLERANCE_DEFAULT
                                                      : CI_REGIONS_TOLERANCE_STEPPER;
    if (o.max_steps == 0)
        o.max_steps = CI_STEPS_DEFAULT_MAX;
    /* a grid solve's cost: the mean over a sample of the box; a refining
       one's: the mean where the curves run (linear peak load P from
       band_lo to WK_RG_BAND_HI: measured 1-110 for |e| <= 0.01, down to 0.47
       at e = 0.1, 1e-4 at 0.3), or the sample's upper quartile if more */
    double sum = 0.0, sum_b = 0.0, cost[WK_RG_SAMPLE * WK_RG_SAMPLE];
    int k = 0, kb = 0;
    const int ns = WK_RG_SAMPLE;
    const double ae = fabs(rq->e);
    const double band_lo = ae >= 0.3 ? 1e-4 : ae >= 0.05 ? 0.4 : 0.9;
    for (int i = 0; i < ns; i++)
        for (int j = 0; j < ns; j++, k++) {
            ci_params p = {rq->m_lo * pow(rq->m_hi / rq->m_lo, i / (ns - 1.0)),
                           rq->v_lo * pow(rq->v_hi / rq->v_lo, j / (ns - 1.0)),
                           rq->e,
                           rq->alpha,
                           rq->N,
                           0.0};
            wk_sum one = {0.0, 0.0};
            run_fo(&p, &o, &one, NULL);
            sum += one.seconds;
            cost[k] = one.seconds;
            double P = p.v * sqrt(p.m);
            if (P >= band_lo && P <= WK_RG_BAND_HI) {
                sum_b += one.seconds;
                kb++;
            }
        }
    qsort(cost, (size_t)k, sizeof cost[0], cmp_double);
    double per = sum / k, per_b = fmax(kb > 0 ? fmax(per, sum_b / kb) : per, cost[3 * k / 4]);
    double tol_m = rq->tol_m > 0.0 ? rq->tol_m : CI_REGIONS_TOL_M_DEFAULT;
    double refine = (WK_RG_C1 * (gm + gv) + WK_RG_C2) *
                    fmax(WK_RG_TOL_MIN, 1.0 + 0.25 * log2(CI_REGIONS_TOL_M_DEFAULT / tol_m));
    double grid = (double)gm * gv, solves = grid + refine;
    double euler = rq->alpha != 0.0 ? gm * WK_RG_EULER * WK_LINPEAK_S : 0.0;
    int threads = rq->threads < 1 ? 1 : rq->threads;
    work_set(w, (grid * per + refine * per_b) / speedup(threads) + euler + threads * WK_THREAD_S,
             solves, "grid",
             "%d x %d grid = %d solves + up to %.0f refining the crossings (tol_m %.2g) = %.3g "
             "solves x %.3g s on %d thread(s)",
             gm, gv, gm * gv, refine, tol_m, solves, (grid * per + refine * per_b) / solves,
             threads);
    w->solves = solves;
}

void ci_meter_reset(ci_meter *m)
{
    atomic_store(&m->runs, 0);
    for (int i = 0; i < CI_INT_COUNT; i++)
        atomic_store(&m->fo_steps[i], 0);
    atomic_store(&m->ad_evals, 0);
    atomic_store(&m->lin_steps, 0);
    atomic_store(&m->fe_elsteps, 0);
    atomic_store(&m->fe_elements, 0);
}

double ci_meter_seconds(const ci_meter *m)
{
    double s = (double)atomic_load(&m->runs) * WK_RUN_S;
    s += (double)atomic_load(&m->fo_steps[CI_INT_RK4]) * WK_RK4_NS;
    s += (double)atomic_load(&m->fo_steps[CI_INT_EXPLICIT]) * WK_EXPL_NS;
    s += (double)atomic_load(&m->fo_steps[CI_INT_PAPER]) * WK_PAPER_NS;
    s += (double)atomic_load(&m->ad_evals) * WK_ADAPT_EVAL_NS;
    s += (double)atomic_load(&m->lin_steps) * WK_LIN_NS;
    s += (double)atomic_load(&m->fe_elsteps) * WK_FE_NS_ELSTEP;
    s += (double)atomic_load(&m->fe_elements) * WK_FE_SETUP_S;
    return s;
}
