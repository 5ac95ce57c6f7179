/*
 * analysis.c - the sweep request handler: strict parsing of a sweep request,
 * the core's parallel sweep, the JSON answer.  Both transports call it.
 */
#include "analysis.h"

#include "cache.h"
#include "fields.h"
#include "jsonw.h"
#include "regions.h"
#include "svg.h"
#include "sweep.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* A number member of a (trusted, self-made) JSON object. */
static double tp_num(const cJSON *o, const char *key)
{
    const cJSON *x = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsNumber(x) ? x->valuedouble : NAN;
}

static const char *const sweep_keys[] = {"vary",    "values", "fixed", "model",
                                         "options", "format", NULL};
static const char *const range_keys[] = {"from", "to", "points", "log", NULL};

static const char *vary_name(int i)
{
    return i == 0 ? "m" : "v";
}
static const char *model_name(int i)
{
    return ci_model_name((ci_model)i);
}

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

int hd_threads(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : n > CI_THREADS_MAX ? CI_THREADS_MAX : (int)n;
}

/* values: an array of numbers, or {from, to, points, log (default true)}.
 *vals is malloc'd (caller frees). */
static int parse_values(const cJSON *root, double **vals, int *n, hd_reply *err)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(root, "values");
    *vals = NULL;
    *n = 0;
    if (!v)
        return fd_bad(err, "missing_field", "values", "values is required");
    if (cJSON_IsArray(v)) {
        int count = cJSON_GetArraySize(v);
        if (count < 1 || count > CI_SWEEP_MAX)
            return fd_bad(err, "invalid_value", "values", "values takes 1 to %d numbers, not %d",
                          CI_SWEEP_MAX, count);
        double *x = malloc((size_t)count * sizeof *x);
        if (!x)
            return fd_bad(err, "invalid_value", "values", "out of memory");
        int i = 0;
        for (const cJSON *c = v->child; c; c = c->next, i++) {
            if (!cJSON_IsNumber(c) || !isfinite(c->valuedouble)) {
                char f[FIELD_LEN];
                snprintf(f, sizeof f, "values[%d]", i);
                free(x);
                return fd_bad(err, "invalid_type", f, "%s must be a finite number", f);
            }
            x[i] = c->valuedouble;
        }
        *vals = x;
        *n = count;
        return 0;
    }
    if (!cJSON_IsObject(v))
        return fd_bad(err, "invalid_type", "values",
                      "values must be an array of numbers or {from, to, points, log}, not %s",
                      fd_type_name(v));
    double from = 0, to = 0;
    int points = 0, logsp = 1;
    if (fd_check_keys(v, "values", range_keys, err) < 0 ||
        fd_get_number(v, "values", "from", 1, &from, err) < 0 ||
        fd_get_number(v, "values", "to", 1, &to, err) < 0 ||
        fd_get_int(v, "values", "points", &points, err) < 0 ||
        fd_get_bool(v, "values", "log", &logsp, err) < 0)
        return -1;
    if (points < 2 || points > CI_SWEEP_MAX)
        return fd_bad(err, "invalid_value", "values.points", "values.points must be in [2, %d]",
                      CI_SWEEP_MAX);
    if (logsp && !(from > 0 && to > 0))
        return fd_bad(err, "invalid_value", "values.from", "a log sweep needs from > 0 and to > 0");
    double *x = malloc((size_t)points * sizeof *x);
    if (!x)
        return fd_bad(err, "invalid_value", "values", "out of memory");
    for (int i = 0; i < points; i++) {
        double t = (double)i / (points - 1);
        x[i] = logsp ? exp(log(from) + t * (log(to) - log(from))) : from + t * (to - from);
    }
    x[points - 1] = to; /* exactly the end asked for */
    *vals = x;
    *n = points;
    return 0;
}

static void sweep_json(jwriter *w, ci_model model, ci_vary vary, const ci_params *base,
                       const ci_sweep_point *pts, int n, int threads, double ms)
{
    long solves = 0, steps = 0;
    jw_obj(w, NULL);
    jw_str(w, "vary", vary == CI_VARY_M ? "m" : "v", 8);
    jw_str(w, "model", ci_model_name(model), 32);
    jw_obj(w, "fixed");
    if (vary != CI_VARY_M)
        jw_num(w, "m", base->m);
    if (vary != CI_VARY_V)
        jw_num(w, "v", base->v);
    jw_num(w, "e", base->e);
    jw_num(w, "alpha", base->alpha);
    jw_long(w, "N", base->N);
    jw_end_obj(w);
    jw_arr(w, "points");
    for (int i = 0; i < n; i++) {
        jw_obj(w, NULL);
        jw_num(w, "m", pts[i].m);
        jw_num(w, "v", pts[i].v);
        solves++;
        if (pts[i].status != CI_OK) {
            jw_obj(w, "error");
            jw_str(w, "code", ci_status_name(pts[i].status), 32);
            jw_str(w, "message", "the model cannot answer this point", 64);
            jw_end_obj(w);
            jw_end_obj(w);
            continue;
        }
        steps += pts[i].steps;
        jw_num(w, "cr", pts[i].cr);
        jw_num(w, "cr_raw", pts[i].cr_raw);
        jw_str(w, "region", ci_region_name(pts[i].region), 16);
        jw_num(w, "peak_load", pts[i].peak_load_primary);
        jw_num(w, "linear_peak_load", pts[i].linear_peak_load);
        jw_str(w, "model", ci_model_name(pts[i].model), 16);
        jw_end_obj(w);
    }
    jw_end_arr(w);
    jw_obj(w, "cost");
    jw_long(w, "solves", solves);
    jw_long(w, "steps", steps);
    jw_long(w, "threads", threads);
    jw_num(w, "compute_ms", ms);
    jw_end_obj(w);
    jw_bool(w, "cached", 0);
    jw_obj(w, "versions");
    jw_str(w, "service", CI_VERSION, 32);
    jw_str(w, "linear", CI_MODEL_VERSION_LINEAR, 32);
    jw_str(w, "first_order", CI_MODEL_VERSION_FO, 32);
    jw_end_obj(w);
    jw_end_obj(w);
}

/* The points as a CSV table: the JSON point members as columns, empty
   cells where a point has none (a point the model cannot answer has only
   m, v and the error code). */
static void sweep_csv(strbuf *b, const ci_sweep_point *pts, int n)
{
    sb_puts(b, "m,v,cr,cr_raw,region,peak_load,linear_peak_load,model,error\n");
    for (int i = 0; i < n; i++) {
        const ci_sweep_point *p = &pts[i];
        sb_number(b, p->m);
        sb_putc(b, ',');
        sb_number(b, p->v);
        if (p->status != CI_OK) {
            sb_puts(b, ",,,,,,,");
            sb_puts(b, ci_status_name(p->status));
            sb_putc(b, '\n');
            continue;
        }
        sb_putc(b, ',');
        sb_number(b, p->cr);
        sb_putc(b, ',');
        sb_number(b, p->cr_raw);
        sb_putc(b, ',');
        sb_puts(b, ci_region_name(p->region));
        sb_putc(b, ',');
        sb_number(b, p->peak_load_primary);
        sb_putc(b, ',');
        sb_number(b, p->linear_peak_load);
        sb_putc(b, ',');
        sb_puts(b, ci_model_name(p->model));
        sb_puts(b, ",\n");
    }
}

static char *sweep_response(ci_model model, ci_vary vary, const ci_params *base,
                            const ci_sweep_point *pts, int n, int threads, double ms, int csv)
{
    strbuf b = STRBUF_INIT;
    jwriter w;
    sb_reserve(&b, 512 + (size_t)n * 200);
    if (csv) {
        sweep_csv(&b, pts, n);
    } else {
        jw_init(&w, &b);
        sweep_json(&w, model, vary, base, pts, n, threads, ms);
    }
    return sb_finish(&b);
}

static const char *table_format_name(int i)
{
    return i == HD_FORMAT_CSV ? "csv" : "json";
}

void hd_sweep_as(const char *json, size_t len, int threads, hd_accept accept, hd_reply *out)
{
    cJSON *root = NULL;
    const cJSON *fixed = NULL, *options = NULL;
    double *vals = NULL;
    int n = 0, vary = 0, model = CI_MODEL_AUTO, format = HD_FORMAT_JSON, has_format;
    ci_params base;
    ci_options opt;
    ci_sweep_point *pts = NULL;
    ci_error cerr;

    out->http_status = 500;
    out->body = NULL;
    out->content_type = NULL;
    memset(&cerr, 0, sizeof cerr);
    if (hd_parse_json(json, len, &root, out) < 0)
        return;
    if (!cJSON_IsObject(root)) {
        fd_bad(out, "invalid_type", "body", "the request must be a JSON object, not %s",
               fd_type_name(root));
        goto done;
    }
    if (fd_check_keys(root, "", sweep_keys, out) < 0 ||
        fd_get_choice(root, "", "vary", 2, vary_name, &vary, out) < 0 ||
        fd_get_choice(root, "", "model", CI_MODEL_FIRST_ORDER + 1, model_name, &model, out) < 0 ||
        fd_get_object(root, "", "options", &options, out) < 0 ||
        (has_format = fd_get_choice(root, "", "format", HD_FORMAT_CSV + 1, table_format_name,
                                    &format, out)) < 0)
        goto done;
    if (!has_format && accept == HD_ACCEPT_CSV)
        format = HD_FORMAT_CSV;
    if (!cJSON_GetObjectItemCaseSensitive(root, "vary")) {
        fd_bad(out, "missing_field", "vary", "vary (\"m\" or \"v\") is required");
        goto done;
    }
    if (fd_get_object(root, "", "fixed", &fixed, out) <= 0) {
        if (!out->body)
            fd_bad(out, "missing_field", "fixed", "fixed (the other parameters) is required");
        goto done;
    }
    if (hd_parse_params(fixed, "fixed", vary_name(vary), &base, out) < 0 ||
        parse_values(root, &vals, &n, out) < 0)
        goto done;
    if (vary == CI_VARY_M)
        base.m = vals[0];
    else
        base.v = vals[0];
    ci_status st = ci_params_check(&base, &cerr);
    if (st != CI_OK) {
        /* name the fixed member, not params.* */
        char f[sizeof cerr.field];
        snprintf(f, sizeof f, "%s", cerr.field);
        if (strncmp(f, "params.", 7) == 0)
            snprintf(cerr.field, sizeof cerr.field, "%s.%s",
                     strcmp(f + 7, vary_name(vary)) == 0 ? "values" : "fixed", f + 7);
        if (strncmp(cerr.field, "values.", 7) == 0)
            snprintf(cerr.field, sizeof cerr.field, "values[0]");
        hd_reply_core_error(out, st, &cerr);
        goto done;
    }
    if (hd_parse_options(options, &base, (ci_model)model, &opt, out) < 0)
        goto done;
    ci_work work;
    ci_sweep_estimate((ci_model)model, &base, &opt, (ci_vary)vary, vals, n, threads, &work);
    if (hd_budget_admit(&opt, &work, out) < 0)
        goto done;
    pts = malloc((size_t)n * sizeof *pts);
    if (!pts) {
        hd_reply_error(out, 500, "out_of_memory", NULL, "out of memory");
        goto done;
    }
    double t0 = now_ms();
    st = ci_sweep((ci_model)model, &base, &opt, (ci_vary)vary, vals, n, threads, pts, &cerr);
    double ms = now_ms() - t0;
    if (st != CI_OK) {
        hd_reply_core_error(out, st, &cerr);
        goto done;
    }
    out->body = sweep_response((ci_model)model, (ci_vary)vary, &base, pts, n, threads, ms,
                               format == HD_FORMAT_CSV);
    if (out->body) {
        out->http_status = 200;
        out->content_type = format == HD_FORMAT_CSV ? HD_CSV_TYPE : NULL;
    } else
        hd_reply_error(out, 500, "out_of_memory", NULL, "the response could not be allocated");
done:
    free(pts);
    free(vals);
    cJSON_Delete(root);
}

void hd_sweep(const char *json, size_t len, int threads, hd_reply *out)
{
    hd_sweep_as(json, len, threads, HD_ACCEPT_JSON, out);
}

/* ---- regions ------------------------------------------------------------- */

static const char *const regions_keys[] = {"e",    "alpha", "N",      "m_range", "v_range",
                                           "grid", "tol_m", "format", "options", NULL};

static const char *format_name(int i)
{
    return i == 0 ? "json" : "svg";
}

/* key: [lo, hi] with lo < hi, both finite and > 0. */
static int get_range(const cJSON *root, const char *key, double *lo, double *hi, hd_reply *err)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(root, key);
    if (!v)
        return 0;
    if (!cJSON_IsArray(v) || cJSON_GetArraySize(v) != 2 || !cJSON_IsNumber(v->child) ||
        !cJSON_IsNumber(v->child->next))
        return fd_bad(err, "invalid_type", key, "%s must be an array of two numbers [lo, hi]", key);
    *lo = v->child->valuedouble;
    *hi = v->child->next->valuedouble;
    if (!(*lo > 0 && *hi > *lo && isfinite(*hi)))
        return fd_bad(err, "invalid_value", key, "%s must be [lo, hi] with 0 < lo < hi", key);
    return 1;
}

static int get_grid(const cJSON *root, int *gm, int *gv, hd_reply *err)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(root, "grid");
    if (!v)
        return 0;
    if (!cJSON_IsArray(v) || cJSON_GetArraySize(v) != 2 || !cJSON_IsNumber(v->child) ||
        !cJSON_IsNumber(v->child->next))
        return fd_bad(err, "invalid_type", "grid", "grid must be [nodes in m, nodes in v]");
    double a = v->child->valuedouble, b = v->child->next->valuedouble;
    if (a != floor(a) || b != floor(b) || a < CI_REGIONS_GRID_MIN || b < CI_REGIONS_GRID_MIN ||
        a > CI_REGIONS_GRID_MAX || b > CI_REGIONS_GRID_MAX)
        return fd_bad(err, "invalid_value", "grid", "grid nodes must be integers in [%d, %d]",
                      CI_REGIONS_GRID_MIN, CI_REGIONS_GRID_MAX);
    *gm = (int)a;
    *gv = (int)b;
    return 1;
}

/* The canonical text of a validated regions request (the cache key). */
static char *regions_key(const ci_regions_req *rq, int svg)
{
    const ci_options *s = &rq->solve;
    strbuf b = STRBUF_INIT;
    jwriter w;
    jw_init(&w, &b);
    jw_obj(&w, NULL);
    jw_str(&w, "request", "regions", 16);
    jw_obj(&w, "versions");
    jw_str(&w, "service", CI_VERSION, 64);
    jw_str(&w, "first_order", CI_MODEL_VERSION_FO, 64);
    jw_str(&w, "linear", CI_MODEL_VERSION_LINEAR, 64);
    jw_end_obj(&w);
    jw_num(&w, "e", rq->e);
    jw_num(&w, "alpha", rq->alpha);
    jw_long(&w, "N", rq->N);
    jw_num(&w, "m_lo", rq->m_lo);
    jw_num(&w, "m_hi", rq->m_hi);
    jw_num(&w, "v_lo", rq->v_lo);
    jw_num(&w, "v_hi", rq->v_hi);
    jw_long(&w, "grid_m", rq->grid_m);
    jw_long(&w, "grid_v", rq->grid_v);
    jw_num(&w, "tol_m", rq->tol_m);
    jw_str(&w, "format", svg ? "svg" : "json", 8);
    jw_obj(&w, "options");
    jw_str(&w, "integrator", ci_integrator_name(s->integrator), 32);
    jw_num(&w, "step", s->step);
    jw_num(&w, "tolerance", s->tolerance);
    jw_num(&w, "c_u", s->c_u);
    jw_num(&w, "c_f", s->c_f);
    jw_long(&w, "max_steps", s->max_steps);
    jw_end_obj(&w);
    jw_end_obj(&w);
    return sb_finish(&b);
}

static void put_curves(jwriter *w, const char *name, const ci_curve *c, int n)
{
    jw_arr(w, name);
    for (int k = 0; k < n; k++) {
        jw_arr(w, NULL);
        for (int i = 0; i < c[k].n; i++) {
            jw_obj(w, NULL);
            jw_num(w, "m", c[k].pts[i].m);
            jw_num(w, "v", c[k].pts[i].v);
            jw_end_obj(w);
        }
        jw_end_arr(w);
    }
    jw_end_arr(w);
}

static char *regions_json(const ci_regions_req *rq, const ci_regions *r, int threads, double ms)
{
    strbuf b = STRBUF_INIT;
    jwriter w;
    double mr[2] = {rq->m_lo, rq->m_hi}, vr[2] = {rq->v_lo, rq->v_hi};
    jw_init(&w, &b);
    jw_obj(&w, NULL);
    jw_num(&w, "e", rq->e);
    jw_num(&w, "alpha", rq->alpha);
    jw_long(&w, "N", rq->N);
    jw_num_array(&w, "m_range", mr, 2, 1.0);
    jw_num_array(&w, "v_range", vr, 2, 1.0);
    put_curves(&w, "linear_transition", r->lt, r->n_lt);
    put_curves(&w, "transition_collapse", r->tc, r->n_tc);
    put_curves(&w, "euler", r->euler, r->n_euler);
    jw_arr(&w, "jumps");
    for (int k = 0; k < r->n_jumps; k++) {
        jw_obj(&w, NULL);
        jw_num(&w, "m", r->jumps[k].m);
        jw_num(&w, "v", r->jumps[k].v);
        jw_num(&w, "level", r->jumps[k].level);
        jw_num(&w, "cr_a", r->jumps[k].cr_a);
        jw_num(&w, "cr_b", r->jumps[k].cr_b);
        jw_end_obj(&w);
    }
    jw_end_arr(&w);
    jw_num(&w, "tol_m", r->tol_m);
    jw_num(&w, "tolerance", r->tolerance);
    jw_obj(&w, "grid");
    jw_long(&w, "m", r->grid_m);
    jw_long(&w, "v", r->grid_v);
    jw_end_obj(&w);
    jw_obj(&w, "diagnostics");
    jw_long(&w, "failed_nodes", r->failed_nodes);
    jw_long(&w, "skipped_cells", r->skipped_cells);
    jw_long(&w, "failed_edges", r->failed_edges);
    jw_long(&w, "euler_skipped", r->euler_skipped);
    jw_end_obj(&w);
    jw_obj(&w, "cost");
    jw_long(&w, "solves", r->solves);
    jw_long(&w, "threads", threads);
    jw_num(&w, "compute_ms", ms);
    jw_end_obj(&w);
    jw_bool(&w, "cached", 0);
    jw_obj(&w, "versions");
    jw_str(&w, "service", CI_VERSION, 32);
    jw_str(&w, "first_order", CI_MODEL_VERSION_FO, 32);
    jw_end_obj(&w);
    jw_end_obj(&w);
    return sb_finish(&b);
}

/* Parse and validate a regions request into rq (and *svg). */
static int parse_regions(const char *json, size_t len, ci_regions_req *rq, int *svg, hd_reply *out)
{
    cJSON *root = NULL;
    const cJSON *options = NULL;
    int fmt = 0, rc = -1;
    ci_regions_req_default(rq);
    if (hd_parse_json(json, len, &root, out) < 0)
        return -1;
    if (!cJSON_IsObject(root)) {
        fd_bad(out, "invalid_type", "body", "the request must be a JSON object, not %s",
               fd_type_name(root));
        goto done;
    }
    if (fd_check_keys(root, "", regions_keys, out) < 0 ||
        fd_get_number(root, "", "e", 0, &rq->e, out) < 0 ||
        fd_get_number(root, "", "alpha", 0, &rq->alpha, out) < 0 ||
        fd_get_int(root, "", "N", &rq->N, out) < 0 ||
        get_range(root, "m_range", &rq->m_lo, &rq->m_hi, out) < 0 ||
        get_range(root, "v_range", &rq->v_lo, &rq->v_hi, out) < 0 ||
        get_grid(root, &rq->grid_m, &rq->grid_v, out) < 0 ||
        fd_get_number(root, "", "tol_m", 0, &rq->tol_m, out) < 0 ||
        fd_get_choice(root, "", "format", 2, format_name, &fmt, out) < 0 ||
        fd_get_object(root, "", "options", &options, out) < 0)
        goto done;
    ci_params p0 = {rq->m_lo, rq->v_lo, rq->e, rq->alpha, rq->N, 0.0};
    ci_options own = rq->solve; /* the regions' defaults (adaptive, its tolerance) */
    if (hd_parse_options(options, &p0, CI_MODEL_FIRST_ORDER, &rq->solve, out) < 0)
        goto done;
    if (!options || !cJSON_GetObjectItemCaseSensitive(options, "integrator"))
        rq->solve.integrator = own.integrator;
    if (!options || !cJSON_GetObjectItemCaseSensitive(options, "tolerance"))
        rq->solve.tolerance = own.tolerance; /* 0: the integrator's region default */
    *svg = fmt == 1;
    rc = 0;
done:
    cJSON_Delete(root);
    return rc;
}

void hd_regions(const char *json, size_t len, int threads, struct cache_db *db, hd_reply *out,
                hd_cache_state *state, int *svg)
{
    ci_regions_req rq;
    ci_regions r;
    ci_error cerr;
    char *key = NULL;

    out->http_status = 500;
    out->body = NULL;
    *svg = 0;
    if (state)
        *state = HD_CACHE_NONE;
    if (parse_regions(json, len, &rq, svg, out) < 0)
        return;
    rq.threads = threads;
    if (db && (key = regions_key(&rq, *svg)) != NULL) {
        char *hit = NULL;
        size_t hit_len = 0;
        if (cache_get(db, key, &hit, &hit_len) == CACHE_OK) {
            free(key);
            out->body = *svg ? hit : hd_mark_cached(hit);
            out->http_status = 200;
            if (state)
                *state = HD_CACHE_HIT;
            return;
        }
        if (state)
            *state = HD_CACHE_MISS;
    }
    ci_work work;
    ci_regions_estimate(&rq, &work);
    if (hd_budget_admit(&rq.solve, &work, out) < 0) {
        free(key);
        if (state)
            *state = HD_CACHE_NONE;
        return;
    }
    memset(&cerr, 0, sizeof cerr);
    double t0 = now_ms();
    ci_status st = ci_regions_compute(&rq, &r, &cerr);
    double ms = now_ms() - t0;
    if (st != CI_OK) {
        free(key);
        hd_reply_core_error(out, st, &cerr);
        return;
    }
    out->body = *svg ? svg_regions(&r, &rq) : regions_json(&rq, &r, threads, ms);
    ci_regions_free(&r);
    if (!out->body) {
        free(key);
        hd_reply_error(out, 500, "out_of_memory", NULL, "the response could not be allocated");
        return;
    }
    out->http_status = 200;
    if (key && cache_put(db, key, out->body, strlen(out->body)) != CACHE_OK && state)
        *state = HD_CACHE_WRITE_FAILED;
    free(key);
}

/* ---- classify -------------------------------------------------------------- */

/* A whole query value as a finite number. */
static int query_number(const char *s, const char *name, int required, double *out, hd_reply *err)
{
    if (!s || !*s) {
        if (required)
            return fd_bad(err, "missing_field", name, "query parameter %s is required", name);
        return 0;
    }
    char *end;
    double x = strtod(s, &end);
    if (end == s || *end || !isfinite(x))
        return fd_bad(err, "invalid_value", name, "%s must be a finite number", name);
    *out = x;
    return 1;
}

/* Where the horizontal line at v crosses the branches of one level: for
   each crossing its ln m, and whether C_R is above the level at smaller m
   (the curves keep the side above the level on their left). */
typedef struct {
    double lnm;
    int above_left;
} crossing;

static int line_crossings(const cJSON *branches, double v, crossing *out, int max)
{
    int n = 0;
    double lv = log(v);
    for (const cJSON *br = branches ? branches->child : NULL; br; br = br->next) {
        const cJSON *a = br->child;
        for (const cJSON *b = a ? a->next : NULL; b; a = b, b = b->next) {
            double va = log(tp_num(a, "v")), vb = log(tp_num(b, "v"));
            if ((va <= lv && lv < vb) || (vb <= lv && lv < va)) {
                double t = (lv - va) / (vb - va);
                double lm = log(tp_num(a, "m")) + t * (log(tp_num(b, "m")) - log(tp_num(a, "m")));
                if (n < max) {
                    out[n].lnm = lm;
                    out[n].above_left = vb > va; /* walking up: left is smaller m */
                    n++;
                }
            }
        }
    }
    return n;
}

void hd_classify(const char *const query[5], int threads, struct cache_db *db, hd_reply *out,
                 hd_cache_state *state)
{
    double m = 0, v = 0, e = 0, alpha = 0, Nd = 1;
    static const char *const names[5] = {"m", "v", "e", "alpha", "N"};
    out->http_status = 500;
    out->body = NULL;
    if (state)
        *state = HD_CACHE_NONE;
    if (query_number(query[0], names[0], 1, &m, out) < 0 ||
        query_number(query[1], names[1], 1, &v, out) < 0 ||
        query_number(query[2], names[2], 0, &e, out) < 0 ||
        query_number(query[3], names[3], 0, &alpha, out) < 0 ||
        query_number(query[4], names[4], 0, &Nd, out) < 0)
        return;
    if (Nd != floor(Nd) || Nd < 1 || Nd > CI_N_MAX) {
        fd_bad(out, "invalid_value", "N", "N must be an integer in [1, %d]", CI_N_MAX);
        return;
    }
    ci_params p = {m, v, e, alpha, (int)Nd, 0.0};
    ci_error cerr;
    memset(&cerr, 0, sizeof cerr);
    ci_status st = ci_params_check(&p, &cerr);
    if (st != CI_OK) {
        if (strncmp(cerr.field, "params.", 7) == 0)
            memmove(cerr.field, cerr.field + 7, strlen(cerr.field + 7) + 1);
        hd_reply_core_error(out, st, &cerr);
        return;
    }
    /* The boundaries of the default box for (e, alpha, N), cached. */
    ci_regions_req rq;
    ci_regions_req_default(&rq);
    char req[256];
    snprintf(req, sizeof req, "{\"e\":%.17g,\"alpha\":%.17g,\"N\":%d}", e, alpha, p.N);
    const char *method = "boundaries", *why = "";
    char whybuf[256] = "";
    double cr = NAN, tol_m = rq.tol_m;
    ci_region region = CI_REGION_LINEAR;
    int solved = 0, in_box = m >= rq.m_lo && m <= rq.m_hi && v >= rq.v_lo && v <= rq.v_hi;
    double nearest = INFINITY;
    if (in_box && 2 * alpha * alpha < rq.m_lo) {
        hd_reply map;
        int svg = 0;
        hd_regions(req, strlen(req), threads, db, &map, state, &svg);
        if (map.http_status != 200) {
            *out = map;
            return;
        }
        cJSON *doc = cJSON_Parse(map.body);
        free(map.body);
        if (!doc) {
            hd_reply_error(out, 500, "internal", NULL, "cannot read the region map");
            return;
        }
        tol_m = tp_num(doc, "tol_m");
        /* For each level: the crossing nearest to m decides the side. */
        const char *levels[2] = {"linear_transition", "transition_collapse"};
        int above[2] = {-1, -1};
        for (int k = 0; k < 2; k++) {
            crossing cx[512];
            int n = line_crossings(cJSON_GetObjectItemCaseSensitive(doc, levels[k]), v, cx, 512);
            double best = INFINITY;
            for (int i = 0; i < n; i++) {
                double d = fabs(log(m) - cx[i].lnm);
                if (d < best) {
                    best = d;
                    above[k] = (log(m) < cx[i].lnm) == cx[i].above_left;
                }
            }
            if (best < nearest)
                nearest = best;
        }
        cJSON_Delete(doc);
        if (above[0] < 0 || above[1] < 0) {
            solved = 1;
            why = "a level's curve does not cross this v inside the box";
        } else if (nearest < 2.0 * log1p(tol_m)) {
            solved = 1;
            snprintf(whybuf, sizeof whybuf,
                     "within %.3g%% in m of a boundary (the refinement tolerance is %.3g%%)",
                     100 * expm1(nearest), 100 * tol_m);
            why = whybuf;
        } else {
            region = above[0]   ? CI_REGION_LINEAR
                     : above[1] ? CI_REGION_TRANSITION
                                : CI_REGION_COLLAPSE;
        }
    } else {
        solved = 1;
        why = "outside the mapped box m [0.01, 1000] x v [0.03, 30]";
    }
    if (solved) {
        method = "solved";
        ci_options o; /* as the map's own solves: adaptive, tolerance 1e-10 */
        ci_options_default(&o);
        o.history = 0;
        o.cr_only = 1;
        o.integrator = CI_INT_ADAPTIVE;
        o.tolerance = 1e-10;
        /* budgeted like any solve: refused over the limit, cancelled at
           the deadline (a point far outside the box can be dear) */
        ci_work work;
        ci_estimate_work(CI_MODEL_FIRST_ORDER, &p, &o, &work);
        if (hd_budget_admit(&o, &work, out) < 0)
            return;
        ci_result r;
        st = ci_solve(CI_MODEL_FIRST_ORDER, &p, &o, &r, &cerr);
        if (st != CI_OK) {
            hd_reply_core_error(out, st, &cerr);
            return;
        }
        cr = r.cr_raw;
        region = r.region;
        ci_result_free(&r);
    }
    strbuf b = STRBUF_INIT;
    jwriter w;
    jw_init(&w, &b);
    jw_obj(&w, NULL);
    jw_num(&w, "m", m);
    jw_num(&w, "v", v);
    jw_num(&w, "e", e);
    jw_num(&w, "alpha", alpha);
    jw_long(&w, "N", p.N);
    jw_str(&w, "region", ci_region_name(region), 16);
    jw_str(&w, "method", method, 16);
    jw_str(&w, "reason", *why ? why : "from the cached boundaries", 256);
    if (solved)
        jw_num(&w, "cr_raw", cr);
    if (isfinite(nearest))
        jw_num(&w, "boundary_distance_m", expm1(nearest));
    jw_num(&w, "tol_m", tol_m);
    jw_end_obj(&w);
    out->body = sb_finish(&b);
    out->http_status = out->body ? 200 : 500;
    if (!out->body)
        hd_reply_error(out, 500, "out_of_memory", NULL, "out of memory");
}
