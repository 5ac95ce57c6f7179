/*
 * handler.h - the one solve request handler of colimpact.
 *
 * Both transports (the command line now, HTTP later) call hd_solve() on the
 * request body and send back hd_reply.body with hd_reply.http_status (the
 * command line turns the status into its exit code with hd_exit_code()).
 * The contract is api/openapi.yaml.
 *
 * The work is split in three steps so that a cache can sit between them:
 *
 *   hd_parse_solve()        JSON text -> validated hd_solve_req   (request.c)
 *   hd_canonical_request()  hd_solve_req -> canonical text, a cache key
 *   ci_solve()              the core
 *   hd_solve_response()     request + result -> response JSON     (response.c)
 *
 * Errors are JSON objects {"error": {"code", "message", "field"}} with an HTTP
 * status: 400 malformed or invalid request, 413 body over HD_MAX_BODY, 422
 * valid request the model cannot answer, 500 out of memory.
 *
 * Thread-safe: no global state (cJSON's global error pointer is not used).
 * Never calls setlocale: the number parser relies on the "C" locale.
 */
#ifndef COLIMPACT_HANDLER_H
#define COLIMPACT_HANDLER_H

#include <stdatomic.h>
#include <stddef.h>
#include "colimpact.h"
#include "output.h"

#define HD_MAX_BODY (1024u * 1024u) /* bytes of a request body (413 above) */

/* A reply: HTTP status and a malloc'd JSON text (no trailing newline) that
   the caller releases with free().  body is NULL only when even the error
   text could not be allocated (then http_status is 500). */
typedef struct hd_reply_s {
    int http_status;
    char *body;
    /* A media type other than application/json (a static string), or NULL
       for JSON.  Set only by hd_solve_as on a CSV answer. */
    const char *content_type;
} hd_reply;

/* A validated solve request: everything ci_solve() needs, defaults filled. */
typedef struct {
    ci_model model;     /* as requested; CI_MODEL_AUTO lets the core choose */
    ci_params params;   /* validated; derived from phys when physical != 0 */
    ci_options options; /* validated; damping resolved to c_u, c_f */
    int physical;       /* 1: the request gave "physical" (SI) input */
    ci_physical phys;   /* the SI input (when physical) */
    ci_scales scales;   /* nondimensional -> SI factors (when physical) */
    hd_output output;   /* what of the answer is written, and how */
} hd_solve_req;

/* The whole solve: parse and validate json[0..len) (not necessarily
   NUL-terminated), run the core, write the response.  Always fills *out;
   the caller frees out->body. */
void hd_solve(const char *json, size_t len, hd_reply *out);

struct cache_db;

/* What the cache did for one request. */
typedef enum {
    HD_CACHE_NONE = 0,    /* no cache, or the request failed before a lookup */
    HD_CACHE_HIT,         /* answered from the cache ("cached":true) */
    HD_CACHE_MISS,        /* computed and stored */
    HD_CACHE_WRITE_FAILED /* computed, not stored: the store failed or the writer queue was full */
} hd_cache_state;

/* hd_solve with a result cache (db may be NULL: then it is hd_solve).  The
   key is hd_canonical_request; a hit returns the stored body with
   "cached":true, byte for byte otherwise. */
void hd_solve_cached(const char *json, size_t len, struct cache_db *db, hd_reply *out,
                     hd_cache_state *state);

/* The media type of the CSV answers. */
#define HD_CSV_TYPE "text/csv; charset=utf-8; header=present"

/* Which answer formats a transport takes. */
typedef enum {
    HD_ACCEPT_JSON = 0, /* JSON unless the request says "format": "csv" */
    HD_ACCEPT_CSV,      /* CSV unless the request says "format": "json" (Accept: text/csv) */
    HD_ACCEPT_JSON_ONLY /* JSON lines only (batch): "format": "csv" is a 400 */
} hd_accept;

/* hd_solve_cached for a transport that takes the formats accept says.  A
   CSV answer has out->content_type "text/csv; charset=utf-8; header=present";
   errors are JSON whatever was asked. */
void hd_solve_as(const char *json, size_t len, struct cache_db *db, hd_accept accept, hd_reply *out,
                 hd_cache_state *state);

/* Exit code of the command line for an HTTP status: 2xx -> 0; 400, 413 and
   other 4xx -> 2 (bad request); 422, 5xx and anything else -> 1 (the
   computation failed). */
int hd_exit_code(int http_status);

/* Parse and validate a solve request.  Returns 0 with *req filled, or -1
   with *err set to the error reply (400, or 413 if len > HD_MAX_BODY; 500
   with a NULL body if even the error text could not be allocated); *err is
   untouched on success. */
int hd_parse_solve(const char *json, size_t len, hd_solve_req *req, hd_reply *err);

/* Canonical text of a validated request: fixed key order, every default
   written out, numbers in their shortest exact form, the service and model
   versions included.  Two requests get the same text exactly when they ask
   the core the same question (key order, number spelling, omitted defaults
   and damping ratios versus coefficients do not matter).  malloc'd; NULL if
   out of memory. */
char *hd_canonical_request(const hd_solve_req *req);

/* Response JSON (status 200) for a request and the core's result, with the
   measured compute time.  malloc'd; NULL if out of memory.  Does not free
   res. */
char *hd_solve_response(const hd_solve_req *req, const ci_result *res, double compute_ms);

/* The history of a solve answer as CSV (csv.c): a header line, one row per
   sample of the chosen series (req->output.series), SI columns after the
   others for a physical request.  malloc'd; NULL if out of memory. */
char *hd_solve_csv(const hd_solve_req *req, const ci_result *res);

/* 1 when res carries every history series (n_hist > 0). */
int hd_has_history(const ci_result *res);
/* The samples of series s (NULL for contact, which is flags). */
const double *hd_series_data(const ci_result *res, hd_series s);
/* The nondimensional -> SI factor of series s. */
double hd_series_scale(const ci_scales *sc, hd_series s);

/* Error JSON text {"error":{"code":code,"message":message,"field":field}};
   field NULL or "" gives null.  malloc'd; NULL if out of memory. */
char *hd_error_body(const char *code, const char *message, const char *field);

/* Fill *out with an error reply (printf-style message). */
#if defined(__GNUC__)
__attribute__((format(printf, 5, 6)))
#endif
void hd_reply_error(hd_reply *out, int http_status, const char *code,
                    const char *field, const char *fmt, ...);

/* Fill *out with the reply for a failed core call: CI_EINVAL -> 400
   "invalid_request", CI_EUNSTABLE -> 422 "unstable_step", CI_ELIMIT -> 422
   "limit_exceeded", CI_EMODEL -> 422 "model_error", CI_ENOTIMPL -> 422
   "not_implemented", CI_ENOMEM -> 500 "out_of_memory", CI_ECANCELLED -> 503
   "deadline_exceeded" (field options.max_seconds; the message names the
   limit that applied); the field and message are the core's. */
void hd_reply_core_error(hd_reply *out, ci_status status, const ci_error *err);

/* ---- the work budget of a request ------------------------------------ *
 * A transport with a deadline (the HTTP server) binds an hd_budget to the
 * thread that handles a request; every handler then estimates the work
 * before doing any (ci_estimate_work and its sweep / regions forms) and
 * refuses what exceeds the limit with 422 "limit_exceeded" (field: what
 * drives the product), and hands the core the cancel flag: a computation
 * past the deadline, or whose client went away, stops and answers 503
 * "deadline_exceeded".  The limit is options.max_seconds when the request
 * gives one, at most max_seconds of the budget.  Without a bound budget
 * (the command line) only options.max_seconds applies, and only to the
 * estimate: no deadline. */
typedef struct {
    double max_seconds;       /* the server's limit per request, 0 = none */
    atomic_int cancel;        /* set by the transport: 1 deadline, 2 client gone */
    atomic_llong deadline_us; /* CLOCK_MONOTONIC microseconds; the handler may bring it
                                 forward (options.max_seconds); 0 = none */
    long long start_us;       /* when the computation started */
    double limit_s;           /* the limit that applied (for the messages) */
    double estimated;         /* estimated seconds admitted so far (a batch's items add up) */
    double defer_above_s;     /* > 0: work estimated above it is not done here (deferred) */
    int deferred;             /* set by hd_budget_admit: the request must run elsewhere */
} hd_budget;

/* Bind b (NULL: none) to the calling thread for the requests it handles
   next.  The caller owns b and keeps it alive while bound. */
void hd_budget_bind(hd_budget *b);

/* Admit work w for options opt under the bound budget (or opt->max_seconds
   alone): 0 with opt->cancel set to the budget's flag, or -1 with out the
   422 limit_exceeded reply.  Work within the limits but estimated (with
   what the request admitted before) above the budget's defer_above_s is
   not admitted either: -1, the budget marked deferred and out a 503 that
   the transport does not send; it runs the request again where long work
   may run (the HTTP server's long lane), with defer_above_s 0. */
int hd_budget_admit(ci_options *opt, const ci_work *w, hd_reply *out);

/* 1 when the bound budget has deferred the request (a batch stops at
   once: its items run again elsewhere). */
int hd_budget_deferred(void);

/* A stored answer's "cached":false (its last occurrence) made true, in
   place; returns body. */
char *hd_mark_cached(char *body);

/* The pieces of request parsing that the sweep and regions parsers share. */
struct cJSON;
/* Strict syntax (413 above HD_MAX_BODY, 400 bad_json) then cJSON; *root
   to be freed with cJSON_Delete.  0 or -1 with err set. */
int hd_parse_json(const char *json, size_t len, struct cJSON **root, hd_reply *err);
/* A params object at path (keys m, v, e, alpha, N, eps_E; m and v required
   except the one named optional, may be NULL).  No range checks. */
int hd_parse_params(const struct cJSON *o, const char *path, const char *optional, ci_params *p,
                    hd_reply *err);
/* The solve options object (o may be NULL: defaults), checked by the core.
   model: for auto and fe, options.tolerance is the target on C_R
   (ci_options.accuracy); otherwise the integrator's tolerance. */
int hd_parse_options(const struct cJSON *o, const ci_params *p, ci_model model, ci_options *opt,
                     hd_reply *err);

#endif
