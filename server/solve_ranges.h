/*
 * solve_ranges.h - a solve whose imperfection and angle are ranges
 * (solve_ranges.c): the worst case over them, and its place in the answer.
 */
#ifndef COLIMPACT_SOLVE_RANGES_H
#define COLIMPACT_SOLVE_RANGES_H

#include "request.h"

/* The worst case found: where (e and alpha, or imperfection in m and
   angle in degrees, as the request gave them), raw C_R over the samples,
   and how many. */
typedef struct {
    double at[2];
    double cr_min, cr_max;
    int n;
} hd_worst;

/* For a request with ranges (req->ranges): every sample solved to its C_R
   moment (C_R only) under the bound budget, the lowest C_R kept; *req is
   then the request at that sample (params, and physical with its derived
   scales).  0 with *w filled, or -1 with out set (400 for a sample outside
   the limits, the budget's 422 or 503, the solve's error). */
int hd_solve_worst(hd_solve_req *req, hd_reply *out, hd_worst *w);

/* body (a JSON solve answer, malloc'd) with "worst_case" added before its
   "cached": the ranges, where the worst is, C_R over the samples.  Returns the new body (body
   freed), or NULL when out of memory (body freed too). */
char *hd_worst_insert(char *body, const hd_solve_req *req, const hd_worst *w);

#endif
