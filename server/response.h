/*
 * response.h - a solve answer written as JSON (response.c) or as the
 * history table in CSV (csv.c), and the history series both read.
 */
#ifndef COLIMPACT_RESPONSE_H
#define COLIMPACT_RESPONSE_H

#include "colimpact/colimpact.h"
#include "output.h"
#include "request.h"

/* Response JSON (status 200) for a request and the core's result, with the
   measured compute time.  malloc'd; NULL if out of memory.  Does not free
   res. */
char *hd_solve_response(const hd_solve_req *req, const ci_result *res, double compute_ms);

/* The history of a solve answer as CSV (csv.c): a header line, one row per
   sample of the chosen series (req->output.series), SI columns after the
   others for a physical request.  malloc'd; NULL if out of memory. */
char *hd_solve_csv(const hd_solve_req *req, const ci_result *res);

/* 1 when res carries every history series (n_hist > 0). */
int hd_has_history(const ci_result *res);
/* The samples of series s (NULL for contact, which is flags). */
const double *hd_series_data(const ci_result *res, hd_series s);
/* The nondimensional -> SI factor of series s. */
double hd_series_scale(const ci_scales *sc, hd_series s);

#endif
