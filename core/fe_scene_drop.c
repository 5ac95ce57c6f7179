/* fe_scene_drop.c - the drop-test scene (fe_solve.h, fe_int.h). */
#include "fe_int.h"

#include <math.h>

/* The drop-test scene (o->fe_scene 1 or 2, see fe_solve.h): node 0 is the
 * fixed base (x and y held; rotation held too if clamped), node L the column
 * top (guided: y held, x and rotation free), the mass a separate rigid body
 * (position xm of its contact face, velocity vm) with a kinematic unilateral
 * contact xm >= x_L.  A drift that would make the mass penetrate is resolved
 * as a perfectly inelastic collision of the mass with the top node
 * (momentum kept, the kinetic energy lost booked as contact dissipation);
 * while they touch they move as one body, with the contact force
 * F = m_a a >= 0 (a the common acceleration); they part as soon as F < 0. */
static void fe_drop_kick(fe_mesh *me, double h, double atx, int clamped)
{
    const int L = me->nn - 1;
    for (int i = 1; i < me->nn; i++) {
        me->vx[i] += (i == L ? atx : -me->fx[i] / me->mx[i]) * h;
        if (!me->fixy[i])
            me->vy[i] -= me->fy[i] / me->mx[i] * h;
        me->vph[i] -= me->fm[i] / me->J[i] * h;
    }
    if (!clamped)
        me->vph[0] -= me->fm[0] / me->J[0] * h;
}

static ci_status fe_drop_setup(fe_run *r)
{
    const ci_params *p = r->p;
    const int n = r->n, ne = p->N * n, nn = ne + 1, L = nn - 1;
    const double eps = p->eps_E, Npi = p->N * CI_PI;
    fe_units *un = &r->un;
    un->eps = eps;
    un->r = sqrt(eps) / Npi;
    un->ca = 1.0;
    un->sa = 0.0;
    un->xL0 = 1.0;
    un->ma = p->m / (Npi * Npi * eps);
    un->v0 = p->v * Npi * eps * sqrt(eps);
    un->tscale = un->v0 / eps;
    const double I = un->r * un->r, ey = p->e * un->r;

    fe_mesh *me = &r->me;
    r->blk = fe_mesh_alloc(me, p->N, n, 0);
    if (!r->blk)
        return err_fail(r->err, CI_ENOMEM, "options.fe_elements", "cannot allocate %d elements",
                        ne);
    for (int i = 0; i < nn; i++) {
        double s = (double)i / ne;
        me->x[i] = s;
        me->y[i] = (i % n == 0) ? 0.0 : ey * sin(Npi * s);
        me->ph[i] = me->vx[i] = me->vy[i] = me->vph[i] = 0.0;
        me->fixy[i] = (unsigned char)(i % n == 0);
    }
    fe_mesh_elements(me, I, r->o);
    r->clamped = r->o->fe_scene == 2;
    r->mt = me->mx[L];
    r->xm = me->x[L];
    r->vm = -un->v0;
    fe_mesh_forces(me);
    r->E0 = 0.5 * un->ma * un->v0 * un->v0; /* impact energy */
    return CI_OK;
}

/* impact: the mass and the resting top node collide (perfectly inelastic) */
static void fe_drop_impact(fe_run *r)
{
    fe_mesh *me = &r->me;
    const double ma = r->un.ma, mt = r->mt;
    double vc = ma * r->vm / (ma + mt);
    r->D = r->E0 - 0.5 * (ma + mt) * vc * vc;
    r->vm = vc;
    me->vx[me->nn - 1] = vc;
    r->a_end = r->am = 0.0;
    fe_mesh_point(me, &r->un, 0.0, 0.0, 1, &r->pt);
    r->pt.u0 = 0.0;
    r->pt.du0 = -1.0;
}

/* The mass and the top node become one body at their common velocity;
   the kinetic energy lost goes to the contact dissipation. */
static double fe_drop_merge(fe_run *r)
{
    fe_mesh *me = &r->me;
    const int L = me->nn - 1;
    const double ma = r->un.ma, mt = r->mt, vm = r->vm;
    double v1 = (ma * vm + mt * me->vx[L]) / (ma + mt);
    r->D += 0.5 * (ma * vm * vm + mt * me->vx[L] * me->vx[L]) - 0.5 * (ma + mt) * v1 * v1;
    r->vm = me->vx[L] = v1;
    return v1;
}

static double fe_drop_drift(fe_run *r, double dt)
{
    fe_mesh *me = &r->me;
    const int L = me->nn - 1;
    fe_drop_kick(me, 0.5 * dt, r->a_end, r->clamped);
    r->vm += r->am * 0.5 * dt;
    for (int i = 1; i < me->nn; i++) {
        me->x[i] += me->vx[i] * dt;
        me->y[i] += me->vy[i] * dt;
        me->ph[i] += me->vph[i] * dt;
    }
    if (!r->clamped)
        me->ph[0] += me->vph[0] * dt;
    r->xm += r->vm * dt;
    double Rimp = 0.0;
    if (r->xm < me->x[L]) { /* the mass arrives on (or stays pressed into) the top */
        const double ma = r->un.ma, mt = r->mt;
        double vpred = r->vm;
        double xc = (ma * r->xm + mt * me->x[L]) / (ma + mt);
        double v1 = fe_drop_merge(r);
        r->xm = me->x[L] = xc;
        Rimp = ma * (v1 - vpred) / dt;
    }
    return Rimp;
}

static int fe_drop_settle(fe_run *r, double dt, double *force, double *E)
{
    fe_mesh *me = &r->me;
    const int L = me->nn - 1;
    const double ma = r->un.ma, mt = r->mt;
    double net = -me->fx[L]; /* internal force on the top node, + = pushes up */
    double F = 0.0;
    if (r->xm <= me->x[L] && net >= 0.0) { /* touching and pressed together */
        double a = net / (ma + mt);
        F = ma * a;
        r->a_end = r->am = a;
        if (r->vm != me->vx[L]) /* align (kept equal by construction) */
            fe_drop_merge(r);
    } else {
        r->a_end = net / mt;
        r->am = 0.0;
    }
    fe_drop_kick(me, 0.5 * dt, r->a_end, r->clamped);
    r->vm += r->am * 0.5 * dt;
    double Tm = 0.5 * ma * r->vm * r->vm;
    *force = F;
    *E = Tm + fe_mesh_kinetic(me) + me->Ua + me->Ub + r->D;
    return r->xm <= me->x[L] && net >= 0.0;
}

static void fe_drop_point(fe_run *r, double force, int now)
{
    fe_mesh_point(&r->me, &r->un, r->t, force, now, &r->pt);
    r->pt.u0 = (r->xm - 1.0) / r->un.eps;
    r->pt.du0 = r->vm / r->un.v0;
}

/* The energies with the mass apart from the column: fe_mesh_energy's
   split (mass node against the rest) replaced by mass against column. */
static void fe_drop_energy(const fe_run *r, double tau, ci_energy *en)
{
    const double eps = r->un.eps;
    fe_mesh_energy(&r->me, &r->un, tau, en);
    en->T_m = 0.5 * r->un.ma * r->vm * r->vm / (eps * eps);
    en->T_f = fe_mesh_kinetic(&r->me) / (eps * eps);
    en->H = en->T_m + en->T_f + en->U_f + en->U_a;
}

/* the mass leaves the top */
static void fe_drop_lift(fe_run *r)
{
    fe_drop_energy(r, r->prev.tau, &r->w.lift_en);
}

/* the mass moves up faster than the top and is more than eps_E l above it */
static int fe_drop_apart(const fe_run *r)
{
    const int L = r->me.nn - 1;
    return r->vm > 0.0 && r->vm > r->me.vx[L] && r->xm - r->me.x[L] > r->un.eps;
}

static void fe_drop_finish(fe_run *r)
{
    const double eps = r->un.eps;
    ci_result *res = r->res;
    res->damping_work = r->D / (eps * eps); /* contact dissipation, units of E A l eps_E^2 */
    ci_energy e0 = {0};
    e0.T_m = r->E0 / (eps * eps);
    e0.H = e0.T_m;
    res->energy_initial = e0;
    fe_drop_energy(r, r->pt.tau, &res->energy_final);
    if (!res->cr_found)
        res->energy_rebound = res->energy_final;
}

const fe_law fe_drop_law = {
    .setup = fe_drop_setup,
    .impact = fe_drop_impact,
    .drift = fe_drop_drift,
    .settle = fe_drop_settle,
    .point = fe_drop_point,
    .lift = fe_drop_lift,
    .apart = fe_drop_apart,
    .finish = fe_drop_finish,
    .what = "of the mass from the column top",
    .apart_note = "finite elements (drop test): separation judged from the motion (mass "
                  "moving away from the column top, apart longer than 2l/c), not proven "
                  "by a bound",
};
