/*
 * regions_handler.h - the region map request handler (regions_handler.c), and the threads an
 * analysis request uses.
 */
#ifndef COLIMPACT_REGIONS_HANDLER_H
#define COLIMPACT_REGIONS_HANDLER_H

#include "handler.h"

/* Worker threads for an analysis request: the cores (at most
   CI_THREADS_MAX). */
int hd_threads(void);

struct cache_db;

/* Regions request (api/openapi.yaml RegionsRequest): {"e", "alpha", "N", "m_range": [lo, hi],
   "v_range": [lo, hi], "grid": [nodes m, nodes v], "tol_m", "format":
   "json"|"svg", "options"} -> the interaction curves as JSON, or the map as
   SVG (*svg = 1).  Cached in db (may be NULL) by the canonical request and
   the versions; a cached JSON answer says "cached":true.  Always fills *out. */
void hd_regions(const char *json, size_t len, int threads, struct cache_db *db, hd_reply *out,
                hd_cache_state *state, int *svg);

#endif
