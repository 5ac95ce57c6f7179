/*
 * analysis.c - the sweep request handler: strict parsing of a sweep request,
 * the core's parallel sweep, the JSON answer.  Both transports call it.
 */
#include "analysis.h"

#include "fields.h"
#include "jsonutil.h"
#include "sweep.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static const char *const sweep_keys[] = {"vary", "values", "fixed", "model", "options", NULL};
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

static char *sweep_response(ci_model model, ci_vary vary, const ci_params *base,
                            const ci_sweep_point *pts, int n, int threads, double ms)
{
    cJSON *o = cJSON_CreateObject(), *arr, *fx, *cost, *ver;
    int fail = !o;
    long solves = 0, steps = 0;
    if (!o)
        return NULL;
    fail |= ju_add_string(o, "vary", vary == CI_VARY_M ? "m" : "v", 8);
    fail |= ju_add_string(o, "model", ci_model_name(model), 32);
    fail |= !(fx = ju_add_object(o, "fixed"));
    if (fx) {
        if (vary != CI_VARY_M)
            fail |= ju_add_number(fx, "m", base->m);
        if (vary != CI_VARY_V)
            fail |= ju_add_number(fx, "v", base->v);
        fail |= ju_add_number(fx, "e", base->e);
        fail |= ju_add_number(fx, "alpha", base->alpha);
        fail |= ju_add_long(fx, "N", base->N);
    }
    fail |= !(arr = ju_add_array(o, "points"));
    for (int i = 0; arr && i < n && !fail; i++) {
        cJSON *p = cJSON_CreateObject();
        if (!p || !cJSON_AddItemToArray(arr, p)) {
            cJSON_Delete(p);
            fail = 1;
            break;
        }
        fail |= ju_add_number(p, "m", pts[i].m);
        fail |= ju_add_number(p, "v", pts[i].v);
        solves++;
        if (pts[i].status != CI_OK) {
            cJSON *e = ju_add_object(p, "error");
            fail |= !e;
            if (e) {
                fail |= ju_add_string(e, "code", ci_status_name(pts[i].status), 32);
                fail |= ju_add_string(e, "message", "the model cannot answer this point", 64);
            }
            continue;
        }
        steps += pts[i].steps;
        fail |= ju_add_number(p, "cr", pts[i].cr);
        fail |= ju_add_number(p, "cr_raw", pts[i].cr_raw);
        fail |= ju_add_string(p, "region", ci_region_name(pts[i].region), 16);
        fail |= ju_add_number(p, "peak_load", pts[i].peak_load_primary);
        fail |= ju_add_number(p, "linear_peak_load", pts[i].linear_peak_load);
    }
    fail |= !(cost = ju_add_object(o, "cost"));
    if (cost) {
        fail |= ju_add_long(cost, "solves", solves);
        fail |= ju_add_long(cost, "steps", steps);
        fail |= ju_add_long(cost, "threads", threads);
        fail |= ju_add_number(cost, "compute_ms", ms);
    }
    fail |= ju_add_bool(o, "cached", 0);
    fail |= !(ver = ju_add_object(o, "versions"));
    if (ver) {
        fail |= ju_add_string(ver, "service", CI_VERSION, 32);
        fail |= ju_add_string(ver, "linear", CI_MODEL_VERSION_LINEAR, 32);
        fail |= ju_add_string(ver, "first_order", CI_MODEL_VERSION_FO, 32);
    }
    char *text = fail ? NULL : cJSON_PrintUnformatted(o);
    cJSON_Delete(o);
    return text;
}

void hd_sweep(const char *json, size_t len, int threads, hd_reply *out)
{
    cJSON *root = NULL;
    const cJSON *fixed = NULL, *options = NULL;
    double *vals = NULL;
    int n = 0, vary = 0, model = CI_MODEL_AUTO;
    ci_params base;
    ci_options opt;
    ci_sweep_point *pts = NULL;
    ci_error cerr;

    out->http_status = 500;
    out->body = NULL;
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
        fd_get_object(root, "", "options", &options, out) < 0)
        goto done;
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
    if (hd_parse_options(options, &base, &opt, out) < 0)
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
    out->body = sweep_response((ci_model)model, (ci_vary)vary, &base, pts, n, threads, ms);
    if (out->body)
        out->http_status = 200;
    else
        hd_reply_error(out, 500, "out_of_memory", NULL, "the response could not be allocated");
done:
    free(pts);
    free(vals);
    cJSON_Delete(root);
}
