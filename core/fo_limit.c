/* fo_limit.c - rk4's step limit with damping (fo_limit.h): the eigenvalues
 * of the linearised damped system (the roots of a quartic, by GSL's
 * balanced companion matrix) against the stability region of the scheme
 * along the ray of each (Newton on |R| = 1).  The undamped limit does not
 * come here: it stays 2 sqrt 2 / omega_max. */
#include "fo_limit.h"

#include <complex.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_poly.h>
#include <math.h>

double fo_rk4_amp(double x, double y)
{
    const double complex z = x + I * y;
    return cabs(1.0 + z * (1.0 + z * (0.5 + z * (1.0 / 6.0 + z * (1.0 / 24.0)))));
}

/* |R(t d)|^2 - 1 and its derivative in t (|d| = 1). */
static double ray_g(double t, double complex d, double *dg)
{
    const double complex z = t * d;
    const double complex R = 1.0 + z * (1.0 + z * (0.5 + z * (1.0 / 6.0 + z * (1.0 / 24.0))));
    const double complex dR = 1.0 + z * (1.0 + z * (0.5 + z * (1.0 / 6.0)));
    *dg = 2.0 * creal(conj(R) * dR * d);
    return creal(R) * creal(R) + cimag(R) * cimag(R) - 1.0;
}

double fo_rk4_ray(double theta)
{
    const double complex d = cexp(I * theta);
    /* Over the left half-plane the boundary lies between 2.6156 and 2.9601:
       |R| <= 1 at lo, > 1 at hi.  Newton, kept in the bracket. */
    double lo = 2.6, hi = 3.0, t = 2.8, dg;
    for (int it = 0; it < 100 && hi - lo > 4e-16 * hi; it++) {
        double g = ray_g(t, d, &dg);
        if (g <= 0.0)
            lo = t;
        else
            hi = t;
        double tn = t - g / dg;
        if (!(tn > lo && tn < hi))
            tn = 0.5 * (lo + hi);
        if (tn == t)
            break;
        t = tn;
    }
    return lo; /* on the stable side, within a few ulps of the boundary */
}

int fo_damped_eigen(const fo_sys *sy, int contact, double u0, double f, double re[4], double im[4])
{
    double M[2][2], K[2][2];
    fo_tangent(sy, contact, u0, f, M, K);
    const double c1 = sy->c_u, c2 = sy->c_f;
    /* (M11 l^2 + c1 l + K11)(M22 l^2 + c2 l + K22) - (M12 l^2 + K12)(M21 l^2 + K21) */
    const double a[5] = {
        K[0][0] * K[1][1] - K[0][1] * K[1][0],
        c1 * K[1][1] + K[0][0] * c2,
        M[0][0] * K[1][1] + c1 * c2 + K[0][0] * M[1][1] - M[0][1] * K[1][0] - K[0][1] * M[1][0],
        M[0][0] * c2 + c1 * M[1][1],
        M[0][0] * M[1][1] - M[0][1] * M[1][0],
    };
    if (!(a[4] > 0.0) || !isfinite(a[0] + a[1] + a[2] + a[3]))
        return -1;
    /* The workspace GSL would allocate, on the stack: this runs every step. */
    double companion[16], z[8];
    gsl_poly_complex_workspace w = {4, companion};
    if (gsl_poly_complex_solve(a, 5, &w, z) != GSL_SUCCESS)
        return -1;
    for (int i = 0; i < 4; i++) {
        re[i] = z[2 * i];
        im[i] = z[2 * i + 1];
    }
    return 0;
}

double fo_rk4_damped_limit(const fo_sys *sy, int contact, double u0, double f, double w2,
                           double *rho)
{
    double re[4], im[4];
    double h = HUGE_VAL, rmax = 0.0;
    if (fo_damped_eigen(sy, contact, u0, f, re, im) == 0) {
        for (int i = 0; i < 4; i++) {
            const double r = hypot(re[i], im[i]);
            if (!(r > 0.0) || im[i] < 0.0)
                continue; /* the rigid mode; a conjugate gives the same limit */
            const double t = re[i] >= 0.0 ? FO_RK4_LIMIT : fo_rk4_ray(atan2(im[i], re[i]));
            if (t / r < h)
                h = t / r;
            if (r > rmax)
                rmax = r;
        }
    }
    if (!(h < HUGE_VAL)) {
        h = FO_RK4_LIMIT / sqrt(w2);
        rmax = sqrt(w2);
    }
    if (rho)
        *rho = rmax;
    return h;
}
