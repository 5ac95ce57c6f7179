/*
 * sweep.h - C_R and peak-load sweeps along m or v (the paper's Figs. 8, 9,
 * 12 and 14), solved in parallel, and Hoff's constant-rate problem (the
 * m -> infinity limit of the peak load).  Units as in colimpact.h.
 */
#ifndef CI_SWEEP_H
#define CI_SWEEP_H

#include "colimpact/colimpact.h"

#define CI_SWEEP_MAX   10000 /* points of one sweep */
#define CI_THREADS_MAX 64

typedef enum { CI_VARY_M = 0, CI_VARY_V } ci_vary;

/* One point of a sweep. */
typedef struct {
    double m, v;       /* the point's parameters */
    ci_status status;  /* CI_OK, or why this point has no answer */
    ci_error error;    /* status not CI_OK: the point's solve's error (field, message as
                          ci_solve gave them); zeroed otherwise */
    double cr, cr_raw; /* primary C_R, clipped and raw */
    ci_region region;
    double peak_load_primary; /* largest compression before the C_R moment, units of P_E */
    double linear_peak_load;  /* the linear solution's peak, same parameters */
    long steps;
    ci_model model; /* the model that answered (auto chooses point by point) */
} ci_sweep_point;

/* A sweep: base with m (vary = CI_VARY_M) or v replaced by values[i],
 * i < n, each solved by model.  Everything is borrowed: the caller owns base,
 * opt and values (n elements, nondimensional like ci_params' m and v) and
 * keeps them for the call. */
typedef struct {
    ci_model model;
    const ci_params *base; /* the fixed parameters; its m or v is replaced */
    const ci_options *opt; /* options of every solve (history 0 and cr_only 1 are forced) */
    ci_vary vary;          /* which parameter values[] gives */
    const double *values;  /* the n values of m or v */
    int n;                 /* points, [1, CI_SWEEP_MAX] */
    int threads;           /* worker threads, 1: the calling thread only */
} ci_sweep_req;

/* Solve the sweep rq on up to rq->threads worker threads.  A point the
 * model cannot answer carries its status and its solve's error (the sweep
 * goes on); the call itself fails (CI_EINVAL, err set) only for bad arguments: base, options,
 * n outside [1, CI_SWEEP_MAX], a value that makes the parameters invalid;
 * and CI_ECANCELLED when opt->cancel was set during the sweep (the points
 * not solved carry CI_ECANCELLED; the flag is read between points and
 * inside every solve).  out has rq->n elements, owned by the caller.
 * Allocates nothing; thread-safe. */
ci_status ci_sweep(const ci_sweep_req *rq, ci_sweep_point *out, ci_error *err);

/* The estimated cost of ci_sweep(rq) (colimpact.h ci_estimate_work per
   point, cr_only): the sum over 1 + 0.7 (threads - 1), at least the
   slowest point, and the threads' start, in seconds; field "points".
   Fills *w (the caller's). */
void ci_sweep_estimate(const ci_sweep_req *rq, ci_work *w);

#endif
