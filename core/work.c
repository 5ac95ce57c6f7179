/* work.c - the cost of a request before any work (colimpact.h
 * ci_estimate_work, sweep.h ci_sweep_estimate, regions.h ci_regions_estimate).
 *
 * The estimate is the dominant product of the request times a measured cost
 * per unit:
 *  - finite elements: elements (N x fe_elements) x time steps.  The steps
 *    are the estimated duration over the step: the critical step of one
 *    unstrained element (fe_beam_dt_crit, the solver's own bound) times
 *    FE_SAFETY, and a duration of WK_FE_TAU_CONTACT x pi v sqrt(m) (the linear
 *    contact) + WK_FE_TAU_EXTRA, or WK_FE_TAU_ROUNDS x 2l/c when longer
 *    (many bays ring on), capped by the solver's cap and max_steps.
 *    Measured (gcc -O2 on the 2-core build machine, unloaded; ci_solve with
 *    history 0 timed by CLOCK_MONOTONIC): 67-102 ns per element-step (m = 6,
 *    v = 1, eps_E = 1e-3 at 8, 16, 32 el/bay and N = 1, 16 el/bay at N = 4,
 *    16, 8 el/bay at N = 100; m = 100, v = 0.3; m = 1, v = 3, eps_E = 5e-3;
 *    eps_E = 1e-4).  Durations at N = 1: 9.5-16.4 tau against 14-29
 *    estimated; at 8 el/bay for N = 2, 4, 8, 16, 32, 64, 100 (m = 6, v = 1,
 *    eps_E = 1e-3): 9.4, 9.4, 10.2, 12.8, 28.3, 79.7, 179 against 16.5,
 *    16.5, 16.5, 31.8, 63.6, 127, 198 (the estimate on the safe side by
 *    1.1-2.5x).  The 10-hour request of the issue (256 el/bay x 1000 bays)
 *    comes out at 3.8e4 s.  Low in the collapse region (v sqrt(m) > 1),
 *    where the response goes on after the contact (deformation phase,
 *    further contacts) to 6-11 x pi v sqrt(m): m = 30, v = 3, 16 el/bay runs
 *    to tau = 400-561 and takes 7-11x the estimate (N = 1 .. 32); not
 *    modelled yet, the deadline stops it.
 *  - first-order: steps x ns per step, the steps from the integrator's step
 *    rule as measured over m = 0.01 .. 1e4 at tolerances 3e-5, 1e-8, 1e-10
 *    (rk4: 21-43694 steps, 75-130 ns each; explicit: 145-886323, 41-70 ns;
 *    adaptive: 11-617, 0.8-40 us): steps ~ K (1 + sqrt m) (3e-5 / tol)^p
 *    with K, p below (the estimate above the measured count but for two of
 *    the 30 points, at most 1.3x below), capped by max_steps; the adaptive
 *    integrator also WK_ADAPT_PER_TAU steps per unit of a long tau_end (1.7
 *    million steps to tau = 1e6 at m = 30, v = 3, tolerance 1e-12).
 *  - linear: a fixed WK_LINEAR_S per solve.
 *  - region maps: grid + refinement solves x the mean estimated solve over
 *    an 8 x 8 sample of the box.  The adaptive cr_only solves of a map cost
 *    less than a single full solve: measured (one thread, e = 0.01) 0.039
 *    ms a solve on the default box against 0.45 estimated, 0.44 ms on the
 *    widest box (20 x 20) against 1.27: the map estimate is on the safe
 *    side by 3-12x (the 400 x 400 widest box: 113 s estimated; 1.8e5
 *    solves at 0.44 ms on 2 threads extrapolate to about 40 s).
 * A request with a history runs twice (ci_solve: the end, then the samples).
 * auto counts its first-order run and, when eps_E is given, the finite
 * element meshes its tolerance makes it try (n/2, n and one doubling, 2n
 * el/bay, auto.h) plus the answer.  This is the expected cost, not a bound:
 * where C_R keeps moving with the mesh the refinement doubles on up to
 * CI_FE_AUTO_MAX (m = 1, v = 1, eps_E = 5e-3 at tolerance 1e-3: 64 el/bay,
 * not 32, several times the estimate).
 * The constants are of one core of the machine they were measured on; a
 * server's budget is seconds of that core.  The deadline (ci_options.cancel)
 * stops what the estimate misjudges, and a loaded machine's slowness. */
#include "ci_internal.h"
#include "auto.h"
#include "fe_beam.h"
#include "fe_solve.h"
#include "regions.h"
#include "sweep.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define WK_FE_NS_ELSTEP   75e-9 /* s per element-step (67-102 measured) */
#define WK_FE_TAU_CONTACT 1.5   /* x pi v sqrt(m) */
#define WK_FE_TAU_EXTRA   5.0   /* tau after the contact until separation is judged */
#define WK_FE_TAU_ROUNDS  10.0  /* x 2l/c: many bays ring on (N = 32, 64, 100: 4.5, 6, 9) */
#define WK_ADAPT_PER_TAU  2.0   /* adaptive steps per unit of a long tau_end (1.7 measured) */
#define WK_FE_SETUP_S     2e-6  /* s per element: mesh, allocation */
#define WK_RUN_S          10e-6 /* s per solve: set-up, recorder */
#define WK_LINEAR_S       20e-6 /* s per linear solve */
#define WK_RK4_K          75.0
#define WK_RK4_P          0.25
#define WK_RK4_NS         110e-9
#define WK_EXPL_K         200.0
#define WK_EXPL_P         0.5
#define WK_EXPL_NS        60e-9
#define WK_ADAPT_K        40.0
#define WK_ADAPT_NS       3e-6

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
    snprintf(w->field, sizeof w->field, "%s", field);
    va_start(ap, fmt);
    vsnprintf(w->what, sizeof w->what, fmt, ap);
    va_end(ap);
}

/* Time steps of one finite element run at n elements per bay. */
static double fe_steps(const ci_params *p, const ci_options *o, int n)
{
    const double eps = p->eps_E > 0.0 && p->eps_E < 1.0 ? p->eps_E : 1e-3;
    const double Npi = p->N * CI_PI, r = sqrt(eps) / Npi;
    const double ca = cos(atan(p->alpha / sqrt(eps)));
    const double L = ca / ((double)p->N * n), tscale = p->v * Npi * sqrt(eps);
    fe_beam el;
    fe_beam_init(&el, 0.0, 0.0, L, 0.0, 1.0, r * r, 1.0, r * r, o->fe_geometric);
    if (o->fe_scaled_inertia)
        fe_beam_scale_inertia(&el);
    double dt = o->step > 0.0 ? o->step : FE_SAFETY * fe_beam_dt_crit(&el, L, 0.0) * tscale;
    double tau = fmax(WK_FE_TAU_CONTACT * CI_PI * p->v * sqrt(p->m) + WK_FE_TAU_EXTRA,
                      WK_FE_TAU_ROUNDS * 2.0 * tscale);
    tau = fmin(fmax(tau, o->tau_end), ci_tau_cap(p, o->tau_end));
    double steps = tau / dt;
    return fmin(steps, (double)o->max_steps);
}

/* Seconds and element-steps of one finite element run. */
static double fe_run(const ci_params *p, const ci_options *o, int n, double *elsteps)
{
    double el = (double)p->N * n, s = el * fe_steps(p, o, n);
    if (elsteps)
        *elsteps += s;
    return WK_RUN_S + el * WK_FE_SETUP_S + s * WK_FE_NS_ELSTEP;
}

/* Steps of one first-order run. */
static double fo_steps(const ci_params *p, const ci_options *o)
{
    double tol = o->tolerance > 0.0 ? o->tolerance : CI_TOLERANCE_DEFAULT, s;
    double sm = 1.0 + sqrt(p->m);
    if (o->step > 0.0 && o->integrator != CI_INT_ADAPTIVE) {
        double tau = fmax(2.0 * CI_PI * p->v * sqrt(p->m) + 10.0, o->tau_end);
        s = fmin(tau, ci_tau_cap(p, o->tau_end)) / o->step;
    } else if (o->integrator == CI_INT_ADAPTIVE)
        s = WK_ADAPT_K * sqrt(sm) * (1.0 + 0.1 * log10(fmax(CI_TOLERANCE_DEFAULT / tol, 1.0))) +
            WK_ADAPT_PER_TAU * o->tau_end;
    else if (o->integrator == CI_INT_RK4)
        s = WK_RK4_K * sm * pow(CI_TOLERANCE_DEFAULT / tol, WK_RK4_P);
    else
        s = WK_EXPL_K * sm * pow(CI_TOLERANCE_DEFAULT / tol, WK_EXPL_P);
    return fmin(s, (double)o->max_steps);
}

static double fo_run(const ci_params *p, const ci_options *o, double *steps)
{
    double s = fo_steps(p, o);
    double ns = o->integrator == CI_INT_ADAPTIVE ? WK_ADAPT_NS
                : o->integrator == CI_INT_RK4    ? WK_RK4_NS
                                                 : WK_EXPL_NS;
    if (steps)
        *steps += s;
    return WK_RUN_S + s * ns;
}

/* The meshes a tolerance makes fe try (auto_fe_refine: n/2, n, and one
   doubling counted), cr_only runs, then the answer's mesh. */
static double fe_accuracy(const ci_params *p, const ci_options *o, double target, int passes,
                          double *elsteps, int *n_answer)
{
    int n = auto_fe_elements(target), n2 = 2 * n <= CI_FE_AUTO_MAX ? 2 * n : n;
    double s = fe_run(p, o, n / 2 >= 2 ? n / 2 : 2, elsteps) + fe_run(p, o, n, elsteps);
    if (n2 != n)
        s += fe_run(p, o, n2, elsteps);
    for (int k = 0; k < passes; k++)
        s += fe_run(p, o, n2, elsteps);
    *n_answer = n2;
    return s;
}

void ci_estimate_work(ci_model model, const ci_params *p, const ci_options *o, ci_work *w)
{
    const int passes = o->history > 0 && !o->cr_only ? 2 : 1;
    double units = 0.0, s;
    if (model == CI_MODEL_LINEAR) {
        work_set(w, passes * WK_LINEAR_S, passes, "params", "%d linear solution(s)", passes);
        return;
    }
    if (model == CI_MODEL_FE) {
        int n = o->fe_elements ? o->fe_elements : FE_ELEMENTS_DEFAULT;
        if (o->fe_elements == 0 && o->accuracy > 0.0) {
            s = fe_accuracy(p, o, o->accuracy, passes, &units, &n);
            work_set(w, s, units, "options.tolerance",
                     "finite elements to the tolerance %.2g: meshes up to %d el/bay x %d bays, "
                     "%.3g element-steps",
                     o->accuracy, n, p->N, units);
            return;
        }
        s = passes * fe_run(p, o, n, &units);
        work_set(w, s, units, n > FE_ELEMENTS_DEFAULT ? "options.fe_elements" : "params.N",
                 "%d elements/bay x %d bays = %d elements x %.3g steps%s = %.3g element-steps", n,
                 p->N, n * p->N, units / passes / ((double)n * p->N),
                 passes > 1 ? " x 2 passes (history)" : "", units);
        return;
    }
    if (model == CI_MODEL_FIRST_ORDER) {
        s = passes * fo_run(p, o, &units);
        work_set(w, s, units,
                 o->step > 0.0                         ? "options.step"
                 : o->tolerance < CI_TOLERANCE_DEFAULT ? "options.tolerance"
                                                       : "params.m",
                 "first-order %s: %.3g steps%s", ci_integrator_name(o->integrator), units,
                 passes > 1 ? " (2 passes: history)" : "");
        return;
    }
    /* auto: the first-order run that decides (at a tenth of the target for
       the fixed-step integrators), then finite elements to the target */
    const double target = o->accuracy > 0.0 ? o->accuracy : CI_ACCURACY_DEFAULT;
    ci_options q = *o;
    if (q.integrator != CI_INT_ADAPTIVE && q.tolerance > 0.1 * target)
        q.tolerance = 0.1 * target;
    double fo_units = 0.0;
    s = o->fe_scene != 0 ? 0.0 : passes * fo_run(p, &q, &fo_units);
    if (p->eps_E > 0.0 || o->fe_scene != 0) {
        int n;
        s += fe_accuracy(p, o, target, passes, &units, &n);
        work_set(w, s, units, o->accuracy > 0.0 ? "options.tolerance" : "params.N",
                 "auto to the tolerance %.2g: first-order %.3g steps, then finite element "
                 "meshes up to %d el/bay x %d bays, %.3g element-steps",
                 target, fo_units, n, p->N, units);
        return;
    }
    work_set(w, s, fo_units, o->accuracy > 0.0 ? "options.tolerance" : "params.m",
             "auto to the tolerance %.2g: first-order %.3g steps", target, fo_units);
}

ci_status ci_work_check(const ci_work *w, double max_seconds, ci_error *err)
{
    if (!(max_seconds > 0.0) || w->seconds <= max_seconds)
        return CI_OK;
    return ci_fail(err, CI_ELIMIT, w->field,
                   "estimated %.3g s of work exceeds the limit of %g s (options.max_seconds, at "
                   "most the server's --max-request-seconds): %s; %s drives it",
                   w->seconds, max_seconds, w->what, w->field);
}

void ci_sweep_estimate(ci_model model, const ci_params *base, const ci_options *opt, ci_vary vary,
                       const double *values, int n, int threads, ci_work *w)
{
    ci_options o = *opt;
    o.history = 0;
    o.cr_only = 1;
    double s = 0.0, per_max = 0.0;
    for (int i = 0; i < n; i++) {
        ci_params p = *base;
        if (vary == CI_VARY_M)
            p.m = values[i];
        else
            p.v = values[i];
        ci_work one;
        ci_estimate_work(model, &p, &o, &one);
        s += one.seconds;
        per_max = fmax(per_max, one.seconds);
    }
    if (threads < 1)
        threads = 1;
    /* the slowest point bounds it from below whatever the threads */
    double t = fmax(s / threads, per_max);
    work_set(w, t, n, "points",
             "%d points x %s solves (%.3g s each on average, the slowest %.3g s) on %d "
             "thread(s)",
             n, ci_model_name(model), s / (n > 0 ? n : 1), per_max, threads);
}

#define WK_REGIONS_EDGE_SOLVES 8.0 /* solves per crossing edge (regions.h: 4-8) */
#define WK_REGIONS_CROSSINGS   3.0 /* crossing edges per level, per node of the longer axis */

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
    /* a solve's cost over the grid: the mean of a coarse sample of it */
    double sum = 0.0;
    int k = 0;
    for (int i = 0; i < 8; i++)
        for (int j = 0; j < 8; j++, k++) {
            ci_params p = {rq->m_lo * pow(rq->m_hi / rq->m_lo, i / 7.0),
                           rq->v_lo * pow(rq->v_hi / rq->v_lo, j / 7.0),
                           rq->e,
                           rq->alpha,
                           rq->N,
                           0.0};
            sum += fo_run(&p, &o, NULL);
        }
    double per = sum / k;
    double tol_m = rq->tol_m > 0.0 ? rq->tol_m : CI_REGIONS_TOL_M_DEFAULT;
    double edge = WK_REGIONS_EDGE_SOLVES * (1.0 + 0.25 * log2(CI_REGIONS_TOL_M_DEFAULT / tol_m));
    double solves = (double)gm * gv + 2.0 * WK_REGIONS_CROSSINGS * (gm > gv ? gm : gv) * edge;
    int threads = rq->threads < 1 ? 1 : rq->threads;
    work_set(w, solves * per / threads, solves, "grid",
             "%d x %d grid = %d solves + about %.0f refining the crossings (tol_m %.2g) = %.3g "
             "solves x %.3g s on %d thread(s)",
             gm, gv, gm * gv, solves - (double)gm * gv, tol_m, solves, per, threads);
}
