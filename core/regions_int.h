/* regions_int.h - what the files of the region map share: the grid and its
 * edges (regions_grid.c), the refinement tasks and their workers
 * (regions_refine.c), chaining (regions_chain.c), added points
 * (regions_densify.c) and the Euler line (regions_euler.c).  Internal:
 * the API is regions.h. */
#ifndef CI_REGIONS_INT_H
#define CI_REGIONS_INT_H

#include "core_int.h"
#include "colimpact/regions.h"

#define RG_N_LEVELS 2 /* the contoured levels: 0 C_R = CI_CR_LINEAR, 1 C_R = 0 */

enum { RG_EDGE_POINT = 1, RG_EDGE_JUMP, RG_EDGE_FAILED };

/* The grid of raw C_R; every array is borrowed from the ci_regions. */
typedef struct {
    int gm, gv;
    const double *mn, *vn; /* node values */
    const double *lm, *lv; /* their logarithms */
    const double *cr;      /* gv rows of gm, NaN = failed */
    int nh, ne;            /* horizontal (fixed v) edges, all edges */
} rg_grid;

/* Level l's value of C_R. */
double rg_grid_level(int l);
/* Node (i, j), the edge (i,j)-(i+1,j) at fixed v, the edge (i,j)-(i,j+1) at fixed m. */
int rg_grid_node(const rg_grid *g, int i, int j);
int rg_grid_edge_h(const rg_grid *g, int i, int j);
int rg_grid_edge_v(const rg_grid *g, int i, int j);
/* The edge's two nodes (a at the smaller parameter); 1 if it is at fixed v. */
int rg_grid_edge_nodes(const rg_grid *g, int id, int *a, int *b);

/* One crossing edge of one level, and its refined point (or jump). */
typedef struct {
    int edge, level;
    /* results */
    int kind;
    double m, v, cr_a, cr_b;
    double x_a, x_b; /* the final bracket (the searched parameter, x_a < x_b) */
    int solves;
} rg_edge_task;

/* The options of the C_R-only solves of maps, lines and designs: in's
   with tolerance 0 the integrator's region default (adaptive
   CI_REGIONS_TOLERANCE_DEFAULT, the others CI_REGIONS_TOLERANCE_STEPPER),
   max_steps 0 the default, no history, stopped at the C_R moment. */
static inline ci_options rg_cr_options(const ci_options *in)
{
    ci_options o = *in;
    if (o.tolerance == 0.0)
        o.tolerance = o.integrator == CI_INT_ADAPTIVE ? CI_REGIONS_TOLERANCE_DEFAULT
                                                      : CI_REGIONS_TOLERANCE_STEPPER;
    if (o.max_steps == 0)
        o.max_steps = CI_STEPS_DEFAULT_MAX;
    o.history = 0;
    o.cr_only = 1;
    return o;
}

/* 1 when a refined edge lies on its level's curve: a crossing or a jump. */
static inline int rg_on_curve(const rg_edge_task *t)
{
    return t->kind == RG_EDGE_POINT || t->kind == RG_EDGE_JUMP;
}

/* The curve's point of a refined edge. */
static inline ci_mv rg_task_point(const rg_edge_task *t)
{
    return (ci_mv){t->m, t->v, t->kind == RG_EDGE_JUMP, t->cr_a, t->cr_b};
}

/* A point added between two consecutive points P, Q of a branch: the
 * crossing on the line through a guess of the curve's middle, along m at
 * fixed v (or along v at fixed m where the chord is nearly flat). */
typedef struct {
    double x0, y0; /* the guess, ln m and ln v */
    int fixed_v;   /* 1: search in ln m at v = exp(y0); 0: in ln v at m = exp(x0) */
    int s;         /* +1 if C_R grows along the search axis (orientation), else -1 */
    double reach;  /* how far from the guess to search, ln units */
    int level;
    rg_edge_task t; /* the result (t.kind RG_EDGE_POINT when found) */
} rg_mid_task;

/* A batch of refinements: edges or added points, the solves' base and options. */
typedef struct rg_job rg_job;
struct rg_job {
    ci_params base;
    ci_options opt;
    const rg_grid *g;
    double tol_m;
    rg_edge_task *tasks; /* edge refinements, or */
    rg_mid_task *mids;   /* added points */
    int n;
};

/* A crossing of C_R = level on one line: x = ln m at v = fixed (fixed_v),
   else x = ln v at m = fixed; C_R - level is ga at xa and gb at xb, of
   opposite sides (>= 0 counting as above). */
typedef struct {
    int fixed_v;
    double fixed, level;
    double xa, ga, xb, gb;
} rg_line;

/* The crossing of ln refined like an edge to a bracket of tol in x, a jump
   when C_R still differs by more than CI_REGIONS_JUMP across a bracket of
   tol (solves of job->base, job->opt; the result, its kind and its solves
   in *t). */
void rg_refine_line(const rg_job *job, const rg_line *ln, double tol, rg_edge_task *t);

/* Refine job's n tasks on up to threads threads (results in the tasks). */
void rg_refine_all(rg_job *job, int threads);

/* One level's crossings for chaining: its tasks [t0, t1) of tasks, found
   through task_of (per edge: the task, or -1), at C_R = L; all borrowed. */
typedef struct {
    const rg_grid *g;
    const unsigned char *cell_ok; /* per cell: four good corners */
    const int *task_of;
    const rg_edge_task *tasks;
    int t0, t1;
    double L;
} rg_chain_in;

/* The level's branches; *out is allocated, *n_out its count (CI_ENOMEM on
   failure, with what was built in *out). */
ci_status rg_chain_level(const rg_chain_in *in, ci_curve **out, int *n_out);
/* qsort order of branches: longest first, ties by the first point. */
int rg_chain_order(const void *pa, const void *pb);

/* A growing list of boxes (owned by the caller: free(boxes)). */
typedef struct {
    ci_box *boxes;
    int n, cap;
} rg_boxes;

/* What densification adds to the map's counts: solves, failed searches,
   and the boxes of the segments the grid does not resolve. */
typedef struct {
    long *solves;
    int *failed;
    rg_boxes *unres;
} rg_tally;

/* Added points for every branch of one level (replaced in place), counted
   into *tally. */
ci_status rg_densify(const rg_job *proto, int threads, ci_curve *cv, int nb, int level,
                     const rg_tally *tally);
/* Append the box of P and Q padded by cells grid cells on every side, for
   level index level.  CI_ENOMEM when it cannot grow. */
ci_status rg_boxes_add(rg_boxes *bx, const rg_grid *g, int level, ci_mv P, ci_mv Q, int cells);
/* Merge overlapping boxes of the same level in place. */
void rg_boxes_merge(rg_boxes *bx);

/* The Euler line inside box {m_lo, m_hi, v_lo, v_hi}; *out allocated. */
ci_status rg_euler_line(const ci_params *base, const ci_options *opt, const rg_grid *g,
                        const double *box, ci_curve **out, int *n_out, int *skipped);

#endif
