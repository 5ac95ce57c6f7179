/* boundary.c - the boundary points on one line of the (m, v) plane: the
 * request's checks and defaults, the scan of C_R, the refinement of every
 * sign change of C_R - level (regions_refine.c), and the release.  See
 * boundary.h for the method. */
#include "colimpact/boundary.h"
#include "parallel.h"
#include "regions_int.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void ci_boundary_req_default(ci_boundary_req *rq)
{
    memset(rq, 0, sizeof *rq);
    rq->N = 1;
    rq->vary = CI_VARY_M;
    rq->fixed = 1.0;
    ci_options_default(&rq->solve);
    rq->solve.integrator = CI_INT_ADAPTIVE;
    rq->solve.tolerance = 0.0;
}

/* The range of rq, its default where lo = hi = 0. */
static void range_of(const ci_boundary_req *rq, double *lo, double *hi)
{
    *lo = rq->lo;
    *hi = rq->hi;
    if (rq->lo == 0.0 && rq->hi == 0.0) {
        int m = rq->vary == CI_VARY_M;
        *lo = m ? fmax(CI_BOUNDARY_M_LO, 4.0 * rq->alpha * rq->alpha) : CI_BOUNDARY_V_LO;
        *hi = m ? CI_BOUNDARY_M_HI : CI_BOUNDARY_V_HI;
    }
}

static int scan_nodes(double lo, double hi, int per_decade)
{
    double n = ceil(per_decade * log10(hi / lo) - 1e-9) + 1.0;
    return n < 3.0 ? 3 : n > CI_BOUNDARY_NODES_MAX ? CI_BOUNDARY_NODES_MAX : (int)n;
}

/* The parameters and range checked (b->lo, b->hi, b->levels set). */
static ci_status check_line(const ci_boundary_req *rq, ci_boundary *b, ci_error *err)
{
    const int vm = rq->vary == CI_VARY_M;
    const double mmin = vm ? CI_M_MIN : CI_V_MIN, mmax = vm ? CI_M_MAX : CI_V_MAX;
    char t1[CI_NUM_TEXT_LEN], t2[CI_NUM_TEXT_LEN];
    if (rq->vary != CI_VARY_M && rq->vary != CI_VARY_V)
        return err_fail(err, CI_EINVAL, "vary", "vary must be m or v");
    range_of(rq, &b->lo, &b->hi);
    if (!isfinite(b->lo) || !isfinite(b->hi) || !(b->lo >= mmin) || !(b->hi <= mmax) ||
        !(b->lo < b->hi))
        return err_fail(err, CI_EINVAL, "range",
                        "range = [%s, %s] of %c must be finite with %g <= lo < hi <= %g",
                        ci_num_text(b->lo, t1), ci_num_text(b->hi, t2), vm ? 'm' : 'v', mmin, mmax);
    double m_lo = vm ? b->lo : rq->fixed;
    if (isfinite(rq->alpha) && isfinite(m_lo) && 2.0 * rq->alpha * rq->alpha >= m_lo)
        return err_fail(err, CI_EINVAL, vm ? "range" : "m",
                        "2 alpha^2 = %s must be below m (%s here): the first-order model needs "
                        "alpha^2 small against m",
                        ci_num_text(2.0 * rq->alpha * rq->alpha, t1), ci_num_text(m_lo, t2));
    if (rq->n_levels < 0 || rq->n_levels > CI_BOUNDARY_LEVELS_MAX)
        return err_fail(err, CI_EINVAL, "levels", "at most %d levels", CI_BOUNDARY_LEVELS_MAX);
    b->n_levels = rq->n_levels ? rq->n_levels : 2;
    for (int k = 0; k < b->n_levels; k++) {
        double L = rq->n_levels ? rq->levels[k] : (k == 0 ? CI_CR_LINEAR : 0.0);
        if (!(L >= -1.0 && L <= 1.0))
            return err_fail(err, CI_EINVAL, "levels", "levels[%d] = %s must be in [-1, 1]", k,
                            ci_num_text(L, t1));
        b->levels[k] = L;
    }
    return CI_OK;
}

/* The request checked: the line, the tolerances, the solves' options. */
static ci_status check_request(const ci_boundary_req *rq, ci_boundary *b, ci_params *base,
                               ci_options *opt, ci_error *err)
{
    ci_status st = check_line(rq, b, err);
    if (st)
        return st;
    *base = (ci_params){rq->vary == CI_VARY_M ? b->lo : rq->fixed,
                        rq->vary == CI_VARY_V ? b->lo : rq->fixed,
                        rq->e,
                        rq->alpha,
                        rq->N,
                        0.0};
    if ((st = ci_params_check(base, err))) {
        /* name the request's own fields */
        const char *f = err ? err->field : "";
        if (err && strncmp(f, "params.", 7) == 0) {
            char name[16];
            snprintf(name, sizeof name, "%s", f + 7);
            if ((name[0] == 'm' && rq->vary == CI_VARY_M) ||
                (name[0] == 'v' && rq->vary == CI_VARY_V))
                snprintf(name, sizeof name, "range");
            snprintf(err->field, sizeof err->field, "%s", name);
        }
        return st;
    }
    b->tol = rq->tol == 0.0 ? CI_BOUNDARY_TOL_DEFAULT : rq->tol;
    if (!(b->tol >= CI_BOUNDARY_TOL_MIN && b->tol <= CI_BOUNDARY_TOL_MAX))
        return err_fail(err, CI_EINVAL, "tolerance",
                        "tolerance = %g must be 0 (default) or in [%g, %g] (relative, in the "
                        "varied parameter)",
                        rq->tol, CI_BOUNDARY_TOL_MIN, CI_BOUNDARY_TOL_MAX);
    b->scan = rq->scan == 0 ? CI_BOUNDARY_SCAN_DEFAULT : rq->scan;
    if (b->scan < CI_BOUNDARY_SCAN_MIN || b->scan > CI_BOUNDARY_SCAN_MAX)
        return err_fail(err, CI_EINVAL, "scan",
                        "scan = %d must be 0 (default) or in [%d, %d] nodes per decade", rq->scan,
                        CI_BOUNDARY_SCAN_MIN, CI_BOUNDARY_SCAN_MAX);
    if (rq->threads < 0 || rq->threads > CI_THREADS_MAX)
        return err_fail(err, CI_EINVAL, "threads", "threads = %d must be in [0, %d]", rq->threads,
                        CI_THREADS_MAX);
    *opt = rg_cr_options(&rq->solve);
    b->tolerance = opt->tolerance;
    b->integrator = opt->integrator;
    b->n_scan = scan_nodes(b->lo, b->hi, b->scan);
    return ci_options_check(opt, err);
}

/* One sign change of one level, refined. */
typedef struct {
    int i, level; /* scan interval [i, i+1] */
    rg_edge_task t;
} bd_task;

typedef struct {
    rg_job job;
    int fixed_v;
    double fixed;
    const double *lx, *cr; /* ln x and raw C_R of the scan nodes */
    const ci_boundary *b;
    bd_task *tasks;
} bd_refine;

static void refine_one(void *ctx, int k)
{
    bd_refine *R = ctx;
    bd_task *t = &R->tasks[k];
    if (core_cancelled(&R->job.opt)) {
        t->t.kind = RG_EDGE_FAILED;
        return;
    }
    double L = R->b->levels[t->level];
    const rg_line ln = {R->fixed_v,      R->fixed,           L, R->lx[t->i], R->cr[t->i] - L,
                        R->lx[t->i + 1], R->cr[t->i + 1] - L};
    rg_refine_line(&R->job, &ln, R->b->tol, &t->t);
}

static int point_order(const void *pa, const void *pb)
{
    const ci_boundary_point *a = pa, *b = pb;
    if (a->x != b->x)
        return a->x < b->x ? -1 : 1;
    return a->level > b->level ? -1 : a->level < b->level ? 1 : 0;
}

/* The scan: C_R at every node (NaN where a solve failed). */
static ci_status scan_line(const ci_boundary_req *rq, const ci_params *base, const ci_options *opt,
                           ci_boundary *b, double *lx, double *cr, ci_error *err)
{
    ci_sweep_point *pts = malloc((size_t)b->n_scan * sizeof *pts);
    double *x = malloc((size_t)b->n_scan * sizeof *x);
    if (!pts || !x) {
        free(pts);
        free(x);
        return err_fail(err, CI_ENOMEM, "", "out of memory for %d scan nodes", b->n_scan);
    }
    double l0 = log(b->lo), l1 = log(b->hi);
    for (int i = 0; i < b->n_scan; i++) {
        lx[i] = l0 + (l1 - l0) * i / (b->n_scan - 1);
        x[i] = i == 0 ? b->lo : i == b->n_scan - 1 ? b->hi : exp(lx[i]);
    }
    ci_sweep_req sw = {CI_MODEL_FIRST_ORDER,         base, opt, rq->vary, x, b->n_scan,
                       rq->threads ? rq->threads : 1};
    ci_status st = ci_sweep(&sw, pts, err);
    for (int i = 0; st == CI_OK && i < b->n_scan; i++) {
        cr[i] = pts[i].status == CI_OK ? pts[i].cr_raw : NAN;
        b->failed_nodes += pts[i].status != CI_OK;
    }
    b->solves += b->n_scan;
    free(pts);
    free(x);
    return st;
}

/* The sign changes of every level between scan nodes. */
static int list_tasks(const ci_boundary *b, const double *cr, bd_task *tasks)
{
    int n = 0;
    for (int i = 0; i + 1 < b->n_scan; i++) {
        if (!isfinite(cr[i]) || !isfinite(cr[i + 1]))
            continue;
        for (int k = 0; k < b->n_levels; k++)
            if ((cr[i] >= b->levels[k]) != (cr[i + 1] >= b->levels[k]))
                tasks[n++] = (bd_task){i, k, {0}};
    }
    return n;
}

/* The refined tasks as points (b->pts, allocated). */
static ci_status collect(ci_boundary *b, const bd_task *tasks, int n, int fixed_v, ci_error *err)
{
    b->pts = n ? malloc((size_t)n * sizeof *b->pts) : NULL;
    if (n && !b->pts)
        return err_fail(err, CI_ENOMEM, "", "out of memory for %d boundary points", n);
    for (int k = 0; k < n; k++) {
        const rg_edge_task *t = &tasks[k].t;
        b->solves += t->solves;
        if (t->kind != RG_EDGE_POINT && t->kind != RG_EDGE_JUMP) {
            b->failed++;
            continue;
        }
        double x = fixed_v ? t->m : t->v;
        ci_boundary_point *p = &b->pts[b->n++];
        *p = (ci_boundary_point){x,
                                 b->levels[tasks[k].level],
                                 t->kind == RG_EDGE_JUMP ? CI_BOUNDARY_JUMP : CI_BOUNDARY_CROSSING,
                                 t->x_a,
                                 t->x_b,
                                 t->cr_a,
                                 t->cr_b,
                                 ci_region_of(t->cr_a),
                                 ci_region_of(t->cr_b)};
    }
    if (b->n > 1)
        qsort(b->pts, (size_t)b->n, sizeof *b->pts, point_order);
    return CI_OK;
}

ci_status ci_boundary_check(const ci_boundary_req *rq, ci_error *err)
{
    ci_boundary b;
    ci_params base;
    ci_options opt;
    memset(&b, 0, sizeof b);
    return check_request(rq, &b, &base, &opt, err);
}

ci_status ci_boundary_find(const ci_boundary_req *rq, ci_boundary *out, ci_error *err)
{
    ci_boundary b;
    memset(&b, 0, sizeof b);
    memset(out, 0, sizeof *out);
    ci_params base;
    ci_options opt;
    ci_status st = check_request(rq, &b, &base, &opt, err);
    if (st)
        return st;
    double *lx = malloc((size_t)b.n_scan * sizeof *lx);
    double *cr = malloc((size_t)b.n_scan * sizeof *cr);
    bd_task *tasks = malloc((size_t)(b.n_scan - 1) * (size_t)b.n_levels * sizeof *tasks);
    if (!lx || !cr || !tasks)
        st = err_fail(err, CI_ENOMEM, "", "out of memory for %d scan nodes", b.n_scan);
    if (st == CI_OK)
        st = scan_line(rq, &base, &opt, &b, lx, cr, err);
    if (st == CI_OK) {
        int n = list_tasks(&b, cr, tasks);
        const int fixed_v = rq->vary == CI_VARY_M;
        bd_refine R = {
            {base, opt, NULL, b.tol, NULL, NULL, 0}, fixed_v, rq->fixed, lx, cr, &b, tasks};
        par_for(n, rq->threads ? rq->threads : 1, refine_one, &R);
        if (core_cancelled(&opt))
            st = err_fail(err, CI_ECANCELLED, "options.max_seconds",
                          "the boundary search was cancelled: the deadline passed or the client "
                          "went away");
        else
            st = collect(&b, tasks, n, fixed_v, err);
    }
    free(lx);
    free(cr);
    free(tasks);
    if (st != CI_OK) {
        ci_boundary_free(&b);
        return st;
    }
    *out = b;
    return CI_OK;
}

void ci_boundary_estimate(const ci_boundary_req *rq, ci_work *w)
{
    ci_boundary b;
    memset(&b, 0, sizeof b);
    range_of(rq, &b.lo, &b.hi);
    int per =
        rq->scan > 0 && rq->scan <= CI_BOUNDARY_SCAN_MAX ? rq->scan : CI_BOUNDARY_SCAN_DEFAULT;
    double decades = b.lo > 0.0 && b.hi > b.lo && isfinite(b.hi / b.lo) ? log10(b.hi / b.lo) : 1.0;
    int n = scan_nodes(b.lo > 0.0 ? b.lo : 1.0, b.lo > 0.0 && b.hi > b.lo ? b.hi : 10.0, per);
    int levels = rq->n_levels > 0 && rq->n_levels <= CI_BOUNDARY_LEVELS_MAX ? rq->n_levels : 2;
    int refine = (int)ceil(40.0 * levels * fmax(1.0, 0.5 * decades));
    int total = n + refine > CI_SWEEP_MAX ? CI_SWEEP_MAX : n + refine;
    double *x = malloc((size_t)total * sizeof *x);
    ci_options opt = rg_cr_options(&rq->solve);
    ci_params base = {rq->fixed, rq->fixed, rq->e, rq->alpha, rq->N, 0.0};
    if (!x) { /* no sample: the scan at its first node's price */
        ci_estimate_work(CI_MODEL_FIRST_ORDER, &base, &opt, w);
        w->seconds *= total;
        w->solves = total;
    } else {
        /* the refining solves priced like scan nodes spread over the range */
        for (int i = 0; i < total; i++)
            x[i] = b.lo > 0.0 && b.hi > b.lo ? b.lo * pow(b.hi / b.lo, (i % n) / (n - 1.0)) : 1.0;
        ci_sweep_req sw = {CI_MODEL_FIRST_ORDER,         &base, &opt, rq->vary, x, total,
                           rq->threads ? rq->threads : 1};
        ci_sweep_estimate(&sw, w);
        free(x);
    }
    snprintf(w->field, sizeof w->field, "range");
    snprintf(w->what, sizeof w->what,
             "%d scan solves and about %d refining ones (range %.3g decades, scan %d per "
             "decade, %d levels)",
             n, refine, decades, per, levels);
}

void ci_boundary_free(ci_boundary *b)
{
    free(b->pts);
    memset(b, 0, sizeof *b);
}

/* ---- a map's curves on a line ------------------------------------------- */

/* The points found so far on a line of constant fixed (fixed_v: v). */
typedef struct {
    int fixed_v;
    double lf; /* ln fixed */
    ci_boundary_point *pts;
    int n, cap;
} on_line;

/* The crossing of the segment a-b of a branch of level with the line, if
   any, appended.  Walking along a branch the side above the level lies
   left: at fixed v walking up the left is smaller m; at fixed m walking
   right the left is larger v. */
static ci_status segment_on_line(on_line *L, ci_mv a, ci_mv b, double level)
{
    double fa = log(L->fixed_v ? a.v : a.m), fb = log(L->fixed_v ? b.v : b.m);
    if (!((fa <= L->lf && L->lf < fb) || (fb <= L->lf && L->lf < fa)))
        return CI_OK;
    double t = (L->lf - fa) / (fb - fa);
    double xa = log(L->fixed_v ? a.m : a.v), xb = log(L->fixed_v ? b.m : b.v);
    double x = exp(xa + t * (xb - xa));
    int above_low = L->fixed_v ? fb > fa : fb < fa;
    const ci_region up = level == CI_CR_LINEAR ? CI_REGION_LINEAR : CI_REGION_TRANSITION;
    const ci_region down = level == CI_CR_LINEAR ? CI_REGION_TRANSITION : CI_REGION_COLLAPSE;
    if (L->n == L->cap) {
        int c = L->cap ? 2 * L->cap : 16;
        ci_boundary_point *g = realloc(L->pts, (size_t)c * sizeof *g);
        if (!g)
            return CI_ENOMEM;
        L->pts = g;
        L->cap = c;
    }
    L->pts[L->n++] = (ci_boundary_point){x,
                                         level,
                                         CI_BOUNDARY_CROSSING,
                                         x,
                                         x,
                                         NAN,
                                         NAN,
                                         above_low ? up : down,
                                         above_low ? down : up};
    return CI_OK;
}

static ci_status curves_on_line(on_line *L, const ci_curve *cv, int nb, double level)
{
    for (int k = 0; k < nb; k++)
        for (int i = 0; i + 1 < cv[k].n; i++)
            if (segment_on_line(L, cv[k].pts[i], cv[k].pts[i + 1], level) != CI_OK)
                return CI_ENOMEM;
    return CI_OK;
}

ci_status ci_regions_on_line(const ci_regions *r, ci_vary vary, double fixed,
                             ci_boundary_point **out, int *n)
{
    on_line L = {vary == CI_VARY_M, log(fixed), NULL, 0, 0};
    *n = 0;
    *out = NULL;
    if (!(fixed > 0.0) || !isfinite(fixed))
        return CI_OK;
    if (curves_on_line(&L, r->lt, r->n_lt, CI_CR_LINEAR) != CI_OK ||
        curves_on_line(&L, r->tc, r->n_tc, 0.0) != CI_OK) {
        free(L.pts);
        return CI_ENOMEM;
    }
    if (L.n)
        qsort(L.pts, (size_t)L.n, sizeof *L.pts, point_order);
    *out = L.pts;
    *n = L.n;
    return CI_OK;
}

int ci_regions_classify(const ci_boundary_point *pts, int n, double m, ci_region *region,
                        double *dist)
{
    const double lm = log(m);
    int above[2] = {-1, -1};
    double best[2] = {INFINITY, INFINITY};
    for (int i = 0; i < n; i++) {
        int k = pts[i].level == CI_CR_LINEAR ? 0 : 1;
        double d = fabs(lm - log(pts[i].x));
        if (d < best[k]) {
            best[k] = d;
            ci_region side = m < pts[i].x ? pts[i].region_lo : pts[i].region_hi;
            above[k] = k == 0 ? side == CI_REGION_LINEAR : side != CI_REGION_COLLAPSE;
        }
    }
    *dist = fmin(best[0], best[1]);
    if (above[0] < 0 || above[1] < 0)
        return -1;
    *region = above[0] ? CI_REGION_LINEAR : above[1] ? CI_REGION_TRANSITION : CI_REGION_COLLAPSE;
    return 0;
}
