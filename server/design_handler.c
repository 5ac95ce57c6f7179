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

static const char *const design_keys[] = {"physical", "target", "range", "tolerance", "scan", NULL};

static const char *target_name(int i)
{
    return i == CI_TARGET_LINEAR ? "linear" : "no_collapse";
}

static int parse_design(const char *json, size_t len, ci_design_req *rq, hd_reply *out)
{
    cJSON *root = NULL;
    const cJSON *physical = NULL;
    int rc = -1, target = 0, has_target, has_physical;
    ci_design_req_default(rq);
    if (hd_parse_json(json, len, &root, out) < 0)
        return -1;
    if (!cJSON_IsObject(root)) {
        fd_bad(out, "invalid_type", "body", "the request must be a JSON object, not %s",
               fd_type_name(root));
        goto done;
    }
    if (fd_check_keys(root, "", design_keys, out) < 0 ||
        (has_physical = fd_get_object(root, "", "physical", &physical, out)) < 0 ||
        (has_target = fd_get_choice(root, "", "target", 2, target_name, &target, out)) < 0 ||
        fd_get_range(root, "range", &rq->lo, &rq->hi, out) < 0 ||
        fd_get_number(root, "", "tolerance", 0, &rq->tol, out) < 0 ||
        fd_get_int(root, "", "scan", &rq->scan, out) < 0)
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
    if (hd_parse_physical(physical, 1, &rq->ph, &rq->free, out) < 0)
        goto done;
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
static char *design_key(const ci_design_req *rq)
{
    strbuf b = STRBUF_INIT;
    jwriter w;
    const ci_physical *x = &rq->ph;
    jw_init(&w, &b);
    jw_obj(&w, NULL);
    jw_obj(&w, "design");
    jw_obj(&w, "physical");
    jw_num(&w, "E", x->E);
    jw_num(&w, "rho", x->rho);
    jw_num(&w, "A", x->A);
    jw_num(&w, "I", x->I);
    jw_num(&w, "r", x->r);
    jw_num(&w, "L", x->L);
    jw_long(&w, "N", x->N);
    jw_num(&w, "mass", rq->free == CI_VARY_M ? 0.0 : x->mass);
    jw_num(&w, "v0", rq->free == CI_VARY_V ? 0.0 : x->v0);
    jw_num(&w, "angle_deg", x->angle_deg);
    jw_num(&w, "imperfection", x->imperfection);
    jw_end_obj(&w);
    jw_str(&w, "free", free_name(rq->free), 8);
    jw_str(&w, "target", target_name(rq->target), 16);
    jw_num(&w, "lo", rq->lo);
    jw_num(&w, "hi", rq->hi);
    jw_num(&w, "tolerance", rq->tol);
    jw_long(&w, "scan", rq->scan);
    jw_end_obj(&w);
    jw_obj(&w, "versions");
    jw_str(&w, "service", CI_VERSION, 32);
    jw_str(&w, "first_order", CI_MODEL_VERSION_FO, 32);
    jw_end_obj(&w);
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

static char *design_json(const ci_design_req *rq, const ci_design *d, int threads, double ms)
{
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
    jw_num(&w, "tolerance", d->line.tol);
    jw_long(&w, "scan", d->line.scan);
    jw_obj(&w, "cost");
    jw_long(&w, "solves", d->line.solves + 2L * d->n_ok);
    jw_long(&w, "threads", threads);
    jw_num(&w, "compute_ms", ms);
    jw_end_obj(&w);
    jw_bool(&w, "cached", 0);
    jw_obj(&w, "versions");
    jw_str(&w, "service", CI_VERSION, 32);
    jw_str(&w, "first_order", CI_MODEL_VERSION_FO, 32);
    jw_end_obj(&w);
    jw_end_obj(&w);
    return sb_finish(&sb);
}

void hd_design(const char *json, size_t len, int threads, struct cache_db *db, hd_reply *out,
               hd_cache_state *state)
{
    ci_design_req rq;
    out->http_status = 500;
    out->body = NULL;
    if (state)
        *state = HD_CACHE_NONE;
    if (parse_design(json, len, &rq, out) < 0)
        return;
    rq.threads = threads;
    char *key = db ? design_key(&rq) : NULL;
    if (hd_cache_answer(db, key, out, state)) {
        free(key);
        return;
    }
    ci_error cerr;
    memset(&cerr, 0, sizeof cerr);
    ci_status st = ci_design_check(&rq, &cerr);
    if (st !=
        CI_OK) { /* the checks before the estimate: a bad request is a 400, whatever it costs */
        free(key);
        if (state)
            *state = HD_CACHE_NONE;
        hd_reply_core_error(out, st, &cerr);
        return;
    }
    ci_work work;
    ci_design_estimate(&rq, &work);
    if (hd_budget_admit(&rq.solve, &work, out) < 0) {
        free(key);
        if (state)
            *state = HD_CACHE_NONE;
        return;
    }
    ci_design d;
    double t0 = clock_ms();
    st = ci_design_find(&rq, &d, &cerr);
    double ms = clock_ms() - t0;
    if (st != CI_OK) {
        free(key);
        if (state)
            *state = HD_CACHE_NONE;
        hd_reply_core_error(out, st, &cerr);
        return;
    }
    out->body = design_json(&rq, &d, threads, ms);
    ci_design_free(&d);
    if (!out->body) {
        free(key);
        hd_reply_error(out, 500, "out_of_memory", NULL, "the response could not be allocated");
        return;
    }
    out->http_status = 200;
    hd_cache_keep(db, key, out, state);
    free(key);
}
