/*
 * handler.c - the solve request handler: request -> core -> reply, and the
 * mapping of failures to HTTP statuses and exit codes.  See handler.h.
 */
#include "handler.h"

#include "cache.h"
#include "clock.h"
#include "note.h"
#include "response.h"
#include "solve_ranges.h"
#include "svg_history.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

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

void hd_put_fo_versions(jwriter *w)
{
    jw_obj(w, "versions");
    jw_str(w, "service", CI_VERSION, 32);
    jw_str(w, "first_order", CI_MODEL_VERSION_FO, 32);
    jw_end_obj(w);
}

void hd_put_analysis_tail(jwriter *w, long solves, int threads, double ms)
{
    jw_obj(w, "cost");
    jw_long(w, "solves", solves);
    jw_long(w, "threads", threads);
    jw_num(w, "compute_ms", ms);
    jw_end_obj(w);
    jw_bool(w, "cached", 0);
    hd_put_fo_versions(w);
    jw_end_obj(w);
    hd_note_solves(CI_MODEL_FIRST_ORDER, solves); /* every analysis solves first-order */
}

int hd_cache_answer(struct cache_db *db, const char *key, hd_reply *out, hd_cache_state *state)
{
    char *hit = NULL;
    size_t hit_len = 0;
    if (!db || !key)
        return 0;
    if (cache_get(db, key, &hit, &hit_len) != CACHE_OK) {
        if (state)
            *state = HD_CACHE_MISS;
        return 0;
    }
    hd_note_answer(hit, hit_len);
    out->body = hd_mark_cached(hit);
    out->http_status = 200;
    hd_note_cache_hit();
    if (state)
        *state = HD_CACHE_HIT;
    return 1;
}

void hd_cache_keep(struct cache_db *db, const char *key, const hd_reply *out, hd_cache_state *state)
{
    if (!db || !key)
        return;
    hd_note_cache_miss();
    hd_note_answer(out->body, strlen(out->body));
    if (cache_put(db, key, out->body, strlen(out->body)) != CACHE_OK && state)
        *state = HD_CACHE_WRITE_FAILED;
}

/* The format of the answer: the request's, else the transport's. */
static int choose_format(hd_solve_req *req, hd_accept accept, hd_reply *out)
{
    hd_output *o = &req->output;
    if (!o->format_given) {
        o->format = accept == HD_ACCEPT_CSV ? HD_FORMAT_CSV : HD_FORMAT_JSON;
        /* a picture is of the whole answer: a request for parts stays JSON */
        if (accept == HD_ACCEPT_SVG && !o->fields_given && !o->series_given)
            o->format = HD_FORMAT_SVG;
    }
    if (o->format == HD_FORMAT_JSON)
        return 0;
    const char *name = o->format == HD_FORMAT_CSV ? "csv" : "svg";
    if (accept == HD_ACCEPT_JSON_ONLY) {
        hd_reply_error(out, 400, "invalid_value", "format",
                       "format \"%s\" is not available here: every answer is a JSON line", name);
        return -1;
    }
    if (req->options.history == 0) {
        hd_reply_error(out, 400, "invalid_value", "options.history",
                       "a%s %s answer is the history %s: options.history must be at least 2 "
                       "samples (0 asks for none)",
                       o->format == HD_FORMAT_CSV ? "" : "n", name,
                       o->format == HD_FORMAT_CSV ? "table" : "picture");
        return -1;
    }
    return 0;
}

/* The media type of an answer in format f (NULL: JSON). */
static const char *type_of(hd_format f)
{
    return f == HD_FORMAT_CSV ? HD_CSV_TYPE : f == HD_FORMAT_SVG ? HD_SVG_TYPE : NULL;
}

/* The stored answer of key, if any: 1 with out the hit (a JSON one marked
   cached; a table or picture as stored). */
static int solve_hit(cache_db *db, const char *key, hd_format f, hd_reply *out,
                     hd_cache_state *state)
{
    char *hit = NULL;
    size_t hit_len = 0;
    if (cache_get(db, key, &hit, &hit_len) != CACHE_OK) {
        if (state)
            *state = HD_CACHE_MISS;
        return 0;
    }
    hd_note_answer(hit, hit_len);
    out->body = f == HD_FORMAT_JSON ? hd_mark_cached(hit) : hit;
    out->http_status = 200;
    out->content_type = type_of(f);
    hd_note_cache_hit();
    if (state)
        *state = HD_CACHE_HIT;
    return 1;
}

/* The computed answer of req in its format (worst: the ranges' worst case,
   or NULL); NULL when out of memory. */
static char *solve_body(const hd_solve_req *req, const ci_result *res, double ms,
                        const hd_worst *worst)
{
    hd_format f = req->output.format;
    char *body = f == HD_FORMAT_CSV   ? hd_solve_csv(req, res)
                 : f == HD_FORMAT_SVG ? svg_history(req, res)
                                      : hd_solve_response(req, res, ms);
    return worst && body ? hd_worst_insert(body, req, worst) : body;
}

void hd_solve_as(const char *json, size_t len, cache_db *db, hd_accept accept, hd_reply *out,
                 hd_cache_state *state)
{
    hd_solve_req req;
    ci_result res;
    ci_error err;
    char *key = NULL;

    if (state)
        *state = HD_CACHE_NONE;
    out->http_status = 500;
    out->body = NULL;
    out->content_type = NULL;
    if (hd_parse_solve(json, len, &req, out) != 0 || choose_format(&req, accept, out) != 0)
        return;
    if (db && (key = hd_canonical_request(&req)) != NULL &&
        solve_hit(db, key, req.output.format, out, state)) {
        free(key);
        return;
    }
    hd_worst worst;
    int ranged = req.ranges.on[0] || req.ranges.on[1];
    /* with ranges req becomes the worst sample's request */
    int refused = ranged && hd_solve_worst(&req, out, &worst) != 0;
    if (!refused) {
        ci_work work;
        ci_estimate_work(req.model, &req.params, &req.options, &work);
        refused = hd_budget_admit(&req.options, &work, out) != 0;
    }
    if (refused) {
        free(key);
        if (state && *state == HD_CACHE_MISS)
            *state = HD_CACHE_NONE;
        return;
    }
    memset(&res, 0, sizeof res);
    memset(&err, 0, sizeof err);
    double t0 = clock_ms();
    ci_status st = ci_solve(req.model, &req.params, &req.options, &res, &err);
    double ms = clock_ms() - t0;
    if (st != CI_OK) {
        free(key);
        hd_reply_core_error(out, st, &err);
        return;
    }
    hd_note_solves(res.model, 1);
    out->body = solve_body(&req, &res, ms, ranged ? &worst : NULL);
    ci_result_free(&res);
    if (out->body) {
        out->http_status = 200;
        out->content_type = type_of(req.output.format);
        hd_cache_keep(db, key, out, state); /* a failed cache write still answers */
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
