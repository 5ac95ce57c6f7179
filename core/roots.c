/* roots.c - bracketed scalar root finding (Illinois method: superlinear,
 * never leaves the bracket, no allocation, so it can run inside a step). */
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
