/* fe_scene_wall.c - the paper's scene: the column strikes the wall (docs/model.md,
 * the finite element model).
 *
 * Mesh: N bays of n corotational Euler-Bernoulli elements (fe_beam.h) along
 * the stress-free imperfect shape y = e sin(N pi s / l), x = s.  Node 0 is the
 * wall end, node N n the mass end.  Units inside: l = E = rho = A = 1.
 *
 * Supports: the mass node carries m_a in x and has y fixed; every bay joint
 * (interior and ends) has y fixed, i.e. it stays on the end-to-end chord,
 * which for alpha = 0 is the x axis at all times (both ends move along x only,
 * spec Section 1).  The wall node therefore sticks in y on the wall and also
 * keeps y = 0 off it; it lifts off freely in x.  Rotations are free (pinned).
 * Oblique impact (alpha != 0): the column is tilted by alpha (reference
 * x = s cos a - w sin a, y = s sin a + w cos a, w the imperfection); both
 * ends still move along x only, so the chord turns as they move, and for
 * N > 1 the joints are held on it by an ideal constraint (fe_chord_*).  The imperfection points
 * along (-sin a, cos a): that orientation matches the first-order model's
 * sign convention (the opposite one gives C_R 0.17 against 0.10 at m = 6,
 * v = 1, e = 0.01, alpha_bar = 0.05).
 *
 * Wall: kinematic unilateral constraint x >= 0 on the wall node.  A node that
 * would penetrate is put on the wall with its x velocity removed (the kinetic
 * energy lost is booked as wall dissipation, the impulse as wall force
 * m (v_pred + x/dt)/dt); a node resting on the wall has its x acceleration
 * removed while the internal force pushes it into the wall, and the wall force
 * is that internal force; it leaves as soon as the internal force pulls.
 *
 * Time: kick-drift-kick central differences, dt = FE_SAFETY times the smallest
 * element critical step at the current lengths, re-evaluated every step.
 *
 * C_R: the mass velocity u0' at the first sustained lift-off of the wall node
 * (off the wall for longer than the axial round trip 2 l/c).  Shorter
 * separations (passing waves) are merged into the surrounding contact. */
#include "fe_int.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* v += a h; the wall node's x acceleration is awx (wall reaction included). */
static void fe_wall_kick(fe_mesh *me, double h, double awx)
{
    for (int i = 0; i < me->nn; i++) {
        me->vx[i] += (i == 0 ? awx : -me->fx[i] / me->mx[i]) * h;
        if (!me->fixy[i])
            me->vy[i] -= me->fy[i] / me->mx[i] * h;
        me->vph[i] -= me->fm[i] / me->J[i] * h;
    }
}

ci_status fe_wall_solve(const ci_params *p, const ci_options *o, double tau_min_end, ci_result *res,
                        ci_error *err, int n)
{
    const int ne = p->N * n, nn = ne + 1;
    const double eps = p->eps_E, Npi = p->N * CI_PI;
    fe_units un;
    un.eps = eps;
    un.r = sqrt(eps) / Npi;
    const double alpha = atan(p->alpha / sqrt(eps)); /* alpha_bar = sqrt(eps_E) tan(alpha) */
    un.ca = cos(alpha);
    un.sa = sin(alpha);
    un.xL0 = un.ca;
    un.ma = p->m * un.ca * un.ca / (Npi * Npi * eps);
    un.v0 = p->v * Npi * eps * sqrt(eps) / un.ca;
    un.tscale = un.v0 * un.ca / eps;
    const double I = un.r * un.r, ey = p->e * un.r;

    fe_mesh me;
    const int nc = p->alpha != 0.0 ? p->N - 1 : 0;
    char *blk = fe_mesh_alloc(&me, p->N, n, nc);
    if (!blk)
        return ci_fail(err, CI_ENOMEM, "options.fe_elements", "cannot allocate %d elements", ne);
    for (int i = 0; i < nn; i++) {
        double s = (double)i / ne, w = (i % n == 0) ? 0.0 : ey * sin(Npi * s);
        me.x[i] = s * un.ca - w * un.sa;
        me.y[i] = s * un.sa + w * un.ca;
        me.ph[i] = me.vy[i] = me.vph[i] = 0.0;
        me.vx[i] = -un.v0;
        /* the ends always, the joints too when the chord is the x axis */
        me.fixy[i] = (unsigned char)(i % n == 0 && (me.nc == 0 || i == 0 || i == nn - 1));
    }
    fe_mesh_elements(&me, I, o);
    me.mx[nn - 1] += un.ma;
    fe_mesh_forces(&me);
    const double E0 = fe_mesh_kinetic(&me); /* impact energy */
    double dt_fixed;
    ci_rec rec;
    ci_status st = fe_run_begin(&me, &un, p, o, tau_min_end, &rec, res, &dt_fixed, err);
    if (st) {
        free(blk);
        return st;
    }
    const double cap = ci_tau_cap(p, tau_min_end);
    const double t_round = 2.0; /* 2 l / c */

    /* impact: the wall node is stopped on the wall */
    double D = 0.5 * me.mx[0] * me.vx[0] * me.vx[0];
    me.vx[0] = 0.0;
    double awx = 0.0, R = 0.0, t = 0.0, hmax = 0.0;
    int wall_held = 1; /* chord constraints: the wall node held through the step */
    int divergent = 0;
    fe_watch w;
    fe_guard guard = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    memset(&w, 0, sizeof w);
    w.t_cr_lift = -1.0;
    w.contact = 1;
    ci_point pt, prev;
    long steps = 0;
    fe_mesh_point(&me, &un, 0.0, 0.0, 1, &pt);
    double ts;
    if (rec_want_sample(&rec, &ts))
        rec_sample(&rec, &pt);
    for (;;) {
        double dt;
        if ((st = fe_run_step_size(&me, &un, o, dt_fixed, steps, pt.tau, &dt, &hmax, err)))
            goto fail;
        fe_wall_kick(&me, 0.5 * dt, awx);
        if (me.nc > 0)
            fe_chord_save(&me);
        double Rimp = 0.0;
        for (int i = 0; i < nn; i++) {
            me.x[i] += me.vx[i] * dt;
            me.y[i] += me.vy[i] * dt;
            me.ph[i] += me.vph[i] * dt;
        }
        if (me.x[0] < 0.0) { /* arrival on the wall */
            double xo = me.x[0] - me.vx[0] * dt, vpred = me.vx[0];
            double vn = xo > 0.0 ? -xo / dt : 0.0;
            Rimp = me.mx[0] * (vn - vpred) / dt;
            /* What the node brings to the wall: its kinetic energy at the
               start of the step plus the work of the internal force over the
               path it actually travelled (to x = 0), not the half-kicked
               velocity's energy, which counts work over a path it never
               took (4.5% balance error at m = 6, v = 3, eps_E = 5e-3 with
               that, 1.4% with this). */
            double vs = vpred - 0.5 * dt * awx;
            D += 0.5 * me.mx[0] * (vs * vs - vn * vn) + me.fx[0] * xo;
            me.vx[0] = vn;
            me.x[0] = 0.0;
        }
        if (me.nc > 0) {
            /* held over the whole step if it was at its start or arrives now */
            int fix_w = wall_held || me.x[0] <= 0.0;
            fe_chord_positions(&me, dt, fix_w);
            if (me.x[0] < 0.0) { /* the projection pushed the free end into the wall */
                me.x[0] = 0.0;
                D += 0.5 * me.mx[0] * me.vx[0] * me.vx[0];
                me.vx[0] = 0.0;
                fe_chord_positions(&me, dt, 1);
            }
        }
        t += dt;
        steps++;
        fe_mesh_forces(&me);
        if (fe_run_guard_step(&guard, &me, t * un.tscale, me.x[nn - 1] - me.x[0], un.xL0))
            break;
        double net = -me.fx[0];
        R = 0.0;
        if (me.nc > 0) {
            /* The wall takes the joints' chord reactions on the wall node too.
               A node on the wall is held to the end of the step (the wall
               does no work on it); if the wall would have to pull, it is
               released from the next step on. */
            if (me.x[0] <= 0.0) {
                D += 0.5 * me.mx[0] * me.vx[0] * me.vx[0];
                me.vx[0] = 0.0;
                fe_wall_kick(&me, 0.5 * dt, 0.0);
                double imp = fe_chord_velocities(&me, 1, 1e-12 * un.v0);
                double push = -net - imp / (0.5 * dt); /* wall force, + = pushes */
                wall_held = push >= 0.0;
                R = wall_held ? push : 0.0;
                awx = wall_held ? 0.0 : net / me.mx[0];
            } else {
                wall_held = 0;
                awx = net / me.mx[0];
                fe_wall_kick(&me, 0.5 * dt, awx);
                fe_chord_velocities(&me, 0, 1e-12 * un.v0);
            }
        } else {
            if (me.x[0] <= 0.0 && net <= 0.0) { /* resting on the wall */
                R = -net;
                awx = 0.0;
                if (me.vx[0] != 0.0) {
                    D += 0.5 * me.mx[0] * me.vx[0] * me.vx[0];
                    me.vx[0] = 0.0;
                }
            } else {
                awx = net / me.mx[0];
            }
            fe_wall_kick(&me, 0.5 * dt, awx);
        }
        int now = me.x[0] <= 0.0 && (me.nc > 0 ? wall_held : awx == 0.0);
        double Rw = R + Rimp;
        double E = fe_mesh_kinetic(&me) + me.Ua + me.Ub + D;
        if ((divergent = fe_run_guard_energy(&guard, &rec, E, E0, t * un.tscale)) != 0)
            break;
        prev = pt;
        fe_mesh_point(&me, &un, t, Rw, now, &pt);
        int confirmed;
        if (fe_run_watch_step(&w, &rec, res, &prev, &pt, t, dt, t_round, now, &confirmed))
            fe_mesh_energy(&me, &un, prev.tau, &w.lift_en); /* the wall node leaves */
        if (confirmed && o->cr_only && pt.tau >= tau_min_end)
            break;
        if (!rec.in_contact && !w.pending && !w.contact && pt.tau >= tau_min_end &&
            t - w.t_lift > t_round && pt.u0 - w.lift.u0 > 1.0 && pt.du0 > 0.0 && me.vx[0] > 0.0) {
            res->tau_separation = w.lift.tau;
            break;
        }
        if (fe_run_past_cap(res, pt.tau, cap, tau_min_end))
            break;
    }
    if ((st = fe_run_end(&me, &un, o, &guard, divergent, dt_fixed, hmax, steps, &rec, &pt, res,
                         err)))
        goto fail;
    res->damping_work = D / (eps * eps); /* wall dissipation, units of E A l eps_E^2 */
    {
        ci_energy e0 = {0};
        e0.T_m = 0.5 * un.ma * un.v0 * un.v0 / (eps * eps);
        e0.T_f = E0 / (eps * eps) - e0.T_m;
        e0.H = e0.T_m + e0.T_f;
        res->energy_initial = e0;
        fe_mesh_energy(&me, &un, pt.tau, &res->energy_final);
        if (!res->cr_found)
            res->energy_rebound = res->energy_final;
    }
    fe_run_watch_warn(&w, res, "of the wall node");
    if (res->n_warnings < CI_MAX_WARNINGS && !rec.in_contact)
        rec_warn(res, "finite elements: separation judged from the motion (mass and wall node "
                      "moving away, off the wall longer than 2l/c), not proven by a bound");
    free(blk);
    return CI_OK;
fail:
    ci_result_free(res);
    res->steps = steps; /* a failed run still reports its work (ci_meter) */
    res->fe_elements = me.n;
    free(blk);
    return st;
}
