/*
 * analysis.h - handlers of the analysis requests built on many solves:
 * sweeps, region maps and the classification of a point from a map.  Same
 * reply type and error objects as the solve handler (handler.h).
 */
#ifndef COLIMPACT_ANALYSIS_H
#define COLIMPACT_ANALYSIS_H

#include "handler.h"

/* Worker threads for an analysis request: the cores (at most
   CI_THREADS_MAX). */
int hd_threads(void);

/* Sweep request (interface.md): {"vary": "m"|"v", "values": [...] or
   {"from", "to", "points", "log"}, "fixed": {params, the varied one
   omitted}, "model", "options"} -> {"points": [{m, v, cr, cr_raw, region,
   peak_load (primary), linear_peak_load} or {m, v, error}], ...}.  Always
   fills *out; the caller frees out->body. */
void hd_sweep(const char *json, size_t len, int threads, hd_reply *out);
/* hd_sweep with "format": "csv" or, when the request does not say, accept
   HD_ACCEPT_CSV: the points as a table (header m, v, cr, cr_raw, region,
   peak_load, linear_peak_load, model, error; one row per point), with
   out->content_type HD_CSV_TYPE.  Errors stay JSON. */
void hd_sweep_as(const char *json, size_t len, int threads, hd_accept accept, hd_reply *out);

struct cache_db;

/* Regions request (interface.md): {"e", "alpha", "N", "m_range": [lo, hi],
   "v_range": [lo, hi], "grid": [nodes m, nodes v], "tol_m", "format":
   "json"|"svg", "options"} -> the interaction curves as JSON, or the map as
   SVG (*svg = 1).  Cached in db (may be NULL) by the canonical request and
   the versions; a cached JSON answer says "cached":true.  Always fills *out. */
void hd_regions(const char *json, size_t len, int threads, struct cache_db *db, hd_reply *out,
                hd_cache_state *state, int *svg);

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
