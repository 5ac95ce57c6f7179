/*
 * svg_history.h - a solve answer as a picture (svg_history.c): the four
 * panels of its history (mass displacement, mass velocity, flexural
 * amplitude, average axial load) against time.
 */
#ifndef COLIMPACT_SVG_HISTORY_H
#define COLIMPACT_SVG_HISTORY_H

#include "request.h"

/* The history of res (n_hist >= 2) for req: contact intervals shaded, the
   C_R moment and the primary peak marked, the linear solution of the same
   parameters dashed beside another model's, model and parameters in the
   caption; SI axes (ms, mm, m/s, kN) when the request was physical.  A
   malloc'd SVG document, or NULL when out of memory. */
char *svg_history(const hd_solve_req *req, const ci_result *res);

#endif
