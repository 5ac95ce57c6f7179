/* bench_estimate.c - the work estimate (core/work.c) against the work done.
 *
 *   build/bench_estimate               the probe set: estimate vs measured
 *   build/bench_estimate big           the probe set and the 400 x 400 map
 *   build/bench_estimate calibrate     the prices: time per run and per unit
 *                                      of work of each model, fitted
 *   build/bench_estimate random N [seed] [limit_s]
 *                                      N random requests over the whole
 *                                      parameter box whose estimate is at
 *                                      most limit_s (default 0.3 s)
 *
 * For each request: the estimate (ci_estimate_work, ci_sweep_estimate,
 * ci_regions_estimate; seconds of one core), the measured wall time (one
 * run when it takes over 50 ms, else the best of 5 batches of repeats) and
 * their ratio, the CPU time of the process over the same (what other
 * processes take does not count: the measure on a shared machine) and the
 * one-thread estimate's ratio to it, the work the core counted
 * (ci_options.meter, all threads) priced as the estimate prices it
 * (ci_meter_seconds: deterministic) and the one-thread estimate's ratio to
 * that.  The estimate promises est/work >= 1; admission wants
 * est/measured >= 1 on an unloaded machine, and the lanes want both not
 * far above 1.  A run is stopped (cancel flag) after 20x its estimate + 1 s
 * and shown as "stopped": the estimate was low by more than that. */
#include "bench_util.h"

#include "colimpact/colimpact.h"
#include "colimpact/regions.h"
#include "colimpact/sweep.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef enum { K_SOLVE, K_SWEEP, K_REGIONS } kind;

typedef struct {
    char name[200];
    kind k;
    ci_model model;
    ci_params p;
    ci_options o;
    ci_vary vary; /* sweeps: values from..to, log-spaced when log */
    double from, to;
    int points, log, threads;
    ci_regions_req rq;
} probe;

/* ---- running one request ------------------------------------------------ */

static ci_status run_once(const probe *pr, ci_meter *mt, const atomic_int *cancel)
{
    ci_error e;
    if (pr->k == K_SOLVE) {
        ci_options o = pr->o;
        o.meter = mt;
        o.cancel = cancel;
        ci_result r;
        ci_status st = ci_solve(pr->model, &pr->p, &o, &r, &e);
        if (st == CI_OK)
            ci_result_free(&r);
        return st;
    }
    if (pr->k == K_SWEEP) {
        double *v = malloc((size_t)pr->points * sizeof *v);
        ci_sweep_point *out = malloc((size_t)pr->points * sizeof *out);
        for (int i = 0; i < pr->points; i++) {
            double t = pr->points > 1 ? (double)i / (pr->points - 1) : 0.0;
            v[i] =
                pr->log ? pr->from * pow(pr->to / pr->from, t) : pr->from + (pr->to - pr->from) * t;
        }
        ci_options o = pr->o;
        o.meter = mt;
        o.cancel = cancel;
        ci_status st = ci_sweep(
            &(ci_sweep_req){pr->model, &pr->p, &o, pr->vary, v, pr->points, pr->threads}, out, &e);
        free(v);
        free(out);
        return st;
    }
    ci_regions_req rq = pr->rq;
    rq.solve.meter = mt;
    rq.solve.cancel = cancel;
    ci_regions r;
    ci_status st = ci_regions_compute(&rq, &r, &e);
    if (st == CI_OK)
        ci_regions_free(&r);
    return st;
}

static void estimate(const probe *pr, ci_work *w)
{
    if (pr->k == K_SOLVE) {
        ci_estimate_work(pr->model, &pr->p, &pr->o, w);
    } else if (pr->k == K_SWEEP) {
        double *v = malloc((size_t)pr->points * sizeof *v);
        for (int i = 0; i < pr->points; i++) {
            double t = pr->points > 1 ? (double)i / (pr->points - 1) : 0.0;
            v[i] =
                pr->log ? pr->from * pow(pr->to / pr->from, t) : pr->from + (pr->to - pr->from) * t;
        }
        ci_sweep_estimate(
            &(ci_sweep_req){pr->model, &pr->p, &pr->o, pr->vary, v, pr->points, pr->threads}, w);
        free(v);
    } else {
        ci_regions_estimate(&pr->rq, w);
    }
}

/* A watchdog: sets the flag once `after` seconds have passed, unless told to stop. */
typedef struct {
    atomic_int flag, done;
    double after;
} watch;

static void *watch_run(void *arg)
{
    watch *w = arg;
    double t0 = now_s();
    while (!atomic_load(&w->done)) {
        if (now_s() - t0 > w->after) {
            atomic_store(&w->flag, 1);
            return NULL;
        }
        struct timespec ts = {0, 5000000};
        nanosleep(&ts, NULL);
    }
    return NULL;
}

typedef struct {
    ci_status st;
    double est, meas, work; /* seconds: estimated, measured, the meter priced */
    double est1, cpu;       /* the estimate on one thread, the CPU time of the process */
    int stopped;
} outcome;

/* CPU seconds of the process: all threads, and what other processes on the
   machine take does not count (the estimate is seconds of one core). */
static double cpu_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static outcome measure(const probe *pr, int repeat)
{
    outcome r = {CI_OK, 0, 0, 0, 0, 0, 0};
    ci_work w;
    estimate(pr, &w);
    r.est = w.seconds;
    probe one = *pr;
    one.threads = 1;
    one.rq.threads = 1;
    ci_work w1;
    estimate(&one, &w1);
    r.est1 = w1.seconds;
    ci_meter mt;
    ci_meter_reset(&mt);
    watch wd;
    atomic_init(&wd.flag, 0);
    atomic_init(&wd.done, 0);
    wd.after = 20.0 * w.seconds + 1.0;
    pthread_t th;
    pthread_create(&th, NULL, watch_run, &wd);
    double t0 = now_s(), c0 = cpu_s();
    r.st = run_once(pr, &mt, &wd.flag);
    r.meas = now_s() - t0;
    r.cpu = cpu_s() - c0;
    atomic_store(&wd.done, 1);
    pthread_join(th, NULL);
    r.stopped = r.st == CI_ECANCELLED;
    r.work = ci_meter_seconds(&mt);
    if (!repeat || r.st != CI_OK || r.meas > 0.05)
        return r;
    /* cheap: the best of 5 batches of about 10 ms each */
    int reps = (int)fmin(1e5, fmax(1.0, 0.01 / fmax(r.meas, 1e-7)));
    double best = HUGE_VAL, best_cpu = HUGE_VAL;
    for (int b = 0; b < 5; b++) {
        double t1 = now_s(), c1 = cpu_s();
        for (int k = 0; k < reps; k++)
            run_once(pr, NULL, NULL);
        best = fmin(best, (now_s() - t1) / reps);
        best_cpu = fmin(best_cpu, (cpu_s() - c1) / reps);
    }
    r.meas = best;
    r.cpu = best_cpu;
    return r;
}

/* ---- the probe set --------------------------------------------------------- */

static probe *probes;
static int n_probes, cap_probes;

static probe *add(const char *name, kind k)
{
    if (n_probes == cap_probes) {
        cap_probes = cap_probes ? 2 * cap_probes : 64;
        probes = realloc(probes, (size_t)cap_probes * sizeof *probes);
    }
    probe *pr = &probes[n_probes++];
    memset(pr, 0, sizeof *pr);
    snprintf(pr->name, sizeof pr->name, "%s", name);
    pr->k = k;
    ci_options_default(&pr->o);
    pr->p = (ci_params){6.0, 1.0, 0.01, 0.0, 1, 0.0};
    pr->threads = 1;
    ci_regions_req_default(&pr->rq);
    return pr;
}

static probe *solve(const char *name, ci_model model, double m, double v, double e, double a, int N,
                    double eps, int history)
{
    probe *pr = add(name, K_SOLVE);
    pr->model = model;
    pr->p = (ci_params){m, v, e, a, N, eps};
    pr->o.history = history;
    return pr;
}

static probe *fo(const char *name, ci_integrator ig, double m, double v, double tol, int history)
{
    probe *pr = solve(name, CI_MODEL_FIRST_ORDER, m, v, 0.01, 0.0, 1, 0.0, history);
    pr->o.integrator = ig;
    if (tol > 0)
        pr->o.tolerance = tol;
    return pr;
}

static probe *fe(const char *name, double m, double v, int N, double eps, int n)
{
    probe *pr = solve(name, CI_MODEL_FE, m, v, 0.01, 0.0, N, eps, 0);
    pr->o.fe_elements = n;
    return pr;
}

static probe *sweep(const char *name, ci_model model, ci_vary vary, double from, double to,
                    int points, int log)
{
    probe *pr = add(name, K_SWEEP);
    pr->model = model;
    pr->vary = vary;
    pr->from = from;
    pr->to = to;
    pr->points = points;
    pr->log = log;
    return pr;
}

static probe *regions(const char *name, double m_lo, double m_hi, double v_lo, double v_hi, int g,
                      int threads)
{
    probe *pr = add(name, K_REGIONS);
    pr->rq.e = 0.01;
    pr->rq.m_lo = m_lo;
    pr->rq.m_hi = m_hi;
    pr->rq.v_lo = v_lo;
    pr->rq.v_hi = v_hi;
    pr->rq.grid_m = pr->rq.grid_v = g;
    pr->rq.threads = threads;
    return pr;
}

static void probe_set(int big)
{
    const ci_integrator RK4 = CI_INT_RK4, EXPL = CI_INT_EXPLICIT, AD = CI_INT_ADAPTIVE;
    probe *pr;
    /* cheap: what the short lane must recognise */
    solve("auto default request (m 6, v 1, history 400)", CI_MODEL_AUTO, 6, 1, 0.01, 0, 1, 0, 400);
    fo("rk4 m 6 v 1 history 400", RK4, 6, 1, 0, 400);
    fo("rk4 m 6 v 1", RK4, 6, 1, 0, 0);
    fo("rk4 m 0.01 v 0.03", RK4, 0.01, 0.03, 0, 0);
    fo("rk4 m 1000 v 30", RK4, 1000, 30, 0, 0);
    fo("rk4 m 1e4 v 1", RK4, 1e4, 1, 0, 0);
    fo("rk4 m 15 v 1 (collapse, Fig. 15)", RK4, 15, 1, 0, 0);
    fo("rk4 m 30 v 3 (collapse)", RK4, 30, 3, 0, 0);
    fo("rk4 m 1e6 v 1e3", RK4, 1e6, 1e3, 0, 0);
    fo("rk4 m 1e-6 v 1e-6", RK4, 1e-6, 1e-6, 0, 0);
    fo("rk4 m 6 v 1 tol 1e-8", RK4, 6, 1, 1e-8, 0);
    fo("rk4 m 1e4 v 1 tol 1e-10", RK4, 1e4, 1, 1e-10, 0);
    pr = fo("rk4 m 6 v 0.01 e 100", RK4, 6, 0.01, 0, 0);
    pr->p.e = 100;
    pr = fo("rk4 m 6 v 1 alpha 0.05", RK4, 6, 1, 0, 0);
    pr->p.alpha = 0.05;
    pr = fo("rk4 m 6 v 1 alpha 0.05 tau_end 1e4", RK4, 6, 1, 0, 0);
    pr->p.alpha = 0.05;
    pr->o.tau_end = 1e4;
    pr = fo("rk4 m 6 v 1 tau_end 1e6", RK4, 6, 1, 0, 0);
    pr->o.tau_end = 1e6;
    pr = fo("rk4 m 6 v 1 damped tau_end 1e3", RK4, 6, 1, 0, 0);
    pr->o.c_u = 0.01;
    pr->o.tau_end = 1e3;
    fo("explicit m 6 v 1", EXPL, 6, 1, 0, 0);
    fo("explicit m 30 v 3", EXPL, 30, 3, 0, 0);
    fo("explicit m 1e4 v 1", EXPL, 1e4, 1, 0, 0);
    fo("explicit m 6 v 1 tol 1e-8", EXPL, 6, 1, 1e-8, 0);
    fo("paper m 6 v 1", CI_INT_PAPER, 6, 1, 0, 0);
    fo("adaptive m 6 v 1", AD, 6, 1, 0, 0);
    fo("adaptive m 6 v 1 tol 1e-12", AD, 6, 1, 1e-12, 0);
    fo("adaptive m 30 v 3 tol 1e-10", AD, 30, 3, 1e-10, 0);
    fo("adaptive m 1e4 v 1 tol 1e-10", AD, 1e4, 1, 1e-10, 0);
    pr = fo("adaptive m 30 v 3 tol 1e-12 tau_end 1e5", AD, 30, 3, 1e-12, 0);
    pr->o.tau_end = 1e5;
    solve("linear m 6 v 1", CI_MODEL_LINEAR, 6, 1, 0.01, 0, 1, 0, 0);
    solve("linear m 6 v 1 alpha 0.05", CI_MODEL_LINEAR, 6, 1, 0.01, 0.05, 1, 0, 0);
    pr = solve("linear m 6 v 0.01 tau_end 1e4", CI_MODEL_LINEAR, 6, 0.01, 0.01, 0, 1, 0, 0);
    pr->o.tau_end = 1e4;
    /* finite elements */
    fe("fe m 6 v 1 eps 1e-3 8 el", 6, 1, 1, 1e-3, 8);
    fe("fe m 6 v 1 eps 1e-3 16 el", 6, 1, 1, 1e-3, 16);
    fe("fe m 6 v 1 eps 1e-3 32 el", 6, 1, 1, 1e-3, 32);
    fe("fe m 6 v 1 eps 1e-3 N 4 16 el", 6, 1, 4, 1e-3, 16);
    fe("fe m 6 v 1 eps 1e-3 N 16 8 el", 6, 1, 16, 1e-3, 8);
    fe("fe m 6 v 1 eps 1e-3 N 100 8 el", 6, 1, 100, 1e-3, 8);
    fe("fe m 100 v 0.3 eps 1e-3 8 el", 100, 0.3, 1, 1e-3, 8);
    fe("fe m 1 v 3 eps 5e-3 8 el", 1, 3, 1, 5e-3, 8);
    fe("fe m 6 v 1 eps 1e-4 8 el", 6, 1, 1, 1e-4, 8);
    fe("fe m 30 v 3 eps 1e-3 16 el (collapse)", 30, 3, 1, 1e-3, 16);
    fe("fe m 30 v 3 eps 1e-3 N 4 16 el (collapse)", 30, 3, 4, 1e-3, 16);
    fe("fe m 15 v 1 eps 1e-3 8 el (collapse)", 15, 1, 1, 1e-3, 8);
    fe("fe m 1000 v 1 eps 1e-3 8 el (collapse)", 1000, 1, 1, 1e-3, 8);
    pr = fe("fe m 6 v 1 eps 1e-3 N 2 alpha 0.05 8 el", 6, 1, 2, 1e-3, 8);
    pr->p.alpha = 0.05;
    pr = fe("fe drop test m 6 v 1 eps 1e-3 8 el", 6, 1, 1, 1e-3, 8);
    pr->o.fe_scene = 1;
    pr = fe("fe m 6 v 1 eps 1e-3 to tolerance 0.01", 6, 1, 1, 1e-3, 0);
    pr->o.accuracy = 0.01;
    pr = fe("fe m 6 v 1 eps 1e-3 history 400", 6, 1, 1, 1e-3, 8);
    pr->o.history = 400;
    /* auto */
    solve("auto m 6 v 1 eps 1e-3 (first-order answers)", CI_MODEL_AUTO, 6, 1, 0.01, 0, 1, 1e-3, 0);
    solve("auto m 6 v 1 eps 0.5 (fuzz/slow)", CI_MODEL_AUTO, 6, 1, 0.01, 0, 1, 0.5, 0);
    solve("auto m 1 v 3 eps 5e-3 (fe)", CI_MODEL_AUTO, 1, 3, 0.01, 0, 1, 5e-3, 0);
    pr = solve("auto m 6 v 1 eps 1e-3 tol 1e-3", CI_MODEL_AUTO, 6, 1, 0.01, 0, 1, 1e-3, 0);
    pr->o.accuracy = 1e-3;
    solve("auto m 30 v 3 eps 1e-3 (collapse)", CI_MODEL_AUTO, 30, 3, 0.01, 0, 1, 1e-3, 0);
    {
        ci_physical ph = {2e22, 7850, 2e-3, 1e-9, 0, 0.5, 2, 3, 2, 0, 1e-4};
        ci_params pp;
        ci_scales sc;
        ci_error e;
        if (ci_physical_to_params(&ph, &pp, &sc, &e) == CI_OK) {
            pr = solve("auto physical E 2e22 (fuzz/slow), history 4", CI_MODEL_AUTO, pp.m, pp.v,
                       pp.e, pp.alpha, pp.N, pp.eps_E, 4);
        }
    }
    /* sweeps */
    sweep("sweep 100 m 0.01..1000 v 1 rk4", CI_MODEL_FIRST_ORDER, CI_VARY_M, 0.01, 1000, 100, 1);
    sweep("sweep 20 m 1..30 v 1 auto", CI_MODEL_AUTO, CI_VARY_M, 1, 30, 20, 0);
    pr = sweep("sweep 200 m 0.01..1000 explicit 1e-8", CI_MODEL_FIRST_ORDER, CI_VARY_M, 0.01, 1000,
               200, 1);
    pr->o.integrator = EXPL;
    pr->o.tolerance = 1e-8;
    pr = sweep("sweep 2000 m 1..30 first_order (fuzz/slow)", CI_MODEL_FIRST_ORDER, CI_VARY_M, 1, 30,
               2000, 0);
    pr = sweep("sweep 50 v 0.03..30 m 6 rk4", CI_MODEL_FIRST_ORDER, CI_VARY_V, 0.03, 30, 50, 1);
    pr = sweep("sweep 20 m 1..100 auto eps 1e-3 tol 3e-3", CI_MODEL_AUTO, CI_VARY_M, 1, 100, 20, 1);
    pr->p.eps_E = 1e-3;
    pr->o.accuracy = 3e-3;
    pr = sweep("sweep 2 m 21..25 v 601 auto eps 0.009 tol 0.05 (fuzz/slow)", CI_MODEL_AUTO,
               CI_VARY_M, 21, 25, 2, 0);
    pr->p = (ci_params){1, 601, 0, 0, 1, 0.009};
    pr->o.accuracy = 0.05;
    /* region maps */
    pr = regions("regions default box 61 x 25 (the classify map)", 0.01, 1000, 0.03, 30, 0, 1);
    pr = regions("regions default box 61 x 25 alpha 0.05", 0.01, 1000, 0.03, 30, 0, 1);
    pr->rq.alpha = 0.05;
    pr = regions("regions default box 61 x 25, 2 threads", 0.01, 1000, 0.03, 30, 0, 2);
    pr = regions("regions default box 120 x 60 (fuzz/slow)", 0.01, 1000, 0.03, 30, 0, 1);
    pr->rq.grid_m = 120;
    pr->rq.grid_v = 60;
    pr = regions("regions default box tol_m 1e-6", 0.01, 1000, 0.03, 30, 0, 1);
    pr->rq.tol_m = 1e-6;
    pr = regions("regions default box explicit", 0.01, 1000, 0.03, 30, 0, 1);
    pr->rq.solve.integrator = EXPL;
    regions("regions widest box 20 x 20", CI_M_MIN, CI_M_MAX, CI_V_MIN, CI_V_MAX, 20, 1);
    regions("regions widest box 60 x 60, 2 threads", CI_M_MIN, CI_M_MAX, CI_V_MIN, CI_V_MAX, 60, 2);
    regions("regions m 1..100 v 0.1..10 20 x 20", 1, 100, 0.1, 10, 20, 1);
    if (big)
        regions("regions widest box 400 x 400, 2 threads", CI_M_MIN, CI_M_MAX, CI_V_MIN, CI_V_MAX,
                400, 2);
}

/* ---- random requests over the box -------------------------------------- */

static unsigned long long rng_state;

static double urand(void)
{
    rng_state = rng_state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

static double logu(double lo, double hi)
{
    return lo * pow(hi / lo, urand());
}

static void random_probe(probe *pr, int idx)
{
    memset(pr, 0, sizeof *pr);
    ci_options_default(&pr->o);
    pr->threads = 1;
    double u = urand();
    pr->k = u < 0.8 ? K_SOLVE : u < 0.92 ? K_SWEEP : K_REGIONS;
    ci_params p;
    p.m = logu(CI_M_MIN, CI_M_MAX);
    p.v = logu(CI_V_MIN, CI_V_MAX);
    p.e = (urand() < 0.5 ? -1 : 1) * logu(1e-4, CI_E_MAX);
    p.alpha = urand() < 0.6 ? 0.0 : fmin(logu(1e-3, CI_ALPHA_MAX), 0.7 * sqrt(0.5 * p.m));
    p.N = urand() < 0.5 ? 1 : (int)logu(1, CI_N_MAX + 1);
    p.eps_E = urand() < 0.5 ? 0.0 : logu(1e-5, 0.9);
    pr->p = p;
    double mu = urand();
    pr->model = mu < 0.25   ? CI_MODEL_AUTO
                : mu < 0.35 ? CI_MODEL_LINEAR
                : mu < 0.75 ? CI_MODEL_FIRST_ORDER
                            : CI_MODEL_FE;
    if (pr->model == CI_MODEL_FE && p.eps_E == 0.0)
        pr->p.eps_E = logu(1e-5, 0.9);
    pr->o.integrator = (ci_integrator)(int)(urand() * 4);
    if (urand() < 0.4)
        pr->o.tolerance = logu(1e-12, 1e-2);
    if (pr->o.integrator == CI_INT_ADAPTIVE && urand() < 0.5)
        pr->o.tolerance = logu(1e-12, 1e-6);
    pr->o.history = urand() < 0.5 ? 0 : urand() < 0.5 ? 400 : (int)logu(2, CI_HISTORY_MAX);
    pr->o.tau_end = urand() < 0.7 ? 0.0 : logu(1, CI_TAU_END_MAX);
    if (urand() < 0.1) {
        pr->o.c_u = logu(1e-4, 1);
        pr->o.c_f = urand() < 0.5 ? 0.0 : logu(1e-4, 1);
    }
    if (pr->model == CI_MODEL_FE || pr->model == CI_MODEL_AUTO) {
        pr->o.fe_elements = urand() < 0.5 ? 8 : 2 + (int)logu(1, 255);
        if (urand() < 0.3) {
            pr->o.accuracy = logu(1e-4, 0.1);
            if (pr->model == CI_MODEL_FE)
                pr->o.fe_elements = 0;
        }
        pr->o.fe_scene = urand() < 0.1 ? 1 + (int)(urand() * 2) : 0;
        pr->o.fe_scaled_inertia = urand() < 0.1;
        pr->o.fe_geometric = urand() < 0.9;
    }
    pr->o.max_steps =
        urand() < 0.2 ? (long)logu(1e3, (double)CI_STEPS_HARD_MAX) : CI_STEPS_DEFAULT_MAX;
    if (pr->k == K_SWEEP) {
        pr->vary = urand() < 0.5 ? CI_VARY_M : CI_VARY_V;
        double lo = pr->vary == CI_VARY_M ? CI_M_MIN : CI_V_MIN;
        double hi = pr->vary == CI_VARY_M ? CI_M_MAX : CI_V_MAX;
        pr->from = logu(lo, hi);
        pr->to = logu(lo, hi);
        pr->points = (int)logu(1, CI_SWEEP_MAX);
        pr->log = urand() < 0.5;
        pr->threads = 1;
        if (pr->vary == CI_VARY_M && p.alpha > 0.0) /* every point must be valid */
            pr->p.alpha = fmin(p.alpha, 0.7 * sqrt(0.5 * fmin(pr->from, pr->to)));
    }
    if (pr->k == K_REGIONS) {
        ci_regions_req *rq = &pr->rq;
        ci_regions_req_default(rq);
        rq->e = p.e;
        rq->N = p.N;
        double a = logu(CI_M_MIN, CI_M_MAX), b = logu(CI_M_MIN, CI_M_MAX);
        rq->m_lo = fmin(a, b);
        rq->m_hi = fmax(a, b) * 1.01;
        a = logu(CI_V_MIN, CI_V_MAX), b = logu(CI_V_MIN, CI_V_MAX);
        rq->v_lo = fmin(a, b);
        rq->v_hi = fmax(a, b) * 1.01;
        rq->alpha = urand() < 0.6 ? 0.0 : fmin(p.alpha, 0.7 * sqrt(0.5 * rq->m_lo));
        if (urand() < 0.5) {
            rq->grid_m = 4 + (int)logu(1, 397);
            rq->grid_v = 4 + (int)logu(1, 397);
        }
        if (urand() < 0.3)
            rq->tol_m = logu(CI_REGIONS_TOL_M_MIN, CI_REGIONS_TOL_M_MAX);
        if (urand() < 0.3)
            rq->solve.integrator = (ci_integrator)(int)(urand() * 4);
        if (urand() < 0.3)
            rq->solve.tolerance = logu(1e-12, 1e-3);
        rq->threads = 1;
    }
    snprintf(pr->name, sizeof pr->name, "#%d", idx);
}

static void describe(const probe *pr, char *buf, size_t n)
{
    const ci_params *p = &pr->p;
    const ci_options *o = &pr->o;
    if (pr->k == K_REGIONS) {
        const ci_regions_req *rq = &pr->rq;
        snprintf(buf, n,
                 "regions e %.3g alpha %.3g N %d m [%.3g, %.3g] v [%.3g, %.3g] grid %d x %d "
                 "tol_m %.2g %s tol %.2g",
                 rq->e, rq->alpha, rq->N, rq->m_lo, rq->m_hi, rq->v_lo, rq->v_hi, rq->grid_m,
                 rq->grid_v, rq->tol_m, ci_integrator_name(rq->solve.integrator),
                 rq->solve.tolerance);
        return;
    }
    int k = 0;
    if (pr->k == K_SWEEP)
        k = snprintf(buf, n, "sweep %d %s %.3g..%.3g%s ", pr->points,
                     pr->vary == CI_VARY_M ? "m" : "v", pr->from, pr->to, pr->log ? " log" : "");
    snprintf(buf + k, n - (size_t)k,
             "%s m %.3g v %.3g e %.3g alpha %.3g N %d eps %.3g | %s tol %.2g acc %.2g hist %d "
             "tau_end %.3g c %.2g/%.2g fe %d scene %d scaled %d geo %d max_steps %ld",
             ci_model_name(pr->model), p->m, p->v, p->e, p->alpha, p->N, p->eps_E,
             ci_integrator_name(o->integrator), o->tolerance, o->accuracy, o->history, o->tau_end,
             o->c_u, o->c_f, o->fe_elements, o->fe_scene, o->fe_scaled_inertia, o->fe_geometric,
             o->max_steps);
}

static int valid(const probe *pr)
{
    ci_error e;
    if (pr->k == K_REGIONS) {
        ci_params b = {pr->rq.m_lo, pr->rq.v_lo, pr->rq.e, pr->rq.alpha, pr->rq.N, 0.0};
        return ci_params_check(&b, &e) == CI_OK;
    }
    if (ci_params_check(&pr->p, &e) || ci_options_check(&pr->o, &e))
        return 0;
    if (pr->k == K_SWEEP) {
        ci_params q = pr->p;
        if (pr->vary == CI_VARY_M)
            q.m = fmin(pr->from, pr->to);
        else
            q.v = fmin(pr->from, pr->to);
        if (ci_params_check(&q, &e))
            return 0;
    }
    return 1;
}

typedef struct {
    double ratio; /* est / work */
    double wall;  /* est / measured */
    int idx;
    outcome oc;
} rec;

static int cmp_rec(const void *a, const void *b)
{
    double x = ((const rec *)a)->ratio, y = ((const rec *)b)->ratio;
    return (x > y) - (x < y);
}

static int random_mode(int n, unsigned long long seed, double limit)
{
    rng_state = seed;
    rec *rs = calloc((size_t)n, sizeof *rs);
    probe *all = calloc((size_t)n, sizeof *all);
    int got = 0, tries = 0, failed = 0;
    while (got < n && tries < 1000 * n) {
        tries++;
        probe *pr = &all[got];
        random_probe(pr, got);
        if (!valid(pr))
            continue;
        ci_work w;
        estimate(pr, &w);
        if (w.seconds > limit)
            continue;
        outcome oc = measure(pr, 0);
        if (oc.st != CI_OK && !oc.stopped) {
            failed++;
            continue; /* a failed run counts nothing */
        }
        rs[got].oc = oc;
        rs[got].ratio = oc.stopped ? 0.0 : oc.est / oc.work;
        rs[got].wall = oc.est / oc.meas;
        rs[got].idx = got;
        got++;
    }
    qsort(rs, (size_t)got, sizeof *rs, cmp_rec);
    printf("%d random requests estimated at most %g s (%d tried, %d failed and skipped)\n", got,
           limit, tries, failed);
    printf("est/work quantiles: min %.3g  1%% %.3g  10%% %.3g  50%% %.3g  90%% %.3g  99%% %.3g  "
           "max %.3g\n",
           rs[0].ratio, rs[got / 100].ratio, rs[got / 10].ratio, rs[got / 2].ratio,
           rs[got * 9 / 10].ratio, rs[got * 99 / 100].ratio, rs[got - 1].ratio);
    char d[600];
    printf("lowest:\n");
    for (int i = 0; i < got && i < 12; i++) {
        describe(&all[rs[i].idx], d, sizeof d);
        printf("  est/work %7.3g est %9.3g s meas %9.3g s%s  %s\n", rs[i].ratio, rs[i].oc.est,
               rs[i].oc.meas, rs[i].oc.stopped ? " STOPPED" : "", d);
    }
    printf("highest:\n");
    for (int i = got - 1; i >= 0 && i >= got - 12; i--) {
        describe(&all[rs[i].idx], d, sizeof d);
        printf("  est/work %7.3g est %9.3g s meas %9.3g s  %s\n", rs[i].ratio, rs[i].oc.est,
               rs[i].oc.meas, d);
    }
    free(rs);
    free(all);
    return 0;
}

/* ---- the prices: seconds per run and per unit, fitted ------------------- */

typedef struct {
    const char *name;
    ci_model model;
    ci_integrator ig;
} kind_def;

/* The units a kind's runs counted in the meter. */
static double kind_units(const kind_def *kd, const ci_meter *mt)
{
    if (kd->model == CI_MODEL_LINEAR)
        return (double)atomic_load(&mt->lin_steps);
    if (kd->model == CI_MODEL_FE)
        return (double)atomic_load(&mt->fe_elsteps);
    if (kd->ig == CI_INT_ADAPTIVE)
        return (double)atomic_load(&mt->ad_evals);
    return (double)atomic_load(&mt->fo_steps[kd->ig]);
}

/* Times a set of solves of one kind (best of 5 batches each) and fits
   time = a runs + b units by least squares in relative error; prints a, b and, for the safe
   side, the largest time / fit over the scenes. */
static void calibrate_kind(const kind_def *kd)
{
    const double ms[] = {0.01, 1.0, 6.0, 30.0, 300.0, 1e4};
    const double vs[] = {0.1, 1.0, 3.0};
    const double tols[] = {3e-5, 1e-8};
    double sxx = 0, sxy = 0, syy = 0, sxt = 0, syt = 0, rows[64][3];
    int n = 0;
    for (int a = 0; a < 6; a++)
        for (int b = 0; b < 3; b++)
            for (int c = 0; c < 2; c++) {
                probe pr;
                memset(&pr, 0, sizeof pr);
                pr.k = K_SOLVE;
                pr.model = kd->model;
                ci_options_default(&pr.o);
                pr.o.history = 0;
                pr.o.integrator = kd->ig;
                if (kd->model == CI_MODEL_FE) { /* fewer, cheaper scenes */
                    if (b != 1 || a > 4)
                        continue;
                    pr.p = (ci_params){ms[a], 1.0, 0.01, 0.0, c ? 4 : 1, 1e-3};
                    pr.o.fe_elements = 4 << a % 3;
                } else {
                    pr.p = (ci_params){ms[a], vs[b], 0.01, 0.0, 1, 0.0};
                    pr.o.tolerance = tols[c];
                }
                ci_meter mt;
                ci_meter_reset(&mt);
                if (run_once(&pr, &mt, NULL) != CI_OK)
                    continue;
                double runs = (double)atomic_load(&mt.runs), units = kind_units(kd, &mt);
                double t1 = now_s();
                run_once(&pr, NULL, NULL);
                double one = now_s() - t1, best = HUGE_VAL;
                int reps = (int)fmin(1e4, fmax(1.0, 0.02 / fmax(one, 1e-7)));
                for (int k = 0; k < 5; k++) {
                    double t0 = now_s();
                    for (int r = 0; r < reps; r++)
                        run_once(&pr, NULL, NULL);
                    best = fmin(best, (now_s() - t0) / reps);
                }
                rows[n][0] = runs;
                rows[n][1] = units;
                rows[n][2] = best;
                /* relative errors: each scene weighs the same */
                double wgt = 1.0 / (best * best);
                sxx += wgt * runs * runs, sxy += wgt * runs * units, syy += wgt * units * units;
                sxt += wgt * runs * best, syt += wgt * units * best;
                n++;
            }
    double det = sxx * syy - sxy * sxy;
    double a = (sxt * syy - syt * sxy) / det, b = (syt * sxx - sxt * sxy) / det;
    double worst = 0.0;
    for (int i = 0; i < n; i++)
        worst = fmax(worst, rows[i][2] / (a * rows[i][0] + b * rows[i][1]));
    printf("%-10s %3d scenes: %8.3g us per run + %8.3g ns per unit; worst time/fit %.2f\n",
           kd->name, n, a * 1e6, b * 1e9, worst);
}

static void calibrate(void)
{
    const kind_def kinds[] = {
        {"rk4", CI_MODEL_FIRST_ORDER, CI_INT_RK4},
        {"explicit", CI_MODEL_FIRST_ORDER, CI_INT_EXPLICIT},
        {"paper", CI_MODEL_FIRST_ORDER, CI_INT_PAPER},
        {"adaptive", CI_MODEL_FIRST_ORDER, CI_INT_ADAPTIVE},
        {"linear", CI_MODEL_LINEAR, CI_INT_RK4},
        {"fe", CI_MODEL_FE, CI_INT_RK4},
    };
    printf("units: steps (rk4, explicit, paper, linear scan), right-hand side evaluations "
           "(adaptive), element-steps (fe)\n");
    for (size_t i = 0; i < sizeof kinds / sizeof kinds[0]; i++)
        calibrate_kind(&kinds[i]);
}

int main(int argc, char **argv)
{
    gsl_set_error_handler_off();
    if (argc > 1 && strcmp(argv[1], "calibrate") == 0) {
        calibrate();
        return 0;
    }
    if (argc > 1 && strcmp(argv[1], "random") == 0) {
        int n = argc > 2 ? atoi(argv[2]) : 1000;
        unsigned long long seed = argc > 3 ? strtoull(argv[3], NULL, 10) : 1;
        double limit = argc > 4 ? atof(argv[4]) : 0.3;
        return random_mode(n, seed, limit);
    }
    probe_set(argc > 1 && strcmp(argv[1], "big") == 0);
    printf("%-54s %9s %9s %8s %9s %8s %9s %8s\n", "request", "est s", "wall s", "est/wall", "cpu s",
           "est1/cpu", "work s", "est/work");
    for (int i = 0; i < n_probes; i++) {
        outcome oc = measure(&probes[i], 1);
        if (oc.st != CI_OK && !oc.stopped) {
            printf("%-54.54s %9.3g failed: %s\n", probes[i].name, oc.est, ci_status_name(oc.st));
            continue;
        }
        printf("%-54.54s %9.3g %9.3g %8.2f %9.3g %8.2f %9.3g %8.2f%s\n", probes[i].name, oc.est,
               oc.meas, oc.est / oc.meas, oc.cpu, oc.est1 / oc.cpu, oc.work, oc.est1 / oc.work,
               oc.stopped ? "  stopped" : "");
        fflush(stdout);
    }
    free(probes);
    return 0;
}
