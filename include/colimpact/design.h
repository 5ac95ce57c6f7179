/*
 * design.h - design answers in SI: for a physical column whose impact speed
 * (or attached mass) is left free, the speeds (or masses) at which it stays
 * in the linear region (C_R >= CI_CR_LINEAR: it rebounds without loss) or
 * does not collapse (C_R > 0), as intervals, from the boundary points of
 * its line in the (m, v) plane (boundary.h).  m is proportional to the
 * mass and v to the impact speed, everything else fixed, so the line is
 * one of constant v (mass free) or constant m (speed free).
 *
 * Accuracy.  Each interval end that is a boundary point carries the
 * first-order model's C_R error bound there (the one ci_solve reports for
 * the adaptive solve: against the converged finite element answer,
 * docs/model.md) and, for a crossing, what that bound moves the point by:
 * the bound over the slope of C_R along the line.  A jump's position has
 * no such bound (C_R is discontinuous there).
 *
 * Ownership.  The caller owns the request; ci_design_find() allocates the
 * intervals and the line's points, released by ci_design_free().  No
 * global state, no I/O; thread-safe.
 */
#ifndef CI_DESIGN_H
#define CI_DESIGN_H

#include "colimpact/boundary.h"

typedef enum { CI_TARGET_LINEAR = 0, CI_TARGET_NO_COLLAPSE } ci_target;

#define CI_DESIGN_SAMPLES_DEFAULT 9 /* samples per ranged quantity */
#define CI_DESIGN_SAMPLES_MIN     2
#define CI_DESIGN_SAMPLES_MAX     33

/* One interval of the free quantity where the target holds: lo and hi in
   SI (m/s or kg) and nondimensional (v or m).  lo_end (hi_end) is 1 where
   the end is the search range's, not a boundary; then the target may hold
   beyond it. */
typedef struct {
    double lo, hi;
    double lo_nd, hi_nd;
    int lo_end, hi_end;
} ci_design_interval;

/* An interval end at a boundary point: its point (in the line's points),
   the first-order C_R error bound there (-1: none holds), what it moves
   the point by (relative, -1 for a jump or without a bound), and the next
   boundary of the other level beyond it (index in the line's points, -1
   if none in the range): the margin to it. */
typedef struct {
    int point;
    double cr_error, x_error;
    int other;
} ci_design_end;

/* The request.  ph: the column, with the free quantity's field ignored.
   lo, hi: the search range of the free quantity in SI (m/s or kg), 0 and 0
   for the line's default range (boundary.h) in SI.  tol, scan, threads,
   solve: as in ci_boundary_req. */
typedef struct {
    ci_physical ph;
    ci_vary free; /* CI_VARY_V: the impact speed v0 is free; CI_VARY_M: the mass */
    ci_target target;
    double lo, hi;
    double tol;
    int scan;
    int threads;
    ci_options solve;
} ci_design_req;

/* The answer; every pointer owned, free with ci_design_free(). */
typedef struct {
    ci_params unit; /* the nondimensional parameters with the free quantity at 1 SI unit */
    ci_scales scales;
    double per_si;          /* nondimensional free quantity per SI unit (v per m/s, m per kg) */
    ci_boundary line;       /* the line's boundary points (x nondimensional) */
    ci_design_interval *ok; /* the intervals where the target holds, increasing */
    int n_ok;
    ci_design_end *ends; /* 2 n_ok: ends[2i] is ok[i]'s lower end, ends[2i+1] its upper */
    ci_region region_lo; /* the region at the range's lower end */
} ci_design;

void ci_design_req_default(ci_design_req *rq);

/* The line of a physical column with the impact speed (free = CI_VARY_V) or
   the mass (CI_VARY_M) left free: the nondimensional parameters with the
   free quantity at 1 m/s or 1 kg (*unit, scales *sc at that value) and the
   factor per SI unit (*per_si).  Validates ph as ci_physical_to_params
   (field "physical.<name>"), the free field excepted.  err may be NULL. */
ci_status ci_physical_line(const ci_physical *ph, ci_vary free, ci_params *unit, ci_scales *sc,
                           double *per_si, ci_error *err);

/* The intervals of rq.  CI_EINVAL naming "physical.<name>", "range",
   "target" or a boundary field; CI_ECANCELLED as ci_boundary_find.  Costs
   the boundary search plus a solve per interval end.  err may be NULL. */
ci_status ci_design_find(const ci_design_req *rq, ci_design *out, ci_error *err);

/* Validate rq as ci_design_find does (the same errors), without any work. */
ci_status ci_design_check(const ci_design_req *rq, ci_error *err);

/* The estimated cost: ci_boundary_estimate of the line and 8 more of its
   solves (the ends' accuracy). */
void ci_design_estimate(const ci_design_req *rq, ci_work *w);

void ci_design_free(ci_design *d);

/* The imperfection and the angle as ranges (the paper stresses how much
   the response moves with e and alpha even when both are tiny): the
   design at samples x samples points of [imp_lo, imp_hi] x [ang_lo,
   ang_hi] (a range with lo == hi is one value; samples 0 = 9, at most 33),
   evenly spaced, ends included. */
typedef struct {
    double imp_lo, imp_hi; /* imperfection amplitude, m */
    double ang_lo, ang_hi; /* angle, degrees, [0, 90) */
    int samples;
} ci_design_ranges;

/* The worst case over the ranges: the design of the sample whose first
   allowable interval ends lowest (the smallest allowable speed or mass),
   where it is, the intervals where the target holds at every sample, and
   C_R over all samples at the worst end (how much it moves across the
   ranges).  Owned: free with ci_design_worst_free(). */
typedef struct {
    ci_design worst;        /* the worst sample's design */
    double imp, ang;        /* where: its imperfection (m) and angle (degrees) */
    ci_design_interval *ok; /* where the target holds at every sample (SI and nondimensional
                               of the worst sample's line), increasing */
    int n_ok;
    double at;             /* the worst end, SI (NaN when no sample has an end) */
    double cr_min, cr_max; /* raw C_R over the samples at it */
    int n_samples;
    long solves; /* every sample's, and those at the worst end */
} ci_design_worst;

/* The worst case of rq over rg (rq->ph's imperfection and angle replaced by
   the samples').  CI_EINVAL naming "physical.imperfection",
   "physical.angle_deg" or a field of ci_design_find; costs n_samples
   designs.  err may be NULL. */
ci_status ci_design_worst_case(const ci_design_req *rq, const ci_design_ranges *rg,
                               ci_design_worst *out, ci_error *err);

void ci_design_worst_free(ci_design_worst *w);

#endif
