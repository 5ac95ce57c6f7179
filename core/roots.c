/* roots.c - bracketed scalar root finding, every finder of the core: two
 * forms of the Illinois method (superlinear, never leaves the bracket, no
 * allocation, so it can run inside a step) and Brent's method as steps
 * that the caller drives (roots.h says why). */
#include "roots.h"

#include <math.h>

double roots_find(roots_fn g, void *ctx, double a, double b, double ga, double gb, double tol)
{
    /* Requires ga < 0 <= gb; returns the left-most point found with g >= 0. */
    int side = 0;
    for (int it = 0; it < 200 && fabs(b - a) > tol; it++) {
        double c = (a * gb - b * ga) / (gb - ga);
        if (!(c > fmin(a, b) && c < fmax(a, b)) || it % 8 == 7)
            c = 0.5 * (a + b); /* keep a guaranteed rate */
        double gc = g(c, ctx);
        if (gc >= 0.0) {
            b = c;
            gb = gc;
            if (side == -1)
                ga *= 0.5;
            side = -1;
        } else {
            a = c;
            ga = gc;
            if (side == 1)
                gb *= 0.5;
            side = 1;
        }
    }
    return b;
}

double roots_nearer(roots_fn g, void *ctx, double a, double b, double ga, double gb, double tol)
{
    int side = 0;
    for (int it = 0; it < 200 && fabs(b - a) > tol; it++) {
        double c = b - gb * (b - a) / (gb - ga);
        if (!(c > fmin(a, b) && c < fmax(a, b)) || it % 8 == 7)
            c = 0.5 * (a + b);
        double gc = g(c, ctx);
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

/* Keep [b, c] a bracket (c back to a when b crossed over) with b the end
 * of smaller |g|. */
void roots_brent_orient(roots_brent *s)
{
    if ((s->fb >= 0.0) == (s->fc >= 0.0)) {
        s->c = s->a, s->fc = s->fa;
        s->d = s->e = s->b - s->a;
    }
    if (fabs(s->fc) < fabs(s->fb)) {
        s->a = s->b, s->b = s->c, s->c = s->a;
        s->fa = s->fb, s->fb = s->fc, s->fc = s->fa;
    }
}

/* The next step d from b toward the midpoint offset xm: inverse quadratic
 * (or secant) interpolation when it shrinks the bracket fast enough, else
 * bisection. */
static void brent_choose_step(roots_brent *s, double tol1, double xm)
{
    if (!(fabs(s->e) >= tol1 && fabs(s->fa) > fabs(s->fb))) {
        s->d = xm;
        s->e = s->d;
        return;
    }
    double p, q, r, sr = s->fb / s->fa;
    if (s->a == s->c) {
        p = 2.0 * xm * sr;
        q = 1.0 - sr;
    } else {
        q = s->fa / s->fc;
        r = s->fb / s->fc;
        p = sr * (2.0 * xm * q * (q - r) - (s->b - s->a) * (r - 1.0));
        q = (q - 1.0) * (r - 1.0) * (sr - 1.0);
    }
    if (p > 0.0)
        q = -q;
    else
        p = -p;
    if (2.0 * p < fmin(3.0 * xm * q - fabs(tol1 * q), fabs(s->e * q))) {
        s->e = s->d;
        s->d = p / q;
    } else {
        s->d = xm;
        s->e = s->d;
    }
}

/* Move b by the chosen step, at least tol1; the caller evaluates g there. */
void roots_brent_advance(roots_brent *s, double tol1, double xm)
{
    brent_choose_step(s, tol1, xm);
    s->a = s->b, s->fa = s->fb;
    s->b += fabs(s->d) > tol1 ? s->d : (xm > 0.0 ? tol1 : -tol1);
}
