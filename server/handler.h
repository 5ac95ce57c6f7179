/*
 * handler.h - the one solve request handler of colimpact.
 *
 * Both transports (the command line and the HTTP server) call hd_solve_as()
 * on the request body and send back hd_reply.body with hd_reply.http_status
 * (the command line turns the status into its exit code with
 * hd_exit_code()).  The contract is api/openapi.yaml.
 *
 * The work is split in three steps so that a cache can sit between them:
 *
 *   hd_parse_solve()        JSON text -> validated hd_solve_req   (request.h)
 *   hd_canonical_request()  hd_solve_req -> canonical text, a cache key
 *   ci_solve()              the core
 *   hd_solve_response()     request + result -> response JSON     (response.h)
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
#include "budget.h"
#include "colimpact/colimpact.h"
#include "output.h"
#include "jsonw.h"
#include "reply.h"
#include "request.h"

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

/* The media type of the pictures. */
#define HD_SVG_TYPE "image/svg+xml"

/* Which answer formats a transport takes. */
typedef enum {
    HD_ACCEPT_JSON = 0,  /* JSON unless the request says "format": "csv" or "svg" */
    HD_ACCEPT_CSV,       /* CSV unless the request says another format (Accept: text/csv) */
    HD_ACCEPT_JSON_ONLY, /* JSON lines only (batch): "format": "csv" or "svg" is a 400 */
    HD_ACCEPT_SVG        /* SVG unless the request says another (Accept: image/svg+xml) */
} hd_accept;

/* hd_solve_cached for a transport that takes the formats accept says.  A
   CSV answer has out->content_type "text/csv; charset=utf-8; header=present";
   errors are JSON whatever was asked. */
void hd_solve_as(const char *json, size_t len, struct cache_db *db, hd_accept accept, hd_reply *out,
                 hd_cache_state *state);

/* A stored answer's "cached":false (its last occurrence) made true, in
   place; returns body. */
char *hd_mark_cached(char *body);

/* "versions": {service, first_order}: what an analysis answer (and its
   cache key) depends on. */
void hd_put_fo_versions(jwriter *w);

/* The end of an analysis answer (a map, a line, a design): cost {solves,
   threads, compute_ms}, "cached": false, versions {service, first_order},
   and the closing brace of the answer. */
void hd_put_analysis_tail(jwriter *w, long solves, int threads, double ms);

/* The cached JSON answer of key (db and key may be NULL: none): 1 with
   out a 200 of the stored body marked cached and *state HD_CACHE_HIT; 0
   otherwise, *state HD_CACHE_MISS when a lookup was made. */
int hd_cache_answer(struct cache_db *db, const char *key, hd_reply *out, hd_cache_state *state);

/* Store out's body under key (db and key may be NULL: nothing); a failed
   store sets *state HD_CACHE_WRITE_FAILED. */
void hd_cache_keep(struct cache_db *db, const char *key, const hd_reply *out,
                   hd_cache_state *state);

#endif
