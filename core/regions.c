/* regions.c - region boundaries by contouring raw C_R on a log grid
 * (marching squares), refining each crossing on its edge by bracketed root
 * finding, and chaining the segments into polylines.  See regions.h. */
#include "regions.h"

#include "ci_internal.h"
#include "sweep.h"

#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

#define N_LEVELS      2
#define RF_ITMAX      100  /* iterations of one edge root find */
#define JUMP_BISECT   4    /* bisections that confirm a jump */
#define MID_STEPS     4    /* steps of an added point's search for a bracket */
#define TOL_V_PER_M   1e-4 /* fixed-m searches: ln v bracket = 1e-4 tol_m */
#define EULER_TOL     1e-10
#define EULER_SAMPLES 8 /* monotonicity check of the linear peak load in v */

static const double LEVELS[N_LEVELS] = {CI_CR_LINEAR, 0.0};

enum { EDGE_POINT = 1, EDGE_JUMP, EDGE_FAILED };

/* ---- the grid and its edges ------------------------------------------- */

typedef struct {
    int gm, gv;
    const double *mn, *vn; /* node values */
    const double *lm, *lv; /* their logarithms */
    const double *cr;      /* gv rows of gm, NaN = failed */
    int nh, ne;            /* horizontal (fixed v) edges, all edges */
} grid;

static int node(const grid *g, int i, int j)
{
    return j * g->gm + i;
}

static int edge_h(const grid *g, int i, int j) /* (i,j)-(i+1,j), fixed v */
{
    return j * (g->gm - 1) + i;
}

static int edge_v(const grid *g, int i, int j) /* (i,j)-(i,j+1), fixed m */
{
    return g->nh + j * g->gm + i;
}

/* The edge's two nodes (a at the smaller parameter) and whether it is at fixed v. */
static int edge_nodes(const grid *g, int id, int *a, int *b)
{
    if (id < g->nh) {
        int j = id / (g->gm - 1), i = id % (g->gm - 1);
        *a = node(g, i, j);
        *b = node(g, i + 1, j);
        return 1;
    }
    int k = id - g->nh, j = k / g->gm, i = k % g->gm;
    *a = node(g, i, j);
    *b = node(g, i, j + 1);
    return 0;
}

/* ---- one edge's refinement -------------------------------------------- */

typedef struct {
    int edge, level;
    /* results */
    int kind;
    double m, v, cr_a, cr_b;
    int solves;
} edge_task;

/* A point added between two consecutive points P, Q of a branch: the
 * crossing on the line through a guess of the curve's middle, along m at
 * fixed v (or along v at fixed m where the chord is nearly flat). */
typedef struct {
    double x0, y0; /* the guess, ln m and ln v */
    int fixed_v;   /* 1: search in ln m at v = exp(y0); 0: in ln v at m = exp(x0) */
    int s;         /* +1 if C_R grows along the search axis (orientation), else -1 */
    double reach;  /* how far from the guess to search, ln units */
    int level;
    edge_task t; /* the result (t.kind EDGE_POINT when found) */
} mid_task;

typedef struct refine_job refine_job;
struct refine_job {
    ci_params base;
    ci_options opt;
    const grid *g;
    double tol_m;
    edge_task *tasks; /* edge refinements, or */
    mid_task *mids;   /* added points */
    int n;
    atomic_int next;
};

typedef struct {
    const refine_job *job;
    int fixed_v;  /* 1: x = ln m at v fixed; 0: x = ln v at m fixed */
    double fixed; /* the fixed parameter */
    double level;
    int solves;
} edge_fn;

/* C_R - level at x; 0 on success. */
static int edge_eval(edge_fn *f, double x, double *g)
{
    ci_params p = f->job->base;
    if (f->fixed_v) {
        p.m = exp(x);
        p.v = f->fixed;
    } else {
        p.m = f->fixed;
        p.v = exp(x);
    }
    ci_result r;
    ci_error e;
    f->solves++;
    if (ci_solve(CI_MODEL_FIRST_ORDER, &p, &f->job->opt, &r, &e) != CI_OK)
        return -1;
    *g = r.cr_raw - f->level;
    ci_result_free(&r);
    return isfinite(*g) ? 0 : -1;
}

/* Shrink the bracket [xn, xp] (g(xn) = gn < 0 <= gp = g(xp)) by bisection,
 * k times.  0 on success. */
static int bisect_k(edge_fn *f, double *xn, double *gn, double *xp, double *gp, int k)
{
    for (; k > 0; k--) {
        double c = 0.5 * (*xn + *xp), gc;
        if (edge_eval(f, c, &gc))
            return -1;
        if (gc >= 0.0)
            *xp = c, *gp = gc;
        else
            *xn = c, *gn = gc;
    }
    return 0;
}

static void set_result(const edge_fn *f, int kind, double x, double xn, double gn, double xp,
                       double gp, edge_task *t)
{
    t->kind = kind;
    t->m = f->fixed_v ? exp(x) : f->fixed;
    t->v = f->fixed_v ? f->fixed : exp(x);
    t->cr_a = (xn < xp ? gn : gp) + f->level;
    t->cr_b = (xn < xp ? gp : gn) + f->level;
}

/* Bracketed root of g = C_R - level between xa and xb (g of opposite
 * sides, g >= 0 counting as above) by Brent's method (inverse quadratic
 * and secant steps, bisection when they do not shrink the bracket fast
 * enough; steps of at least tol/2), down to a bracket of tol.  A bracket
 * of tol_jump across which C_R still differs by more than CI_REGIONS_JUMP
 * after JUMP_BISECT more bisections is a jump. */
static void refine_edge(edge_fn *f, double a, double fa, double b, double fb, double tol,
                        double tol_jump, edge_task *t)
{
    double c = a, fc = fa, d = b - a, e = d;
    int jump_checked = 0;
    for (int it = 0;; it++) {
        if ((fb >= 0.0) == (fc >= 0.0)) {
            c = a, fc = fa;
            d = e = b - a;
        }
        if (fabs(fc) < fabs(fb)) {
            a = b, b = c, c = a;
            fa = fb, fb = fc, fc = fa;
        }
        /* [b, c] brackets the root, b the best estimate. */
        if (fabs(c - b) <= tol_jump && !jump_checked) {
            jump_checked = 1;
            if (fabs(fc - fb) > CI_REGIONS_JUMP) {
                double xn = fb < 0.0 ? b : c, gn = fb < 0.0 ? fb : fc;
                double xp = fb < 0.0 ? c : b, gp = fb < 0.0 ? fc : fb;
                if (bisect_k(f, &xn, &gn, &xp, &gp, JUMP_BISECT)) {
                    t->kind = EDGE_FAILED;
                    return;
                }
                if (gp - gn > CI_REGIONS_JUMP) {
                    set_result(f, EDGE_JUMP, 0.5 * (xn + xp), xn, gn, xp, gp, t);
                    return;
                }
                /* steep but continuous: go on from the smaller bracket */
                b = xp, fb = gp, a = c = xn, fa = fc = gn;
                d = e = b - a;
                continue;
            }
        }
        double tol1 = 0.5 * tol, xm = 0.5 * (c - b);
        if (fabs(xm) <= tol1)
            break;
        if (it >= RF_ITMAX) {
            t->kind = EDGE_FAILED;
            return;
        }
        if (fabs(e) >= tol1 && fabs(fa) > fabs(fb)) {
            double p, q, r, s = fb / fa;
            if (a == c) {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                q = fa / fc;
                r = fb / fc;
                p = s * (2.0 * xm * q * (q - r) - (b - a) * (r - 1.0));
                q = (q - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if (p > 0.0)
                q = -q;
            else
                p = -p;
            if (2.0 * p < fmin(3.0 * xm * q - fabs(tol1 * q), fabs(e * q))) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b, fa = fb;
        b += fabs(d) > tol1 ? d : (xm > 0.0 ? tol1 : -tol1);
        if (edge_eval(f, b, &fb)) {
            t->kind = EDGE_FAILED;
            return;
        }
    }
    double xn = fb < 0.0 ? b : c, gn = fb < 0.0 ? fb : fc;
    double xp = fb < 0.0 ? c : b, gp = fb < 0.0 ? fc : fb;
    set_result(f, EDGE_POINT, xn - gn * (xp - xn) / (gp - gn), xn, gn, xp, gp, t);
}

static void refine_task(const refine_job *job, edge_task *t)
{
    const grid *g = job->g;
    int a, b;
    edge_fn f = {job, edge_nodes(g, t->edge, &a, &b), 0.0, LEVELS[t->level], 0};
    double xa, xb;
    if (f.fixed_v) {
        f.fixed = g->vn[a / g->gm];
        xa = g->lm[a % g->gm];
        xb = g->lm[b % g->gm];
    } else {
        f.fixed = g->mn[a % g->gm];
        xa = g->lv[a / g->gm];
        xb = g->lv[b / g->gm];
    }
    double ga = g->cr[a] - f.level, gb = g->cr[b] - f.level;
    double tol = f.fixed_v ? job->tol_m : TOL_V_PER_M * job->tol_m;
    refine_edge(&f, xa, ga, xb, gb, tol, job->tol_m, t);
    t->solves = f.solves;
}

/* Step from the guess toward the level (secant predictions with some
 * overshoot, else growing steps) until the sign changes, then refine the
 * bracket like an edge. */
static void mid_run(const refine_job *job, mid_task *mt)
{
    const grid *gr = job->g; /* the search stays inside the box */
    double mlo = gr->lm[0], mhi = gr->lm[gr->gm - 1], vlo = gr->lv[0], vhi = gr->lv[gr->gv - 1];
    double lo = mt->fixed_v ? mlo : vlo, hi = mt->fixed_v ? mhi : vhi;
    double fixed = mt->fixed_v ? fmin(fmax(mt->y0, vlo), vhi) : fmin(fmax(mt->x0, mlo), mhi);
    edge_fn f = {job, mt->fixed_v, exp(fixed), LEVELS[mt->level], 0};
    double tol = mt->fixed_v ? job->tol_m : TOL_V_PER_M * job->tol_m, h = job->tol_m;
    double x0 = fmin(fmax(mt->fixed_v ? mt->x0 : mt->y0, lo), hi), x = x0, g, xp, gp;
    mt->t.kind = 0;
    if (edge_eval(&f, x, &g))
        goto failed;
    int dir = g < 0.0 ? mt->s : -mt->s; /* toward the level */
    double step = h;
    for (int k = 0; k < MID_STEPS; k++) {
        xp = x, gp = g;
        x = xp + dir * step;
        if (fabs(x - x0) > mt->reach || x < lo || x > hi)
            break;
        if (edge_eval(&f, x, &g))
            goto failed;
        if ((g >= 0.0) != (gp >= 0.0)) {
            refine_edge(&f, xp, gp, x, g, tol, job->tol_m, &mt->t);
            mt->t.solves = f.solves;
            return;
        }
        double pred = g * (x - xp) / (gp - g); /* secant: the level lies pred further on */
        step = pred * dir > 0.0 ? fmax(1.5 * fabs(pred), h) : 4.0 * step;
    }
    mt->t.solves = f.solves;
    return; /* no crossing within reach: nothing added */
failed:
    mt->t.kind = EDGE_FAILED;
    mt->t.solves = f.solves;
}

static void *refine_worker(void *arg)
{
    refine_job *job = arg;
    for (;;) {
        int i = atomic_fetch_add(&job->next, 1);
        if (i >= job->n)
            return NULL;
        if (ci_cancelled(&job->opt)) { /* the rest is not refined (the caller stops) */
            if (job->mids)
                job->mids[i].t.kind = EDGE_FAILED;
            else
                job->tasks[i].kind = EDGE_FAILED;
            continue;
        }
        if (job->mids)
            mid_run(job, &job->mids[i]);
        else
            refine_task(job, &job->tasks[i]);
    }
}

static void refine_all(refine_job *job, int threads)
{
    atomic_init(&job->next, 0);
    if (threads > job->n)
        threads = job->n;
    pthread_t tid[CI_THREADS_MAX];
    int started = 0;
    for (int t = 1; t < threads; t++) {
        if (pthread_create(&tid[started], NULL, refine_worker, job) != 0)
            break; /* fewer threads: the caller's finishes the job */
        started++;
    }
    refine_worker(job);
    for (int t = 0; t < started; t++)
        pthread_join(tid[t], NULL);
}

/* ---- validation --------------------------------------------------------- */

static ci_status check_range_pair(ci_error *err, const char *field, double lo, double hi,
                                  double min, double max)
{
    if (!isfinite(lo) || !isfinite(hi))
        return ci_fail(err, CI_EINVAL, field, "%s must be two finite numbers", field);
    if (!(lo > 0.0) || !(hi > 0.0))
        return ci_fail(err, CI_EINVAL, field, "%s = [%g, %g] must be positive", field, lo, hi);
    if (!(lo < hi))
        return ci_fail(err, CI_EINVAL, field, "%s = [%g, %g] needs lo < hi", field, lo, hi);
    if (lo < min || hi > max)
        return ci_fail(err, CI_EINVAL, field, "%s = [%g, %g] must lie within [%g, %g]", field, lo,
                       hi, min, max);
    return CI_OK;
}

static ci_status check_request(const ci_regions_req *rq, ci_options *opt, ci_error *err)
{
    ci_status st;
    if (!isfinite(rq->e) || fabs(rq->e) > CI_E_MAX)
        return ci_fail(err, CI_EINVAL, "e", "e = %g must be finite, |e| <= %g", rq->e, CI_E_MAX);
    if (!isfinite(rq->alpha) || rq->alpha < 0.0 || rq->alpha > CI_ALPHA_MAX)
        return ci_fail(err, CI_EINVAL, "alpha", "alpha = %g must be in [0, %g]", rq->alpha,
                       CI_ALPHA_MAX);
    if (rq->N < 1 || rq->N > CI_N_MAX)
        return ci_fail(err, CI_EINVAL, "N", "N = %d must be in [1, %d]", rq->N, CI_N_MAX);
    if ((st = check_range_pair(err, "m_range", rq->m_lo, rq->m_hi, CI_M_MIN, CI_M_MAX)) ||
        (st = check_range_pair(err, "v_range", rq->v_lo, rq->v_hi, CI_V_MIN, CI_V_MAX)))
        return st;
    if (2.0 * rq->alpha * rq->alpha >= rq->m_lo)
        return ci_fail(err, CI_EINVAL, "alpha",
                       "alpha^2 = %g is not small against m_lo = %g (needs 2 alpha^2 < m_lo)",
                       rq->alpha * rq->alpha, rq->m_lo);
    int gs[2] = {rq->grid_m, rq->grid_v};
    for (int k = 0; k < 2; k++)
        if (gs[k] != 0 && (gs[k] < CI_REGIONS_GRID_MIN || gs[k] > CI_REGIONS_GRID_MAX))
            return ci_fail(err, CI_EINVAL, "grid",
                           "grid_%c = %d must be 0 (default) or in [%d, %d] nodes", "mv"[k], gs[k],
                           CI_REGIONS_GRID_MIN, CI_REGIONS_GRID_MAX);
    if (rq->tol_m != 0.0 &&
        !(rq->tol_m >= CI_REGIONS_TOL_M_MIN && rq->tol_m <= CI_REGIONS_TOL_M_MAX))
        return ci_fail(err, CI_EINVAL, "tol_m", "tol_m = %g must be 0 (default) or in [%g, %g]",
                       rq->tol_m, CI_REGIONS_TOL_M_MIN, CI_REGIONS_TOL_M_MAX);
    if (rq->threads < 0)
        return ci_fail(err, CI_EINVAL, "threads", "threads = %d must be >= 0", rq->threads);
    *opt = rq->solve;
    if (opt->tolerance == 0.0)
        opt->tolerance = opt->integrator == CI_INT_ADAPTIVE ? CI_REGIONS_TOLERANCE_DEFAULT
                                                            : CI_REGIONS_TOLERANCE_STEPPER;
    if (opt->max_steps == 0)
        opt->max_steps = CI_STEPS_DEFAULT_MAX;
    opt->history = 0;
    opt->cr_only = 1;
    return ci_options_check(opt, err);
}

static int default_nodes(double lo, double hi, double per_decade)
{
    int n = (int)ceil(per_decade * log10(hi / lo) - 1e-9) + 1;
    if (n < CI_REGIONS_GRID_DEFAULT_MIN)
        n = CI_REGIONS_GRID_DEFAULT_MIN;
    if (n > CI_REGIONS_GRID_MAX)
        n = CI_REGIONS_GRID_MAX;
    return n;
}

void ci_regions_req_default(ci_regions_req *rq)
{
    memset(rq, 0, sizeof *rq);
    rq->N = 1;
    rq->m_lo = 0.01;
    rq->m_hi = 1000.0;
    rq->v_lo = 0.03;
    rq->v_hi = 30.0;
    rq->tol_m = CI_REGIONS_TOL_M_DEFAULT;
    rq->threads = 1;
    ci_options_default(&rq->solve);
    rq->solve.integrator = CI_INT_ADAPTIVE;
    rq->solve.tolerance = 0.0; /* the integrator's default for regions */
    rq->solve.history = 0;
}

void ci_regions_free(ci_regions *r)
{
    ci_curve *sets[3] = {r->lt, r->tc, r->euler};
    int ns[3] = {r->n_lt, r->n_tc, r->n_euler};
    for (int k = 0; k < 3; k++) {
        for (int i = 0; sets[k] && i < ns[k]; i++)
            free(sets[k][i].pts);
        free(sets[k]);
    }
    free(r->jumps);
    free(r->m_nodes);
    free(r->v_nodes);
    free(r->cr_grid);
    memset(r, 0, sizeof *r);
}

/* ---- marching squares and chaining ------------------------------------ */

/* The segments of one cell for level L, oriented with C_R above L on the
 * left: along the cell's boundary counterclockwise (corners c0 (i,j), c1
 * (i+1,j), c2 (i+1,j+1), c3 (i,j+1)), a segment starts on an edge that goes
 * from above to below and ends on one that goes from below to above.  In a
 * saddle cell the mean of the corners decides: above, each start joins the
 * next end counterclockwise (the above corners connect); below, the
 * previous one.  Writes up to 2 (start, end) edge pairs; returns how many. */
static int cell_segments(const grid *g, int i, int j, double L, int seg[2][2])
{
    int c[4] = {node(g, i, j), node(g, i + 1, j), node(g, i + 1, j + 1), node(g, i, j + 1)};
    int e[4] = {edge_h(g, i, j), edge_v(g, i + 1, j), edge_h(g, i, j + 1), edge_v(g, i, j)};
    int up[4], starts[2], ends[2], ns = 0, nend = 0, is_end[4] = {0, 0, 0, 0};
    for (int k = 0; k < 4; k++)
        up[k] = g->cr[c[k]] >= L;
    for (int k = 0; k < 4; k++) {
        if (up[k] && !up[(k + 1) % 4])
            starts[ns++] = k;
        else if (!up[k] && up[(k + 1) % 4]) {
            ends[nend++] = k;
            is_end[k] = 1;
        }
    }
    if (ns == 0)
        return 0;
    if (ns == 1) {
        seg[0][0] = e[starts[0]];
        seg[0][1] = e[ends[0]];
        return 1;
    }
    double mean = 0.25 * (g->cr[c[0]] + g->cr[c[1]] + g->cr[c[2]] + g->cr[c[3]]);
    int step = mean >= L ? 1 : 3; /* next (+1) or previous (-1 = +3 mod 4) */
    for (int s = 0; s < 2; s++) {
        int k = (starts[s] + step) % 4;
        while (!is_end[k])
            k = (k + step) % 4;
        seg[s][0] = e[starts[s]];
        seg[s][1] = e[k];
    }
    return 2;
}

/* Chains of one level's tasks [t0, t1) into branches. */
static ci_status chain_level(const grid *g, const unsigned char *cell_ok, const int *task_of,
                             const edge_task *tasks, int t0, int t1, double L, ci_curve **out,
                             int *n_out)
{
    int n = t1 - t0;
    *out = NULL;
    *n_out = 0;
    if (n == 0)
        return CI_OK;
    int *next = malloc((size_t)n * sizeof *next), *prev = malloc((size_t)n * sizeof *prev);
    int *order = malloc((size_t)(2 * n) * sizeof *order);
    int *starts = malloc((size_t)(n + 1) * sizeof *starts);
    unsigned char *seen = calloc((size_t)n, 1);
    ci_status st = CI_OK;
    if (!next || !prev || !order || !starts || !seen) {
        st = CI_ENOMEM;
        goto done;
    }
    for (int k = 0; k < n; k++)
        next[k] = prev[k] = -1;
    for (int j = 0; j + 1 < g->gv; j++)
        for (int i = 0; i + 1 < g->gm; i++) {
            if (!cell_ok[j * (g->gm - 1) + i])
                continue;
            int seg[2][2], ns = cell_segments(g, i, j, L, seg);
            for (int s = 0; s < ns; s++) {
                int a = task_of[seg[s][0]], b = task_of[seg[s][1]];
                if (a < 0 || b < 0 || tasks[a].kind != EDGE_POINT || tasks[b].kind != EDGE_POINT)
                    continue; /* a jump or a failed edge ends the branch */
                next[a - t0] = b - t0;
                prev[b - t0] = a - t0;
            }
        }
    /* Open branches first (from a point with no predecessor), then loops. */
    int nb = 0, no = 0;
    for (int pass = 0; pass < 2; pass++)
        for (int k = 0; k < n; k++) {
            if (seen[k] || tasks[t0 + k].kind != EDGE_POINT || (pass == 0 && prev[k] >= 0))
                continue;
            starts[nb++] = no;
            int q = k;
            do {
                seen[q] = 1;
                order[no++] = q;
                q = next[q];
            } while (q >= 0 && !seen[q]);
            if (q == k)
                order[no++] = k; /* closed loop: repeat the first point */
        }
    starts[nb] = no;
    if (nb == 0)
        goto done;
    ci_curve *cv = calloc((size_t)nb, sizeof *cv);
    if (!cv) {
        st = CI_ENOMEM;
        goto done;
    }
    *out = cv;
    *n_out = nb;
    for (int b = 0; b < nb; b++) {
        int len = starts[b + 1] - starts[b];
        cv[b].pts = malloc((size_t)len * sizeof *cv[b].pts);
        if (!cv[b].pts) {
            st = CI_ENOMEM;
            goto done;
        }
        cv[b].n = len;
        for (int k = 0; k < len; k++) {
            const edge_task *t = &tasks[t0 + order[starts[b] + k]];
            cv[b].pts[k].m = t->m;
            cv[b].pts[k].v = t->v;
        }
    }
done:
    free(next);
    free(prev);
    free(order);
    free(starts);
    free(seen);
    return st;
}

/* ---- added points between the edge points ------------------------------ */

/* Segments shorter than this (ln units, times tol_m) are left alone. */
#define DENSIFY_MIN_LEN 8.0

static int seg_wanted(ci_mv p, ci_mv q, double tol_m)
{
    return hypot(log(q.m / p.m), log(q.v / p.v)) >= DENSIFY_MIN_LEN * tol_m;
}

/* Curvature of the circle through three points (ln m, ln v). */
static double curvature3(ci_mv A, ci_mv B, ci_mv C)
{
    double ax = log(A.m), ay = log(A.v), bx = log(B.m), by = log(B.v);
    double cx = log(C.m), cy = log(C.v);
    double cross = fabs((bx - ax) * (cy - ay) - (by - ay) * (cx - ax));
    double d = hypot(bx - ax, by - ay) * hypot(cx - bx, cy - by) * hypot(cx - ax, cy - ay);
    return d > 0.0 ? 2.0 * cross / d : INFINITY;
}

/* The task for segment i of branch c, or 0 when the chord is close enough
 * already: its distance from the curve, kappa len^2 / 8 with kappa the
 * larger curvature of the circles through the segment and either
 * neighbour, is under tol_m / 2 along the search axis.  The guess is the
 * Catmull-Rom spline's middle (the chord's at the ends of a branch, or when
 * the spline strays), the search axis the one more normal to the chord, its
 * direction from the orientation (C_R above the level left of P -> Q). */
static int mid_setup(const ci_curve *c, int i, int level, double tol_m, mid_task *mt)
{
    ci_mv P = c->pts[i], Q = c->pts[i + 1];
    double px = log(P.m), py = log(P.v), qx = log(Q.m), qy = log(Q.v);
    double dx = qx - px, dy = qy - py, len = hypot(dx, dy);
    double gx = 0.5 * (px + qx), gy = 0.5 * (py + qy);
    int fixed_v = fabs(dy) >= 0.25 * fabs(dx), nb = 0;
    double kappa = 0.0;
    if (i > 0) {
        kappa = fmax(kappa, curvature3(c->pts[i - 1], P, Q));
        nb++;
    }
    if (i + 2 < c->n) {
        kappa = fmax(kappa, curvature3(P, Q, c->pts[i + 2]));
        nb++;
    }
    double along = len / (fixed_v ? fabs(dy) : fabs(dx)); /* normal -> axis distance */
    if (nb > 0 && kappa * len * len / 8.0 * along < 0.5 * tol_m)
        return 0;
    if (nb == 2) {
        double ax = log(c->pts[i - 1].m), ay = log(c->pts[i - 1].v);
        double bx = log(c->pts[i + 2].m), by = log(c->pts[i + 2].v);
        double cx = (9.0 * (px + qx) - ax - bx) / 16.0, cy = (9.0 * (py + qy) - ay - by) / 16.0;
        if (hypot(cx - gx, cy - gy) < 0.25 * len)
            gx = cx, gy = cy;
    }
    memset(mt, 0, sizeof *mt);
    mt->x0 = gx;
    mt->y0 = gy;
    mt->fixed_v = fixed_v;
    mt->s = mt->fixed_v ? (dy < 0.0 ? 1 : -1) : (dx > 0.0 ? 1 : -1);
    mt->reach = 0.5 * len + 4.0 * tol_m;
    mt->level = level;
    return 1;
}

/* Accept the added point M of segment P -> Q if it projects inside the
 * segment and lies near it; *dev is its distance from the chord along the
 * search axis (ln units). */
static int mid_accept(ci_mv P, ci_mv Q, const mid_task *mt, double *dev)
{
    if (mt->t.kind != EDGE_POINT)
        return 0;
    double dx = log(Q.m / P.m), dy = log(Q.v / P.v), len2 = dx * dx + dy * dy;
    double mx = log(mt->t.m / P.m), my = log(mt->t.v / P.v);
    double t = (mx * dx + my * dy) / len2, cross = fabs(dx * my - dy * mx);
    *dev = cross / (mt->fixed_v ? fabs(dy) : fabs(dx));
    return t > 0.05 && t < 0.95 && cross < 0.5 * len2;
}

/* Add points to every branch of one level: into each segment one, then
 * into the halves of a segment whose added point lay more than 2 tol_m
 * off the chord (the halves' chords then err by about a quarter of that),
 * up to DENSIFY_DEPTH times.  Branches are replaced in place. */
#define DENSIFY_DEPTH 3
static ci_status densify(const refine_job *proto, int threads, ci_curve *cv, int nb, int level,
                         long *solves, int *failed)
{
    const double tol_m = proto->tol_m;
    ci_status st = CI_OK;
    unsigned char **flag = calloc((size_t)(nb > 0 ? nb : 1), sizeof *flag);
    mid_task *mids = NULL;
    if (!flag)
        return CI_ENOMEM;
    for (int b = 0; b < nb; b++) {
        int ns = cv[b].n - 1;
        if (!(flag[b] = malloc((size_t)(ns > 0 ? ns : 1)))) {
            st = CI_ENOMEM;
            goto done;
        }
        for (int i = 0; i < ns; i++)
            flag[b][i] = (unsigned char)seg_wanted(cv[b].pts[i], cv[b].pts[i + 1], tol_m);
    }
    for (int depth = 0; depth < DENSIFY_DEPTH; depth++) {
        int n = 0;
        for (int b = 0; b < nb; b++)
            for (int i = 0; i + 1 < cv[b].n; i++)
                n += flag[b][i];
        if (n == 0)
            break;
        if (!(mids = malloc((size_t)n * sizeof *mids))) {
            st = CI_ENOMEM;
            goto done;
        }
        for (int b = 0, k = 0; b < nb; b++)
            for (int i = 0; i + 1 < cv[b].n; i++)
                if (flag[b][i] && !mid_setup(&cv[b], i, level, tol_m, &mids[k++])) {
                    flag[b][i] = 0; /* the chord is close enough: no point added */
                    k--;
                    n--;
                }
        refine_job job = *proto;
        job.tasks = NULL;
        job.mids = mids;
        job.n = n;
        refine_all(&job, threads);
        for (int b = 0, k = 0; b < nb; b++) {
            int ns = cv[b].n - 1, added = 0;
            for (int i = 0; i < ns; i++)
                added += flag[b][i];
            ci_mv *np = malloc((size_t)(cv[b].n + added) * sizeof *np);
            unsigned char *nf = malloc((size_t)(ns + added > 0 ? ns + added : 1));
            if (!np || !nf) {
                free(np);
                free(nf);
                st = CI_ENOMEM;
                goto done;
            }
            int w = 0, wf = 0;
            for (int i = 0; i < ns; i++) {
                ci_mv P = cv[b].pts[i], Q = cv[b].pts[i + 1];
                np[w++] = P;
                double dev;
                mid_task *mt = flag[b][i] ? &mids[k++] : NULL;
                if (mt) {
                    *solves += mt->t.solves;
                    *failed += mt->t.kind == EDGE_FAILED;
                }
                if (mt && mid_accept(P, Q, mt, &dev)) {
                    ci_mv M = {mt->t.m, mt->t.v};
                    /* more points only where the curve is resolved (an added point
                       far off the chord means the grid missed structure there) */
                    double len = hypot(log(Q.m / P.m), log(Q.v / P.v));
                    int more = depth + 1 < DENSIFY_DEPTH && dev > 2.0 * tol_m && dev < 0.1 * len;
                    np[w++] = M;
                    nf[wf++] = (unsigned char)(more && seg_wanted(P, M, tol_m));
                    nf[wf++] = (unsigned char)(more && seg_wanted(M, Q, tol_m));
                } else
                    nf[wf++] = 0;
            }
            np[w++] = cv[b].pts[ns];
            free(cv[b].pts);
            free(flag[b]);
            cv[b].pts = np;
            cv[b].n = w;
            flag[b] = nf;
        }
        free(mids);
        mids = NULL;
    }
done:
    free(mids);
    for (int b = 0; b < nb; b++)
        free(flag[b]);
    free(flag);
    return st;
}

/* Branches longest first (ties: by the first point), so that the main
 * curve leads and the order does not depend on the grid's numbering. */
static int branch_cmp(const void *pa, const void *pb)
{
    const ci_curve *a = pa, *b = pb;
    if (a->n != b->n)
        return a->n > b->n ? -1 : 1;
    if (a->n == 0)
        return 0;
    if (a->pts[0].m != b->pts[0].m)
        return a->pts[0].m < b->pts[0].m ? -1 : 1;
    return (a->pts[0].v > b->pts[0].v) - (a->pts[0].v < b->pts[0].v);
}

/* ---- the Euler line ----------------------------------------------------- */

/* Linear peak load - 1 at (m, exp(x)) or (exp(x), v); -2 on failure. */
typedef struct {
    ci_params p;
    int vary_v;
} euler_fn;

static double euler_g(euler_fn *f, double x)
{
    ci_params p = f->p;
    if (f->vary_v)
        p.v = exp(x);
    else
        p.m = exp(x);
    double P = ci_linear_peak_load(&p);
    return P < 0.0 ? -2.0 : P - 1.0;
}

/* Root of a monotonic g in [a, b] with ga, gb of opposite signs (Illinois). */
static double euler_root(euler_fn *f, double a, double b, double ga, double gb)
{
    int side = 0;
    for (int it = 0; it < 200 && fabs(b - a) > EULER_TOL; it++) {
        double c = b - gb * (b - a) / (gb - ga);
        if (!(c > fmin(a, b) && c < fmax(a, b)) || it % 8 == 7)
            c = 0.5 * (a + b);
        double gc = euler_g(f, c);
        if ((gc < 0.0) == (gb < 0.0)) {
            b = c, gb = gc;
            if (side == 1)
                ga *= 0.5;
            side = 1;
        } else {
            a = c, ga = gc;
            if (side == -1)
                gb *= 0.5;
            side = -1;
        }
    }
    return fabs(gb) < fabs(ga) ? b : a;
}

/* Where the line leaves the box between node in (inside) and node out
 * (where_out: -1 below v_lo, 1 above v_hi): the box edge's crossing.
 * Returns 0 if there is none to add. */
static int euler_exit(const ci_params *base, const grid *g, const double *box, int in, int out,
                      int where_out, ci_mv *pt)
{
    if (where_out != -1 && where_out != 1)
        return 0;
    double ve = where_out == -1 ? box[2] : box[3];
    if (base->alpha == 0.0) {
        *pt = (ci_mv){1.0 / (ve * ve), ve};
        return 1;
    }
    euler_fn f = {*base, 0};
    f.p.v = ve;
    double xa = g->lm[in], xb = g->lm[out];
    double ga = euler_g(&f, xa), gb = euler_g(&f, xb);
    if (ga <= -2.0 || gb <= -2.0 || (ga < 0.0) == (gb < 0.0))
        return 0;
    *pt = (ci_mv){exp(euler_root(&f, xa, xb, ga, gb)), ve};
    return 1;
}

/* v at each grid m with linear peak load 1 (NaN: none in the box, or the
 * bracket was not monotonic); where the line leaves the box between two
 * nodes, the crossing of the box edge is added. */
static ci_status euler_line(const ci_params *base, const ci_options *opt, const grid *g,
                            const double *box, ci_curve **out, int *n_out, int *skipped)
{
    int gm = g->gm, np = 0, nb = 0;
    *out = NULL;
    *n_out = 0;
    ci_mv *pts = malloc((size_t)(3 * gm) * sizeof *pts);
    int *len = calloc((size_t)gm, sizeof *len);
    double *vr = malloc((size_t)gm * sizeof *vr);
    signed char *where = malloc((size_t)gm); /* -1 below the box, 1 above, 0 inside, 2 failed */
    ci_status st = CI_OK;
    if (!pts || !len || !vr || !where) {
        st = CI_ENOMEM;
        goto done;
    }
    const double lv0 = log(box[2]), lv1 = log(box[3]);
    for (int i = 0; i < gm; i++) {
        double m = g->mn[i];
        vr[i] = NAN;
        if (ci_cancelled(opt)) { /* each node of m: tens of linear solutions for alpha != 0 */
            st = CI_ECANCELLED;
            goto done;
        }
        if (base->alpha == 0.0) {
            double v = 1.0 / sqrt(m);
            where[i] = v < box[2] ? -1 : v > box[3] ? 1 : 0;
            if (!where[i])
                vr[i] = v;
            continue;
        }
        euler_fn f = {*base, 1};
        f.p.m = m;
        double g0 = euler_g(&f, lv0), g1 = euler_g(&f, lv1), gprev = g0;
        int mono = g0 > -2.0 && g1 > -2.0 && g1 > g0;
        for (int k = 1; mono && k < EULER_SAMPLES; k++) {
            double gk = euler_g(&f, lv0 + (lv1 - lv0) * k / EULER_SAMPLES);
            mono = gk > -2.0 && gk >= gprev;
            gprev = gk;
        }
        if (!mono) {
            where[i] = 2;
            (*skipped)++;
        } else if (g0 >= 0.0)
            where[i] = -1; /* load above P_E already at v_lo: the line lies below */
        else if (g1 < 0.0)
            where[i] = 1;
        else {
            where[i] = 0;
            vr[i] = exp(euler_root(&f, lv0, lv1, g0, g1));
        }
    }
    /* Runs of inside nodes, each extended to the box edge it leaves by. */
    for (int i = 0; i < gm;) {
        if (where[i] != 0) {
            i++;
            continue;
        }
        int i1 = i;
        while (i1 + 1 < gm && where[i1 + 1] == 0)
            i1++;
        int n0 = np;
        ci_mv edge;
        if (i > 0 && euler_exit(base, g, box, i, i - 1, where[i - 1], &edge))
            pts[np++] = edge;
        for (int k = i; k <= i1; k++)
            pts[np++] = (ci_mv){g->mn[k], vr[k]};
        if (i1 + 1 < gm && euler_exit(base, g, box, i1, i1 + 1, where[i1 + 1], &edge))
            pts[np++] = edge;
        len[nb++] = np - n0;
        i = i1 + 1;
    }
    if (nb == 0)
        goto done;
    ci_curve *cv = calloc((size_t)nb, sizeof *cv);
    if (!cv) {
        st = CI_ENOMEM;
        goto done;
    }
    *out = cv;
    *n_out = nb;
    for (int b = 0, off = 0; b < nb; off += len[b], b++) {
        cv[b].pts = malloc((size_t)len[b] * sizeof *cv[b].pts);
        if (!cv[b].pts) {
            st = CI_ENOMEM;
            goto done;
        }
        cv[b].n = len[b];
        memcpy(cv[b].pts, pts + off, (size_t)len[b] * sizeof *pts);
    }
done:
    free(pts);
    free(len);
    free(vr);
    free(where);
    return st;
}

/* ---- the whole computation --------------------------------------------- */

static ci_status regions_cancelled(ci_error *err, int gm, int gv)
{
    return ci_fail(err, CI_ECANCELLED, "options.max_seconds",
                   "the %d x %d region map was cancelled: the deadline passed or the client "
                   "went away",
                   gm, gv);
}

ci_status ci_regions_compute(const ci_regions_req *rq, ci_regions *out, ci_error *err)
{
    memset(out, 0, sizeof *out);
    ci_options opt;
    ci_status st = check_request(rq, &opt, err);
    if (st)
        return st;
    ci_params base = {rq->m_lo, rq->v_lo, rq->e, rq->alpha, rq->N, 0.0};
    if ((st = ci_params_check(&base, err)))
        return st;
    const double box[4] = {rq->m_lo, rq->m_hi, rq->v_lo, rq->v_hi};
    int gm =
        rq->grid_m ? rq->grid_m : default_nodes(rq->m_lo, rq->m_hi, CI_REGIONS_NODES_PER_DECADE_M);
    int gv =
        rq->grid_v ? rq->grid_v : default_nodes(rq->v_lo, rq->v_hi, CI_REGIONS_NODES_PER_DECADE_V);
    int threads = rq->threads < 1 ? 1 : rq->threads > CI_THREADS_MAX ? CI_THREADS_MAX : rq->threads;
    out->grid_m = gm;
    out->grid_v = gv;
    out->tol_m = rq->tol_m ? rq->tol_m : CI_REGIONS_TOL_M_DEFAULT;
    out->tolerance = opt.tolerance;
    out->integrator = opt.integrator;

    size_t nn = (size_t)gm * (size_t)gv;
    double *lm = malloc((size_t)gm * sizeof *lm), *lv = malloc((size_t)gv * sizeof *lv);
    ci_sweep_point *row = malloc((size_t)gm * sizeof *row);
    out->m_nodes = malloc((size_t)gm * sizeof *out->m_nodes);
    out->v_nodes = malloc((size_t)gv * sizeof *out->v_nodes);
    out->cr_grid = malloc(nn * sizeof *out->cr_grid);
    unsigned char *cell_ok = calloc((size_t)(gm - 1) * (size_t)(gv - 1), 1);
    int *task_of = NULL;
    edge_task *tasks = NULL;
    if (!lm || !lv || !row || !out->m_nodes || !out->v_nodes || !out->cr_grid || !cell_ok) {
        st = ci_fail(err, CI_ENOMEM, "", "out of memory for a %d x %d grid", gm, gv);
        goto fail;
    }
    for (int i = 0; i < gm; i++) {
        lm[i] = log(rq->m_lo) + (log(rq->m_hi) - log(rq->m_lo)) * i / (gm - 1);
        out->m_nodes[i] = i == 0 ? rq->m_lo : i == gm - 1 ? rq->m_hi : exp(lm[i]);
    }
    for (int j = 0; j < gv; j++) {
        lv[j] = log(rq->v_lo) + (log(rq->v_hi) - log(rq->v_lo)) * j / (gv - 1);
        out->v_nodes[j] = j == 0 ? rq->v_lo : j == gv - 1 ? rq->v_hi : exp(lv[j]);
    }
    lm[0] = log(out->m_nodes[0]);
    lm[gm - 1] = log(out->m_nodes[gm - 1]);
    lv[0] = log(out->v_nodes[0]);
    lv[gv - 1] = log(out->v_nodes[gv - 1]);

    /* The grid: one sweep along m per row of v. */
    for (int j = 0; j < gv; j++) {
        ci_params p = base;
        p.v = out->v_nodes[j];
        if ((st = ci_sweep(CI_MODEL_FIRST_ORDER, &p, &opt, CI_VARY_M, out->m_nodes, gm, threads,
                           row, err)))
            goto fail;
        for (int i = 0; i < gm; i++) {
            double c = row[i].status == CI_OK ? row[i].cr_raw : NAN;
            if (!isfinite(c)) {
                c = NAN;
                out->failed_nodes++;
            }
            out->cr_grid[(size_t)j * gm + i] = c;
        }
    }
    out->solves = (long)nn;
    grid g = {gm, gv, out->m_nodes, out->v_nodes, lm, lv, out->cr_grid, (gm - 1) * gv, 0};
    g.ne = g.nh + gm * (gv - 1);
    for (int j = 0; j + 1 < gv; j++)
        for (int i = 0; i + 1 < gm; i++) {
            const double *c = out->cr_grid;
            int ok = !isnan(c[node(&g, i, j)]) && !isnan(c[node(&g, i + 1, j)]) &&
                     !isnan(c[node(&g, i + 1, j + 1)]) && !isnan(c[node(&g, i, j + 1)]);
            cell_ok[j * (gm - 1) + i] = (unsigned char)ok;
            out->skipped_cells += !ok;
        }

    /* Crossing edges of a contoured cell, per level. */
    task_of = malloc((size_t)N_LEVELS * g.ne * sizeof *task_of);
    if (!task_of) {
        st = ci_fail(err, CI_ENOMEM, "", "out of memory");
        goto fail;
    }
    int nt = 0, level_start[N_LEVELS + 1];
    for (int pass = 0; pass < 2; pass++) {
        nt = 0;
        for (int l = 0; l < N_LEVELS; l++) {
            level_start[l] = nt;
            for (int id = 0; id < g.ne; id++) {
                int a, b, fixed_v = edge_nodes(&g, id, &a, &b), in_cell = 0;
                task_of[l * g.ne + id] = -1;
                double ca = g.cr[a], cb = g.cr[b];
                if (isnan(ca) || isnan(cb) || (ca >= LEVELS[l]) == (cb >= LEVELS[l]))
                    continue;
                int i = a % gm, j = a / gm;
                if (fixed_v)
                    in_cell = (j > 0 && cell_ok[(j - 1) * (gm - 1) + i]) ||
                              (j + 1 < gv && cell_ok[j * (gm - 1) + i]);
                else
                    in_cell = (i > 0 && cell_ok[j * (gm - 1) + i - 1]) ||
                              (i + 1 < gm && cell_ok[j * (gm - 1) + i]);
                if (!in_cell)
                    continue;
                if (pass == 1) {
                    memset(&tasks[nt], 0, sizeof tasks[nt]);
                    tasks[nt].edge = id;
                    tasks[nt].level = l;
                    task_of[l * g.ne + id] = nt;
                }
                nt++;
            }
        }
        level_start[N_LEVELS] = nt;
        if (pass == 0 && nt > 0 && !(tasks = malloc((size_t)nt * sizeof *tasks))) {
            st = ci_fail(err, CI_ENOMEM, "", "out of memory");
            goto fail;
        }
    }
    if (nt > 0) {
        refine_job job = {base, opt, &g, out->tol_m, tasks, NULL, nt, 0};
        refine_all(&job, threads);
    }
    if (ci_cancelled(&opt)) { /* its solves failed fast: the edges are not answers */
        st = regions_cancelled(err, gm, gv);
        goto fail;
    }
    for (int k = 0; k < nt; k++) {
        out->solves += tasks[k].solves;
        out->failed_edges += tasks[k].kind == EDGE_FAILED;
        out->n_jumps += tasks[k].kind == EDGE_JUMP;
    }
    if (out->n_jumps > 0) {
        if (!(out->jumps = malloc((size_t)out->n_jumps * sizeof *out->jumps))) {
            st = ci_fail(err, CI_ENOMEM, "", "out of memory");
            goto fail;
        }
        for (int k = 0, n = 0; k < nt; k++)
            if (tasks[k].kind == EDGE_JUMP)
                out->jumps[n++] = (ci_jump){tasks[k].m, tasks[k].v, LEVELS[tasks[k].level],
                                            tasks[k].cr_a, tasks[k].cr_b};
    }
    ci_curve **sets[N_LEVELS] = {&out->lt, &out->tc};
    int *counts[N_LEVELS] = {&out->n_lt, &out->n_tc};
    refine_job proto = {base, opt, &g, out->tol_m, NULL, NULL, 0, 0};
    for (int l = 0; l < N_LEVELS; l++)
        if ((st = chain_level(&g, cell_ok, task_of + (size_t)l * g.ne, tasks, level_start[l],
                              level_start[l + 1], LEVELS[l], sets[l], counts[l])) ||
            (st = densify(&proto, threads, *sets[l], *counts[l], l, &out->solves,
                          &out->failed_edges))) {
            ci_fail(err, st, "", "out of memory");
            goto fail;
        } else if (*counts[l] > 1)
            qsort(*sets[l], (size_t)*counts[l], sizeof **sets[l], branch_cmp);
    if (ci_cancelled(&opt)) {
        st = regions_cancelled(err, gm, gv);
        goto fail;
    }
    if ((st = euler_line(&base, &opt, &g, box, &out->euler, &out->n_euler,
                         &out->euler_skipped))) {
        if (st == CI_ECANCELLED)
            regions_cancelled(err, gm, gv);
        else
            ci_fail(err, st, "", "out of memory");
        goto fail;
    }
    free(lm);
    free(lv);
    free(row);
    free(cell_ok);
    free(task_of);
    free(tasks);
    return CI_OK;
fail:
    free(lm);
    free(lv);
    free(row);
    free(cell_ok);
    free(task_of);
    free(tasks);
    ci_regions_free(out);
    return st;
}
