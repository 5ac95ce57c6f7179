/* fo_model.c - the first-order 2-DOF equations (docs/model.md, the first-order model):
 * accelerations in contact and in free flight, tangent frequencies for the
 * stability limit, loads, and the bound that proves permanent separation. */
#include "core_int.h"
#include "fo_limit.h"
#include "roots.h"

#include <math.h>

void fo_sys_init(fo_sys *sy, const ci_params *p, const ci_options *o)
{
    sy->m = p->m;
    sy->v = p->v;
    sy->v2 = p->v * p->v;
    sy->e = p->e;
    sy->a = p->alpha;
    sy->s = (p->N % 2 == 0) ? 1.0 : -1.0;
    sy->c_u = o ? o->c_u : 0.0;
    sy->c_f = o ? o->c_f : 0.0;
    double m11 = sy->m * sy->v2, m12 = sy->s * sy->a * sy->v2, m22 = 0.5 * sy->v2;
    double det = m11 * m22 - m12 * m12; /* > 0: ci_params_check demands 2 alpha^2 < m */
    sy->ci11 = m22 / det;
    sy->ci12 = -m12 / det;
    sy->ci22 = m11 / det;
    sy->half_inv_det = 0.5 / det;
}

/* Solve A x = b; -1 if (nearly) singular. */
static int solve2(const double A[2][2], const double b[2], double *x1, double *x2)
{
    const double a11 = A[0][0], a12 = A[0][1], a21 = A[1][0], a22 = A[1][1];
    const double b1 = b[0], b2 = b[1];
    double det = a11 * a22 - a12 * a21;
    double scale = fabs(a11 * a22) + fabs(a12 * a21);
    if (!(fabs(det) > 1e-13 * scale))
        return -1;
    double inv = 1.0 / det;
    *x1 = (b1 * a22 - a12 * b2) * inv;
    *x2 = (a11 * b2 - a21 * b1) * inv;
    return 0;
}

int fo_accel_solve(const fo_sys *sy, int contact, const fo_accel_at *a, double *au, double *af)
{
    const double u0 = a->x.u0, f = a->x.f, wu = a->x.du0, wf = a->x.df;
    const double h = a->h, dfv = a->dfv, extra2 = a->extra2;
    double v2 = sy->v2, m11 = sy->m * v2, m12 = sy->s * sy->a * v2, m21, m22, r1, r2;
    if (contact) {
        double P = ci_min0(fo_uR(sy, u0, f));
        r1 = -P;
        r2 = 0.5 * sy->e - 0.5 * (1.0 + P) * f + extra2;
        if (sy->c_u == 0.0 && sy->c_f == 0.0) { /* the common case: no solve */
            *au = sy->ci11 * r1 + sy->ci12 * r2;
            *af = sy->ci12 * r1 + sy->ci22 * r2;
            return 0;
        }
        r2 -= extra2;
        m21 = m12;
        m22 = 0.5 * v2;
    } else {
        /* u1'' = u0'' + (f'^2 + f f'')/2 moved to the left-hand side. */
        m21 = (sy->s - 1.0) * sy->a * v2;
        m22 = 0.5 * v2 * (1.0 - sy->a * f);
        r1 = 0.0;
        r2 = 0.5 * (sy->e - f) + 0.5 * sy->a * v2 * dfv * dfv;
        if (!(m22 > 0.0))
            return -1;
    }
    /* Damping C q' with q' = w + h/2 q'' (the paper's M~ = M + C h/2). */
    m11 += 0.5 * h * sy->c_u;
    m22 += 0.5 * h * sy->c_f;
    r1 -= sy->c_u * wu;
    r2 -= sy->c_f * wf;
    r2 += extra2;
    const double A[2][2] = {{m11, m12}, {m21, m22}}, rhs[2] = {r1, r2};
    return solve2(A, rhs, au, af);
}

double fo_omega2_max(const fo_sys *sy, int contact, double u0, double f)
{
    double M[2][2], K[2][2];
    fo_tangent(sy, contact, u0, f, M, K);
    const double M11 = M[0][0], M12 = M[0][1], M21 = M[1][0], M22 = M[1][1];
    const double K11 = K[0][0], K12 = K[0][1], K21 = K[1][0], K22 = K[1][1];
    /* det(K - lambda M) = 0: A lambda^2 - B lambda + C = 0. */
    double A = M11 * M22 - M12 * M21;
    double B = K11 * M22 + K22 * M11 - K12 * M21 - K21 * M12;
    double C = K11 * K22 - K12 * K21;
    double disc = B * B - 4.0 * A * C;
    double half_inv = contact ? sy->half_inv_det : 0.5 / A;
    if (disc >= 0.0) /* largest modulus: the root whose sign matches B */
        return (fabs(B) + sqrt(disc)) * fabs(half_inv);
    return sqrt(fabs(2.0 * C * half_inv)); /* complex pair: its modulus */
}

void fo_point(const fo_sys *sy, int contact, double tau, const fo_state *x, rec_point *pt)
{
    pt->tau = tau;
    pt->u0 = x->u0;
    pt->du0 = x->du0;
    pt->f = x->f;
    pt->df = x->df;
    pt->contact = contact;
    if (contact) {
        pt->P = ci_min0(fo_uR(sy, x->u0, x->f));
        pt->P1 = pt->P + 0.25 * (x->f * x->f - sy->e * sy->e);
    } else {
        pt->P = 0.0;
        pt->P1 = 0.0;
    }
}

/* Free-flight first integral (undamped): f'^2 A(f)^2 + V(f) = Phi with
 * A(f) = A0 - A1 f and V(f) = (A0 + e A1) f^2/2 - e A0 f - A1 f^3/3,
 * found from A f'' = (e - f)/2 + A1 f'^2 with the integrating factor A^2. */
static double fo_V(double A0, double A1, double e, double f)
{
    return 0.5 * (A0 + e * A1) * f * f - e * A0 * f - A1 * f * f * f / 3.0;
}

typedef struct {
    double A0, A1, e, Phi;
} fo_V_ctx;

static double fo_V_g(double f, void *ctx)
{
    const fo_V_ctx *c = ctx;
    return fo_V(c->A0, c->A1, c->e, f) - c->Phi;
}

/* Root of V(f) = Phi between inside (V <= Phi: on the orbit) and outside
 * (V > Phi).  Returns the end of the final bracket outside, so the orbit's
 * bound is never too narrow (Illinois: it runs at every lift-off). */
static double fo_V_root(double A0, double A1, double e, double Phi, double inside, double outside)
{
    fo_V_ctx c = {A0, A1, e, Phi};
    double tol = 1e-15 * (1.0 + fabs(inside) + fabs(outside));
    return roots_find(fo_V_g, &c, inside, outside, fmin(fo_V_g(inside, &c), -1e-300),
                      fo_V_g(outside, &c), tol);
}

int fo_separation_bound(const fo_sys *sy, double tau, const fo_state *x, double *tau_proof)
{
    const double m = sy->m, e = sy->e, a = sy->a, s = sy->s, v2 = sy->v2;
    double fmin_, fmax_;
    /* Margin against rounding in the bound. */
    const double slack = 1e-12 * (1.0 + fabs(x->u0) + e * e);
    if (a == 0.0) {
        /* Harmonic f about e (omega = 1/v); damping only shrinks it. */
        double R = sqrt((x->f - e) * (x->f - e) + v2 * x->df * x->df);
        fmin_ = e - R;
        fmax_ = e + R;
        double L = (fmin_ <= 0.0 && fmax_ >= 0.0)
                       ? -0.25 * e * e
                       : 0.25 * (fmin(fmin_ * fmin_, fmax_ * fmax_) - e * e);
        double V = x->du0;
        if (!(V > 0.0))
            return 0;
        double need = -(x->u0 + L) + slack; /* distance the mass must still travel */
        if (need <= 0.0) {
            *tau_proof = tau;
            return 1;
        }
        double beta = sy->c_u / (m * v2);
        if (beta == 0.0) {
            *tau_proof = tau + need / V;
            return 1;
        }
        if (V / beta <= need)
            return 0; /* the damped mass stalls before the bound clears */
        *tau_proof = tau - log(1.0 - beta * need / V) / beta;
        return 1;
    }
    if (sy->c_u != 0.0 || sy->c_f != 0.0)
        return 0; /* no bound derived for damped oblique impact */
    double A0 = 0.5 * v2 + (s - 1.0) * a * a * v2 / m, A1 = 0.5 * a * v2;
    double fsing = A0 / A1;
    if (!(x->f < fsing))
        return -1;
    double Af = A0 - A1 * x->f;
    double Phi = x->df * x->df * Af * Af + fo_V(A0, A1, e, x->f);
    if (!(e < fsing) || Phi >= fo_V(A0, A1, e, fsing))
        return -1; /* the orbit reaches a f ~ 1 where the model breaks down */
    double lo = fmin(x->f, e), hi = fmax(x->f, e);
    fmax_ = fo_V_root(A0, A1, e, Phi, hi, fsing);
    double d = 1.0 + fabs(lo);
    while (fo_V(A0, A1, e, lo - d) <= Phi)
        d *= 2.0;
    fmin_ = fo_V_root(A0, A1, e, Phi, lo, lo - d);
    /* u0 = u0s + (p/m)(tau - taus) - (s a/m)(f - fs) with p = m u0' + s a f'. */
    double p = m * x->du0 + s * a * x->df;
    if (!(p > 0.0))
        return 0;
    double fv = 2.0 * s * a / m; /* vertex of g(f) = f^2/4 - (s a/m) f */
    fv = fmin(fmax(fv, fmin_), fmax_);
    double gmin = 0.25 * fv * fv - s * a * fv / m;
    double base = x->u0 + s * a * x->f / m - 0.25 * e * e + gmin;
    double need = -base + slack;
    *tau_proof = tau + (need > 0.0 ? need * m / p : 0.0);
    return 1;
}
