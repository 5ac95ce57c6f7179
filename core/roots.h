/* roots.h - bracketed root finding used by every model's event location. */
#ifndef CI_ROOTS_H
#define CI_ROOTS_H

typedef double (*roots_fn)(double x, void *ctx);

/* A root of g in the bracket [a, b] (a may exceed b) with g(a) = ga < 0 <= gb = g(b),
 * to |interval| <= tol.  Returns the end of the final bracket where g >= 0. */
double roots_find(roots_fn g, void *ctx, double a, double b, double ga, double gb, double tol);

/* A root of g in [a, b] (either order) with ga = g(a), gb = g(b) of
 * opposite signs, to |interval| <= tol (at most 200 iterations): the end of
 * the final bracket with the smaller |g|.  The same method as roots_find
 * with the secant written from b and the nearer end returned: the region
 * map's Euler line is computed with this one (the two differ in the last
 * digits). */
double roots_nearer(roots_fn g, void *ctx, double a, double b, double ga, double gb, double tol);

/* Brent's method as steps, for a caller that evaluates g itself (its
 * evaluation may fail) and inspects the bracket between steps (the region
 * map's jump check).  [b, c] brackets the root (g of opposite sides, g >= 0
 * counting as above), b the best estimate, a the previous b; d the last
 * step, e the one before.  Start with {a, fa, b, fb, a, fa, b - a, b - a}.
 * Each iteration: roots_brent_orient; stop when |c - b| / 2 <= tol1; else
 * roots_brent_advance(s, tol1, (c - b) / 2) and set fb = g(b). */
typedef struct {
    double a, fa, b, fb, c, fc, d, e;
} roots_brent;

/* Keep [b, c] a bracket (c back to a when b crossed over) with b the end
 * of smaller |g|. */
void roots_brent_orient(roots_brent *s);

/* Move b by the next step toward the midpoint offset xm (inverse quadratic
 * or secant interpolation when it shrinks the bracket fast enough, else
 * bisection), at least tol1; the caller evaluates g at the new b. */
void roots_brent_advance(roots_brent *s, double tol1, double xm);

#endif
