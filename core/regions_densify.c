/* regions_densify.c - points added between a branch's edge points where
 * its chords stray from the curve. */
#include "regions_int.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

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
static int mid_setup(const ci_curve *c, int i, int level, double tol_m, rg_mid_task *mt)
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
static int mid_accept(ci_mv P, ci_mv Q, const rg_mid_task *mt, double *dev)
{
    if (!rg_on_curve(&mt->t))
        return 0;
    double dx = log(Q.m / P.m), dy = log(Q.v / P.v), len2 = dx * dx + dy * dy;
    double mx = log(mt->t.m / P.m), my = log(mt->t.v / P.v);
    double t = (mx * dx + my * dy) / len2, cross = fabs(dx * my - dy * mx);
    *dev = cross / (mt->fixed_v ? fabs(dy) : fabs(dx));
    return t > 0.05 && t < 0.95 && cross < 0.5 * len2;
}

#define DENSIFY_DEPTH 3

/* One level's densification: the branches, and per branch one flag per
 * segment (1: the segment gets an added point this round). */
typedef struct {
    const rg_job *proto;
    int threads, level;
    double tol_m;
    ci_curve *cv;
    int nb;
    unsigned char **flag;
    long *solves;
    int *failed;
    rg_boxes *unres;
    ci_status st; /* CI_ENOMEM once an unresolved box could not be kept */
} densify_ctx;

ci_status rg_boxes_add(rg_boxes *bx, const rg_grid *g, int level, ci_mv P, ci_mv Q, int cells)
{
    double pm = exp(cells * (g->lm[1] - g->lm[0])), pv = exp(cells * (g->lv[1] - g->lv[0]));
    if (bx->n == bx->cap) {
        int cap = bx->cap ? 2 * bx->cap : 16;
        ci_box *nb = realloc(bx->boxes, (size_t)cap * sizeof *nb);
        if (!nb)
            return CI_ENOMEM;
        bx->boxes = nb;
        bx->cap = cap;
    }
    bx->boxes[bx->n++] = (ci_box){rg_grid_level(level), fmin(P.m, Q.m) / pm, fmax(P.m, Q.m) * pm,
                                  fmin(P.v, Q.v) / pv, fmax(P.v, Q.v) * pv};
    return CI_OK;
}

/* Segment P -> Q is not resolved by the grid: its box, padded by a cell. */
static void densify_unresolved(densify_ctx *dc, ci_mv P, ci_mv Q)
{
    if (rg_boxes_add(dc->unres, dc->proto->g, dc->level, P, Q, 1) != CI_OK)
        dc->st = CI_ENOMEM;
}

/* The first round's flags: every segment long enough. */
static ci_status densify_flags_init(densify_ctx *dc)
{
    for (int b = 0; b < dc->nb; b++) {
        int ns = dc->cv[b].n - 1;
        if (!(dc->flag[b] = malloc((size_t)(ns > 0 ? ns : 1))))
            return CI_ENOMEM;
        for (int i = 0; i < ns; i++)
            dc->flag[b][i] =
                (unsigned char)seg_wanted(dc->cv[b].pts[i], dc->cv[b].pts[i + 1], dc->tol_m);
    }
    return CI_OK;
}

static int densify_count(const densify_ctx *dc)
{
    int n = 0;
    for (int b = 0; b < dc->nb; b++)
        for (int i = 0; i + 1 < dc->cv[b].n; i++)
            n += dc->flag[b][i];
    return n;
}

/* The tasks of the n flagged segments, in order; a segment whose chord is
 * close enough already loses its flag.  Returns how many tasks remain. */
static int densify_setup(densify_ctx *dc, rg_mid_task *mids, int n)
{
    for (int b = 0, k = 0; b < dc->nb; b++)
        for (int i = 0; i + 1 < dc->cv[b].n; i++)
            if (dc->flag[b][i] && !mid_setup(&dc->cv[b], i, dc->level, dc->tol_m, &mids[k++])) {
                dc->flag[b][i] = 0; /* the chord is close enough: no point added */
                k--;
                n--;
            }
    return n;
}

/* The point mt found for segment P -> Q, if accepted: *M, and the next
 * round's flags of its halves P -> M, M -> Q in more[0], more[1].  More
 * points only where the curve is resolved (an added point far off the
 * chord means the grid missed structure there). */
static int densify_point(densify_ctx *dc, ci_mv P, ci_mv Q, const rg_mid_task *mt, int depth,
                         ci_mv *M, unsigned char more[2])
{
    double dev;
    if (!mid_accept(P, Q, mt, &dev)) {
        if (mt->t.kind != RG_EDGE_FAILED) /* no crossing near the chord's middle */
            densify_unresolved(dc, P, Q);
        return 0;
    }
    *M = rg_task_point(&mt->t);
    double len = hypot(log(Q.m / P.m), log(Q.v / P.v));
    if (dev >= 0.1 * len)
        densify_unresolved(dc, P, Q);
    int deeper = depth + 1 < DENSIFY_DEPTH && dev > 2.0 * dc->tol_m && dev < 0.1 * len;
    more[0] = (unsigned char)(deeper && seg_wanted(P, *M, dc->tol_m));
    more[1] = (unsigned char)(deeper && seg_wanted(*M, Q, dc->tol_m));
    return 1;
}

/* Branch b with its accepted points inserted, and its flags for the next
 * round; *k is the next of mids (the flagged segments' tasks, in order). */
static ci_status densify_branch(densify_ctx *dc, int b, const rg_mid_task *mids, int *k, int depth)
{
    ci_curve *c = &dc->cv[b];
    const unsigned char *flag = dc->flag[b];
    int ns = c->n - 1, added = 0;
    for (int i = 0; i < ns; i++)
        added += flag[i];
    ci_mv *np = malloc((size_t)(c->n + added) * sizeof *np);
    unsigned char *nf = malloc((size_t)(ns + added > 0 ? ns + added : 1));
    if (!np || !nf) {
        free(np);
        free(nf);
        return CI_ENOMEM;
    }
    int w = 0, wf = 0;
    for (int i = 0; i < ns; i++) {
        ci_mv P = c->pts[i], Q = c->pts[i + 1];
        np[w++] = P;
        const rg_mid_task *mt = flag[i] ? &mids[(*k)++] : NULL;
        if (mt) {
            *dc->solves += mt->t.solves;
            *dc->failed += mt->t.kind == RG_EDGE_FAILED;
        }
        if (mt && densify_point(dc, P, Q, mt, depth, &np[w], &nf[wf])) {
            w++;
            wf += 2;
        } else
            nf[wf++] = 0;
    }
    np[w++] = c->pts[ns];
    free(c->pts);
    free(dc->flag[b]);
    c->pts = np;
    c->n = w;
    dc->flag[b] = nf;
    return CI_OK;
}

/* One round: a point for each of the n flagged segments, found in parallel,
 * then inserted. */
static ci_status densify_round(densify_ctx *dc, int depth, int n)
{
    rg_mid_task *mids = malloc((size_t)n * sizeof *mids);
    if (!mids)
        return CI_ENOMEM;
    n = densify_setup(dc, mids, n);
    rg_job job = *dc->proto;
    job.tasks = NULL;
    job.mids = mids;
    job.n = n;
    rg_refine_all(&job, dc->threads);
    ci_status st = CI_OK;
    for (int b = 0, k = 0; b < dc->nb && st == CI_OK; b++)
        st = densify_branch(dc, b, mids, &k, depth);
    free(mids);
    return st;
}

/* Add points to every branch of one level: into each segment one, then
 * into the halves of a segment whose added point lay more than 2 tol_m
 * off the chord (the halves' chords then err by about a quarter of that),
 * up to DENSIFY_DEPTH times.  Branches are replaced in place. */
ci_status rg_densify(const rg_job *proto, int threads, ci_curve *cv, int nb, int level,
                     const rg_tally *tally)
{
    long *solves = tally->solves;
    int *failed = tally->failed;
    rg_boxes *unres = tally->unres;
    unsigned char **flag = calloc((size_t)(nb > 0 ? nb : 1), sizeof *flag);
    if (!flag)
        return CI_ENOMEM;
    densify_ctx dc = {proto, threads, level,  proto->tol_m, cv,   nb,
                      flag,  solves,  failed, unres,        CI_OK};
    ci_status st = densify_flags_init(&dc);
    for (int depth = 0; st == CI_OK && depth < DENSIFY_DEPTH; depth++) {
        int n = densify_count(&dc);
        if (n == 0)
            break;
        st = densify_round(&dc, depth, n);
    }
    for (int b = 0; b < nb; b++)
        free(flag[b]);
    free(flag);
    return st != CI_OK ? st : dc.st;
}

static int boxes_overlap(const ci_box *a, const ci_box *b)
{
    return a->level == b->level && a->m_lo <= b->m_hi && b->m_lo <= a->m_hi && a->v_lo <= b->v_hi &&
           b->v_lo <= a->v_hi;
}

void rg_boxes_merge(rg_boxes *bx)
{
    int merged = 1;
    while (merged) {
        merged = 0;
        for (int i = 0; i < bx->n; i++)
            for (int j = i + 1; j < bx->n; j++)
                if (boxes_overlap(&bx->boxes[i], &bx->boxes[j])) {
                    ci_box *a = &bx->boxes[i];
                    const ci_box *b = &bx->boxes[j];
                    a->m_lo = fmin(a->m_lo, b->m_lo);
                    a->m_hi = fmax(a->m_hi, b->m_hi);
                    a->v_lo = fmin(a->v_lo, b->v_lo);
                    a->v_hi = fmax(a->v_hi, b->v_hi);
                    bx->boxes[j--] = bx->boxes[--bx->n];
                    merged = 1;
                }
    }
}
