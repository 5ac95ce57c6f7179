/*
 * boundary_handler.h - POST /v1/boundary and `colimpact boundary`
 * (boundary_handler.c): the region boundaries on one line of the (m, v)
 * plane.
 */
#ifndef COLIMPACT_BOUNDARY_HANDLER_H
#define COLIMPACT_BOUNDARY_HANDLER_H

#include "handler.h"

struct cache_db;

/* Boundary request: {"e", "alpha", "N", exactly one of "v" (m varies) and
   "m" (v varies), "range": [lo, hi] of the varied one, "levels": [C_R, ...],
   "tolerance" (relative, in the varied parameter), "scan" (nodes per
   decade)} -> every boundary point on that line, ordered, with its kind
   (crossing or jump), bracket, C_R and region on each side.  Validated
   strictly (400 naming the field); budgeted (hd_budget_admit); cached in db
   (may be NULL) by the canonical request and the versions: a cached answer
   says "cached":true.  Always fills *out. */
void hd_boundary(const char *json, size_t len, int threads, struct cache_db *db, hd_reply *out,
                 hd_cache_state *state);

#endif
