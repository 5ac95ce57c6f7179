/*
 * sweep_handler.h - the sweep request handler (sweep_handler.c): C_R and peak loads along m or v.
 */
#ifndef COLIMPACT_SWEEP_HANDLER_H
#define COLIMPACT_SWEEP_HANDLER_H

#include "handler.h"

/* Sweep request (api/openapi.yaml SweepRequest): {"vary": "m"|"v", "values": [...] or
   {"from", "to", "points", "log"}, "fixed": {params, the varied one
   omitted}, "model", "options"} -> {"points": [{m, v, cr, cr_raw, region,
   peak_load (primary), linear_peak_load} or {m, v, error}], ...}.  Always
   fills *out; the caller frees out->body. */
void hd_sweep(const char *json, size_t len, int threads, hd_reply *out);
/* hd_sweep with "format": "csv" or, when the request does not say, accept
   HD_ACCEPT_CSV: the points as a table (header m, v, cr, cr_raw, region,
   peak_load, linear_peak_load, model, error; one row per point), with
   out->content_type HD_CSV_TYPE; with "format": "svg" or, when the request
   does not say, accept HD_ACCEPT_SVG: the sweep as a picture (svg_sweep.h),
   HD_SVG_TYPE.  Accept HD_ACCEPT_JSON_ONLY refuses csv and svg (400 naming
   format).  Errors stay JSON; nothing is cached. */
void hd_sweep_as(const char *json, size_t len, int threads, hd_accept accept, hd_reply *out);

#endif
