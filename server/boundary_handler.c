/*
 * boundary_handler.c - POST /v1/boundary and `colimpact boundary`: the
 * request parsed, looked up in the cache, computed by the core
 * (colimpact/boundary.h) and written as JSON.
 */
#include "boundary_handler.h"

#include "budget.h"
#include "clock.h"
#include "fields.h"
#include "jsonw.h"
#include "colimpact/boundary.h"
#include "colimpact/design.h"
#include "request.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const boundary_keys[] = {"e",      "alpha",     "N",    "v",        "m", "range",
                                            "levels", "tolerance", "scan", "physical", NULL};

/* A line given in SI: the column without its v0 (v varies) or its mass (m
   varies), and the nondimensional value per SI unit of the free one. */
typedef struct {
    int on;
    double per_si;
    ci_params unit;
} si_line;

/* physical instead of e, alpha, N, v, m: the line of the column, its range
   in SI.  0, or -1 with err set. */
static int get_physical_line(const cJSON *root, const cJSON *physical, ci_boundary_req *rq,
                             si_line *si, hd_reply *err)
{
    static const char *const nd[] = {"e", "alpha", "N", "v", "m"};
    if (fd_refuse_present(root, nd, 5,
                          "give the line nondimensional (e, alpha, N, v or m) or in SI "
                          "(physical), not both",
                          err) < 0)
        return -1;
    ci_physical ph;
    ci_vary free;
    ci_scales sc;
    if (hd_parse_physical(physical, 1, &ph, &free, err) < 0)
        return -1;
    ci_error cerr;
    memset(&cerr, 0, sizeof cerr);
    ci_status st = ci_physical_line(&ph, free, &si->unit, &sc, &si->per_si, &cerr);
    if (st != CI_OK) {
        hd_reply_core_error(err, st, &cerr);
        return -1;
    }
    si->on = 1;
    rq->e = si->unit.e;
    rq->alpha = si->unit.alpha;
    rq->N = si->unit.N;
    rq->vary = free;
    rq->fixed = free == CI_VARY_V ? si->unit.m : si->unit.v;
    rq->lo *= si->per_si; /* the range was read in SI */
    rq->hi *= si->per_si;
    return 0;
}

/* levels: an array of 1 to CI_BOUNDARY_LEVELS_MAX numbers. */
static int get_levels(const cJSON *root, ci_boundary_req *rq, hd_reply *err)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(root, "levels");
    if (!v)
        return 0;
    int n = cJSON_IsArray(v) ? cJSON_GetArraySize(v) : -1;
    if (n < 1 || n > CI_BOUNDARY_LEVELS_MAX)
        return fd_bad(err, "invalid_type", "levels",
                      "levels must be an array of 1 to %d C_R values, each in [-1, 1]",
                      CI_BOUNDARY_LEVELS_MAX);
    int k = 0;
    for (const cJSON *x = v->child; x; x = x->next, k++) {
        char field[32];
        snprintf(field, sizeof field, "levels[%d]", k);
        if (!cJSON_IsNumber(x) || !isfinite(x->valuedouble))
            return fd_bad(err, "invalid_type", field, "%s must be a number, not %s", field,
                          fd_type_name(x));
        rq->levels[k] = x->valuedouble == 0 ? 0.0 : x->valuedouble;
    }
    rq->n_levels = n;
    return 1;
}

/* Exactly one of v (m varies) and m (v varies). */
static int get_line(const cJSON *root, ci_boundary_req *rq, hd_reply *err)
{
    double v = 0, m = 0;
    int hv = fd_get_number(root, "", "v", 0, &v, err), hm;
    if (hv < 0 || (hm = fd_get_number(root, "", "m", 0, &m, err)) < 0)
        return -1;
    if (hv && hm)
        return fd_bad(err, "invalid_value", "m",
                      "give v (then m varies along the line) or m (then v varies), not both");
    if (!hv && !hm)
        return fd_bad(err, "missing_field", "v",
                      "give v (then m varies along the line) or m (then v varies)");
    rq->vary = hv ? CI_VARY_M : CI_VARY_V;
    rq->fixed = hv ? v : m;
    return 0;
}

static int parse_boundary(const char *json, size_t len, ci_boundary_req *rq, si_line *si,
                          hd_reply *out)
{
    cJSON *root = NULL;
    const cJSON *physical = NULL;
    int rc = -1, has_physical = 0;
    memset(si, 0, sizeof *si);
    ci_boundary_req_default(rq);
    if (hd_parse_request(json, len, boundary_keys, &root, out) < 0 ||
        (has_physical = fd_get_object(root, "", "physical", &physical, out)) < 0 ||
        fd_get_range(root, "range", &rq->lo, &rq->hi, out) < 0 || get_levels(root, rq, out) < 0 ||
        fd_get_number(root, "", "tolerance", 0, &rq->tol, out) < 0 ||
        fd_get_int(root, "", "scan", &rq->scan, out) < 0)
        goto done;
    if (has_physical) {
        if (get_physical_line(root, physical, rq, si, out) < 0)
            goto done;
    } else if (fd_get_number(root, "", "e", 0, &rq->e, out) < 0 ||
               fd_get_number(root, "", "alpha", 0, &rq->alpha, out) < 0 ||
               fd_get_int(root, "", "N", &rq->N, out) < 0 || get_line(root, rq, out) < 0)
        goto done;
    rc = 0;
done:
    cJSON_Delete(root);
    return rc;
}

/* The canonical request with the versions: the cache key. */
static char *boundary_key(const ci_boundary_req *rq, const si_line *si)
{
    strbuf b = STRBUF_INIT;
    jwriter w;
    jw_init(&w, &b);
    jw_obj(&w, NULL);
    jw_obj(&w, "boundary");
    jw_num(&w, "e", rq->e);
    jw_num(&w, "alpha", rq->alpha);
    jw_long(&w, "N", rq->N);
    jw_num(&w, rq->vary == CI_VARY_M ? "v" : "m", rq->fixed);
    jw_num(&w, "lo", rq->lo);
    jw_num(&w, "hi", rq->hi);
    jw_num_array(&w, "levels", rq->levels, rq->n_levels, 1.0);
    jw_num(&w, "tolerance", rq->tol);
    jw_long(&w, "scan", rq->scan);
    if (si->on) /* the SI values of the answer scale with it */
        jw_num(&w, "per_si", si->per_si);
    jw_end_obj(&w);
    hd_put_fo_versions(&w);
    jw_end_obj(&w);
    return sb_finish(&b);
}

static void put_point(jwriter *w, const char *x, const ci_boundary_point *p, const si_line *si,
                      const char *si_key)
{
    double br[2] = {p->x_lo, p->x_hi};
    jw_obj(w, NULL);
    if (si->on)
        jw_num(w, si_key, p->x / si->per_si);
    jw_num(w, x, p->x);
    jw_num(w, "level", p->level);
    jw_str(w, "kind", p->kind == CI_BOUNDARY_JUMP ? "jump" : "crossing", 16);
    jw_num_array(w, "bracket", br, 2, 1.0);
    jw_num(w, "cr_below", p->cr_lo);
    jw_num(w, "cr_above", p->cr_hi);
    jw_str(w, "region_below", ci_region_name(p->region_lo), 16);
    jw_str(w, "region_above", ci_region_name(p->region_hi), 16);
    jw_end_obj(w);
}

static char *boundary_json(const ci_boundary_req *rq, const si_line *si, const ci_boundary *b,
                           int threads, double ms)
{
    strbuf sb = STRBUF_INIT;
    jwriter w;
    const char *x = rq->vary == CI_VARY_M ? "m" : "v";
    const char *si_key = rq->vary == CI_VARY_M ? "mass_kg" : "v0_ms";
    double range[2] = {b->lo, b->hi};
    jw_init(&w, &sb);
    jw_obj(&w, NULL);
    jw_num(&w, "e", rq->e);
    jw_num(&w, "alpha", rq->alpha);
    jw_long(&w, "N", rq->N);
    jw_num(&w, rq->vary == CI_VARY_M ? "v" : "m", rq->fixed);
    jw_str(&w, "vary", x, 2);
    jw_num_array(&w, "range", range, 2, 1.0);
    if (si->on) {
        double r_si[2] = {b->lo / si->per_si, b->hi / si->per_si};
        jw_obj(&w, "physical_line");
        jw_str(&w, "free", rq->vary == CI_VARY_M ? "mass" : "v0", 8);
        jw_num(&w, rq->vary == CI_VARY_M ? "m_per_kg" : "v_per_ms", si->per_si);
        jw_num(&w, "eps_E", si->unit.eps_E);
        jw_num_array(&w, rq->vary == CI_VARY_M ? "range_kg" : "range_ms", r_si, 2, 1.0);
        jw_end_obj(&w);
    }
    jw_num_array(&w, "levels", b->levels, b->n_levels, 1.0);
    jw_num(&w, "tolerance", b->tol);
    jw_long(&w, "scan", b->scan);
    jw_arr(&w, "points");
    for (int i = 0; i < b->n; i++)
        put_point(&w, x, &b->pts[i], si, si_key);
    jw_end_arr(&w);
    jw_obj(&w, "diagnostics");
    jw_long(&w, "scan_nodes", b->n_scan);
    jw_long(&w, "failed_nodes", b->failed_nodes);
    jw_long(&w, "failed_points", b->failed);
    jw_num(&w, "solve_tolerance", b->tolerance);
    jw_str(&w, "integrator", ci_integrator_name(b->integrator), 16);
    jw_end_obj(&w);
    hd_put_analysis_tail(&w, b->solves, threads, ms);
    return sb_finish(&sb);
}

void hd_boundary(const char *json, size_t len, int threads, struct cache_db *db, hd_reply *out,
                 hd_cache_state *state)
{
    ci_boundary_req rq;
    si_line si;
    out->http_status = 500;
    out->body = NULL;
    if (state)
        *state = HD_CACHE_NONE;
    if (parse_boundary(json, len, &rq, &si, out) < 0)
        return;
    rq.threads = threads;
    char *key = db ? boundary_key(&rq, &si) : NULL;
    if (hd_cache_answer(db, key, out, state)) {
        free(key);
        return;
    }
    ci_error cerr;
    memset(&cerr, 0, sizeof cerr);
    /* the checks before the estimate: a bad request is a 400, whatever it costs */
    ci_status st = ci_boundary_check(&rq, &cerr);
    if (st != CI_OK) {
        free(key);
        if (state)
            *state = HD_CACHE_NONE;
        hd_reply_core_error(out, st, &cerr);
        return;
    }
    ci_work work;
    ci_boundary_estimate(&rq, &work);
    if (hd_budget_admit(&rq.solve, &work, out) < 0) {
        free(key);
        if (state)
            *state = HD_CACHE_NONE;
        return;
    }
    ci_boundary b;
    double t0 = clock_ms();
    st = ci_boundary_find(&rq, &b, &cerr);
    double ms = clock_ms() - t0;
    if (st != CI_OK) {
        free(key);
        if (state)
            *state = HD_CACHE_NONE;
        hd_reply_core_error(out, st, &cerr);
        return;
    }
    out->body = boundary_json(&rq, &si, &b, threads, ms);
    ci_boundary_free(&b);
    if (!out->body) {
        free(key);
        hd_reply_error(out, 500, "out_of_memory", NULL, "the response could not be allocated");
        return;
    }
    out->http_status = 200;
    hd_cache_keep(db, key, out, state);
    free(key);
}
