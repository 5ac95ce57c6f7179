/*
 * handler.c - the solve request handler: request -> core -> reply, and the
 * mapping of failures to HTTP statuses and exit codes.  See handler.h.
 */
#include "handler.h"

#include "cache.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

int hd_exit_code(int http_status)
{
    if (http_status >= 200 && http_status < 300)
        return 0;
    /* 422: a valid request the model cannot answer is a failed computation. */
    if (http_status >= 400 && http_status < 500 && http_status != 422)
        return 2;
    return 1;
}

void hd_reply_error(hd_reply *out, int http_status, const char *code, const char *field,
                    const char *fmt, ...)
{
    char msg[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    out->body = hd_error_body(code, msg, field);
    out->http_status = out->body ? http_status : 500;
    out->content_type = NULL;
}

/* The budget of the request this thread handles (handler.h). */
static _Thread_local hd_budget *tl_budget;

void hd_budget_bind(hd_budget *b)
{
    tl_budget = b;
}

int hd_budget_deferred(void)
{
    return tl_budget && tl_budget->deferred;
}

int hd_budget_admit(ci_options *opt, const ci_work *w, hd_reply *out)
{
    hd_budget *b = tl_budget;
    double limit = opt->max_seconds;
    if (b && b->max_seconds > 0.0 && (!(limit > 0.0) || limit > b->max_seconds))
        limit = b->max_seconds;
    ci_error err;
    if (ci_work_check(w, limit, &err) != CI_OK) {
        hd_reply_core_error(out, CI_ELIMIT, &err);
        return -1;
    }
    if (!b)
        return 0;
    if (limit > 0.0 && b->estimated + w->seconds > limit) { /* a batch's items together */
        hd_reply_error(out, 422, "limit_exceeded", "items",
                       "the items so far and this one are estimated at %.3g s together, over "
                       "the limit of %g s per request (options.max_seconds, at most the "
                       "server's --max-request-seconds): split the batch",
                       b->estimated + w->seconds, limit);
        return -1;
    }
    if (b->defer_above_s > 0.0 && b->estimated + w->seconds > b->defer_above_s) {
        b->deferred = 1;
        hd_reply_error(out, 503, "deferred", NULL, "the request runs in the long lane");
        return -1;
    }
    b->estimated += w->seconds;
    if (limit > 0.0) { /* the request may ask for less than the server's deadline */
        long long d = b->start_us + (long long)(limit * 1e6);
        long long cur = atomic_load(&b->deadline_us);
        if (cur == 0 || d < cur)
            atomic_store(&b->deadline_us, d);
        if (b->limit_s == 0.0 || limit < b->limit_s)
            b->limit_s = limit;
    }
    opt->cancel = &b->cancel;
    return 0;
}

void hd_reply_core_error(hd_reply *out, ci_status status, const ci_error *err)
{
    static const struct {
        ci_status status;
        int http;
        const char *code;
    } map[] = {
        {CI_EINVAL, 400, "invalid_request"},       {CI_EUNSTABLE, 422, "unstable_step"},
        {CI_ELIMIT, 422, "limit_exceeded"},        {CI_EMODEL, 422, "model_error"},
        {CI_ENOTIMPL, 422, "not_implemented"},     {CI_ENOMEM, 500, "out_of_memory"},
        {CI_ECANCELLED, 503, "deadline_exceeded"},
    };
    char field[sizeof err->field + 1], message[sizeof err->message + 1];
    int http = 500;
    const char *code = "internal";

    for (size_t i = 0; i < sizeof map / sizeof map[0]; i++) {
        if (map[i].status == status) {
            http = map[i].http;
            code = map[i].code;
        }
    }
    /* The core's strings need not be NUL-terminated at full length. */
    snprintf(field, sizeof field, "%.*s", (int)sizeof err->field, err->field);
    snprintf(message, sizeof message, "%.*s", (int)sizeof err->message, err->message);
    if (!message[0])
        snprintf(message, sizeof message, "the core failed (%s)", ci_status_name(status));
    if (status == CI_ECANCELLED && tl_budget && atomic_load(&tl_budget->cancel) == 1) {
        hd_reply_error(out, http, code, field,
                       "the computation ran past its deadline of %g s (options.max_seconds, at "
                       "most the server's --max-request-seconds %g) and was stopped: %s",
                       tl_budget->limit_s, tl_budget->max_seconds, message);
        return;
    }
    hd_reply_error(out, http, code, field, "%s", message);
}

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

/* The stored body says "cached":false; a hit answers it with true.  The
 * flag is a top-level field written after every history, so its last
 * occurrence is the one. */
char *hd_mark_cached(char *body)
{
    static const char from[] = "\"cached\":false", to[] = "\"cached\":true";
    char *at = NULL, *p = body;
    while ((p = strstr(p, from)) != NULL)
        at = p++;
    if (!at)
        return body;
    memcpy(at, to, sizeof to - 1);
    memmove(at + sizeof to - 1, at + sizeof from - 1, strlen(at + sizeof from - 1) + 1);
    return body;
}

/* The format of the answer: the request's, else the transport's. */
static int choose_format(hd_solve_req *req, hd_accept accept, hd_reply *out)
{
    hd_output *o = &req->output;
    if (!o->format_given)
        o->format = accept == HD_ACCEPT_CSV ? HD_FORMAT_CSV : HD_FORMAT_JSON;
    if (o->format != HD_FORMAT_CSV)
        return 0;
    if (accept == HD_ACCEPT_JSON_ONLY) {
        hd_reply_error(out, 400, "invalid_value", "format",
                       "format \"csv\" is not available here: every answer is a JSON line");
        return -1;
    }
    if (req->options.history == 0) {
        hd_reply_error(out, 400, "invalid_value", "options.history",
                       "a csv answer is the history table: options.history must be at least 2 "
                       "samples (0 asks for none)");
        return -1;
    }
    return 0;
}

void hd_solve_as(const char *json, size_t len, cache_db *db, hd_accept accept, hd_reply *out,
                 hd_cache_state *state)
{
    hd_solve_req req;
    ci_result res;
    ci_error err;
    ci_status st;
    double t0, ms;
    char *key = NULL;

    if (state)
        *state = HD_CACHE_NONE;
    out->http_status = 500;
    out->body = NULL;
    out->content_type = NULL;
    if (hd_parse_solve(json, len, &req, out) != 0 || choose_format(&req, accept, out) != 0)
        return;
    int csv = req.output.format == HD_FORMAT_CSV;
    if (db && (key = hd_canonical_request(&req)) != NULL) {
        char *hit = NULL;
        size_t hit_len = 0;
        if (cache_get(db, key, &hit, &hit_len) == CACHE_OK) {
            free(key);
            out->body = csv ? hit : hd_mark_cached(hit);
            out->http_status = 200;
            out->content_type = csv ? HD_CSV_TYPE : NULL;
            if (state)
                *state = HD_CACHE_HIT;
            return;
        }
        if (state)
            *state = HD_CACHE_MISS;
    }

    ci_work work;
    ci_estimate_work(req.model, &req.params, &req.options, &work);
    if (hd_budget_admit(&req.options, &work, out) != 0) {
        free(key);
        if (state && *state == HD_CACHE_MISS)
            *state = HD_CACHE_NONE;
        return;
    }
    memset(&res, 0, sizeof res);
    memset(&err, 0, sizeof err);
    t0 = now_ms();
    st = ci_solve(req.model, &req.params, &req.options, &res, &err);
    ms = now_ms() - t0;
    if (st != CI_OK) {
        free(key);
        hd_reply_core_error(out, st, &err);
        return;
    }
    out->body = csv ? hd_solve_csv(&req, &res) : hd_solve_response(&req, &res, ms);
    ci_result_free(&res);
    if (out->body) {
        out->http_status = 200;
        out->content_type = csv ? HD_CSV_TYPE : NULL;
        /* A failed cache write still answers the request. */
        if (key && cache_put(db, key, out->body, strlen(out->body)) != CACHE_OK && state)
            *state = HD_CACHE_WRITE_FAILED;
    } else {
        hd_reply_error(out, 500, "out_of_memory", NULL, "the response could not be allocated");
    }
    free(key);
}

void hd_solve_cached(const char *json, size_t len, cache_db *db, hd_reply *out,
                     hd_cache_state *state)
{
    hd_solve_as(json, len, db, HD_ACCEPT_JSON, out, state);
}

void hd_solve(const char *json, size_t len, hd_reply *out)
{
    hd_solve_cached(json, len, NULL, out, NULL);
}
