/* sweep.c - a sweep's points solved in parallel (parallel.h: points differ
 * a lot in cost, so each thread takes the next one). */
#include "colimpact/sweep.h"

#include "core_int.h"
#include "parallel.h"

#include <stdio.h>
#include <string.h>

typedef struct {
    ci_model model;
    const ci_params *base;
    ci_options opt;
    ci_vary vary;
    const double *values;
    int n;
    ci_sweep_point *out;
} sweep_job;

static void sweep_one(sweep_job *job, int i)
{
    ci_params p = *job->base;
    if (job->vary == CI_VARY_M)
        p.m = job->values[i];
    else
        p.v = job->values[i];
    ci_sweep_point *pt = &job->out[i];
    memset(pt, 0, sizeof *pt);
    pt->m = p.m;
    pt->v = p.v;
    ci_result r;
    pt->status = ci_solve(job->model, &p, &job->opt, &r, &pt->error);
    if (pt->status != CI_OK)
        return;
    memset(&pt->error, 0, sizeof pt->error);
    pt->cr = r.cr;
    pt->cr_raw = r.cr_raw;
    pt->model = r.model;
    pt->region = r.region;
    pt->peak_load_primary = r.peak_load_primary;
    pt->linear_peak_load = r.model == CI_MODEL_LINEAR ? r.peak_load_primary : r.linear_peak_load;
    pt->steps = r.steps;
    ci_result_free(&r);
}

static void sweep_item(void *ctx, int i)
{
    sweep_job *job = ctx;
    if (core_cancelled(&job->opt)) { /* the rest is not solved */
        ci_sweep_point *pt = &job->out[i];
        memset(pt, 0, sizeof *pt);
        pt->status = err_fail(&pt->error, CI_ECANCELLED, "options.max_seconds",
                              "this point was not solved: the deadline passed or the client "
                              "went away");
        return;
    }
    sweep_one(job, i);
}

ci_status ci_sweep(const ci_sweep_req *rq, ci_sweep_point *out, ci_error *err)
{
    const ci_params *base = rq->base;
    const ci_options *opt = rq->opt;
    const ci_vary vary = rq->vary;
    const double *values = rq->values;
    const int n = rq->n;
    ci_status st;
    if (n < 1 || n > CI_SWEEP_MAX)
        return err_fail(err, CI_EINVAL, "values", "a sweep takes 1 to %d points, not %d",
                        CI_SWEEP_MAX, n);
    if (vary != CI_VARY_M && vary != CI_VARY_V)
        return err_fail(err, CI_EINVAL, "vary", "vary must be m or v");
    if ((st = ci_options_check(opt, err)))
        return st;
    for (int i = 0; i < n; i++) {
        ci_params p = *base;
        if (vary == CI_VARY_M)
            p.m = values[i];
        else
            p.v = values[i];
        if ((st = ci_params_check(&p, err)) != CI_OK) {
            char f[sizeof err->field];
            if (err) {
                snprintf(f, sizeof f, "values[%d]", i);
                snprintf(err->field, sizeof err->field, "%s", f);
            }
            return st;
        }
    }
    sweep_job job = {rq->model, base, *opt, vary, values, n, out};
    job.opt.history = 0;
    job.opt.cr_only = 1;
    par_for(n, rq->threads, sweep_item, &job);
    if (core_cancelled(opt))
        return err_fail(err, CI_ECANCELLED, "options.max_seconds",
                        "the sweep of %d points was cancelled: the deadline passed or the client "
                        "went away",
                        n);
    return CI_OK;
}
