/* fo_limit.h - the step limits of the fixed-form integrators of the
 * first-order model once damping is given (docs/model.md, stability with
 * damping): the eigenvalues of the linearised damped system at a state and
 * rk4's stability region along their rays.  Pure functions, no state. */
#ifndef FO_LIMIT_H
#define FO_LIMIT_H

#include "core_int.h"

/* rk4 is stable on the imaginary axis up to |h omega| = 2 sqrt 2. */
#define FO_RK4_LIMIT 2.8284271247461903

/* The tangent mass and stiffness of the state (u0, f) in a phase: the
   linearised system M q'' + C q' + K q = 0, q = (u0, f), C = diag(c_u,
   c_f); what fo_omega2_max takes its frequencies from. */
static inline void fo_tangent(const fo_sys *sy, int contact, double u0, double f, double M[2][2],
                              double K[2][2])
{
    const double v2 = sy->v2;
    M[0][0] = sy->m * v2;
    M[0][1] = sy->s * sy->a * v2;
    if (contact) {
        double P = ci_min0(fo_uR(sy, u0, f));
        M[1][0] = M[0][1];
        M[1][1] = 0.5 * v2;
        K[0][0] = 1.0;
        K[0][1] = K[1][0] = 0.5 * f;
        K[1][1] = 0.5 * (1.0 + P) + 0.25 * f * f;
    } else {
        M[1][0] = (sy->s - 1.0) * sy->a * v2;
        M[1][1] = 0.5 * v2 * (1.0 - sy->a * f);
        K[0][0] = K[0][1] = K[1][0] = 0.0;
        K[1][1] = 0.5;
    }
}

/* rk4's stability function R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24: |R(x + iy)|.
   (No <complex.h> here: its macro I would clash with ci_physical.I.) */
double fo_rk4_amp(double x, double y);

/* The largest t with |R(t e^(i theta))| <= 1 for theta in [pi/2, pi] (the
   left half-plane; rk4's region is star-shaped there and lies inside
   |z| < 3, tests/test_damping.c): 2 sqrt 2 at pi/2, 2.785 at pi. */
double fo_rk4_ray(double theta);

/* The four eigenvalues of the linearised damped system at a state, the
   roots of det(lambda^2 M + lambda C + K) = 0 (fo_tangent): real parts in
   re, imaginary parts in im.  Returns 0, or -1 when det M is not positive
   or the roots are not found. */
int fo_damped_eigen(const fo_sys *sy, int contact, double u0, double f, double re[4], double im[4]);

/* rk4's step limit at a state with damping: the least over the eigenvalues
   lambda of fo_rk4_ray(arg lambda) / |lambda|; a growing mode (Re lambda
   >= 0, past buckling) is limited as an undamped frequency |lambda|, by
   FO_RK4_LIMIT / |lambda|.  *rho (may be NULL) gets the largest |lambda|,
   what the automatic step resolves as it resolves omega_max without
   damping.  w2 (omega_max^2 at the state) stands in where no eigenvalue is
   found.  Dimensionless time. */
double fo_rk4_damped_limit(const fo_sys *sy, int contact, double u0, double f, double w2,
                           double *rho);

#endif
