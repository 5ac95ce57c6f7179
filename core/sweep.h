/*
 * sweep.h - C_R and peak-load sweeps along m or v (the paper's Figs. 8, 9,
 * 12 and 14), solved in parallel, and Hoff's constant-rate problem (the
 * m -> infinity limit of the peak load).  Units as in colimpact.h.
 */
#ifndef CI_SWEEP_H
#define CI_SWEEP_H

#include "colimpact.h"

#define CI_SWEEP_MAX   10000 /* points of one sweep */
#define CI_THREADS_MAX 64

typedef enum { CI_VARY_M = 0, CI_VARY_V } ci_vary;

/* One point of a sweep. */
typedef struct {
    double m, v;       /* the point's parameters */
    ci_status status;  /* CI_OK, or why this point has no answer */
    double cr, cr_raw; /* primary C_R, clipped and raw */
    ci_region region;
    double peak_load_primary; /* largest compression before the C_R moment, units of P_E */
    double linear_peak_load;  /* the linear solution's peak, same parameters */
    long steps;
    ci_model model; /* the model that answered (auto chooses point by point) */
} ci_sweep_point;

/* Solve base with m (vary = CI_VARY_M) or v replaced by values[i], i < n,
 * on up to threads worker threads (1: the calling thread only).  Every solve
 * uses opt with history 0 and cr_only set.  A point the model cannot answer
 * carries its status (the sweep goes on); the call itself fails (CI_EINVAL,
 * err set) only for bad arguments: base, options, n outside [1,
 * CI_SWEEP_MAX], a value that makes the parameters invalid; and CI_ECANCELLED
 * when opt->cancel was set during the sweep (the points not solved carry
 * CI_ECANCELLED; the flag is read between points and inside every solve).  out has n
 * elements, owned by the caller.  Allocates nothing; thread-safe. */
ci_status ci_sweep(ci_model model, const ci_params *base, const ci_options *opt, ci_vary vary,
                   const double *values, int n, int threads, ci_sweep_point *out, ci_error *err);

/* The estimated cost of that ci_sweep (colimpact.h ci_estimate_work per
   point, cr_only): the sum over 1 + 0.7 (threads - 1), at least the
   slowest point, and the threads' start; field "points".  Fills *w. */
void ci_sweep_estimate(ci_model model, const ci_params *base, const ci_options *opt, ci_vary vary,
                       const double *values, int n, int threads, ci_work *w);

#endif
