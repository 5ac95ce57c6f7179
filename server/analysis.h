/*
 * analysis.h - handlers of the analysis requests built on many solves:
 * sweeps (and, with issue 4's region maps, regions).  Same reply type and
 * error objects as the solve handler (handler.h).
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

#endif
