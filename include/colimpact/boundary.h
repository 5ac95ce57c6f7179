/*
 * boundary.h - the region boundaries on one line of the (m, v) plane: for
 * fixed e, alpha, N and a fixed v (or m), every m (or v) in a range where
 * the raw primary C_R of the first-order model crosses or jumps across a
 * level (CI_CR_LINEAR and 0 by default: linear / transition and transition
 * / collapse), each located to a relative tolerance; and the region of a
 * point read off a region map's curves.  Units as in colimpact.h:
 * everything nondimensional.
 *
 * Method.  Raw C_R (cr_only solves, as regions.h: adaptive at 1e-10 by
 * default) on `scan` log-spaced nodes per decade of the range; in every
 * scan interval where C_R - level changes sign, the bracketed root find of
 * the region map's edges (regions.h: Brent in ln x down to a bracket of
 * tol, x the varied parameter); a bracket of tol across which C_R still
 * differs by more than CI_REGIONS_JUMP after four more bisections is a
 * jump (the end grazing the wall: C_R is discontinuous there), reported
 * with C_R on both sides.  Two crossings of one level closer than a scan
 * interval (1/scan of a decade) can be missed: the answer names the scan.
 *
 * Ownership.  The caller owns the request; ci_boundary_find() allocates the
 * points (as many as found: no cap), released by ci_boundary_free().  No
 * global state, no I/O; thread-safe (ci_sweep's threads for the scan).
 */
#ifndef CI_BOUNDARY_H
#define CI_BOUNDARY_H

#include "colimpact/regions.h"
#include "colimpact/sweep.h"

#define CI_BOUNDARY_LEVELS_MAX   8
#define CI_BOUNDARY_SCAN_DEFAULT 40 /* scan nodes per decade of the range */
#define CI_BOUNDARY_SCAN_MIN     4
#define CI_BOUNDARY_SCAN_MAX     400
#define CI_BOUNDARY_NODES_MAX    4001 /* scan nodes of one line, at most */
#define CI_BOUNDARY_TOL_DEFAULT  1e-4 /* relative accuracy of a boundary point in x */
#define CI_BOUNDARY_TOL_MIN      1e-9
#define CI_BOUNDARY_TOL_MAX      0.05
/* Default ranges: m in [max(0.01, 4 alpha^2), 1000] (the first-order model
   needs 2 alpha^2 < m), v in [0.03, 30]: the region map's default box. */
#define CI_BOUNDARY_M_LO 0.01
#define CI_BOUNDARY_M_HI 1000.0
#define CI_BOUNDARY_V_LO 0.03
#define CI_BOUNDARY_V_HI 30.0

typedef enum { CI_BOUNDARY_CROSSING = 0, CI_BOUNDARY_JUMP } ci_boundary_kind;

/* One boundary point on the line.  x is m (vary m) or v (vary v); for a
   crossing the secant root of the final bracket [x_lo, x_hi], for a jump
   its middle.  cr_lo, cr_hi: raw C_R at x_lo and x_hi; region_lo,
   region_hi: the regions there (below and above x). */
typedef struct {
    double x, level;
    ci_boundary_kind kind;
    double x_lo, x_hi;
    double cr_lo, cr_hi;
    ci_region region_lo, region_hi;
} ci_boundary_point;

/* The request.  Zero means default for lo and hi (both, then the default
   range), n_levels (then CI_CR_LINEAR and 0), tol, scan, threads (1),
   solve.tolerance (CI_REGIONS_TOLERANCE_DEFAULT for the adaptive
   integrator, CI_REGIONS_TOLERANCE_STEPPER for the others) and
   solve.max_steps; ci_boundary_req_default() gives the recommended one. */
typedef struct {
    double e;      /* imperfection e_bar, |e| <= CI_E_MAX */
    double alpha;  /* impact-angle parameter alpha_bar, [0, CI_ALPHA_MAX] */
    int N;         /* bays, [1, CI_N_MAX] */
    ci_vary vary;  /* which parameter varies along the line */
    double fixed;  /* the other one: v (vary m) or m (vary v) */
    double lo, hi; /* the varied parameter's range, within the model's limits, lo < hi;
                      vary m: 2 alpha^2 < lo */
    double levels[CI_BOUNDARY_LEVELS_MAX]; /* C_R levels, each in [-1, 1] */
    int n_levels;                          /* [0, CI_BOUNDARY_LEVELS_MAX], 0 = the two regions' */
    double tol;       /* relative accuracy in x, 0 = default, else [1e-9, 0.05] */
    int scan;         /* scan nodes per decade, 0 = default, else [4, 400] */
    int threads;      /* worker threads, 0 = 1, at most CI_THREADS_MAX */
    ci_options solve; /* options of every solve (history 0 and cr_only 1 are forced) */
} ci_boundary_req;

/* The answer; pts owned (NULL when n is 0), free with ci_boundary_free(). */
typedef struct {
    ci_boundary_point *pts; /* ordered by x, then by level as requested */
    int n;
    double lo, hi; /* the range used */
    int n_levels;  /* the levels used */
    double levels[CI_BOUNDARY_LEVELS_MAX];
    int n_scan;       /* scan nodes */
    int failed_nodes; /* scan solves that failed: their intervals are not searched */
    int failed;       /* crossings whose refinement hit a failed solve: dropped */
    long solves;
    double tol, tolerance; /* the tolerances used */
    ci_integrator integrator;
    int scan; /* scan nodes per decade used */
} ci_boundary;

/* Defaults: e = alpha = 0, N = 1, vary m at v = 1, the default range, the
   two regions' levels, default tol and scan, 1 thread, the adaptive
   integrator at tolerance 0 (= CI_REGIONS_TOLERANCE_DEFAULT). */
void ci_boundary_req_default(ci_boundary_req *rq);

/* The boundary points of rq.  Validates it: CI_EINVAL with err->field "e",
   "alpha", "N", "v" or "m" (the fixed one), "range", "levels", "tolerance",
   "scan", "threads" or "options.<name>".  CI_ECANCELLED when
   rq->solve.cancel was set.  On CI_OK out owns its points; on failure it
   owns nothing.  Costs n_scan solves plus ~10-20 per point found (adaptive:
   10-100 us each).  err may be NULL. */
ci_status ci_boundary_find(const ci_boundary_req *rq, ci_boundary *out, ci_error *err);

/* Validate rq as ci_boundary_find does (the same errors), without any
   work: for a caller that estimates the cost after the checks. */
ci_status ci_boundary_check(const ci_boundary_req *rq, ci_error *err);

/* The estimated cost of ci_boundary_find(rq), before any work: the scan
   (ci_sweep_estimate) plus 40 refining solves per level and per two decades
   of the range; field "range".  rq need not be checked.  Fills *w. */
void ci_boundary_estimate(const ci_boundary_req *rq, ci_work *w);

/* Release out's points and zero it (safe on a zeroed struct, and twice). */
void ci_boundary_free(ci_boundary *b);

/* The crossings of a region map's curves (r->lt at level CI_CR_LINEAR,
   r->tc at 0) with the line vary = fixed, as boundary points ordered by x,
   with the region on each side from the curves' orientation (the side
   where C_R is above the level lies to the left): *out allocated (NULL
   when none), *n its count.  Points interpolate the polylines linearly in
   log-log, so they are within about r->tol_m of the curves in m.  kind is
   CI_BOUNDARY_CROSSING, x_lo = x_hi = x, C_R unknown (NaN).  CI_ENOMEM on
   an allocation failure (then nothing is allocated). */
ci_status ci_regions_on_line(const ci_regions *r, ci_vary vary, double fixed,
                             ci_boundary_point **out, int *n);

/* The region of (m, v) from the crossings of the line at v (from
   ci_regions_on_line): the nearest crossing of each level decides its side.
   Returns 0 and *region, with *dist the distance in ln m to the nearest
   crossing of either level; -1 when a level does not cross the line at v
   (the map cannot tell). */
int ci_regions_classify(const ci_boundary_point *pts, int n, double m, ci_region *region,
                        double *dist);

#endif
