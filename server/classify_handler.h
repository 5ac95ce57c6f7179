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
   N default 0, 0, 1).  The map and the direct solve go through the bound
   work budget (handler.h hd_budget_admit): 422 limit_exceeded over it, 503
   deadline_exceeded when stopped at the deadline. */
void hd_classify(const char *const query[5], int threads, struct cache_db *db, hd_reply *out,
                 hd_cache_state *state);

#endif
