/* regions_euler.c - the Euler line (linear peak load = P_E) across the
 * grid's m nodes, clipped to the box. */
#include "regions_int.h"
#include "roots.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define EULER_TOL     1e-10
#define EULER_SAMPLES 8 /* monotonicity check of the linear peak load in v */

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

static double euler_root_g(double x, void *ctx)
{
    return euler_g(ctx, x);
}

static double euler_root(euler_fn *f, double a, double b, double ga, double gb)
{
    return roots_nearer(euler_root_g, f, a, b, ga, gb, EULER_TOL);
}

/* Where the line leaves the box between node in (inside) and node out
 * (where_out: -1 below v_lo, 1 above v_hi): the box edge's crossing.
 * Returns 0 if there is none to add. */
static int euler_exit(const ci_params *base, const rg_grid *g, const double *box, int in, int out,
                      int where_out, ci_mv *pt)
{
    if (where_out != -1 && where_out != 1)
        return 0;
    double ve = where_out == -1 ? box[2] : box[3];
    if (base->alpha == 0.0) {
        *pt = (ci_mv){.m = 1.0 / (ve * ve), .v = ve};
        return 1;
    }
    euler_fn f = {*base, 0};
    f.p.v = ve;
    double xa = g->lm[in], xb = g->lm[out];
    double ga = euler_g(&f, xa), gb = euler_g(&f, xb);
    if (ga <= -2.0 || gb <= -2.0 || (ga < 0.0) == (gb < 0.0))
        return 0;
    *pt = (ci_mv){.m = exp(euler_root(&f, xa, xb, ga, gb)), .v = ve};
    return 1;
}

/* The Euler line's walk over the grid's m nodes; arrays owned by
 * rg_euler_line. */
typedef struct {
    const ci_params *base;
    const rg_grid *g;
    const double *box;
    double lv0, lv1;    /* ln v_lo, ln v_hi */
    double *vr;         /* per node: v on the line, NaN if none */
    signed char *where; /* per node: -1 below the box, 1 above, 0 inside, 2 failed */
    ci_mv *pts;         /* the branches' points, one after the other */
    int *len;           /* the branches' point counts */
    int np, nb;
} euler_ctx;

/* g at v_lo (*g0) and v_hi (*g1); 1 if g rises from one to the other and
 * does not fall at the EULER_SAMPLES points between. */
static int euler_monotonic(euler_fn *f, double lv0, double lv1, double *g0, double *g1)
{
    *g0 = euler_g(f, lv0);
    *g1 = euler_g(f, lv1);
    double gprev = *g0;
    int mono = *g0 > -2.0 && *g1 > -2.0 && *g1 > *g0;
    for (int k = 1; mono && k < EULER_SAMPLES; k++) {
        double gk = euler_g(f, lv0 + (lv1 - lv0) * k / EULER_SAMPLES);
        mono = gk > -2.0 && gk >= gprev;
        gprev = gk;
    }
    return mono;
}

/* Where node i lies relative to the line, and its v on it when inside. */
static void euler_node(euler_ctx *ec, int i, int *skipped)
{
    const double *box = ec->box;
    double m = ec->g->mn[i];
    if (ec->base->alpha == 0.0) {
        double v = 1.0 / sqrt(m);
        ec->where[i] = v < box[2] ? -1 : v > box[3] ? 1 : 0;
        if (!ec->where[i])
            ec->vr[i] = v;
        return;
    }
    euler_fn f = {*ec->base, 1};
    f.p.m = m;
    double g0, g1;
    if (!euler_monotonic(&f, ec->lv0, ec->lv1, &g0, &g1)) {
        ec->where[i] = 2;
        (*skipped)++;
    } else if (g0 >= 0.0)
        ec->where[i] = -1; /* load above P_E already at v_lo: the line lies below */
    else if (g1 < 0.0)
        ec->where[i] = 1;
    else {
        ec->where[i] = 0;
        ec->vr[i] = exp(euler_root(&f, ec->lv0, ec->lv1, g0, g1));
    }
}

/* The branch of the run of inside nodes from node i, extended to the box
 * edge it leaves by; returns the node after the run. */
static int euler_run(euler_ctx *ec, int i)
{
    const rg_grid *g = ec->g;
    int gm = g->gm, i1 = i, n0 = ec->np;
    while (i1 + 1 < gm && ec->where[i1 + 1] == 0)
        i1++;
    ci_mv edge;
    if (i > 0 && euler_exit(ec->base, g, ec->box, i, i - 1, ec->where[i - 1], &edge))
        ec->pts[ec->np++] = edge;
    for (int k = i; k <= i1; k++)
        ec->pts[ec->np++] = (ci_mv){.m = g->mn[k], .v = ec->vr[k]};
    if (i1 + 1 < gm && euler_exit(ec->base, g, ec->box, i1, i1 + 1, ec->where[i1 + 1], &edge))
        ec->pts[ec->np++] = edge;
    ec->len[ec->nb++] = ec->np - n0;
    return i1 + 1;
}

/* The branches as curves: *out allocated (with what was built on failure). */
static ci_status euler_curves(const euler_ctx *ec, ci_curve **out, int *n_out)
{
    int nb = ec->nb;
    ci_curve *cv = calloc((size_t)nb, sizeof *cv);
    if (!cv)
        return CI_ENOMEM;
    *out = cv;
    *n_out = nb;
    for (int b = 0, off = 0; b < nb; off += ec->len[b], b++) {
        cv[b].pts = malloc((size_t)ec->len[b] * sizeof *cv[b].pts);
        if (!cv[b].pts)
            return CI_ENOMEM;
        cv[b].n = ec->len[b];
        memcpy(cv[b].pts, ec->pts + off, (size_t)ec->len[b] * sizeof *ec->pts);
    }
    return CI_OK;
}

/* v at each grid m with linear peak load 1 (NaN: none in the box, or the
 * bracket was not monotonic); where the line leaves the box between two
 * nodes, the crossing of the box edge is added. */
ci_status rg_euler_line(const ci_params *base, const ci_options *opt, const rg_grid *g,
                        const double *box, ci_curve **out, int *n_out, int *skipped)
{
    int gm = g->gm;
    *out = NULL;
    *n_out = 0;
    euler_ctx ec = {base, g, box, 0.0, 0.0, NULL, NULL, NULL, NULL, 0, 0};
    ec.pts = malloc((size_t)(3 * gm) * sizeof *ec.pts);
    ec.len = calloc((size_t)gm, sizeof *ec.len);
    ec.vr = malloc((size_t)gm * sizeof *ec.vr);
    ec.where = malloc((size_t)gm);
    ci_status st = CI_OK;
    if (!ec.pts || !ec.len || !ec.vr || !ec.where) {
        st = CI_ENOMEM;
        goto done;
    }
    ec.lv0 = log(box[2]);
    ec.lv1 = log(box[3]);
    for (int i = 0; i < gm; i++) {
        ec.vr[i] = NAN;
        if (core_cancelled(opt)) { /* each node of m: tens of linear solutions for alpha != 0 */
            st = CI_ECANCELLED;
            goto done;
        }
        euler_node(&ec, i, skipped);
    }
    for (int i = 0; i < gm;)
        i = ec.where[i] != 0 ? i + 1 : euler_run(&ec, i);
    if (ec.nb > 0)
        st = euler_curves(&ec, out, n_out);
done:
    free(ec.pts);
    free(ec.len);
    free(ec.vr);
    free(ec.where);
    return st;
}
