/* fe_mesh.c - the finite element mesh: allocation, elements and lumped
 * masses, internal forces, kinetic energy, and the reported point and
 * energies (fe_int.h). */
#include "fe_int.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void fe_mesh_forces(fe_mesh *me)
{
    const int nn = me->nn;
    memset(me->fx, 0, (size_t)nn * sizeof(double));
    memset(me->fy, 0, (size_t)nn * sizeof(double));
    memset(me->fm, 0, (size_t)nn * sizeof(double));
    double sumN = 0.0, Ua = 0.0, Ub = 0.0, dtc = HUGE_VAL, tmax = 0.0;
    for (int k = 0; k < me->ne; k++) {
        double q1[3] = {me->x[k], me->y[k], me->ph[k]};
        double q2[3] = {me->x[k + 1], me->y[k + 1], me->ph[k + 1]};
        double f[6];
        fe_beam_out out;
        fe_beam_force(&me->el[k], q1, q2, f, &out);
        me->fx[k] += f[0];
        me->fy[k] += f[1];
        me->fm[k] += f[2];
        me->fx[k + 1] += f[3];
        me->fy[k + 1] += f[4];
        me->fm[k + 1] += f[5];
        sumN += out.N;
        tmax = fmax(tmax, fmax(fabs(out.t1), fabs(out.t2)));
        Ua += out.U_axial;
        Ub += out.U_bend;
        if (out.dt_crit < dtc)
            dtc = out.dt_crit;
    }
    me->sumN = sumN;
    me->Ua = Ua;
    me->Ub = Ub;
    me->dtc = dtc;
    me->tmax = tmax;
}

/* Too few elements per bay to buckle right (measured at m = 6, v = 1,
 * e = 0.01, eps_E = 1e-3 against 32 el/bay: chord only, C_R off by 0.19 at
 * 2 el/bay, 0.054 at 4, 0.014 at 8; with the geometric term 0.054 at 2,
 * 0.012 at 4, 0.003 at 8).  The chord-only Euler load is about 0.84/n^2
 * high (1.3% at 8, 0.32% at 16, tests/test_fe.c). */
void fe_mesh_warn(ci_result *res, int n, int geometric)
{
    if (geometric && n < 4)
        rec_warn(res, CI_WARN_FE_MESH_TOO_COARSE_TO_BUCKLE,
                 "%d elements per bay are too few to follow the buckled shape: C_R came out "
                 "0.05 off at m = 6, v = 1 (measured); use at least 8",
                 n);
    else if (!geometric && n < 8)
        rec_warn(res, CI_WARN_FE_NO_GEOMETRIC_TERM_BUCKLES_LATE,
                 "%d elements per bay without the geometric term buckle too late: the discrete "
                 "Euler load is about %.2g%% high and C_R came out %s off at m = 6, v = 1 "
                 "(measured); use the geometric term or at least 16",
                 n, 84.0 / (n * n), n < 4 ? "0.19" : "0.05");
}

double fe_mesh_kinetic(const fe_mesh *me)
{
    double K = 0.0;
    for (int i = 0; i < me->nn; i++)
        K += me->mx[i] * (me->vx[i] * me->vx[i] + me->vy[i] * me->vy[i]) +
             me->J[i] * me->vph[i] * me->vph[i];
    return 0.5 * K;
}

void fe_mesh_point(const fe_mesh *me, const fe_units *un, double t, double R, int contact,
                   rec_point *pt)
{
    const int n = me->n, L = me->nn - 1;
    double xm, ym, vxm, vym;
    if (n % 2 == 0) {
        xm = me->x[n / 2];
        ym = me->y[n / 2];
        vxm = me->vx[n / 2];
        vym = me->vy[n / 2];
    } else {
        xm = 0.5 * (me->x[n / 2] + me->x[n / 2 + 1]);
        ym = 0.5 * (me->y[n / 2] + me->y[n / 2 + 1]);
        vxm = 0.5 * (me->vx[n / 2] + me->vx[n / 2 + 1]);
        vym = 0.5 * (me->vy[n / 2] + me->vy[n / 2 + 1]);
    }
    /* deflection of the first bay's middle from its chord (joints 0 and n) */
    double cx = me->x[n] - me->x[0], cy = me->y[n] - me->y[0], cl = hypot(cx, cy);
    cx /= cl;
    cy /= cl;
    double fy = cx * (ym - me->y[0]) - cy * (xm - me->x[0]);
    double dfy = cx * (vym - me->vy[0]) - cy * (vxm - me->vx[0]); /* chord spin neglected */
    pt->tau = t * un->tscale;
    pt->u0 = (me->x[L] - un->xL0) * un->ca / un->eps;
    pt->du0 = me->vx[L] / un->v0;
    pt->f = fy / un->r;
    pt->df = dfy / un->r / un->tscale;
    pt->P = me->sumN / me->ne / un->eps;
    pt->P1 = -R / un->eps;
    pt->contact = contact;
}

void fe_mesh_energy(const fe_mesh *me, const fe_units *un, double tau, ci_energy *en)
{
    const int L = me->nn - 1;
    double s = 1.0 / (un->eps * un->eps); /* units of E A l eps_E^2 */
    double Tm = 0.5 * un->ma * me->vx[L] * me->vx[L];
    en->tau = tau;
    en->T_m = Tm * s;
    en->T_f = (fe_mesh_kinetic(me) - Tm) * s; /* whole column: axial and flexural */
    en->T_c = 0.0;
    en->U_f = me->Ub * s;
    en->U_a = me->Ua * s;
    en->H = en->T_m + en->T_f + en->U_f + en->U_a;
}

/* One block for a mesh of N bays of n elements: 11 node arrays, the
 * constraint gradients of nc chord constraints (4 each), the elements, the
 * y-fixity flags.  Returns the block (the caller frees it) or NULL. */
char *fe_mesh_alloc(fe_mesh *me, int N, int n, int nc)
{
    const int ne = N * n, nn = ne + 1;
    const size_t nd = (size_t)nn, ng = 4 * (size_t)nc;
    char *blk = malloc((11 * nd + ng) * sizeof(double) + (size_t)ne * sizeof(fe_beam) + nd);
    if (!blk)
        return NULL;
    double *d = (double *)(void *)blk;
    me->nn = nn;
    me->ne = ne;
    me->n = n;
    me->nc = nc;
    me->x = d;
    me->y = d + nd;
    me->ph = d + 2 * nd;
    me->vx = d + 3 * nd;
    me->vy = d + 4 * nd;
    me->vph = d + 5 * nd;
    me->fx = d + 6 * nd;
    me->fy = d + 7 * nd;
    me->fm = d + 8 * nd;
    me->mx = d + 9 * nd;
    me->J = d + 10 * nd;
    me->grad0 = nc > 0 ? d + 11 * nd : NULL;
    me->el = (fe_beam *)(void *)(d + 11 * nd + ng);
    me->fixy = (unsigned char *)(me->el + ne);
    return blk;
}

/* The elements on the reference nodes (x, y set), second moment I, and the
 * lumped masses and rotary inertias they give the nodes. */
void fe_mesh_elements(fe_mesh *me, double I, const ci_options *o)
{
    for (int i = 0; i < me->nn; i++)
        me->mx[i] = me->J[i] = 0.0;
    for (int k = 0; k < me->ne; k++) {
        fe_beam *el = &me->el[k];
        fe_beam_init(el, (fe_xy){me->x[k], me->y[k]}, (fe_xy){me->x[k + 1], me->y[k + 1]},
                     (fe_section){1.0, I, 1.0, I}, o->fe_geometric);
        if (o->fe_scaled_inertia)
            fe_beam_scale_inertia(el);
        double mk = fe_beam_node_mass(el), jk = fe_beam_node_inertia(el);
        me->mx[k] += mk;
        me->mx[k + 1] += mk;
        me->J[k] += jk;
        me->J[k + 1] += jk;
    }
}
