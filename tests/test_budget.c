/*
 * test_budget.c - the work budget: the cancel flag stops every long loop of
 * the core quickly (fe, rk4, explicit, paper, adaptive, linear, the free
 * flight's scan, sweep, region map), and the estimate before any work
 * refuses the 10-hour finite element request and the other known runaways
 * while it admits every api/examples request and the benchmark scenes; it
 * covers the work a computation does (in the core's own units, over random
 * requests) and is near it on the probes; classify's direct solve is
 * budgeted.
 */
#include <criterion/criterion.h>

#include <dirent.h>
#include <limits.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "analysis.h"
#include "batch.h"
#include "core_int.h"
#include "fo_free.h"
#include "handler.h"
#include "colimpact/regions.h"
#include "colimpact/sweep.h"
#include "test_proc.h"
#include "testutil.h"

#define CANCEL_AFTER_S 0.05 /* the canceller's wait */
#define STOP_WITHIN_S  0.1  /* from the flag to the return */

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

TestSuite(budget, .init = tu_setup);

/* ---- cancellation --------------------------------------------------------- */

typedef struct {
    atomic_int flag;
    double set_at; /* when the flag was set */
} canceller;

static void *cancel_later(void *arg)
{
    canceller *c = arg;
    struct timespec w = {0, (long)(CANCEL_AFTER_S * 1e9)};
    nanosleep(&w, NULL);
    c->set_at = now_s();
    atomic_store(&c->flag, 1);
    return NULL;
}

typedef ci_status (*run_fn)(const atomic_int *cancel, void *ctx);

/* Runs f with a flag set after CANCEL_AFTER_S: it must return CI_ECANCELLED
   within STOP_WITHIN_S of the flag (so it must also have run that long). */
static void expect_cancelled(const char *what, run_fn f, void *ctx)
{
    canceller c;
    atomic_init(&c.flag, 0);
    c.set_at = 0.0;
    pthread_t t;
    cr_assert_eq(pthread_create(&t, NULL, cancel_later, &c), 0);
    ci_status st = f(&c.flag, ctx);
    double back = now_s();
    pthread_join(t, NULL);
    cr_assert_eq(st, CI_ECANCELLED, "%s: status %s, not cancelled (finished before the flag?)",
                 what, ci_status_name(st));
    cr_assert_gt(c.set_at, 0.0);
    cr_assert_lt(back - c.set_at, STOP_WITHIN_S, "%s: stopped %.3f s after the flag", what,
                 back - c.set_at);
}

typedef struct {
    ci_model model;
    ci_params p;
    ci_options o;
} solve_case;

static ci_status run_solve(const atomic_int *cancel, void *ctx)
{
    solve_case *sc = ctx;
    sc->o.cancel = cancel;
    ci_result r;
    ci_error e;
    ci_status st = ci_solve(sc->model, &sc->p, &sc->o, &r, &e);
    if (st == CI_OK)
        ci_result_free(&r);
    else if (st == CI_ECANCELLED)
        cr_expect_str_eq(e.field, "options.max_seconds");
    return st;
}

/* A first-order solve at a fixed tiny step: the contact alone needs more
   than CI_STEPS_HARD_MAX steps (2.6 s explicit, 3.4 s rk4 to that limit),
   far longer than CANCEL_AFTER_S.  (At 1e-5 the run is over in 0.1 s: the
   proven separation is flown in closed form, whatever tau_end.) */
static solve_case fo_long(ci_integrator integ)
{
    solve_case sc = {CI_MODEL_FIRST_ORDER, {6.0, 1.0, 0.01, 0.0, 1, 0.0}, {0}};
    ci_options_default(&sc.o);
    sc.o.integrator = integ;
    sc.o.history = 0;
    sc.o.step = 1e-7;
    sc.o.tau_end = 100.0;
    sc.o.max_steps = CI_STEPS_HARD_MAX;
    return sc;
}

Test(budget, cancel_fe)
{
    solve_case sc = {CI_MODEL_FE, {6.0, 1.0, 0.01, 0.0, 100, 1e-3}, {0}};
    ci_options_default(&sc.o);
    sc.o.history = 0;
    sc.o.fe_elements = 8; /* 800 elements, ~1.7 s */
    expect_cancelled("fe", run_solve, &sc);
}

Test(budget, cancel_fe_drop)
{
    solve_case sc = {CI_MODEL_FE, {6.0, 1.0, 0.01, 0.0, 100, 1e-3}, {0}};
    ci_options_default(&sc.o);
    sc.o.history = 0;
    sc.o.fe_elements = 8;
    sc.o.fe_scene = 1;
    sc.o.tau_end = 1000.0;
    expect_cancelled("fe drop test", run_solve, &sc);
}

Test(budget, cancel_rk4)
{
    solve_case sc = fo_long(CI_INT_RK4);
    expect_cancelled("rk4", run_solve, &sc);
}

Test(budget, cancel_explicit)
{
    solve_case sc = fo_long(CI_INT_EXPLICIT);
    expect_cancelled("explicit", run_solve, &sc);
}

Test(budget, cancel_paper)
{
    solve_case sc = fo_long(CI_INT_PAPER);
    sc.o.step = 0.0; /* the paper's own step */
    sc.o.tau_end = 1e5;
    expect_cancelled("paper", run_solve, &sc);
}

Test(budget, cancel_adaptive)
{
    solve_case sc = fo_long(CI_INT_ADAPTIVE);
    sc.o.step = 0.0;
    sc.o.tolerance = 1e-12;
    sc.o.tau_end = CI_TAU_END_MAX;
    expect_cancelled("adaptive", run_solve, &sc);
}

Test(budget, cancel_auto)
{
    /* auto at a tight tolerance goes on to finite elements at 64 el/bay */
    solve_case sc = {CI_MODEL_AUTO, {6.0, 1.0, 0.01, 0.0, 20, 1e-3}, {0}};
    ci_options_default(&sc.o);
    sc.o.history = 0;
    sc.o.accuracy = 1e-8;
    expect_cancelled("auto", run_solve, &sc);
}

typedef struct {
    double *values;
    int n;
    ci_sweep_point *out;
} sweep_case;

static ci_status run_sweep(const atomic_int *cancel, void *ctx)
{
    sweep_case *sc = ctx;
    ci_params base = {1.0, 1.0, 0.01, 0.0, 1, 0.0};
    ci_options o;
    ci_options_default(&o);
    o.integrator = CI_INT_EXPLICIT;
    o.tolerance = 1e-10;
    o.cancel = cancel;
    ci_error e;
    return ci_sweep(
        &(ci_sweep_req){CI_MODEL_FIRST_ORDER, &base, &o, CI_VARY_M, sc->values, sc->n, 2}, sc->out,
        &e);
}

Test(budget, cancel_sweep)
{
    sweep_case sc = {malloc(CI_SWEEP_MAX * sizeof(double)), CI_SWEEP_MAX,
                     malloc(CI_SWEEP_MAX * sizeof(ci_sweep_point))};
    cr_assert(sc.values && sc.out);
    for (int i = 0; i < sc.n; i++)
        sc.values[i] = 100.0 + i;
    expect_cancelled("sweep", run_sweep, &sc);
    int cancelled = 0;
    for (int i = 0; i < sc.n; i++)
        cancelled += sc.out[i].status == CI_ECANCELLED;
    cr_expect_gt(cancelled, 0, "no point was left unsolved");
    free(sc.values);
    free(sc.out);
}

static ci_status run_regions(const atomic_int *cancel, void *ctx)
{
    (void)ctx;
    ci_regions_req rq;
    ci_regions_req_default(&rq);
    rq.m_lo = CI_M_MIN;
    rq.m_hi = CI_M_MAX;
    rq.v_lo = CI_V_MIN;
    rq.v_hi = CI_V_MAX;
    rq.grid_m = rq.grid_v = CI_REGIONS_GRID_MAX;
    rq.threads = 2;
    rq.solve.cancel = cancel;
    ci_regions r;
    ci_error e;
    ci_status st = ci_regions_compute(&rq, &r, &e);
    if (st == CI_OK)
        ci_regions_free(&r);
    return st;
}

Test(budget, cancel_regions)
{
    expect_cancelled("regions", run_regions, NULL);
}

/* The closed-form free flight (fo_free.c) scans ahead for the next
   contact: on a grazing orbit (the wall end coming back to the wall every
   flexural half period, the mass leaving at 1e-12) it steps 0.01 v at a
   time, for as long as the flight lasts.  Called directly: no solve leaves
   the wall this slowly, but the loop must read the flag. */
typedef struct {
    ci_params p;
    ci_options o;
    long steps;
    int back;
} fly_case;

static ci_status run_fly(const atomic_int *cancel, void *ctx)
{
    fly_case *fc = ctx;
    fc->o.cancel = cancel;
    fo_sys sy;
    fo_sys_init(&sy, &fc->p, &fc->o);
    ci_result res;
    rec_state rec;
    ci_error e;
    cr_assert_eq(rec_init(&rec, &res, &fc->p, &fc->o, 0.0, &e), CI_OK);
    double tau = 0.0;
    fo_state x = {0.0, 0.0, 1e-12, 1000.0}; /* at the wall, f swinging through 0 */
    fc->steps = 0;
    fc->back = fo_free_fly(&sy, &rec, &fc->o, &tau, &x, 1e12, &fc->steps);
    ci_result_free(&res);
    return fc->back == FO_FLY_CANCELLED ? CI_ECANCELLED : CI_OK;
}

static fly_case fly_grazing(void)
{
    fly_case fc = {{1.0, 1e-3, 0.0, 0.0, 1, 0.0}, {0}, 0, 0};
    ci_options_default(&fc.o);
    fc.o.history = 0;
    fc.o.max_steps = LONG_MAX; /* the flag alone stops it */
    return fc;
}

Test(budget, cancel_free_flight)
{
    fly_case fc = fly_grazing();
    expect_cancelled("free flight", run_fly, &fc);
    cr_expect_gt(fc.steps, 1000, "the flight was not under way: %ld steps", fc.steps);
}

Test(budget, max_steps_in_free_flight)
{
    /* the scan's steps are the solve's: max_steps bounds them too */
    fly_case fc = fly_grazing();
    fc.o.max_steps = 100000;
    run_fly(NULL, &fc);
    cr_expect_eq(fc.back, FO_FLY_MAX_STEPS);
    cr_expect_eq(fc.steps, 100000);
}

Test(budget, no_flag_no_change)
{
    /* a flag that stays 0 changes nothing */
    atomic_int zero;
    atomic_init(&zero, 0);
    ci_params p = {6.0, 1.0, 0.01, 0.0, 1, 1e-3};
    ci_options o;
    ci_options_default(&o);
    o.history = 0;
    ci_result a, b;
    ci_error e;
    cr_assert_eq(ci_solve(CI_MODEL_FIRST_ORDER, &p, &o, &a, &e), CI_OK);
    o.cancel = &zero;
    cr_assert_eq(ci_solve(CI_MODEL_FIRST_ORDER, &p, &o, &b, &e), CI_OK);
    cr_expect_eq(a.cr_raw, b.cr_raw);
    cr_expect_eq(a.steps, b.steps);
    ci_result_free(&a);
    ci_result_free(&b);
}

/* ---- the estimate --------------------------------------------------------- */

#define BUDGET_S 30.0 /* the server's default */

Test(budget, refuses_the_10_hour_request)
{
    ci_params p = {6.0, 1.0, 0.01, 0.0, 1000, 1e-3};
    ci_options o;
    ci_options_default(&o);
    o.fe_elements = 256;
    o.history = 0;
    double t0 = now_s();
    ci_work w;
    ci_estimate_work(CI_MODEL_FE, &p, &o, &w);
    ci_error e;
    ci_status st = ci_work_check(&w, BUDGET_S, &e);
    double dt = now_s() - t0;
    cr_assert_eq(st, CI_ELIMIT);
    cr_expect_str_eq(e.field, "options.fe_elements");
    cr_expect(strstr(e.message, "256000 elements") != NULL, "%s", e.message);
    cr_expect(strstr(e.message, "30 s") != NULL, "%s", e.message);
    cr_expect_gt(w.seconds, 3600.0, "the estimate %.3g s is not hours", w.seconds);
    cr_expect_lt(dt, 0.1);
    /* at the default mesh the bays drive it */
    o.fe_elements = 8;
    ci_estimate_work(CI_MODEL_FE, &p, &o, &w);
    cr_expect_str_eq(w.field, "params.N");
}

Test(budget, refuses_the_other_runaways)
{
    ci_work w;
    ci_error e;
    /* auto at tolerance 1e-8 with N = 1000 */
    ci_params p = {6.0, 1.0, 0.01, 0.0, 1000, 1e-3};
    ci_options o;
    ci_options_default(&o);
    o.history = 0;
    o.accuracy = 1e-8;
    ci_estimate_work(CI_MODEL_AUTO, &p, &o, &w);
    cr_expect_eq(ci_work_check(&w, BUDGET_S, &e), CI_ELIMIT, "auto 1e-8: %.3g s", w.seconds);
    cr_expect_str_eq(e.field, "options.tolerance");
    /* a 10,000-point auto sweep with eps_E at 1e-8 */
    static double vals[CI_SWEEP_MAX];
    for (int i = 0; i < CI_SWEEP_MAX; i++)
        vals[i] = 1.0 + i * 0.01;
    ci_params b = {1.0, 1.0, 0.01, 0.0, 1, 1e-3};
    ci_sweep_estimate(&(ci_sweep_req){CI_MODEL_AUTO, &b, &o, CI_VARY_M, vals, CI_SWEEP_MAX, 1}, &w);
    cr_expect_eq(ci_work_check(&w, BUDGET_S, &e), CI_ELIMIT, "sweep: %.3g s", w.seconds);
    cr_expect_str_eq(e.field, "points");
    /* the widest box at 400 x 400 with tol_m 1e-6 */
    ci_regions_req rq;
    ci_regions_req_default(&rq);
    rq.m_lo = CI_M_MIN;
    rq.m_hi = CI_M_MAX;
    rq.v_lo = CI_V_MIN;
    rq.v_hi = CI_V_MAX;
    rq.grid_m = rq.grid_v = CI_REGIONS_GRID_MAX;
    rq.tol_m = 1e-6;
    rq.threads = 2;
    ci_regions_estimate(&rq, &w);
    cr_expect_eq(ci_work_check(&w, BUDGET_S, &e), CI_ELIMIT, "regions: %.3g s", w.seconds);
    cr_expect_str_eq(e.field, "grid");
    /* no limit: nothing refused */
    cr_expect_eq(ci_work_check(&w, 0.0, &e), CI_OK);
}

Test(budget, admits_the_benchmark_scenes)
{
    ci_work w;
    ci_error e;
    ci_params p = {6.0, 1.0, 0.01, 0.0, 1, 1e-3};
    ci_options o;
    ci_options_default(&o);
    const int ne[] = {8, 16, 32, 64, 256};
    for (int i = 0; i < 5; i++) { /* bench_fe and beyond */
        o.fe_elements = ne[i];
        ci_estimate_work(CI_MODEL_FE, &p, &o, &w);
        cr_expect_eq(ci_work_check(&w, BUDGET_S, &e), CI_OK, "fe %d el/bay: %s", ne[i], e.message);
    }
    /* bench_solve: every integrator over its grid of scenes */
    const double ms[] = {0.01, 1, 100, 1e4}, vs[] = {0.01, 1, 30};
    const ci_integrator ig[] = {CI_INT_RK4, CI_INT_EXPLICIT, CI_INT_PAPER, CI_INT_ADAPTIVE};
    const double tols[] = {3e-5, 1e-8, 1e-12};
    for (int a = 0; a < 4; a++)
        for (int b = 0; b < 3; b++)
            for (int c = 0; c < 4; c++)
                for (int d = 0; d < 3; d++) {
                    ci_params q = {ms[a], vs[b], 0.01, 0.0, 1, 0.0};
                    ci_options_default(&o);
                    o.integrator = ig[c];
                    o.tolerance = tols[d];
                    ci_estimate_work(CI_MODEL_FIRST_ORDER, &q, &o, &w);
                    cr_expect_eq(ci_work_check(&w, BUDGET_S, &e), CI_OK, "%s", e.message);
                    ci_estimate_work(CI_MODEL_AUTO, &q, &o, &w);
                    cr_expect_eq(ci_work_check(&w, BUDGET_S, &e), CI_OK, "%s", e.message);
                }
    /* bench_regions: the default box and grid, one thread */
    ci_regions_req rq;
    ci_regions_req_default(&rq);
    ci_regions_estimate(&rq, &w);
    cr_expect_eq(ci_work_check(&w, BUDGET_S, &e), CI_OK, "%s", e.message);
    /* bench_sweep: 200 points of m at 1e-8, explicit */
    static double vals[200];
    for (int i = 0; i < 200; i++)
        vals[i] = 0.01 * pow(1e5, i / 199.0);
    ci_params b = {1.0, 1.0, 0.01, 0.0, 1, 0.0};
    ci_options_default(&o);
    o.integrator = CI_INT_EXPLICIT;
    o.tolerance = 1e-8;
    ci_sweep_estimate(&(ci_sweep_req){CI_MODEL_FIRST_ORDER, &b, &o, CI_VARY_M, vals, 200, 1}, &w);
    cr_expect_eq(ci_work_check(&w, BUDGET_S, &e), CI_OK, "%s", e.message);
}

/* Every api/examples request through its handler under the server's
   default budget, with the flag already set: a request the estimate admits
   is cancelled at once (503), one it refuses answers 422 limit_exceeded. */
Test(budget, admits_every_example)
{
    char dir[4096];
    tp_path(dir, sizeof dir, "api/examples");
    DIR *d = opendir(dir);
    cr_assert_not_null(d, "cannot open %s", dir);
    struct dirent *de;
    int n = 0;
    while ((de = readdir(d)) != NULL) {
        const char *name = de->d_name;
        if (!strstr(name, ".json") || strstr(name, ".jsonl"))
            continue;
        char path[4096 + 256];
        snprintf(path, sizeof path, "%s/%s", dir, name);
        char *t = tp_read_file(path, NULL);
        cr_assert_not_null(t, "cannot read %s", path);
        hd_budget b;
        memset(&b, 0, sizeof b);
        b.max_seconds = BUDGET_S;
        atomic_init(&b.cancel, 1);
        atomic_init(&b.deadline_us, 0);
        hd_budget_bind(&b);
        hd_reply rep = {0, NULL, NULL};
        int svg = 0;
        if (strncmp(name, "sweep", 5) == 0)
            hd_sweep_as(t, strlen(t), 1, HD_ACCEPT_JSON, &rep);
        else if (strncmp(name, "regions", 7) == 0)
            hd_regions(t, strlen(t), 2, NULL, &rep, NULL, &svg);
        else if (strncmp(name, "batch", 5) == 0)
            hd_batch(t, strlen(t), NULL, &rep, NULL, NULL);
        else if (strncmp(name, "boundary", 8) == 0)
            hd_boundary(t, strlen(t), 2, NULL, &rep, NULL);
        else if (strncmp(name, "design", 6) == 0)
            hd_design(t, strlen(t), 2, NULL, &rep, NULL);
        else
            hd_solve_as(t, strlen(t), NULL, HD_ACCEPT_JSON, &rep, NULL);
        hd_budget_bind(NULL);
        cr_assert_not_null(rep.body);
        cr_expect(strstr(rep.body, "limit_exceeded") == NULL, "%s refused: %s", name, rep.body);
        if (strncmp(name, "batch", 5) != 0) {
            cr_expect_eq(rep.http_status, 503, "%s: %d %s", name, rep.http_status, rep.body);
            cr_expect(strstr(rep.body, "deadline_exceeded") != NULL, "%s: %s", name, rep.body);
        }
        free(rep.body);
        free(t);
        n++;
    }
    closedir(d);
    cr_expect_geq(n, 10, "only %d examples", n);
}

/* classify: a point outside the mapped box is solved directly, through the
   budget like any solve: cancelled by the bound budget's flag (503), and
   refused when its estimate is over the limit (422). */
Test(budget, classify_solve_is_budgeted)
{
    const char *q[5] = {"5000", "2", "0.01", NULL, NULL}; /* m past the box's 1000 */
    hd_budget b;
    memset(&b, 0, sizeof b);
    b.max_seconds = BUDGET_S;
    atomic_init(&b.cancel, 1);
    atomic_init(&b.deadline_us, 0);
    hd_budget_bind(&b);
    hd_reply rep = {0, NULL, NULL};
    hd_classify(q, 1, NULL, &rep, NULL);
    hd_budget_bind(NULL);
    cr_assert_not_null(rep.body);
    cr_expect_eq(rep.http_status, 503, "%d %s", rep.http_status, rep.body);
    cr_expect(strstr(rep.body, "deadline_exceeded") != NULL, "%s", rep.body);
    free(rep.body);
    /* a limit below the solve's estimate: refused before any work */
    ci_params p = {5000.0, 2.0, 0.01, 0.0, 1, 0.0};
    ci_options o;
    ci_options_default(&o);
    o.history = 0;
    o.cr_only = 1;
    o.integrator = CI_INT_ADAPTIVE;
    o.tolerance = 1e-10;
    ci_work w;
    ci_estimate_work(CI_MODEL_FIRST_ORDER, &p, &o, &w);
    memset(&b, 0, sizeof b);
    b.max_seconds = 0.5 * w.seconds;
    atomic_init(&b.cancel, 0);
    atomic_init(&b.deadline_us, 0);
    hd_budget_bind(&b);
    hd_classify(q, 1, NULL, &rep, NULL);
    hd_budget_bind(NULL);
    cr_assert_not_null(rep.body);
    cr_expect_eq(rep.http_status, 422, "%d %s", rep.http_status, rep.body);
    cr_expect(strstr(rep.body, "limit_exceeded") != NULL, "%s", rep.body);
    free(rep.body);
    /* without a budget (the command line) it is answered */
    hd_classify(q, 1, NULL, &rep, NULL);
    cr_expect_eq(rep.http_status, 200, "%d %s", rep.http_status, rep.body);
    cr_expect(strstr(rep.body, "\"method\":\"solved\"") != NULL, "%s", rep.body);
    free(rep.body);
}

Test(budget, request_asks_for_less)
{
    /* options.max_seconds below the estimate: refused, naming the product */
    const char req[] = "{\"model\":\"fe\",\"params\":{\"m\":6,\"v\":1,\"e\":0.01,\"eps_E\":0.001,"
                       "\"N\":100},\"options\":{\"fe_elements\":8,\"history\":0,"
                       "\"max_seconds\":0.01}}";
    hd_reply rep = {0, NULL, NULL};
    hd_solve_as(req, strlen(req), NULL, HD_ACCEPT_JSON, &rep, NULL); /* no budget bound */
    cr_assert_eq(rep.http_status, 422, "%s", rep.body);
    cr_expect(strstr(rep.body, "\"limit_exceeded\"") && strstr(rep.body, "\"params.N\""), "%s",
              rep.body);
    free(rep.body);
    /* out of range */
    const char bad[] = "{\"model\":\"linear\",\"params\":{\"m\":6,\"v\":1},\"options\":"
                       "{\"max_seconds\":-1}}";
    hd_solve_as(bad, strlen(bad), NULL, HD_ACCEPT_JSON, &rep, NULL);
    cr_expect_eq(rep.http_status, 400, "%s", rep.body);
    cr_expect(strstr(rep.body, "options.max_seconds") != NULL, "%s", rep.body);
    free(rep.body);
}

/* A batch's items share one budget: under 2.5 times an item's estimate
   (about 3 s each), two items are admitted (and cancelled at once by the
   set flag), the third is refused naming the items; a cheap fourth still
   fits (admitted, then cancelled like the others: the flag is set). */
Test(budget, batch_items_share_the_budget)
{
    ci_params ip = {6.0, 1.0, 0.01, 0.0, 100, 1e-3};
    ci_options io;
    ci_options_default(&io);
    io.fe_elements = 8;
    io.history = 0;
    ci_work iw;
    ci_estimate_work(CI_MODEL_FE, &ip, &io, &iw);
    cr_assert_gt(iw.seconds, 0.5, "the item is not long: %.3g s", iw.seconds);
    const char item[] = "{\"model\":\"fe\",\"params\":{\"m\":6,\"v\":1,\"e\":0.01,\"eps_E\":0.001,"
                        "\"N\":100},\"options\":{\"fe_elements\":8,\"history\":0}}";
    const char cheap[] = "{\"model\":\"linear\",\"params\":{\"m\":6,\"v\":1},\"options\":"
                         "{\"history\":0}}";
    char body[2048];
    snprintf(body, sizeof body, "{\"requests\":[%s,%s,%s,%s]}", item, item, item, cheap);
    hd_budget b;
    memset(&b, 0, sizeof b);
    b.max_seconds = 2.5 * iw.seconds;
    atomic_init(&b.cancel, 1);
    atomic_init(&b.deadline_us, 0);
    hd_budget_bind(&b);
    hd_reply rep = {0, NULL, NULL};
    hd_batch(body, strlen(body), NULL, &rep, NULL, NULL);
    hd_budget_bind(NULL);
    cr_assert_eq(rep.http_status, 200, "%s", rep.body);
    const char *p = rep.body;
    const char *want[4] = {"deadline_exceeded", "deadline_exceeded", "limit_exceeded",
                           "deadline_exceeded"};
    for (int k = 0; k < 4; k++) {
        const char *at = strstr(p, want[k]);
        cr_assert_not_null(at, "item %d: no %s in %s", k, want[k], rep.body);
        p = at + 1;
    }
    cr_expect(strstr(rep.body, "\"field\":\"items\"") != NULL, "%s", rep.body);
    free(rep.body);
}

/* ---- the estimate against the work done ------------------------------------
 * In units of work, not wall time: the core counts what a computation did
 * (ci_options.meter: steps, element-steps, adaptive evaluations, runs) and
 * ci_meter_seconds prices the counts as the estimate prices its own, so
 * estimate >= metered is deterministic whatever the machine's load.  (The
 * prices themselves are bench_estimate calibrate's.) */

typedef enum { RQ_SOLVE, RQ_SWEEP, RQ_REGIONS } rq_kind;

typedef struct {
    rq_kind k;
    ci_model model;
    ci_params p;
    ci_options o;
    ci_vary vary;
    double values[16];
    int n;
    ci_regions_req rq;
    char what[200];
} work_req;

static void work_estimate(const work_req *r, ci_work *w)
{
    if (r->k == RQ_SOLVE)
        ci_estimate_work(r->model, &r->p, &r->o, w);
    else if (r->k == RQ_SWEEP)
        ci_sweep_estimate(&(ci_sweep_req){r->model, &r->p, &r->o, r->vary, r->values, r->n, 1}, w);
    else
        ci_regions_estimate(&r->rq, w);
}

/* Runs r with a meter and the cancel flag; the status (a failed run still
   counts its work). */
static ci_status work_run(const work_req *r, ci_meter *mt, const atomic_int *cancel)
{
    ci_error e;
    if (r->k == RQ_SOLVE) {
        ci_options o = r->o;
        o.meter = mt;
        o.cancel = cancel;
        ci_result res;
        ci_status st = ci_solve(r->model, &r->p, &o, &res, &e);
        if (st == CI_OK)
            ci_result_free(&res);
        return st;
    }
    if (r->k == RQ_SWEEP) {
        ci_options o = r->o;
        o.meter = mt;
        o.cancel = cancel;
        ci_sweep_point out[16];
        return ci_sweep(&(ci_sweep_req){r->model, &r->p, &o, r->vary, r->values, r->n, 1}, out, &e);
    }
    ci_regions_req rq = r->rq;
    rq.solve.meter = mt;
    rq.solve.cancel = cancel;
    ci_regions reg;
    ci_status st = ci_regions_compute(&rq, &reg, &e);
    if (st == CI_OK)
        ci_regions_free(&reg);
    return st;
}

/* A watchdog that sets the flag after `after` seconds unless told to stop. */
typedef struct {
    atomic_int flag, done;
    double after;
} work_watch;

static void *work_watch_run(void *arg)
{
    work_watch *w = arg;
    double t0 = now_s();
    while (!atomic_load(&w->done)) {
        if (now_s() - t0 > w->after) {
            atomic_store(&w->flag, 1);
            return NULL;
        }
        struct timespec ts = {0, 2000000};
        nanosleep(&ts, NULL);
    }
    return NULL;
}

/* est / metered for r; 0 when the run had to be stopped (the estimate low
   by more than 50 x: the watchdog's margin, loose for a loaded machine). */
static double work_ratio(const work_req *r, ci_work *w)
{
    work_estimate(r, w);
    ci_meter mt;
    ci_meter_reset(&mt);
    work_watch wd;
    atomic_init(&wd.flag, 0);
    atomic_init(&wd.done, 0);
    wd.after = 1.0 + 50.0 * w->seconds;
    pthread_t t;
    cr_assert_eq(pthread_create(&t, NULL, work_watch_run, &wd), 0);
    ci_status st = work_run(r, &mt, &wd.flag);
    atomic_store(&wd.done, 1);
    pthread_join(t, NULL);
    if (st == CI_ECANCELLED && atomic_load(&wd.flag))
        return 0.0;
    return w->seconds / ci_meter_seconds(&mt);
}

static unsigned long long work_rng;

static double work_u(void)
{
    work_rng = work_rng * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(work_rng >> 11) * (1.0 / 9007199254740992.0);
}

static double work_logu(double lo, double hi)
{
    return lo * pow(hi / lo, work_u());
}

/* A request from the practical box: m [0.01, 1e4], v [0.01, 30], |e| up to
   1, alpha up to 0.1 (alpha^2 / m <= 0.01, the model's own validity), any
   integrator, tolerance, tau_end up to 1e4, history, damping; finite
   elements up to 64 elements (eps_E 1e-4 .. 0.02, the drop tests, to a
   tolerance); auto with and without eps_E; sweeps of up to 16 points and
   maps of up to 10 x 10 nodes over part of the box. */
static void work_random(work_req *r)
{
    memset(r, 0, sizeof *r);
    ci_options_default(&r->o);
    ci_params *p = &r->p;
    p->m = work_logu(1e-2, 1e4);
    p->v = work_logu(1e-2, 30.0);
    p->e = (work_u() < 0.5 ? -1.0 : 1.0) * work_logu(1e-4, 1.0);
    p->alpha = work_u() < 0.6 ? 0.0 : fmin(work_logu(1e-3, 0.1), 0.1 * sqrt(p->m));
    p->N = work_u() < 0.6 ? 1 : 1 + (int)(work_u() * 8);
    p->eps_E = work_u() < 0.5 ? 0.0 : work_logu(1e-4, 0.02);
    double u = work_u();
    r->k = u < 0.85 ? RQ_SOLVE : u < 0.93 ? RQ_SWEEP : RQ_REGIONS;
    u = work_u();
    r->model = u < 0.45   ? CI_MODEL_FIRST_ORDER
               : u < 0.55 ? CI_MODEL_LINEAR
               : u < 0.75 ? CI_MODEL_FE
                          : CI_MODEL_AUTO;
    ci_options *o = &r->o;
    o->integrator = (ci_integrator)(int)(work_u() * 4);
    if (work_u() < 0.5)
        o->tolerance =
            o->integrator == CI_INT_ADAPTIVE ? work_logu(1e-11, 1e-6) : work_logu(1e-10, 1e-3);
    o->history = work_u() < 0.5 ? 0 : work_u() < 0.5 ? 400 : (int)work_logu(2, 5000);
    o->tau_end = work_u() < 0.75 ? 0.0 : work_logu(1.0, 1e4);
    if (work_u() < 0.1)
        o->c_u = work_logu(1e-4, 0.1);
    if (r->model == CI_MODEL_FE || r->model == CI_MODEL_AUTO) {
        if (r->model == CI_MODEL_FE && p->eps_E == 0.0)
            p->eps_E = work_logu(1e-4, 0.02);
        o->fe_elements = 2 + (int)(work_u() * 15);
        while (o->fe_elements * p->N > 64)
            p->N--;
        o->fe_scene = work_u() < 0.15 ? 1 + (int)(work_u() * 2) : 0;
        if (work_u() < 0.25) {
            o->accuracy = work_logu(3e-3, 0.05);
            if (r->model == CI_MODEL_FE)
                o->fe_elements = 0;
        }
    }
    if (r->k == RQ_SWEEP) {
        o->history = 0;
        r->vary = work_u() < 0.5 ? CI_VARY_M : CI_VARY_V;
        r->n = 1 + (int)(work_u() * 16);
        double lo = r->vary == CI_VARY_M ? work_logu(1e-2, 1e4) : work_logu(1e-2, 30.0);
        for (int i = 0; i < r->n; i++)
            r->values[i] = lo * (1.0 + 0.3 * i);
        if (r->vary == CI_VARY_M && p->alpha > 0.1 * sqrt(lo))
            p->alpha = 0.1 * sqrt(lo);
    }
    if (r->k == RQ_REGIONS) {
        ci_regions_req *rq = &r->rq;
        ci_regions_req_default(rq);
        rq->e = p->e;
        rq->N = p->N;
        rq->m_lo = work_logu(1e-2, 1e3);
        rq->m_hi = rq->m_lo * work_logu(2.0, 1e3);
        rq->v_lo = work_logu(1e-2, 3.0);
        rq->v_hi = rq->v_lo * work_logu(2.0, 1e2);
        rq->alpha = p->alpha > 0.1 * sqrt(rq->m_lo) ? 0.1 * sqrt(rq->m_lo) : p->alpha;
        rq->grid_m = 4 + (int)(work_u() * 7);
        rq->grid_v = 4 + (int)(work_u() * 7);
        if (work_u() < 0.3)
            rq->tol_m = work_logu(1e-5, 1e-2);
        if (work_u() < 0.3)
            rq->solve.integrator = work_u() < 0.5 ? CI_INT_EXPLICIT : CI_INT_RK4;
    }
    snprintf(r->what, sizeof r->what,
             "kind %d model %s m %.4g v %.4g e %.3g alpha %.3g N %d eps_E %.3g %s tol %.3g "
             "acc %.3g hist %d tau_end %.3g c_u %.3g fe %d scene %d",
             (int)r->k, ci_model_name(r->model), p->m, p->v, p->e, p->alpha, p->N, p->eps_E,
             ci_integrator_name(o->integrator), o->tolerance, o->accuracy, o->history, o->tau_end,
             o->c_u, o->fe_elements, o->fe_scene);
}

static int work_valid(const work_req *r)
{
    ci_error e;
    if (r->k == RQ_REGIONS) {
        ci_params b = {r->rq.m_lo, r->rq.v_lo, r->rq.e, r->rq.alpha, r->rq.N, 0.0};
        return ci_params_check(&b, &e) == CI_OK;
    }
    if (ci_params_check(&r->p, &e) != CI_OK || ci_options_check(&r->o, &e) != CI_OK)
        return 0;
    for (int i = 0; r->k == RQ_SWEEP && i < r->n; i++) {
        ci_params q = r->p;
        if (r->vary == CI_VARY_M)
            q.m = r->values[i];
        else
            q.v = r->values[i];
        if (ci_params_check(&q, &e) != CI_OK)
            return 0;
    }
    return 1;
}

#define WORK_REQUESTS 1000 /* random requests run */
#define WORK_MAX_EST                                                                               \
    0.02 /* s: only requests estimated at most this are run (a fast test; an                       \
            underestimate is among them, an overestimate is what is left out) */

/* No Criterion .timeout on the two estimate tests: with both, Criterion
   2.4's runner leaks a timer (LeakSanitizer fails make sanitize); each run
   has its own watchdog at 50 x its estimate instead. */
Test(budget, estimate_covers_the_work_done)
{
    work_rng = 20261113;
    int run = 0, tried = 0;
    double lowest = HUGE_VAL;
    char low_what[200] = "";
    while (run < WORK_REQUESTS && tried < 100 * WORK_REQUESTS) {
        tried++;
        work_req r;
        work_random(&r);
        if (!work_valid(&r))
            continue;
        ci_work w;
        work_estimate(&r, &w);
        if (w.seconds > WORK_MAX_EST)
            continue;
        double ratio = work_ratio(&r, &w);
        cr_expect(ratio > 0.0, "stopped: the estimate %.3g s was low by over 50 x: %s", w.seconds,
                  r.what);
        cr_expect_geq(ratio, 1.0, "estimate / work %.3f < 1: %s (%s)", ratio, r.what, w.what);
        if (ratio < lowest) {
            lowest = ratio;
            snprintf(low_what, sizeof low_what, "%s", r.what);
        }
        run++;
    }
    cr_assert_eq(run, WORK_REQUESTS, "only %d requests of the box were run", run);
    cr_log_info("estimate / work over %d random requests: lowest %.3f (%s)", run, lowest, low_what);
}

/* The requests the service sees most, and the long ones it must judge: the
   estimate covers their work and is not far above it (5 x in units). */
Test(budget, estimate_near_the_work_on_the_probes)
{
    work_req probes[12];
    int n = 0;
    work_req *r;
#define SOLVE_PROBE(MODEL, M, V, N_, EPS, HIST)                                                    \
    r = &probes[n++];                                                                              \
    memset(r, 0, sizeof *r);                                                                       \
    r->k = RQ_SOLVE;                                                                               \
    r->model = MODEL;                                                                              \
    r->p = (ci_params){M, V, 0.01, 0.0, N_, EPS};                                                  \
    ci_options_default(&r->o);                                                                     \
    r->o.history = HIST;                                                                           \
    snprintf(r->what, sizeof r->what, "%s m %g v %g N %d eps_E %g history %d",                     \
             ci_model_name(MODEL), (double)(M), (double)(V), N_, (double)(EPS), HIST)
    SOLVE_PROBE(CI_MODEL_AUTO, 6, 1, 1, 0, 400); /* the default request */
    SOLVE_PROBE(CI_MODEL_FIRST_ORDER, 6, 1, 1, 0, 0);
    SOLVE_PROBE(CI_MODEL_FIRST_ORDER, 30, 3, 1, 0, 0); /* collapse */
    SOLVE_PROBE(CI_MODEL_FIRST_ORDER, 6, 1, 1, 0, 0);
    r->o.integrator = CI_INT_EXPLICIT;
    r->o.tolerance = 1e-8;
    strcat(r->what, ", explicit at 1e-8");
    SOLVE_PROBE(CI_MODEL_FIRST_ORDER, 6, 1, 1, 0, 0);
    r->o.integrator = CI_INT_ADAPTIVE;
    strcat(r->what, ", adaptive");
    SOLVE_PROBE(CI_MODEL_LINEAR, 6, 1, 1, 0, 0);
    r->p.alpha = 0.05;
    strcat(r->what, ", alpha 0.05");
    SOLVE_PROBE(CI_MODEL_FE, 6, 1, 1, 1e-3, 0);
    SOLVE_PROBE(CI_MODEL_FE, 6, 1, 4, 1e-3, 0);
    r->o.fe_elements = 16;
    strcat(r->what, ", 16 el/bay");
    SOLVE_PROBE(CI_MODEL_FE, 30, 3, 1, 1e-3, 0); /* collapse: the long response */
    r->o.fe_elements = 16;
    strcat(r->what, ", 16 el/bay");
    SOLVE_PROBE(CI_MODEL_FE, 6, 1, 1, 1e-3, 0);
    r->o.fe_scene = 1;
    strcat(r->what, ", the drop test");
#undef SOLVE_PROBE
    r = &probes[n++];
    memset(r, 0, sizeof *r);
    r->k = RQ_SWEEP;
    r->model = CI_MODEL_FIRST_ORDER;
    r->p = (ci_params){1.0, 1.0, 0.01, 0.0, 1, 0.0};
    ci_options_default(&r->o);
    r->vary = CI_VARY_M;
    r->n = 16;
    for (int i = 0; i < r->n; i++)
        r->values[i] = 0.01 * pow(1e5, i / 15.0);
    snprintf(r->what, sizeof r->what, "sweep of 16 m 0.01 .. 1000");
    r = &probes[n++];
    memset(r, 0, sizeof *r);
    r->k = RQ_REGIONS;
    ci_regions_req_default(&r->rq);
    r->rq.e = 0.01;
    snprintf(r->what, sizeof r->what, "the default map (61 x 25: classify's)");
    for (int i = 0; i < n; i++) {
        ci_work w;
        double ratio = work_ratio(&probes[i], &w);
        cr_expect_geq(ratio, 1.0, "%s: estimate / work %.3f", probes[i].what, ratio);
        cr_expect_leq(ratio, 5.0, "%s: estimate / work %.3f (%s)", probes[i].what, ratio, w.what);
        cr_log_info("%s: estimate / work %.2f", probes[i].what, ratio);
    }
}

/* A refusal whose product in words is long keeps its end, the field that
   drives the cost: the words are cut ("..."), the message fits. */
Test(budget, refusal_keeps_the_field_when_the_words_are_long)
{
    ci_work w;
    memset(&w, 0, sizeof w);
    w.seconds = 100.0;
    memset(w.what, 'x', sizeof w.what - 1);
    snprintf(w.field, sizeof w.field, "options.fe_elements");
    ci_error e;
    cr_assert_eq(ci_work_check(&w, 30.0, &e), CI_ELIMIT);
    const char *end = "...; options.fe_elements drives it";
    size_t n = strlen(e.message);
    cr_assert_lt(n, sizeof e.message);
    cr_assert_geq(n, strlen(end));
    cr_expect_str_eq(e.message + n - strlen(end), end, "%s", e.message);
    cr_expect_str_eq(e.field, "options.fe_elements");
}
