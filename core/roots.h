/* roots.h - bracketed root finding used by every model's event location. */
#ifndef CI_ROOTS_H
#define CI_ROOTS_H

typedef double (*roots_fn)(double x, void *ctx);

/* A root of g in the bracket [a, b] (a may exceed b) with g(a) = ga < 0 <= gb = g(b),
 * to |interval| <= tol.  Returns the end of the final bracket where g >= 0. */
double roots_find(roots_fn g, void *ctx, double a, double b, double ga, double gb, double tol);

#endif
