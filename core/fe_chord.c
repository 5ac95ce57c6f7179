/* fe_chord.c - the chord constraint of the oblique impact (fe_int.h). */
#include "fe_int.h"

#include <math.h>

/* Oblique impact with N > 1 bays: the joints J_k (nodes k n, k = 1..N-1)
 * stay on the chord from the wall node W (node 0) to the mass node M (node
 * L), which turns as the ends move along x (both have y fixed).  The
 * constraint g_k = (x_J - x_W) D_y - (y_J - y_W) D_x = 0, D = M - W, is
 * ideal (workless: its forces act along grad g_k, on the joint and on both
 * ends), and held by RATTLE: positions projected after the drift (the
 * correction over dt also corrects the half-step velocity), velocities
 * projected onto grad g . v = 0 after the second kick.  Gauss-Seidel sweeps
 * over the constraints, which couple only through the two ends. */
#define FE_CHORD_TOL 1e-14 /* on g_k (length^2, l = 1) */
#define FE_CHORD_IT  100

/* grad g_k over (x_J, y_J, x_W, x_M) and g_k itself. */
static double fe_chord_grad(const fe_mesh *me, int k, double gr[4])
{
    const int J = (k + 1) * me->n, L = me->nn - 1;
    double Dx = me->x[L] - me->x[0], Dy = me->y[L] - me->y[0];
    double rx = me->x[J] - me->x[0], ry = me->y[J] - me->y[0];
    gr[0] = Dy;
    gr[1] = -Dx;
    gr[2] = -Dy + ry;
    gr[3] = -ry;
    return rx * Dy - ry * Dx;
}

/* Inverse masses of (x_J, y_J, x_W, x_M); the wall node's x is held when fix_w. */
static void fe_chord_w(const fe_mesh *me, int k, int fix_w, double w[4])
{
    const int J = (k + 1) * me->n, L = me->nn - 1;
    w[0] = w[1] = 1.0 / me->mx[J];
    w[2] = fix_w ? 0.0 : 1.0 / me->mx[0];
    w[3] = 1.0 / me->mx[L];
}

static void fe_chord_apply(fe_mesh *me, int k, const double d[4], double *px, double *py)
{
    const int J = (k + 1) * me->n, L = me->nn - 1;
    px[J] += d[0];
    py[J] += d[1];
    px[0] += d[2];
    px[L] += d[3];
}

/* Before the drift: the constraint gradients at the start of the step
   (SHAKE corrects along them). */
void fe_chord_save(fe_mesh *me)
{
    for (int k = 0; k < me->nc; k++)
        fe_chord_grad(me, k, me->grad0 + 4 * k);
}

/* Position projection after the drift of step dt (velocities corrected by
   the displacement over dt), along the gradients fe_chord_save kept. */
void fe_chord_positions(fe_mesh *me, double dt, int fix_w)
{
    for (int it = 0; it < FE_CHORD_IT; it++) {
        double worst = 0.0;
        for (int k = 0; k < me->nc; k++) {
            double gr[4], w[4], d[4], den = 0.0;
            const double *g0 = me->grad0 + 4 * k;
            double g = fe_chord_grad(me, k, gr);
            fe_chord_w(me, k, fix_w, w);
            for (int i = 0; i < 4; i++)
                den += w[i] * g0[i] * gr[i];
            double lam = -g / den;
            for (int i = 0; i < 4; i++)
                d[i] = w[i] * g0[i] * lam;
            fe_chord_apply(me, k, d, me->x, me->y);
            for (int i = 0; i < 4; i++)
                d[i] /= dt;
            fe_chord_apply(me, k, d, me->vx, me->vy);
            worst = fmax(worst, fabs(g));
        }
        if (worst < FE_CHORD_TOL)
            break;
    }
}

/* Velocity projection; returns the constraint impulse on the wall node in
   x (what the wall takes when fix_w). */
double fe_chord_velocities(fe_mesh *me, int fix_w, double tol)
{
    const int L = me->nn - 1;
    double imp = 0.0;
    for (int it = 0; it < FE_CHORD_IT; it++) {
        double worst = 0.0;
        for (int k = 0; k < me->nc; k++) {
            const int J = (k + 1) * me->n;
            double gr[4], w[4], d[4], den = 0.0;
            fe_chord_grad(me, k, gr);
            fe_chord_w(me, k, fix_w, w);
            double gd =
                gr[0] * me->vx[J] + gr[1] * me->vy[J] + gr[2] * me->vx[0] + gr[3] * me->vx[L];
            for (int i = 0; i < 4; i++)
                den += w[i] * gr[i] * gr[i];
            double mu = -gd / den;
            for (int i = 0; i < 4; i++)
                d[i] = w[i] * gr[i] * mu;
            fe_chord_apply(me, k, d, me->vx, me->vy);
            imp += gr[2] * mu;
            worst = fmax(worst, fabs(gd));
        }
        if (worst < tol)
            break;
    }
    return imp;
}
