/* bench_sweep.c - speed of ci_sweep: 100 points of m, log-spaced over
 * [0.01, 1000], at v = 1, e = 0.01, alpha = 0 (all three regions), first-order
 * model with the default (rk4) integrator, cr_only as every sweep.
 * Median wall time of 7 runs with 1 and with 2 threads, and the speed-up;
 * the two answers must be identical.  The same sweep at tolerance 1e-8, and
 * with the explicit integrator at 1e-8 (points 150x dearer), which shows the
 * speed-up once thread start-up (50-180 us on this VM) no longer matters.
 * `make bench`. */
#include "colimpact/colimpact.h"
#include "colimpact/sweep.h"

#include "bench_util.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define NPTS 100
#define RUNS 7

static ci_sweep_point out[2][NPTS];

/* Median milliseconds of RUNS sweeps on the given threads; the last answer
   stays in res.  Returns a negative value on failure. */
static double median_ms(const ci_params *base, const ci_options *o, const double *ms, int threads,
                        ci_sweep_point *res)
{
    double t[RUNS];
    for (int k = 0; k < RUNS; k++) {
        ci_error e;
        double t0 = now_s();
        ci_status st = ci_sweep(
            &(ci_sweep_req){CI_MODEL_FIRST_ORDER, base, o, CI_VARY_M, ms, NPTS, threads}, res, &e);
        t[k] = 1e3 * (now_s() - t0);
        if (st != CI_OK) {
            fprintf(stderr, "bench_sweep: %s (%s)\n", e.message, e.field);
            return -1.0;
        }
    }
    qsort(t, RUNS, sizeof t[0], cmp_d);
    return t[RUNS / 2];
}

/* One configuration: both thread counts, the check, the report lines. */
static int run_case(const char *label, int explicit_int, double tolerance, const double *ms)
{
    ci_params base = {1.0, 1.0, 0.01, 0.0, 1, 0.0};
    ci_options o;
    ci_options_default(&o);
    if (explicit_int)
        o.integrator = CI_INT_EXPLICIT;
    o.tolerance = tolerance;
    double t1 = median_ms(&base, &o, ms, 1, out[0]);
    double t2 = median_ms(&base, &o, ms, 2, out[1]);
    if (t1 < 0.0 || t2 < 0.0)
        return 1;
    int count[3] = {0, 0, 0}, failed = 0;
    long steps = 0;
    for (int i = 0; i < NPTS; i++) {
        const ci_sweep_point *a = &out[0][i], *b = &out[1][i];
        if (a->status != b->status || a->m != b->m ||
            memcmp(&a->cr_raw, &b->cr_raw, sizeof a->cr_raw) != 0 ||
            memcmp(&a->peak_load_primary, &b->peak_load_primary, sizeof a->peak_load_primary) !=
                0 ||
            a->steps != b->steps) {
            fprintf(stderr, "bench_sweep: 1 and 2 threads differ at m = %g\n", a->m);
            return 1;
        }
        if (a->status != CI_OK) {
            failed++;
            continue;
        }
        count[a->region]++;
        steps += a->steps;
    }
    printf("%-28s %7d %7d %7d %9ld %10.3f %10.3f %8.2fx\n", label, count[0], count[1], count[2],
           steps, t1, t2, t1 / t2);
    return failed ? 1 : 0;
}

int main(void)
{
    gsl_set_error_handler_off();
    double ms[NPTS];
    for (int i = 0; i < NPTS; i++)
        ms[i] = 0.01 * pow(1e5, (double)i / (NPTS - 1));
    printf("sweep: %d points of m in [0.01, 1000] (log), v = 1, e = 0.01, alpha = 0, first-order "
           "default (rk4) integrator, cr_only; median of %d runs\n",
           NPTS, RUNS);
    printf("%-28s %7s %7s %7s %9s %10s %10s %9s\n", "tolerance", "linear", "trans", "collapse",
           "steps", "1thr_ms", "2thr_ms", "speed-up");
    int bad = run_case("3e-5 (default)", 0, CI_TOLERANCE_DEFAULT, ms);
    bad |= run_case("1e-8", 0, 1e-8, ms);
    bad |= run_case("explicit 1e-8 (heavy points)", 1, 1e-8, ms);
    return bad;
}
