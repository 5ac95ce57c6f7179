/*
 * regions.h - the region boundaries (the paper's interaction curves, its
 * Figs. 10-11) in the (m, v) plane, for given e, alpha, N, over a box
 * [m_lo, m_hi] x [v_lo, v_hi] in log-log coordinates.  Units as in
 * colimpact.h: everything nondimensional (docs/model.md, nondimensional form).
 *
 * Curves:
 *   lt     C_R = CI_CR_LINEAR (0.98): linear / transition
 *   tc     C_R = 0: transition / collapse
 *   euler  linear peak load = P_E (v sqrt(m) = 1 for alpha = 0)
 * C_R is the raw primary C_R of the first-order model.  It is not assumed
 * monotonic in m or v: a curve may have several branches and closed loops.
 * Where C_R jumps across a level (the end just grazing the wall) the
 * region boundary runs on through the jump: the curve's point there is
 * flagged (ci_mv.jump, with C_R on both sides) and listed as a ci_jump too.
 *
 * Method.  Raw C_R on a log-spaced grid of nodes (ci_sweep, cr_only solves),
 * marching squares on the cells (saddle cells resolved by the mean of the
 * four corners), every crossing refined on its cell edge by bracketed root
 * finding (Brent: inverse quadratic and secant steps, bisection when they
 * stall) of C_R - level: in ln m on edges at fixed v, to a bracket of tol_m
 * (relative m); in ln v on edges at fixed m, to 1e-4 tol_m (relative v), so
 * that the m error stays far below tol_m wherever the curve is not flatter
 * than 1e-4 in log-log.  The point is the secant of the final bracket.  A
 * bracket that has shrunk to tol_m (relative) while C_R on its two sides
 * still differs by more than CI_REGIONS_JUMP, and still does after four
 * more bisections, is a jump; a failed solve ends a branch.
 * Segments are chained into polylines through shared edges.  Then each
 * segment whose chord may miss the curve by more than tol_m / 2 in m
 * (kappa len^2 / 8, kappa from the circles through it and a neighbour)
 * gets a point of its own: the crossing on the line through the middle of
 * a Catmull-Rom spline, along m at fixed v (along v where the chord is
 * flat), refined like an edge; where that point lay more than 2 tol_m off
 * the chord, its halves get one too (three levels at most; not where the
 * point lay off by more than a tenth of the segment: the grid does not
 * resolve the curve there).  So the polylines, not only their vertices,
 * are within about tol_m in m of the curves where the grid resolves them.
 *
 * Solves.  First-order model, rq->solve with history 0 and cr_only; by
 * default the adaptive integrator (GSL rk8pd) at tolerance 1e-10: with
 * cr_only it is four to five times cheaper here than the explicit one at
 * 1e-6 (it takes ~100 steps where the explicit one takes thousands at
 * large m) and its C_R error is ~1e-10.  That matters at the jumps, whose
 * position moves as the square root of the solve error (the end grazing
 * the wall): about 0.2% in m with the explicit integrator at 1e-6.
 *
 * Ownership.  The caller owns the request.  ci_regions_compute() allocates
 * every array in the result (all bounded by the grid, at most
 * CI_REGIONS_GRID_MAX^2 nodes); release them with ci_regions_free().  No
 * global state, no I/O; thread-safe (it starts and joins its own threads).
 */
#ifndef CI_REGIONS_H
#define CI_REGIONS_H

#include "colimpact/colimpact.h"

#define CI_REGIONS_GRID_MIN          4    /* nodes per axis, at least */
#define CI_REGIONS_GRID_MAX          400  /* nodes per axis, at most */
#define CI_REGIONS_TOL_M_DEFAULT     1e-3 /* relative accuracy in m of a boundary point */
#define CI_REGIONS_TOL_M_MIN         1e-6
#define CI_REGIONS_TOL_M_MAX         0.05
#define CI_REGIONS_TOLERANCE_DEFAULT 1e-10 /* adaptive solves' tolerance (C_R error ~1e-10) */
#define CI_REGIONS_TOLERANCE_STEPPER 1e-6  /* explicit / paper (C_R error ~1e-6) */
#define CI_REGIONS_JUMP              0.02  /* C_R step across a tiny bracket that is a jump */
/* Default grid: nodes per decade of m and of v (then clamped to
   [CI_REGIONS_GRID_DEFAULT_MIN, CI_REGIONS_GRID_MAX]): 61 x 25 nodes for
   m in [0.01, 1000], v in [0.03, 30]. */
#define CI_REGIONS_NODES_PER_DECADE_M 12.0
#define CI_REGIONS_NODES_PER_DECADE_V 8.0
#define CI_REGIONS_GRID_DEFAULT_MIN   9

/* A point of the (m, v) plane.  On a level's curve: jump 1 where C_R jumps
   across the level there (the boundary runs on through the jump; cr_a, cr_b
   are the raw C_R at the lower and upper end of the final bracket, along m
   at fixed v or along v at fixed m), 0 for a crossing (cr_a, cr_b then
   bracket the level just as closely).  Elsewhere (Euler line) 0 and 0. */
typedef struct {
    double m, v;
    int jump;
    double cr_a, cr_b;
} ci_mv;

/* One branch of a curve: n points ordered along it.  For lt and tc,
   walking along the branch in log m (right), log v (up) coordinates, the
   side where C_R is above the level lies to the left.  A closed loop
   repeats its first point at the end.  pts owned by the ci_regions. */
typedef struct {
    int n;
    ci_mv *pts;
} ci_curve;

/* C_R jumps across level between two points closer than the tolerance
   (on a grid edge at fixed v, or at fixed m).  (m, v) is the middle of the
   final bracket; cr_a is the raw C_R at its lower end (smaller m, or
   smaller v), cr_b at its upper end. */
typedef struct {
    double m, v, level, cr_a, cr_b;
} ci_jump;

/* A box of the (m, v) plane where a level's curve is not resolved by the
   grid: a segment whose added point lay far off its chord (more than a
   tenth of the segment) or was not found near it, padded by a grid cell
   on every side; overlapping boxes of a level merged.  There the curve may
   miss structure (closed lobes, oscillations of C_R about the level) that
   a finer grid finds. */
typedef struct {
    double level;
    double m_lo, m_hi, v_lo, v_hi;
} ci_box;

/* The request.  Zero means "default" for grid_m, grid_v, tol_m, threads,
   solve.tolerance (then CI_REGIONS_TOLERANCE_DEFAULT for the adaptive
   integrator, CI_REGIONS_TOLERANCE_STEPPER for the others) and
   solve.max_steps (then CI_STEPS_DEFAULT_MAX), so a zeroed struct plus e,
   alpha, N and the box is a complete request (with the explicit
   integrator, solve.integrator = 0); ci_regions_req_default() gives the
   recommended one (adaptive). */
typedef struct {
    double e;           /* imperfection e_bar, |e| <= CI_E_MAX */
    double alpha;       /* impact-angle parameter alpha_bar, [0, CI_ALPHA_MAX], 2 alpha^2 < m_lo */
    int N;              /* bays, [1, CI_N_MAX] */
    double m_lo, m_hi;  /* mass parameter range, CI_M_MIN <= m_lo < m_hi <= CI_M_MAX */
    double v_lo, v_hi;  /* velocity parameter range, CI_V_MIN <= v_lo < v_hi <= CI_V_MAX */
    int grid_m, grid_v; /* nodes per axis, log-spaced, 0 = default, else in [4, 400] */
    double tol_m;       /* relative accuracy in m, 0 = 1e-3, else in [1e-6, 0.05] */
    int threads;        /* worker threads, 0 = 1, at most CI_THREADS_MAX (sweep.h) */
    ci_options solve;   /* options of every solve (history 0 and cr_only 1 are forced) */
} ci_regions_req;

/* The answer.  Every pointer is owned by the struct (NULL when its count
   is 0); free with ci_regions_free(). */
typedef struct {
    ci_curve *lt; /* C_R = 0.98 branches, longest first */
    int n_lt;
    ci_curve *tc; /* C_R = 0 branches, longest first */
    int n_tc;
    ci_curve *euler; /* linear peak load = P_E, clipped to the box */
    int n_euler;
    ci_jump *jumps; /* jumps across either level */
    int n_jumps;
    ci_box *unresolved; /* where a curve is not resolved by the grid */
    int n_unresolved;

    long solves;       /* first-order solves: grid, edge refinements, added points */
    int failed_nodes;  /* grid solves that failed (cr_grid NaN there) */
    int skipped_cells; /* cells with a failed corner: not contoured */
    int failed_edges;  /* crossings (edges, added points) whose refinement hit a failed
                          solve: dropped */
    int euler_skipped; /* grid m where the Euler bracket failed or was not monotonic */

    double tol_m;             /* the tolerances used */
    double tolerance;         /* solve tolerance used */
    ci_integrator integrator; /* the integrator used */
    int grid_m, grid_v;
    double *m_nodes; /* grid_m node values of m, increasing */
    double *v_nodes; /* grid_v node values of v, increasing */
    double *cr_grid; /* grid_v rows of grid_m raw C_R (row j at v_nodes[j]), NaN where a
                        solve failed: for pictures */
} ci_regions;

/* Defaults: e = alpha = 0, N = 1, the box m [0.01, 1000] x v [0.03, 30],
   default grid and tol_m, 1 thread, ci_options_default() with the adaptive
   integrator and tolerance 0 (= CI_REGIONS_TOLERANCE_DEFAULT; a caller
   that switches to the explicit integrator and keeps tolerance 0 gets
   CI_REGIONS_TOLERANCE_STEPPER). */
void ci_regions_req_default(ci_regions_req *rq);

/* Compute the curves of rq.  Validates the request: CI_EINVAL with
   err->field "e", "alpha" (also when 2 alpha^2 >= m_lo), "N", "m_range",
   "v_range", "grid", "tol_m", "threads" or "options.<name>" for rq->solve.
   CI_ECANCELLED when rq->solve.cancel was set (read inside every solve and
   between the grid's rows and the refinement stages).
   On CI_OK out is filled and owns its arrays; on failure out owns nothing
   (CI_ENOMEM if an allocation failed).  The cost is grid_m * grid_v solves
   plus ~4-8 per crossing edge and per added point (adaptive: 10-100 us a
   solve; explicit: a few us to a millisecond, growing with sqrt(m)); every
   root find is capped at 100 iterations.  err may be NULL. */
ci_status ci_regions_compute(const ci_regions_req *rq, ci_regions *out, ci_error *err);

/* The estimated cost of ci_regions_compute(rq) before any work: the grid's
   solves at the mean estimate (ci_estimate_work) over a 16 x 16 sample of
   the box, plus up to 33 (grid_m + grid_v) + 660 refining solves (more at
   a smaller tol_m) at the mean where the curves run, over 1 + 0.7
   (threads - 1); field "grid".  rq need not be checked (256 estimates:
   well under a millisecond).  Fills *w. */
void ci_regions_estimate(const ci_regions_req *rq, ci_work *w);

/* Release every array of r and zero it (safe on a zeroed struct, and twice). */
void ci_regions_free(ci_regions *r);

#endif
