/* fe_beam.c - corotational 2-D Euler-Bernoulli element (see fe_beam.h). */
#include "fe_beam.h"

#include <math.h>

#define FE_PI 3.14159265358979323846

double fe_wrap(double a)
{
    if (a > -FE_PI && a <= FE_PI)
        return a;
    double r = a - 2.0 * FE_PI * ceil((a - FE_PI) / (2.0 * FE_PI));
    if (r <= -FE_PI) /* rounding at the boundary */
        r += 2.0 * FE_PI;
    return r;
}

void fe_beam_init(fe_beam *el, fe_xy a, fe_xy b, fe_section s, int geometric)
{
    double dx = b.x - a.x, dy = b.y - a.y;
    el->L0 = hypot(dx, dy);
    el->cb0 = dx / el->L0;
    el->sb0 = dy / el->L0;
    el->EA = s.EA;
    el->EI = s.EI;
    el->rhoA = s.rhoA;
    el->rhoI = s.rhoI;
    el->geometric = geometric ? 1 : 0;
}

double fe_beam_node_mass(const fe_beam *el)
{
    return 0.5 * el->rhoA * el->L0;
}

double fe_beam_node_inertia(const fe_beam *el)
{
    return 0.5 * el->rhoI * el->L0;
}

void fe_beam_scale_inertia(fe_beam *el)
{
    double r2 = el->EI / el->EA, q = 1.0 - 12.0 * r2 / (el->L0 * el->L0);
    if (q <= 0.0)
        return;
    double need = 3.0 * el->rhoA * r2 / q;
    if (need > el->rhoI)
        el->rhoI = need;
}

double fe_beam_dt_crit(const fe_beam *el, double L, double N)
{
    double m = 0.5 * el->rhoA * L, J = 0.5 * el->rhoI * L;
    double w2a = 4.0 * el->EA / (el->rhoA * L * L);
    double w2b = 24.0 * el->EI / (m * L * L * L) + (J > 0.0 ? 6.0 * el->EI / (L * J) : 0.0);
    /* Tension stiffens the bending modes (string term N/L on the lateral
       motion, geometric term up to N L/6 on the rotations); compression
       softens them, which the bound may ignore. */
    if (N > 0.0 && el->geometric)
        w2b += 2.0 * N / (m * L) + (J > 0.0 ? N * L / (6.0 * J) : 0.0);
    else if (N > 0.0)
        w2b += 2.0 * N / (m * L);
    return 2.0 / sqrt(w2a > w2b ? w2a : w2b);
}

void fe_beam_force(const fe_beam *el, const double q1[3], const double q2[3], double f[6],
                   fe_beam_out *out)
{
    double Lx = q2[0] - q1[0], Ly = q2[1] - q1[1];
    double Ln = hypot(Lx, Ly);
    double c = Lx / Ln, s = Ly / Ln;
    /* chord rotation from the reference, already in (-pi, pi] */
    double dbeta = atan2(el->cb0 * s - el->sb0 * c, el->cb0 * c + el->sb0 * s);
    double t1 = fe_wrap(q1[2] - dbeta), t2 = fe_wrap(q2[2] - dbeta);
    double L0 = el->L0, d = Ln - L0;
    double bow = el->geometric ? L0 / 30.0 * (2.0 * t1 * t1 - t1 * t2 + 2.0 * t2 * t2) : 0.0;
    double de = d + bow;
    double N = el->EA / L0 * de;
    double k = el->EI / L0;
    double M1 = k * (4.0 * t1 + 2.0 * t2), M2 = k * (2.0 * t1 + 4.0 * t2);
    if (el->geometric) {
        double g = N * L0 / 30.0;
        M1 += g * (4.0 * t1 - t2);
        M2 += g * (4.0 * t2 - t1);
    }
    double V = (M1 + M2) / Ln;
    f[0] = -N * c - V * s;
    f[1] = -N * s + V * c;
    f[2] = M1;
    f[3] = N * c + V * s;
    f[4] = N * s - V * c;
    f[5] = M2;
    if (out) {
        out->N = N;
        out->M1 = M1;
        out->M2 = M2;
        out->Ln = Ln;
        out->t1 = t1;
        out->t2 = t2;
        out->U_axial = 0.5 * el->EA / L0 * de * de;
        out->U_bend = 2.0 * k * (t1 * t1 + t1 * t2 + t2 * t2);
        out->dt_crit = fe_beam_dt_crit(el, Ln, N);
    }
}
