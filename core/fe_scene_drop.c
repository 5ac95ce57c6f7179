/* fe_scene_drop.c - the drop-test scene (fe_solve.h, fe_int.h). */
#include "fe_int.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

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

ci_status fe_drop_solve(const ci_params *p, const ci_options *o, double tau_min_end, ci_result *res,
                        ci_error *err, int n)
{
    const int clamped = o->fe_scene == 2;
    const int ne = p->N * n, nn = ne + 1, L = nn - 1;
    const double eps = p->eps_E, Npi = p->N * CI_PI;
    fe_units un;
    un.eps = eps;
    un.r = sqrt(eps) / Npi;
    un.ca = 1.0;
    un.sa = 0.0;
    un.xL0 = 1.0;
    un.ma = p->m / (Npi * Npi * eps);
    un.v0 = p->v * Npi * eps * sqrt(eps);
    un.tscale = un.v0 / eps;
    const double I = un.r * un.r, ey = p->e * un.r, ma = un.ma, v0 = un.v0;

    fe_mesh me;
    char *blk = fe_mesh_alloc(&me, p->N, n, 0);
    if (!blk)
        return ci_fail(err, CI_ENOMEM, "options.fe_elements", "cannot allocate %d elements", ne);
    for (int i = 0; i < nn; i++) {
        double s = (double)i / ne;
        me.x[i] = s;
        me.y[i] = (i % n == 0) ? 0.0 : ey * sin(Npi * s);
        me.ph[i] = me.vx[i] = me.vy[i] = me.vph[i] = 0.0;
        me.fixy[i] = (unsigned char)(i % n == 0);
    }
    fe_mesh_elements(&me, I, o);
    const double mt = me.mx[L];
    double xm = me.x[L], vm = -v0;
    fe_mesh_forces(&me);
    const double E0 = 0.5 * ma * v0 * v0; /* impact energy */
    double dt_fixed;
    ci_rec rec;
    ci_status st = fe_run_begin(&me, &un, p, o, tau_min_end, &rec, res, &dt_fixed, err);
    if (st) {
        free(blk);
        return st;
    }
    const double cap = ci_tau_cap(p, tau_min_end);
    const double t_round = 2.0; /* 2 l / c */

    /* impact: the mass and the resting top node collide (perfectly inelastic) */
    double vc = ma * vm / (ma + mt);
    double D = E0 - 0.5 * (ma + mt) * vc * vc;
    vm = vc;
    me.vx[L] = vc;
    double atx = 0.0, am = 0.0, F = 0.0, t = 0.0, hmax = 0.0;
    int divergent = 0;
    fe_watch w;
    fe_guard guard = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    memset(&w, 0, sizeof w);
    w.t_cr_lift = -1.0;
    w.contact = 1;
    ci_point pt, prev;
    long steps = 0;
    fe_mesh_point(&me, &un, 0.0, 0.0, 1, &pt);
    pt.u0 = 0.0;
    pt.du0 = -1.0;
    double ts;
    if (rec_want_sample(&rec, &ts))
        rec_sample(&rec, &pt);
    for (;;) {
        double dt;
        if ((st = fe_run_step_size(&me, &un, o, dt_fixed, steps, pt.tau, &dt, &hmax, err)))
            goto fail;
        fe_drop_kick(&me, 0.5 * dt, atx, clamped);
        vm += am * 0.5 * dt;
        for (int i = 1; i < nn; i++) {
            me.x[i] += me.vx[i] * dt;
            me.y[i] += me.vy[i] * dt;
            me.ph[i] += me.vph[i] * dt;
        }
        if (!clamped)
            me.ph[0] += me.vph[0] * dt;
        xm += vm * dt;
        double Rimp = 0.0;
        if (xm < me.x[L]) { /* the mass arrives on (or stays pressed into) the top */
            double vpred = vm;
            double p_tot = ma * vm + mt * me.vx[L];
            double v1 = p_tot / (ma + mt), xc = (ma * xm + mt * me.x[L]) / (ma + mt);
            D += 0.5 * (ma * vm * vm + mt * me.vx[L] * me.vx[L]) - 0.5 * (ma + mt) * v1 * v1;
            vm = me.vx[L] = v1;
            xm = me.x[L] = xc;
            Rimp = ma * (v1 - vpred) / dt;
        }
        t += dt;
        steps++;
        fe_mesh_forces(&me);
        if (fe_run_guard_step(&guard, &me, t * un.tscale, me.x[L] - me.x[0], 1.0))
            break;
        double net = -me.fx[L]; /* internal force on the top node, + = pushes up */
        F = 0.0;
        if (xm <= me.x[L] && net >= 0.0) { /* touching and pressed together */
            double a = net / (ma + mt);
            F = ma * a;
            atx = am = a;
            if (vm != me.vx[L]) { /* align (kept equal by construction) */
                double v1 = (ma * vm + mt * me.vx[L]) / (ma + mt);
                D += 0.5 * (ma * vm * vm + mt * me.vx[L] * me.vx[L]) - 0.5 * (ma + mt) * v1 * v1;
                vm = me.vx[L] = v1;
            }
        } else {
            atx = net / mt;
            am = 0.0;
        }
        fe_drop_kick(&me, 0.5 * dt, atx, clamped);
        vm += am * 0.5 * dt;
        int now = xm <= me.x[L] && net >= 0.0;
        double Fw = F + Rimp; /* compressive contact force on the top */
        double Tm = 0.5 * ma * vm * vm;
        double E = Tm + fe_mesh_kinetic(&me) + me.Ua + me.Ub + D;
        if ((divergent = fe_run_guard_energy(&guard, &rec, E, E0, t * un.tscale)) != 0)
            break;
        prev = pt;
        fe_mesh_point(&me, &un, t, Fw, now, &pt);
        pt.u0 = (xm - 1.0) / eps;
        pt.du0 = vm / v0;
        int confirmed;
        if (fe_run_watch_step(&w, &rec, res, &prev, &pt, t, dt, t_round, now, &confirmed)) {
            /* the mass leaves the top */
            fe_mesh_energy(&me, &un, prev.tau, &w.lift_en);
            w.lift_en.T_m = Tm / (eps * eps);
            w.lift_en.T_f = fe_mesh_kinetic(&me) / (eps * eps);
            w.lift_en.H = w.lift_en.T_m + w.lift_en.T_f + w.lift_en.U_f + w.lift_en.U_a;
        }
        if (confirmed && o->cr_only && pt.tau >= tau_min_end)
            break;
        if (!rec.in_contact && !w.pending && !w.contact && pt.tau >= tau_min_end &&
            t - w.t_lift > t_round && vm > 0.0 && vm > me.vx[L] && xm - me.x[L] > eps) {
            res->tau_separation = w.lift.tau;
            break;
        }
        if (fe_run_past_cap(res, pt.tau, cap, tau_min_end))
            break;
    }
    if ((st = fe_run_end(&me, &un, o, &guard, divergent, dt_fixed, hmax, steps, &rec, &pt, res,
                         err)))
        goto fail;
    res->damping_work = D / (eps * eps); /* contact dissipation, units of E A l eps_E^2 */
    {
        ci_energy e0 = {0};
        e0.T_m = E0 / (eps * eps);
        e0.H = e0.T_m;
        res->energy_initial = e0;
        ci_energy ef;
        fe_mesh_energy(&me, &un, pt.tau, &ef);
        ef.T_m = 0.5 * ma * vm * vm / (eps * eps);
        ef.T_f = fe_mesh_kinetic(&me) / (eps * eps);
        ef.H = ef.T_m + ef.T_f + ef.U_f + ef.U_a;
        res->energy_final = ef;
        if (!res->cr_found)
            res->energy_rebound = res->energy_final;
    }
    fe_run_watch_warn(&w, res, "of the mass from the column top");
    if (res->n_warnings < CI_MAX_WARNINGS && !rec.in_contact)
        rec_warn(res, "finite elements (drop test): separation judged from the motion (mass "
                      "moving away from the column top, apart longer than 2l/c), not proven "
                      "by a bound");
    free(blk);
    return CI_OK;
fail:
    ci_result_free(res);
    res->steps = steps; /* a failed run still reports its work (ci_meter) */
    res->fe_elements = me.n;
    free(blk);
    return st;
}
