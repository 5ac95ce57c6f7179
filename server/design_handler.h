/*
 * design_handler.h - POST /v1/design and `colimpact design`
 * (design_handler.c): allowable impact speed or mass of a physical column,
 * in SI.
 */
#ifndef COLIMPACT_DESIGN_HANDLER_H
#define COLIMPACT_DESIGN_HANDLER_H

#include "handler.h"

struct cache_db;

/* Design request: {"physical": {the solve's physical object without "v0"
   or without "mass"}, "target": "linear" | "no_collapse", "range": [lo, hi]
   of the free quantity in SI (m/s or kg), "tolerance", "scan"} -> the
   intervals of the free quantity where the target holds, in SI and
   nondimensional, each end with its accuracy and the margin to the other
   boundary; the line's boundary points.  Validated strictly (400 naming the
   field); budgeted; cached in db (may be NULL) like solves.  Always fills
   *out. */
void hd_design(const char *json, size_t len, int threads, struct cache_db *db, hd_reply *out,
               hd_cache_state *state);

#endif
