/*
 * design_handler.c - POST /v1/design and `colimpact design`: the request
 * parsed, looked up in the cache, computed by the core
 * (colimpact/design.h) and written as JSON, SI first.
 */
#include "design_handler.h"

#include "budget.h"
#include "clock.h"
#include "fields.h"
#include "jsonw.h"
#include "request.h"
#include "colimpact/design.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const design_keys[] = {"physical", "target",  "range", "tolerance",
                                          "scan",     "samples", NULL};

/* A design request: the request of one design, and the ranges of the
   imperfection and the angle when physical gives them as [min, max]. */
typedef struct {
    ci_design_req rq;
    ci_design_ranges rg;
    int ranged;
} design_in;

static const char *target_name(int i)
{
    return i == CI_TARGET_LINEAR ? "linear" : "no_collapse";
}

static int parse_design(const char *json, size_t len, design_in *in, hd_reply *out)
{
    cJSON *root = NULL;
    const cJSON *physical = NULL;
    ci_design_req *rq = &in->rq;
    int rc = -1, target = 0, has_target, has_physical, ri = 0, ra = 0;
    ci_design_req_default(rq);
    memset(&in->rg, 0, sizeof in->rg);
    if (hd_parse_request(json, len, design_keys, &root, out) < 0 ||
        (has_physical = fd_get_object(root, "", "physical", &physical, out)) < 0 ||
        (has_target = fd_get_choice(root, "", "target", 2, target_name, &target, out)) < 0 ||
        fd_get_range(root, "range", &rq->lo, &rq->hi, out) < 0 ||
        fd_get_number(root, "", "tolerance", 0, &rq->tol, out) < 0 ||
        fd_get_int(root, "", "scan", &rq->scan, out) < 0 ||
        fd_get_int(root, "", "samples", &in->rg.samples, out) < 0)
        goto done;
    if (!has_physical) {
        fd_bad(out, "missing_field", "physical",
               "physical (the column in SI, without v0 or without mass) is required");
        goto done;
    }
    if (!has_target) {
        fd_bad(out, "missing_field", "target",
               "target is required: linear (rebound without loss, C_R >= 0.98) or no_collapse "
               "(C_R > 0)");
        goto done;
    }
    cJSON *ph = cJSON_GetObjectItemCaseSensitive(root, "physical"); /* ours to edit */
    if ((ri = hd_take_range(ph, "physical", "imperfection", &in->rg.imp_lo, &in->rg.imp_hi, out)) <
            0 ||
        (ra = hd_take_range(ph, "physical", "angle_deg", &in->rg.ang_lo, &in->rg.ang_hi, out)) <
            0 ||
        hd_parse_physical(physical, 1, &rq->ph, &rq->free, out) < 0)
        goto done;
    in->ranged = ri || ra;
    if (!ri)
        in->rg.imp_lo = in->rg.imp_hi = rq->ph.imperfection;
    if (!ra)
        in->rg.ang_lo = in->rg.ang_hi = rq->ph.angle_deg;
    if (!in->ranged && cJSON_GetObjectItemCaseSensitive(root, "samples")) {
        fd_bad(out, "invalid_value", "samples",
               "samples is used only with physical.imperfection or physical.angle_deg as a "
               "range [min, max]");
        goto done;
    }
    rq->target = (ci_target)target;
    rc = 0;
done:
    cJSON_Delete(root);
    return rc;
}

static const char *free_name(ci_vary free)
{
    return free == CI_VARY_V ? "v0" : "mass";
}

static const char *si_name(ci_vary free)
{
    return free == CI_VARY_V ? "v0_ms" : "mass_kg";
}

static const char *nd_name(ci_vary free)
{
    return free == CI_VARY_V ? "v" : "m";
}

/* The canonical request with the versions: the cache key. */
static char *design_key(const design_in *in)
{
    strbuf b = STRBUF_INIT;
    jwriter w;
    const ci_design_req *rq = &in->rq;
    ci_physical x = rq->ph;
    if (rq->free == CI_VARY_M) /* the free quantity is not part of the request */
        x.mass = 0.0;
    else
        x.v0 = 0.0;
    jw_init(&w, &b);
    jw_obj(&w, NULL);
    jw_obj(&w, "design");
    hd_put_physical(&w, &x);
    jw_str(&w, "free", free_name(rq->free), 8);
    jw_str(&w, "target", target_name(rq->target), 16);
    jw_num(&w, "lo", rq->lo);
    jw_num(&w, "hi", rq->hi);
    jw_num(&w, "tolerance", rq->tol);
    jw_long(&w, "scan", rq->scan);
    if (in->ranged) {
        double ir[2] = {in->rg.imp_lo, in->rg.imp_hi}, ar[2] = {in->rg.ang_lo, in->rg.ang_hi};
        jw_num_array(&w, "imperfection_range", ir, 2, 1.0);
        jw_num_array(&w, "angle_range", ar, 2, 1.0);
        jw_long(&w, "samples", in->rg.samples);
    }
    jw_end_obj(&w);
    hd_put_fo_versions(&w);
    jw_end_obj(&w);
    return sb_finish(&b);
}

/* A number, or null where it is unknown (negative). */
static void num_or_null(jwriter *w, const char *key, double x)
{
    if (x >= 0.0)
        jw_num(w, key, x);
    else
        jw_null(w, key);
}

/* One interval end: the range's, or a boundary with its accuracy. */
static void put_end(jwriter *w, const char *key, const ci_design *d, const ci_design_end *e,
                    ci_vary free)
{
    if (e->point < 0) {
        jw_null(w, key);
        return;
    }
    const ci_boundary_point *p = &d->line.pts[e->point];
    jw_obj(w, key);
    jw_str(w, "kind", p->kind == CI_BOUNDARY_JUMP ? "jump" : "crossing", 16);
    jw_num(w, "level", p->level);
    jw_str(w, "region_below", ci_region_name(p->region_lo), 16);
    jw_str(w, "region_above", ci_region_name(p->region_hi), 16);
    num_or_null(w, "cr_error", e->cr_error);
    num_or_null(w, "position_error", e->x_error);
    if (e->other >= 0) {
        const ci_boundary_point *o = &d->line.pts[e->other];
        jw_obj(w, "margin");
        jw_num(w, "level", o->level);
        jw_num(w, si_name(free), o->x / d->per_si);
        jw_num(w, nd_name(free), o->x);
        jw_num(w, "ratio", o->x / p->x);
        jw_end_obj(w);
    } else {
        jw_null(w, "margin");
    }
    jw_end_obj(w);
}

static void put_intervals(jwriter *w, const ci_design *d, ci_vary free)
{
    jw_arr(w, "allowable");
    for (int i = 0; i < d->n_ok; i++) {
        const ci_design_interval *iv = &d->ok[i];
        double si[2] = {iv->lo, iv->hi}, nd[2] = {iv->lo_nd, iv->hi_nd};
        jw_obj(w, NULL);
        jw_num_array(w, si_name(free), si, 2, 1.0);
        jw_num_array(w, nd_name(free), nd, 2, 1.0);
        jw_str(w, "lo_end", iv->lo_end ? "range" : "boundary", 16);
        jw_str(w, "hi_end", iv->hi_end ? "range" : "boundary", 16);
        put_end(w, "lo_boundary", d, &d->ends[2 * i], free);
        put_end(w, "hi_boundary", d, &d->ends[2 * i + 1], free);
        jw_end_obj(w);
    }
    jw_end_arr(w);
}

static void put_points(jwriter *w, const ci_design *d, ci_vary free)
{
    jw_arr(w, "boundaries");
    for (int i = 0; i < d->line.n; i++) {
        const ci_boundary_point *p = &d->line.pts[i];
        jw_obj(w, NULL);
        jw_num(w, si_name(free), p->x / d->per_si);
        jw_num(w, nd_name(free), p->x);
        jw_num(w, "level", p->level);
        jw_str(w, "kind", p->kind == CI_BOUNDARY_JUMP ? "jump" : "crossing", 16);
        jw_str(w, "region_below", ci_region_name(p->region_lo), 16);
        jw_str(w, "region_above", ci_region_name(p->region_hi), 16);
        jw_end_obj(w);
    }
    jw_end_arr(w);
}

static void put_params(jwriter *w, const ci_design *d, ci_vary free)
{
    jw_obj(w, "params");
    if (free == CI_VARY_V)
        jw_num(w, "m", d->unit.m);
    else
        jw_num(w, "v", d->unit.v);
    jw_num(w, "e", d->unit.e);
    jw_num(w, "alpha", d->unit.alpha);
    jw_long(w, "N", d->unit.N);
    jw_num(w, "eps_E", d->unit.eps_E);
    jw_num(w, free == CI_VARY_V ? "v_per_ms" : "m_per_kg", d->per_si);
    jw_end_obj(w);
}

/* The worst case over the ranges: where, the intervals that hold at every
   sample, and C_R across the samples at the worst end. */
static void put_worst(jwriter *w, const design_in *in, const ci_design_worst *wc)
{
    const ci_vary free = in->rq.free;
    double ir[2] = {in->rg.imp_lo, in->rg.imp_hi}, ar[2] = {in->rg.ang_lo, in->rg.ang_hi};
    jw_obj(w, "worst_case");
    jw_num_array(w, "imperfection", ir, 2, 1.0);
    jw_num_array(w, "angle_deg", ar, 2, 1.0);
    jw_long(w, "samples", wc->n_samples);
    jw_obj(w, "at");
    jw_num(w, "imperfection", wc->imp);
    jw_num(w, "angle_deg", wc->ang);
    jw_end_obj(w);
    jw_arr(w, "allowable_everywhere");
    for (int i = 0; i < wc->n_ok; i++) {
        double si[2] = {wc->ok[i].lo, wc->ok[i].hi};
        jw_obj(w, NULL);
        jw_num_array(w, si_name(free), si, 2, 1.0);
        jw_str(w, "lo_end", wc->ok[i].lo_end ? "range" : "boundary", 16);
        jw_str(w, "hi_end", wc->ok[i].hi_end ? "range" : "boundary", 16);
        jw_end_obj(w);
    }
    jw_end_arr(w);
    if (isfinite(wc->at)) {
        jw_obj(w, "cr_across");
        jw_num(w, si_name(free), wc->at);
        jw_num(w, "cr_min", wc->cr_min);
        jw_num(w, "cr_max", wc->cr_max);
        jw_end_obj(w);
    } else {
        jw_null(w, "cr_across");
    }
    jw_end_obj(w);
}

static char *design_json(const design_in *in, const ci_design *d, const ci_design_worst *wc,
                         int threads, double ms)
{
    const ci_design_req *rq = &in->rq;
    strbuf sb = STRBUF_INIT;
    jwriter w;
    const ci_vary free = rq->free;
    double si[2] = {d->line.lo / d->per_si, d->line.hi / d->per_si};
    double nd[2] = {d->line.lo, d->line.hi};
    jw_init(&w, &sb);
    jw_obj(&w, NULL);
    jw_str(&w, "target", target_name(rq->target), 16);
    jw_str(&w, "free", free_name(free), 8);
    jw_str(&w, "unit", free == CI_VARY_V ? "m/s" : "kg", 8);
    put_intervals(&w, d, free);
    jw_obj(&w, "range");
    jw_num_array(&w, si_name(free), si, 2, 1.0);
    jw_num_array(&w, nd_name(free), nd, 2, 1.0);
    jw_end_obj(&w);
    jw_str(&w, "region_at_range_start", ci_region_name(d->region_lo), 16);
    put_params(&w, d, free);
    jw_str(&w, "model", "first_order", 16);
    jw_str(&w, "decided_by",
           "first-order model, adaptive integrator (C_R-only solves at 1e-10); cr_error is its "
           "bound against finite elements at each boundary (eps_E known: axial inertia counted)",
           256);
    put_points(&w, d, free);
    if (wc)
        put_worst(&w, in, wc);
    jw_num(&w, "tolerance", d->line.tol);
    jw_long(&w, "scan", d->line.scan);
    hd_put_analysis_tail(&w, wc ? wc->solves : d->line.solves + 2L * d->n_ok, threads, ms);
    return sb_finish(&sb);
}

/* The checks before the estimate: a bad request is a 400, whatever it
   would cost (a range's ends both checked). */
static ci_status design_check(const design_in *in, ci_error *err)
{
    if (in->ranged && in->rg.samples != 0 &&
        (in->rg.samples < CI_DESIGN_SAMPLES_MIN || in->rg.samples > CI_DESIGN_SAMPLES_MAX)) {
        if (err) {
            err->status = CI_EINVAL;
            snprintf(err->field, sizeof err->field, "samples");
            snprintf(err->message, sizeof err->message,
                     "samples = %d must be 0 (default) or in [%d, %d]", in->rg.samples,
                     CI_DESIGN_SAMPLES_MIN, CI_DESIGN_SAMPLES_MAX);
        }
        return CI_EINVAL;
    }
    ci_design_req q = in->rq;
    for (int k = 0; k < 2; k++) {
        q.ph.imperfection = k ? in->rg.imp_hi : in->rg.imp_lo;
        q.ph.angle_deg = k ? in->rg.ang_hi : in->rg.ang_lo;
        ci_status st = ci_design_check(&q, err);
        if (st)
            return st;
    }
    return CI_OK;
}

/* The answer of a checked request (out filled on failure). */
static char *design_compute(const design_in *in, int threads, hd_reply *out)
{
    ci_error cerr;
    memset(&cerr, 0, sizeof cerr);
    ci_design d;
    ci_design_worst wc;
    double t0 = clock_ms();
    ci_status st = in->ranged ? ci_design_worst_case(&in->rq, &in->rg, &wc, &cerr)
                              : ci_design_find(&in->rq, &d, &cerr);
    double ms = clock_ms() - t0;
    if (st != CI_OK) {
        hd_reply_core_error(out, st, &cerr);
        return NULL;
    }
    char *body = in->ranged ? design_json(in, &wc.worst, &wc, threads, ms)
                            : design_json(in, &d, NULL, threads, ms);
    if (in->ranged)
        ci_design_worst_free(&wc);
    else
        ci_design_free(&d);
    if (!body)
        hd_reply_error(out, 500, "out_of_memory", NULL, "the response could not be allocated");
    return body;
}

void hd_design(const char *json, size_t len, int threads, struct cache_db *db, hd_reply *out,
               hd_cache_state *state)
{
    design_in in;
    out->http_status = 500;
    out->body = NULL;
    if (state)
        *state = HD_CACHE_NONE;
    if (parse_design(json, len, &in, out) < 0)
        return;
    in.rq.threads = threads;
    char *key = db ? design_key(&in) : NULL;
    if (hd_cache_answer(db, key, out, state)) {
        free(key);
        return;
    }
    ci_error cerr;
    memset(&cerr, 0, sizeof cerr);
    ci_status st = design_check(&in, &cerr);
    char *body = NULL;
    if (st != CI_OK) {
        hd_reply_core_error(out, st, &cerr);
    } else { /* estimated only once checked */
        ci_work work;
        ci_design_estimate(&in.rq, &work);
        /* the samples of a range: each a design */
        int per = in.rg.samples ? in.rg.samples : CI_DESIGN_SAMPLES_DEFAULT;
        work.seconds *=
            (in.rg.imp_hi > in.rg.imp_lo ? per : 1) * (in.rg.ang_hi > in.rg.ang_lo ? per : 1);
        if (hd_budget_admit(&in.rq.solve, &work, out) == 0)
            body = design_compute(&in, threads, out);
    }
    if (!body) {
        free(key);
        if (state)
            *state = HD_CACHE_NONE;
        return;
    }
    out->body = body;
    out->http_status = 200;
    hd_cache_keep(db, key, out, state);
    free(key);
}
