/* regions_chain.c - marching squares over the grid's cells and the
 * chaining of their segments into branches. */
#include "regions_int.h"

#include <stdlib.h>

/* The segments of one cell for level L, oriented with C_R above L on the
 * left: along the cell's boundary counterclockwise (corners c0 (i,j), c1
 * (i+1,j), c2 (i+1,j+1), c3 (i,j+1)), a segment starts on an edge that goes
 * from above to below and ends on one that goes from below to above.  In a
 * saddle cell the mean of the corners decides: above, each start joins the
 * next end counterclockwise (the above corners connect); below, the
 * previous one.  Writes up to 2 (start, end) edge pairs; returns how many. */
static int cell_segments(const rg_grid *g, int i, int j, double L, int seg[2][2])
{
    int c[4] = {rg_grid_node(g, i, j), rg_grid_node(g, i + 1, j), rg_grid_node(g, i + 1, j + 1),
                rg_grid_node(g, i, j + 1)};
    int e[4] = {rg_grid_edge_h(g, i, j), rg_grid_edge_v(g, i + 1, j), rg_grid_edge_h(g, i, j + 1),
                rg_grid_edge_v(g, i, j)};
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

/* One level's chaining: the links between its n points (index k is task
 * t0 + k) and the branches as runs of order; arrays owned by
 * rg_chain_level. */
typedef struct {
    const rg_chain_in *in;
    int n;
    int *next, *prev; /* per point: the next and previous along the curve, or -1 */
    int *order;       /* the branches' points, one branch after the other */
    int *starts;      /* branch b is order[starts[b] .. starts[b + 1]) */
    unsigned char *seen;
    int nb, no; /* branches, points in order */
} chain_ctx;

/* Link the two ends of every cell segment whose edges both have points. */
static void chain_link_cells(chain_ctx *cc)
{
    const rg_chain_in *in = cc->in;
    const rg_grid *g = in->g;
    const int *task_of = in->task_of;
    for (int j = 0; j + 1 < g->gv; j++)
        for (int i = 0; i + 1 < g->gm; i++) {
            if (!in->cell_ok[j * (g->gm - 1) + i])
                continue;
            int seg[2][2], ns = cell_segments(g, i, j, in->L, seg);
            for (int s = 0; s < ns; s++) {
                int a = task_of[seg[s][0]], b = task_of[seg[s][1]];
                if (a < 0 || b < 0 || !rg_on_curve(&in->tasks[a]) || !rg_on_curve(&in->tasks[b]))
                    continue; /* a failed edge ends the branch; a jump is on it */
                cc->next[a - in->t0] = b - in->t0;
                cc->prev[b - in->t0] = a - in->t0;
            }
        }
}

/* The branch from point k along next, until it ends or closes. */
static void chain_walk(chain_ctx *cc, int k)
{
    cc->starts[cc->nb++] = cc->no;
    int q = k;
    do {
        cc->seen[q] = 1;
        cc->order[cc->no++] = q;
        q = cc->next[q];
    } while (q >= 0 && !cc->seen[q]);
    if (q == k)
        cc->order[cc->no++] = k; /* closed loop: repeat the first point */
}

/* Open branches first (from a point with no predecessor), then loops. */
static void chain_branches(chain_ctx *cc)
{
    const rg_edge_task *tasks = cc->in->tasks + cc->in->t0;
    for (int pass = 0; pass < 2; pass++)
        for (int k = 0; k < cc->n; k++) {
            if (cc->seen[k] || !rg_on_curve(&tasks[k]) || (pass == 0 && cc->prev[k] >= 0))
                continue;
            chain_walk(cc, k);
        }
    cc->starts[cc->nb] = cc->no;
}

/* The branches as curves: *out allocated (with what was built on failure). */
static ci_status chain_curves(const chain_ctx *cc, ci_curve **out, int *n_out)
{
    const rg_edge_task *tasks = cc->in->tasks + cc->in->t0;
    int nb = cc->nb;
    ci_curve *cv = calloc((size_t)nb, sizeof *cv);
    if (!cv)
        return CI_ENOMEM;
    *out = cv;
    *n_out = nb;
    for (int b = 0; b < nb; b++) {
        int len = cc->starts[b + 1] - cc->starts[b];
        cv[b].pts = malloc((size_t)len * sizeof *cv[b].pts);
        if (!cv[b].pts)
            return CI_ENOMEM;
        cv[b].n = len;
        for (int k = 0; k < len; k++) {
            const rg_edge_task *t = &tasks[cc->order[cc->starts[b] + k]];
            cv[b].pts[k] = rg_task_point(t);
        }
    }
    return CI_OK;
}

/* Chains of one level's tasks into branches (regions_int.h). */
ci_status rg_chain_level(const rg_chain_in *in, ci_curve **out, int *n_out)
{
    int n = in->t1 - in->t0;
    *out = NULL;
    *n_out = 0;
    if (n == 0)
        return CI_OK;
    chain_ctx cc = {in, n, NULL, NULL, NULL, NULL, NULL, 0, 0};
    cc.next = malloc((size_t)n * sizeof *cc.next);
    cc.prev = malloc((size_t)n * sizeof *cc.prev);
    cc.order = malloc((size_t)(2 * n) * sizeof *cc.order);
    cc.starts = malloc((size_t)(n + 1) * sizeof *cc.starts);
    cc.seen = calloc((size_t)n, 1);
    ci_status st = CI_OK;
    if (!cc.next || !cc.prev || !cc.order || !cc.starts || !cc.seen)
        st = CI_ENOMEM;
    else {
        for (int k = 0; k < n; k++)
            cc.next[k] = cc.prev[k] = -1;
        chain_link_cells(&cc);
        chain_branches(&cc);
        if (cc.nb > 0)
            st = chain_curves(&cc, out, n_out);
    }
    free(cc.next);
    free(cc.prev);
    free(cc.order);
    free(cc.starts);
    free(cc.seen);
    return st;
}

/* Branches longest first (ties: by the first point), so that the main
 * curve leads and the order does not depend on the grid's numbering. */
int rg_chain_order(const void *pa, const void *pb)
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
