/* regions_euler.c - the Euler line (linear peak load = P_E) across the
 * grid's m nodes, clipped to the box. */
#include "regions_int.h"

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

/* Root of a monotonic g in [a, b] with ga, gb of opposite signs (Illinois).
 * Not roots.c's ci_root: that one's secant form and choice of end differ
 * in the last digits, and the Euler line's answers are these. */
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
static int euler_exit(const ci_params *base, const rg_grid *g, const double *box, int in, int out,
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
ci_status rg_euler_line(const ci_params *base, const ci_options *opt, const rg_grid *g,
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
