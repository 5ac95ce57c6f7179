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
 * docs/model.md, the scene).  The wall node therefore sticks in y on the wall and also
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

static ci_status fe_wall_setup(fe_run *r)
{
    const ci_params *p = r->p;
    const int n = r->n, ne = p->N * n, nn = ne + 1;
    const double eps = p->eps_E, Npi = p->N * CI_PI;
    fe_units *un = &r->un;
    un->eps = eps;
    un->r = sqrt(eps) / Npi;
    const double alpha = atan(p->alpha / sqrt(eps)); /* alpha_bar = sqrt(eps_E) tan(alpha) */
    un->ca = cos(alpha);
    un->sa = sin(alpha);
    un->xL0 = un->ca;
    un->ma = p->m * un->ca * un->ca / (Npi * Npi * eps);
    un->v0 = p->v * Npi * eps * sqrt(eps) / un->ca;
    un->tscale = un->v0 * un->ca / eps;
    const double I = un->r * un->r, ey = p->e * un->r;

    fe_mesh *me = &r->me;
    const int nc = p->alpha != 0.0 ? p->N - 1 : 0;
    r->blk = fe_mesh_alloc(me, p->N, n, nc);
    if (!r->blk)
        return err_fail(r->err, CI_ENOMEM, "options.fe_elements", "cannot allocate %d elements",
                        ne);
    for (int i = 0; i < nn; i++) {
        double s = (double)i / ne, w = (i % n == 0) ? 0.0 : ey * sin(Npi * s);
        me->x[i] = s * un->ca - w * un->sa;
        me->y[i] = s * un->sa + w * un->ca;
        me->ph[i] = me->vy[i] = me->vph[i] = 0.0;
        me->vx[i] = -un->v0;
        /* the ends always, the joints too when the chord is the x axis */
        me->fixy[i] = (unsigned char)(i % n == 0 && (me->nc == 0 || i == 0 || i == nn - 1));
    }
    fe_mesh_elements(me, I, r->o);
    me->mx[nn - 1] += un->ma;
    fe_mesh_forces(me);
    r->E0 = fe_mesh_kinetic(me); /* impact energy */
    return CI_OK;
}

/* impact: the wall node is stopped on the wall */
static void fe_wall_impact(fe_run *r)
{
    fe_mesh *me = &r->me;
    r->D = 0.5 * me->mx[0] * me->vx[0] * me->vx[0];
    me->vx[0] = 0.0;
    r->a_end = 0.0;
    r->held = 1;
    fe_mesh_point(me, &r->un, 0.0, 0.0, 1, &r->pt);
}

/* A drift that took the wall node through the wall: put it on the wall;
   returns the wall's impulse over dt. */
static double fe_wall_arrive(fe_run *r, double dt)
{
    fe_mesh *me = &r->me;
    double xo = me->x[0] - me->vx[0] * dt, vpred = me->vx[0];
    double vn = xo > 0.0 ? -xo / dt : 0.0;
    double Rimp = me->mx[0] * (vn - vpred) / dt;
    /* What the node brings to the wall: its kinetic energy at the start of
       the step plus the work of the internal force over the path it actually
       travelled (to x = 0), not the half-kicked velocity's energy, which
       counts work over a path it never took (docs/model.md, the finite
       element model, has the measured difference). */
    double vs = vpred - 0.5 * dt * r->a_end;
    r->D += 0.5 * me->mx[0] * (vs * vs - vn * vn) + me->fx[0] * xo;
    me->vx[0] = vn;
    me->x[0] = 0.0;
    return Rimp;
}

static double fe_wall_drift(fe_run *r, double dt)
{
    fe_mesh *me = &r->me;
    fe_wall_kick(me, 0.5 * dt, r->a_end);
    if (me->nc > 0)
        fe_chord_save(me);
    double Rimp = 0.0;
    for (int i = 0; i < me->nn; i++) {
        me->x[i] += me->vx[i] * dt;
        me->y[i] += me->vy[i] * dt;
        me->ph[i] += me->vph[i] * dt;
    }
    if (me->x[0] < 0.0) /* arrival on the wall */
        Rimp = fe_wall_arrive(r, dt);
    if (me->nc > 0) {
        /* held over the whole step if it was at its start or arrives now */
        int fix_w = r->held || me->x[0] <= 0.0;
        fe_chord_positions(me, dt, fix_w);
        if (me->x[0] < 0.0) { /* the projection pushed the free end into the wall */
            me->x[0] = 0.0;
            r->D += 0.5 * me->mx[0] * me->vx[0] * me->vx[0];
            me->vx[0] = 0.0;
            fe_chord_positions(me, dt, 1);
        }
    }
    return Rimp;
}

/* The second half-kick with chord constraints.  The wall takes the joints'
   chord reactions on the wall node too.  A node on the wall is held to the
   end of the step (the wall does no work on it); if the wall would have to
   pull, it is released from the next step on.  Returns the wall force. */
static double fe_wall_settle_chord(fe_run *r, double dt, double net)
{
    fe_mesh *me = &r->me;
    if (me->x[0] <= 0.0) {
        r->D += 0.5 * me->mx[0] * me->vx[0] * me->vx[0];
        me->vx[0] = 0.0;
        fe_wall_kick(me, 0.5 * dt, 0.0);
        double imp = fe_chord_velocities(me, 1, 1e-12 * r->un.v0);
        double push = -net - imp / (0.5 * dt); /* wall force, + = pushes */
        r->held = push >= 0.0;
        r->a_end = r->held ? 0.0 : net / me->mx[0];
        return r->held ? push : 0.0;
    }
    r->held = 0;
    r->a_end = net / me->mx[0];
    fe_wall_kick(me, 0.5 * dt, r->a_end);
    fe_chord_velocities(me, 0, 1e-12 * r->un.v0);
    return 0.0;
}

static int fe_wall_settle(fe_run *r, double dt, double *force, double *E)
{
    fe_mesh *me = &r->me;
    double net = -me->fx[0];
    double R = 0.0;
    if (me->nc > 0) {
        R = fe_wall_settle_chord(r, dt, net);
    } else {
        if (me->x[0] <= 0.0 && net <= 0.0) { /* resting on the wall */
            R = -net;
            r->a_end = 0.0;
            if (me->vx[0] != 0.0) {
                r->D += 0.5 * me->mx[0] * me->vx[0] * me->vx[0];
                me->vx[0] = 0.0;
            }
        } else {
            r->a_end = net / me->mx[0];
        }
        fe_wall_kick(me, 0.5 * dt, r->a_end);
    }
    *force = R;
    *E = fe_mesh_kinetic(me) + me->Ua + me->Ub + r->D;
    return me->x[0] <= 0.0 && (me->nc > 0 ? r->held : r->a_end == 0.0);
}

static void fe_wall_point(fe_run *r, double force, int now)
{
    fe_mesh_point(&r->me, &r->un, r->t, force, now, &r->pt);
}

/* the wall node leaves */
static void fe_wall_lift(fe_run *r)
{
    fe_mesh_energy(&r->me, &r->un, r->prev.tau, &r->w.lift_en);
}

/* the mass has moved more than l eps_E since the lift-off, both move away */
static int fe_wall_apart(const fe_run *r)
{
    return r->pt.u0 - r->w.lift.u0 > 1.0 && r->pt.du0 > 0.0 && r->me.vx[0] > 0.0;
}

static void fe_wall_finish(fe_run *r)
{
    const double eps = r->un.eps;
    ci_result *res = r->res;
    res->damping_work = r->D / (eps * eps); /* wall dissipation, units of E A l eps_E^2 */
    ci_energy e0 = {0};
    e0.T_m = 0.5 * r->un.ma * r->un.v0 * r->un.v0 / (eps * eps);
    e0.T_f = r->E0 / (eps * eps) - e0.T_m;
    e0.H = e0.T_m + e0.T_f;
    res->energy_initial = e0;
    fe_mesh_energy(&r->me, &r->un, r->pt.tau, &res->energy_final);
    if (!res->cr_found)
        res->energy_rebound = res->energy_final;
}

const fe_law fe_wall_law = {
    .setup = fe_wall_setup,
    .impact = fe_wall_impact,
    .drift = fe_wall_drift,
    .settle = fe_wall_settle,
    .point = fe_wall_point,
    .lift = fe_wall_lift,
    .apart = fe_wall_apart,
    .finish = fe_wall_finish,
    .what = "of the wall node",
    .apart_note = "finite elements: separation judged from the motion (mass and wall node "
                  "moving away, off the wall longer than 2l/c), not proven by a bound",
};
