/*
 * classify_handler.h - the classification of one point (classify_handler.c).
 */
#ifndef COLIMPACT_CLASSIFY_HANDLER_H
#define COLIMPACT_CLASSIFY_HANDLER_H

#include "handler.h"

struct cache_db;

/* GET /v1/classify?m=&v=&e=&alpha=&N=: the region of (m, v) from the
   cached boundaries of the default box for (e, alpha, N) (computed and
   cached on a miss); a point within the refinement tolerance of a
   boundary, outside the box or on a line that a curve does not cross is
   solved directly.  query: the five values as text (NULL: absent; e, alpha,
   N default 0, 0, 1); each given value must be a JSON number (no empty
   value, no NaN or inf text, no hex, no spaces), else a 400 naming it.  The map and the direct
   solve go through the bound work budget (handler.h hd_budget_admit): 422 limit_exceeded over it,
   503 deadline_exceeded when stopped at the deadline. */
void hd_classify(const char *const query[5], int threads, struct cache_db *db, hd_reply *out,
                 hd_cache_state *state);

/* One query parameter as the transport decoded it (percent-decoding done):
   key of key_len bytes, value NULL when the parameter had no '='. */
typedef struct {
    char *key;
    size_t key_len;
    char *value;
} hd_query_arg;

/* A request target's query parameters in their order, repeats kept; the
   strings owned (hd_query_free).  Zero-initialise. */
typedef struct {
    hd_query_arg *args;
    int n, cap;
    int oom; /* a parameter could not be stored: answered 500 */
} hd_query;

/* Append a copy of one parameter (value NULL: no '='); on failure sets
   q->oom. */
void hd_query_add(hd_query *q, const char *key, size_t key_len, const char *value,
                  size_t value_len);
void hd_query_free(hd_query *q);

/* The query checked (each of m, v, e, alpha, N at most once and nothing
   else, else a 400 duplicate_field or unknown_field naming the parameter),
   then hd_classify. */
void hd_classify_query(const hd_query *q, int threads, struct cache_db *db, hd_reply *out,
                       hd_cache_state *state);

#endif
