/*
 * batch.h - many solve requests in one call, for design tools and for
 * benchmarks that must not pay a process start per solve.  Both transports
 * run every item through hd_batch_item(), so an item's answer is exactly
 * what a single solve of the same text gives.
 *
 *   colimpact batch [FILE|-]  JSON lines in, one answer line per request
 *                             line out (hd_batch_stream)
 *   POST /v1/batch            {"requests": [...]} -> {"results": [...]}
 *                             (hd_batch)
 *
 * A failed item is {"error": {code, message, field}, "status": S} (plus
 * "line": L on the command line), S being the HTTP status the single solve
 * would have had; the other items are answered all the same.
 */
#ifndef COLIMPACT_BATCH_H
#define COLIMPACT_BATCH_H

#include "handler.h"

#include <stdio.h>

#define HD_BATCH_MAX_LINES 100000L      /* request lines of one `colimpact batch` */
#define HD_BATCH_MAX_ITEMS 1000         /* items of one POST /v1/batch */
#define HD_BATCH_MAX_REPLY (128u << 20) /* bytes of one /v1/batch answer */

struct cache_db;

/* One item: hd_solve_cached(json[0..len), db) (db may be NULL: no cache).
   On success out->body is the solve response, byte for byte; on failure
   it is the solve's error object with ,"status":S (and ,"line":line when
   line > 0) added, out->http_status = S.  Always fills *out (body NULL
   only when out of memory, status 500); the caller frees out->body.
   state may be NULL. */
void hd_batch_item(const char *json, size_t len, struct cache_db *db, long line, hd_reply *out,
                   hd_cache_state *state);

/* The command line: read JSON lines from in until EOF, write one answer
   line per request line to out (flushed per line, so a tool can talk to
   it through a pipe).  A line of only blanks (space, tab, CR) is skipped
   but counted in the line numbers; a line over HD_MAX_BODY bytes gets the
   solve's 413 error and is not kept in memory.  After max_lines request
   lines, the next request line gets a too_large error (field "line") and
   reading stops.  Returns the exit code of the worst line (2 bad request
   over 1 computation failed over 0), or 1 if out cannot be written. */
int hd_batch_stream(FILE *in, FILE *out, long max_lines);

/* POST /v1/batch: {"requests": [solve request, ...]} (at most
   HD_BATCH_MAX_ITEMS; a bare array is a 400 naming "requests") ->
   200 {"results": [item, ...]} in order, each item as hd_batch_item gives
   it (line 0), whatever the items' statuses.  Items that would make the
   answer exceed HD_BATCH_MAX_REPLY bytes are not computed and get a 413
   too_large item.  A malformed body is a 400 (413 over HD_MAX_BODY).
   Always fills *out; the caller frees out->body.  *hits and *misses (may
   be NULL) count the items answered from and stored to the cache. */
void hd_batch(const char *json, size_t len, struct cache_db *db, hd_reply *out, int *hits,
              int *misses);

/* hd_batch with the answer bounded by max_reply bytes instead of
   HD_BATCH_MAX_REPLY (the tests use a small bound). */
void hd_batch_limited(const char *json, size_t len, struct cache_db *db, size_t max_reply,
                      hd_reply *out, int *hits, int *misses);

#endif
