/*
 * solve_ranges.c - the worst case of a solve over ranges of imperfection
 * and angle: the samples checked, budgeted and solved to their C_R moment,
 * the lowest kept, and the answer told where it is and how far C_R moves
 * across the ranges.
 */
#include "solve_ranges.h"

#include "budget.h"
#include "jsonw.h"
#include "note.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Samples along quantity k: HD_RANGE_SAMPLES when ranged, else 1. */
static int samples_of(const hd_ranges *r, int k)
{
    return r->on[k] && r->hi[k] > r->lo[k] ? HD_RANGE_SAMPLES : 1;
}

static double value_at(const hd_ranges *r, int k, int i)
{
    int n = samples_of(r, k);
    return n == 1 ? r->lo[k] : r->lo[k] + (r->hi[k] - r->lo[k]) * i / (n - 1.0);
}

/* The request at sample (i, j): its e and alpha (or imperfection and
   angle, then m, v, e, alpha and the scales derived again). */
static ci_status at_sample(const hd_solve_req *base, int i, int j, hd_solve_req *q, ci_error *err)
{
    *q = *base;
    double a = value_at(&base->ranges, 0, i), b = value_at(&base->ranges, 1, j);
    if (!base->physical) {
        q->params.e = a;
        q->params.alpha = b;
        return ci_params_check(&q->params, err);
    }
    q->phys.imperfection = a;
    q->phys.angle_deg = b;
    return ci_physical_to_params(&q->phys, &q->params, &q->scales, err);
}

int hd_solve_worst(hd_solve_req *req, hd_reply *out, hd_worst *w)
{
    hd_ranges *r = &req->ranges;
    const double own[2] = {req->physical ? req->phys.imperfection : req->params.e,
                           req->physical ? req->phys.angle_deg : req->params.alpha};
    for (int k = 0; k < 2; k++)
        if (!r->on[k])
            r->lo[k] = r->hi[k] = own[k];
    const int ni = samples_of(r, 0), nj = samples_of(r, 1);
    ci_options o = req->options;
    o.history = 0;
    o.cr_only = 1;
    ci_work sum = {0.0, 0.0, 0.0, "", ""}, one;
    ci_error err;
    memset(&err, 0, sizeof err);
    for (int j = 0; j < nj; j++) /* every sample within the limits, and its price */
        for (int i = 0; i < ni; i++) {
            hd_solve_req q;
            ci_status st = at_sample(req, i, j, &q, &err);
            if (st != CI_OK) {
                hd_reply_core_error(out, st, &err);
                return -1;
            }
            ci_estimate_work(q.model, &q.params, &o, &one);
            sum.seconds += one.seconds;
            sum.product += one.product;
            sum.solves += one.solves;
            if (i == 0 && j == 0)
                memcpy(sum.field, one.field, sizeof sum.field);
        }
    snprintf(sum.what, sizeof sum.what, "%d samples of the ranges, each solved to its C_R moment",
             ni * nj);
    if (hd_budget_admit(&o, &sum, out) != 0)
        return -1;
    w->cr_min = INFINITY;
    w->cr_max = -INFINITY;
    w->n = ni * nj;
    hd_solve_req worst = *req;
    for (int j = 0; j < nj; j++)
        for (int i = 0; i < ni; i++) {
            hd_solve_req q;
            ci_result res;
            at_sample(req, i, j, &q, &err);
            ci_status st = ci_solve(q.model, &q.params, &o, &res, &err);
            if (st != CI_OK) {
                hd_reply_core_error(out, st, &err);
                return -1;
            }
            hd_note_solves(res.model, 1);
            if (res.cr_raw < w->cr_min) {
                w->cr_min = res.cr_raw;
                w->at[0] = value_at(r, 0, i);
                w->at[1] = value_at(r, 1, j);
                worst = q;
            }
            w->cr_max = fmax(w->cr_max, res.cr_raw);
            ci_result_free(&res);
        }
    *req = worst;
    return 0;
}

char *hd_worst_insert(char *body, const hd_solve_req *req, const hd_worst *w)
{
    /* before the top-level "cached" (written after every history, so its
       last occurrence) */
    static const char mark[] = ",\"cached\":false";
    const char *at = NULL;
    for (const char *p = body; (p = strstr(p, mark)) != NULL; p++)
        at = p;
    if (!at || body[0] != '{')
        return body; /* not the JSON answer (csv): nothing to add */
    size_t n = strlen(body), t = n - (size_t)(at - body);
    const char *names[2] = {req->physical ? "imperfection" : "e",
                            req->physical ? "angle_deg" : "alpha"};
    strbuf b = STRBUF_INIT;
    jwriter jw;
    sb_reserve(&b, n + 512);
    sb_put(&b, body, n - t);
    sb_putc(&b, ',');
    jw_init(&jw, &b);
    jw_obj(&jw, "worst_case");
    for (int k = 0; k < 2; k++) {
        double r[2] = {req->ranges.lo[k], req->ranges.hi[k]};
        jw_num_array(&jw, names[k], r, 2, 1.0);
    }
    jw_long(&jw, "samples", w->n);
    jw_obj(&jw, "at");
    jw_num(&jw, names[0], w->at[0]);
    jw_num(&jw, names[1], w->at[1]);
    jw_end_obj(&jw);
    jw_num(&jw, "cr_min", w->cr_min);
    jw_num(&jw, "cr_max", w->cr_max);
    jw_end_obj(&jw);
    sb_puts(&b, at);
    free(body);
    return sb_finish(&b);
}
