/* fe_solve.c - the nonlinear finite element model (docs/model.md, the finite element model).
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
#include "fe_solve.h"
#include "fe_beam.h"

#include <math.h>
#include <stdlib.h>

#include <string.h>

typedef struct {
    int nn, ne, n;
    double *x, *y, *ph, *vx, *vy, *vph, *fx, *fy, *fm, *mx, *J;
    unsigned char *fixy;
    fe_beam *el;
    double sumN, Ua, Ub, dtc; /* from the last force evaluation */
    double tmax;              /* largest |end rotation against the chord| there, rad */
    int nc;                   /* joints held on the moving chord (oblique impact, N > 1) */
    double *grad0;            /* nc > 0: 4 per constraint, its gradient at the step's start */
} fe_mesh;

static void fe_forces(fe_mesh *me)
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

/* Where the mesh stops describing the column.  An element whose ends turn
 * more than FE_ROT_LIMIT against its chord is outside the small-strain
 * element's range (the mesh is too coarse for the deformation: results from
 * then on are not mesh-converged).  A column whose ends have come within
 * FE_FOLD_LIMIT of its length has folded: the model has no self-contact, and
 * with a heavy mass it would let the mass pass through the column and the
 * wall, so the run stops there. */
#define FE_ROT_LIMIT  0.5
#define FE_ROT_STOP   1.0 /* the run stops here: the element is far outside its range */
#define FE_FOLD_LIMIT 0.5
/* Energy balance (kinetic + strain + dissipated against the impact energy)
   beyond which the run counts as diverged. */
#define FE_DIVERGED   1.25
#define FE_DRIFT_WARN 0.01 /* a balance error worth a warning */

typedef struct {
    double tau_rot, tmax;   /* first tau over FE_ROT_LIMIT (0 = never), largest seen */
    double tau_fold;        /* tau where the run stopped folded (0 = did not) */
    double tau_stop;        /* tau where it stopped for rotations over FE_ROT_STOP */
    double tau_div;         /* tau where the late response diverged (after C_R) */
    double drift, drift_cr; /* energy balance error over the run, and up to the C_R moment */
} fe_guard;

/* After a force evaluation at tau with end-to-end extent `span` (reference
   span0): returns 1 when the run must stop (folded, or rotations far out of
   range). */
static int fe_guard_step(fe_guard *g, const fe_mesh *me, double tau, double span, double span0)
{
    if (me->tmax > g->tmax)
        g->tmax = me->tmax;
    if (g->tau_rot == 0.0 && me->tmax > FE_ROT_LIMIT)
        g->tau_rot = tau;
    if (me->tmax > FE_ROT_STOP) {
        g->tau_stop = tau;
        return 1;
    }
    if (span < FE_FOLD_LIMIT * span0) {
        g->tau_fold = tau;
        return 1;
    }
    return 0;
}

/* Energy E against the impact energy E0 at tau: 0 fine (the balance error
   g->drift, and g->drift_cr before the C_R moment, kept); 1 diverged after
   the C_R moment (stop, keep what came before, warn); 2 diverged before it
   (an error: nothing of the answer is known). */
static int fe_guard_energy(fe_guard *g, const ci_rec *rec, double E, double E0, double tau)
{
    if (isfinite(E) && E <= FE_DIVERGED * E0) {
        double dr = fabs(E - E0) / E0;
        if (dr > g->drift)
            g->drift = dr;
        if (!rec->cr_done)
            g->drift_cr = g->drift;
        return 0;
    }
    if (rec->cr_done) {
        g->tau_div = tau;
        return 1;
    }
    return 2;
}

/* Too few elements per bay to buckle right (measured at m = 6, v = 1,
 * e = 0.01, eps_E = 1e-3 against 32 el/bay: chord only, C_R off by 0.19 at
 * 2 el/bay, 0.054 at 4, 0.014 at 8; with the geometric term 0.054 at 2,
 * 0.012 at 4, 0.003 at 8).  The chord-only Euler load is about 0.84/n^2
 * high (1.3% at 8, 0.32% at 16, tests/test_fe.c). */
static void fe_mesh_warn(ci_result *res, int n, int geometric)
{
    if (geometric && n < 4)
        rec_warn(res,
                 "%d elements per bay are too few to follow the buckled shape: C_R came out "
                 "0.05 off at m = 6, v = 1 (measured); use at least 8",
                 n);
    else if (!geometric && n < 8)
        rec_warn(res,
                 "%d elements per bay without the geometric term buckle too late: the discrete "
                 "Euler load is about %.2g%% high and C_R came out %s off at m = 6, v = 1 "
                 "(measured); use the geometric term or at least 16",
                 n, 84.0 / (n * n), n < 4 ? "0.19" : "0.05");
}

static void fe_guard_warn(const fe_guard *g, ci_result *res)
{
    if (g->tau_rot > 0.0)
        rec_warn(res,
                 "from tau = %.6g elements turn up to %.3g rad against their chords (limit "
                 "%.2g): options.fe_elements is too coarse for this deformation, so the "
                 "response from there on is not mesh-converged%s",
                 g->tau_rot, g->tmax, FE_ROT_LIMIT,
                 res->cr_found && res->tau_cr < g->tau_rot
                     ? " (C_R and the primary peak come before it)"
                     : "");
    if (g->tau_stop > 0.0)
        rec_warn(res,
                 "the run stopped at tau = %.6g where elements turned more than %.2g rad "
                 "against their chords (refine options.fe_elements to follow it further)",
                 g->tau_stop, FE_ROT_STOP);
    if (g->tau_div > 0.0)
        rec_warn(res,
                 "the late response diverged at tau = %.6g (energy balance off by more than "
                 "%.0f%%), after the C_R moment: the run stops there, what came before stands",
                 g->tau_div, 100.0 * (FE_DIVERGED - 1.0));
    if (g->drift > FE_DRIFT_WARN && g->tau_div == 0.0)
        rec_warn(res,
                 "energy balance off by %.2g%% of the impact energy over the run (%.2g%% up to "
                 "the C_R moment): the response after the primary rebound (later contacts, "
                 "final velocity) is not converged",
                 100.0 * g->drift, 100.0 * g->drift_cr);
    if (g->tau_fold > 0.0)
        rec_warn(res,
                 "the column folded to %.2g of its length by tau = %.6g: the model has no "
                 "self-contact, so the response is followed no further (what came before "
                 "stands)",
                 FE_FOLD_LIMIT, g->tau_fold);
}

/* v += a h; the wall node's x acceleration is awx (wall reaction included). */
static void fe_kick(fe_mesh *me, double h, double awx)
{
    for (int i = 0; i < me->nn; i++) {
        me->vx[i] += (i == 0 ? awx : -me->fx[i] / me->mx[i]) * h;
        if (!me->fixy[i])
            me->vy[i] -= me->fy[i] / me->mx[i] * h;
        me->vph[i] -= me->fm[i] / me->J[i] * h;
    }
}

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
static void fe_chord_save(fe_mesh *me)
{
    for (int k = 0; k < me->nc; k++)
        fe_chord_grad(me, k, me->grad0 + 4 * k);
}

/* Position projection after the drift of step dt (velocities corrected by
   the displacement over dt), along the gradients fe_chord_save kept. */
static void fe_chord_positions(fe_mesh *me, double dt, int fix_w)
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
static double fe_chord_velocities(fe_mesh *me, int fix_w, double tol)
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

static double fe_kinetic(const fe_mesh *me)
{
    double K = 0.0;
    for (int i = 0; i < me->nn; i++)
        K += me->mx[i] * (me->vx[i] * me->vx[i] + me->vy[i] * me->vy[i]) +
             me->J[i] * me->vph[i] * me->vph[i];
    return 0.5 * K;
}

typedef struct {
    double eps, v0, r, ma, tscale; /* tau = tscale t */
    double ca, sa;                 /* cos and sin of the impact angle alpha */
    double xL0;                    /* reference x of the mass node, l cos alpha */
} fe_units;

static void fe_point(const fe_mesh *me, const fe_units *un, double t, double R, int contact,
                     ci_point *pt)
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

static void fe_energy(const fe_mesh *me, const fe_units *un, double tau, ci_energy *en)
{
    const int L = me->nn - 1;
    double s = 1.0 / (un->eps * un->eps); /* units of E A l eps_E^2 */
    double Tm = 0.5 * un->ma * me->vx[L] * me->vx[L];
    en->tau = tau;
    en->T_m = Tm * s;
    en->T_f = (fe_kinetic(me) - Tm) * s; /* whole column: axial and flexural */
    en->T_c = 0.0;
    en->U_f = me->Ub * s;
    en->U_a = me->Ua * s;
    en->H = en->T_m + en->T_f + en->U_f + en->U_a;
}

static ci_point fe_lerp(const ci_point *a, const ci_point *b, double ts)
{
    ci_point q = *b;
    double w = b->tau > a->tau ? (ts - a->tau) / (b->tau - a->tau) : 1.0;
    q.tau = ts;
    q.u0 = a->u0 + w * (b->u0 - a->u0);
    q.du0 = a->du0 + w * (b->du0 - a->du0);
    q.f = a->f + w * (b->f - a->f);
    q.df = a->df + w * (b->df - a->df);
    q.P = a->P + w * (b->P - a->P);
    q.P1 = a->P1 + w * (b->P1 - a->P1);
    q.contact = w < 0.5 ? a->contact : b->contact;
    return q;
}

/* The contact bookkeeping both scenes share: a separation counts (C_R,
 * contact end) only once it has lasted an axial round trip t_round = 2l/c;
 * a shorter one is merged into the contact and counted in micro. */
typedef struct {
    int contact, pending;
    long micro;
    double micro_max; /* longest merged separation before the C_R moment, in 2l/c */
    double t_cr_lift; /* start of the separation that gave C_R (-1 before it) */
    double cr_sep;    /* how long that one lasted before the end came back, in 2l/c (0: never) */
    ci_point lift;    /* state at the pending (or last confirmed) lift-off */
    double t_lift;
    ci_energy lift_en; /* energies there: the caller fills them when a lift-off starts */
} fe_watch;

/* Report the step prev -> pt ending at time t (step dt) with the end in
 * contact (now) or not.  Returns 1 when a lift-off starts at this step (the
 * caller then fills w->lift_en); *confirmed = 1 when one is confirmed. */
static int fe_watch_step(fe_watch *w, ci_rec *rec, ci_result *res, const ci_point *prev,
                         const ci_point *pt, double t, double dt, double t_round, int now,
                         int *confirmed)
{
    int started = 0;
    double ts;
    if (prev->du0 < 0.0 && pt->du0 >= 0.0)
        rec_velocity_zero(rec, pt);
    if (w->contact && !now) { /* the end leaves */
        if (rec->in_contact && !w->pending) {
            w->pending = 1;
            w->lift = *prev;
            w->t_lift = t - dt;
            started = 1;
        }
    } else if (!w->contact && now) { /* it comes back */
        if (w->pending) {
            w->pending = 0;
            w->micro++;
            if (!rec->cr_done && (t - w->t_lift) / t_round > w->micro_max)
                w->micro_max = (t - w->t_lift) / t_round;
        } else {
            if (w->t_cr_lift >= 0.0 && w->cr_sep == 0.0)
                w->cr_sep = (t - w->t_cr_lift) / t_round;
            rec_contact_start(rec, pt);
        }
    }
    w->contact = now;
    if (now)
        rec_load(rec, pt);
    *confirmed = 0;
    if (w->pending && t - w->t_lift > t_round) {
        w->pending = 0;
        *confirmed = 1;
        int first = !rec->cr_done;
        rec_p1_zero(rec, &w->lift);
        rec_contact_end(rec, &w->lift);
        if (first) {
            res->energy_rebound = w->lift_en;
            w->t_cr_lift = w->t_lift;
        }
    }
    while (rec_want_sample(rec, &ts) && ts <= pt->tau) {
        ci_point q = fe_lerp(prev, pt, ts);
        rec_sample(rec, &q);
    }
    return started;
}

/* One block for a mesh of N bays of n elements: 11 node arrays, the
 * constraint gradients of nc chord constraints (4 each), the elements, the
 * y-fixity flags.  Returns the block (the caller frees it) or NULL. */
static char *fe_mesh_alloc(fe_mesh *me, int N, int n, int nc)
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
static void fe_mesh_elements(fe_mesh *me, double I, const ci_options *o)
{
    for (int i = 0; i < me->nn; i++)
        me->mx[i] = me->J[i] = 0.0;
    for (int k = 0; k < me->ne; k++) {
        fe_beam *el = &me->el[k];
        fe_beam_init(el, me->x[k], me->y[k], me->x[k + 1], me->y[k + 1], 1.0, I, 1.0, I,
                     o->fe_geometric);
        if (o->fe_scaled_inertia)
            fe_beam_scale_inertia(el);
        double mk = fe_beam_node_mass(el), jk = fe_beam_node_inertia(el);
        me->mx[k] += mk;
        me->mx[k + 1] += mk;
        me->J[k] += jk;
        me->J[k + 1] += jk;
    }
}

/* The start of a run: a fixed step (o->step in tau, *dt_fixed in time, 0
 * for the automatic one) above the critical step at impact is refused
 * unless allow_unstable; the recorder; res->step_limit. */
static ci_status fe_run_begin(const fe_mesh *me, const fe_units *un, const ci_params *p,
                              const ci_options *o, double tau_min_end, ci_rec *rec, ci_result *res,
                              double *dt_fixed, ci_error *err)
{
    *dt_fixed = o->step > 0.0 ? o->step / un->tscale : 0.0;
    if (*dt_fixed > me->dtc && !o->allow_unstable)
        return ci_fail(err, CI_EUNSTABLE, "options.step",
                       "options.step = %g exceeds the critical step %.6g (tau units) of this "
                       "mesh at impact",
                       o->step, me->dtc * un->tscale);
    ci_status st = rec_init(rec, res, p, o, tau_min_end, err);
    if (st == CI_OK)
        res->step_limit = me->dtc * un->tscale;
    return st;
}

/* The next step: FE_SAFETY times the critical step now, or the fixed one
 * (refused once the shortening elements bring the critical step below it,
 * unless allow_unstable); max_steps; the cancel flag (every step: a step
 * costs microseconds, the read a nanosecond).  *hmax follows the largest. */
static ci_status fe_step_size(const fe_mesh *me, const fe_units *un, const ci_options *o,
                              double dt_fixed, long steps, double tau, double *dt, double *hmax,
                              ci_error *err)
{
    if (ci_cancelled(o))
        return ci_fail_cancelled(err, "the finite element solve", steps);
    if (steps >= o->max_steps)
        return ci_fail(err, CI_ELIMIT, "options.max_steps",
                       "the finite element solve needs more than max_steps = %ld steps "
                       "(stopped at tau = %.6g)",
                       o->max_steps, tau);
    *dt = FE_SAFETY * me->dtc;
    if (dt_fixed > 0.0) {
        if (dt_fixed > me->dtc && !o->allow_unstable)
            return ci_fail(err, CI_EUNSTABLE, "options.step",
                           "options.step = %g exceeds the critical step %.6g (tau units) "
                           "reached at tau = %.6g as the elements shortened",
                           o->step, me->dtc * un->tscale, tau);
        *dt = dt_fixed;
    }
    if (*dt > *hmax)
        *hmax = *dt;
    return CI_OK;
}

/* The end of a run (stopped after the point pt): a divergence before the
 * C_R moment (divergent == 2) is the error; otherwise the result's
 * bookkeeping and the warnings of the guard and the mesh. */
static ci_status fe_run_end(const fe_mesh *me, const fe_units *un, const ci_options *o,
                            const fe_guard *g, int divergent, double dt_fixed, double hmax,
                            long steps, ci_rec *rec, const ci_point *pt, ci_result *res,
                            ci_error *err)
{
    if (divergent == 2)
        return ci_fail(err, CI_EUNSTABLE, dt_fixed > 0.0 ? "options.step" : "model",
                       "the finite element solution diverged at tau = %.6g (step %.6g against "
                       "the critical step %.6g, tau units)",
                       pt->tau, hmax * un->tscale, me->dtc * un->tscale);
    res->steps = steps;
    res->fe_elements = me->n;
    res->step_used = hmax * un->tscale;
    res->model = CI_MODEL_FE;
    res->separated = 0; /* no bound proves it for the finite element model */
    rec_finish(rec, pt);
    fe_guard_warn(g, res);
    fe_mesh_warn(res, me->n, o->fe_geometric);
    res->energy_drift = g->drift;
    return CI_OK;
}

/* A run past the cap stops with a warning (returns 1). */
static int fe_past_cap(ci_result *res, double tau, double cap, double tau_min_end)
{
    if (tau < cap || tau < tau_min_end)
        return 0;
    rec_warn(res,
             "separation not reached by tau = %.6g (the finite element model stops at this cap)",
             tau);
    return 1;
}

/* The merged separations, and whether C_R hangs on the threshold: one that
 * came within 25% of 2l/c before the C_R moment means a small change of mesh
 * or step can move C_R to the next lift-off. */
static void fe_watch_warn(const fe_watch *w, ci_result *res, const char *what)
{
    if (w->cr_sep > 0.0 && w->cr_sep < 1.25)
        rec_warn(res,
                 "the separation that gave C_R lasted only %.2f of the axial round trip 2l/c "
                 "before the end came back: so near the threshold that a small change of mesh "
                 "or step can merge it into the contact and take C_R at a later lift-off",
                 w->cr_sep);
    if (w->micro == 0)
        return;
    if (w->micro_max > 0.75)
        rec_warn(res,
                 "%ld short separations %s (under the axial round trip 2l/c) were counted as "
                 "part of the contact; one before the C_R moment lasted %.2f of 2l/c, so near "
                 "the threshold that a small change of mesh or step can move C_R to the next "
                 "lift-off",
                 w->micro, what, w->micro_max);
    else
        rec_warn(res,
                 "%ld short separations %s (under the axial round trip 2l/c) were counted as "
                 "part of the contact",
                 w->micro, what);
}

/* The drop-test scene (o->fe_scene 1 or 2, see fe_solve.h): node 0 is the
 * fixed base (x and y held; rotation held too if clamped), node L the column
 * top (guided: y held, x and rotation free), the mass a separate rigid body
 * (position xm of its contact face, velocity vm) with a kinematic unilateral
 * contact xm >= x_L.  A drift that would make the mass penetrate is resolved
 * as a perfectly inelastic collision of the mass with the top node
 * (momentum kept, the kinetic energy lost booked as contact dissipation);
 * while they touch they move as one body, with the contact force
 * F = m_a a >= 0 (a the common acceleration); they part as soon as F < 0. */
static void fe_kick_drop(fe_mesh *me, double h, double atx, int clamped)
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

static ci_status fe_solve_drop(const ci_params *p, const ci_options *o, double tau_min_end,
                               ci_result *res, ci_error *err, int n)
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
    fe_forces(&me);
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
    fe_point(&me, &un, 0.0, 0.0, 1, &pt);
    pt.u0 = 0.0;
    pt.du0 = -1.0;
    double ts;
    if (rec_want_sample(&rec, &ts))
        rec_sample(&rec, &pt);
    for (;;) {
        double dt;
        if ((st = fe_step_size(&me, &un, o, dt_fixed, steps, pt.tau, &dt, &hmax, err)))
            goto fail;
        fe_kick_drop(&me, 0.5 * dt, atx, clamped);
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
        fe_forces(&me);
        if (fe_guard_step(&guard, &me, t * un.tscale, me.x[L] - me.x[0], 1.0))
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
        fe_kick_drop(&me, 0.5 * dt, atx, clamped);
        vm += am * 0.5 * dt;
        int now = xm <= me.x[L] && net >= 0.0;
        double Fw = F + Rimp; /* compressive contact force on the top */
        double Tm = 0.5 * ma * vm * vm;
        double E = Tm + fe_kinetic(&me) + me.Ua + me.Ub + D;
        if ((divergent = fe_guard_energy(&guard, &rec, E, E0, t * un.tscale)) != 0)
            break;
        prev = pt;
        fe_point(&me, &un, t, Fw, now, &pt);
        pt.u0 = (xm - 1.0) / eps;
        pt.du0 = vm / v0;
        int confirmed;
        if (fe_watch_step(&w, &rec, res, &prev, &pt, t, dt, t_round, now, &confirmed)) {
            /* the mass leaves the top */
            fe_energy(&me, &un, prev.tau, &w.lift_en);
            w.lift_en.T_m = Tm / (eps * eps);
            w.lift_en.T_f = fe_kinetic(&me) / (eps * eps);
            w.lift_en.H = w.lift_en.T_m + w.lift_en.T_f + w.lift_en.U_f + w.lift_en.U_a;
        }
        if (confirmed && o->cr_only && pt.tau >= tau_min_end)
            break;
        if (!rec.in_contact && !w.pending && !w.contact && pt.tau >= tau_min_end &&
            t - w.t_lift > t_round && vm > 0.0 && vm > me.vx[L] && xm - me.x[L] > eps) {
            res->tau_separation = w.lift.tau;
            break;
        }
        if (fe_past_cap(res, pt.tau, cap, tau_min_end))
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
        fe_energy(&me, &un, pt.tau, &ef);
        ef.T_m = 0.5 * ma * vm * vm / (eps * eps);
        ef.T_f = fe_kinetic(&me) / (eps * eps);
        ef.H = ef.T_m + ef.T_f + ef.U_f + ef.U_a;
        res->energy_final = ef;
        if (!res->cr_found)
            res->energy_rebound = res->energy_final;
    }
    fe_watch_warn(&w, res, "of the mass from the column top");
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

ci_status fe_solve(const ci_params *p, const ci_options *o, double tau_min_end, ci_result *res,
                   ci_error *err)
{
    res->h_tau = NULL;
    res->n_hist = 0;
    if (!(p->eps_E > 0.0) || !(p->eps_E < 1.0))
        return ci_fail(err, CI_EINVAL, "params.eps_E",
                       "the finite element model needs params.eps_E in (0, 1) (it sets the "
                       "slenderness and the axial wave speed), got %g",
                       p->eps_E);
    const int n = o->fe_elements ? o->fe_elements : FE_ELEMENTS_DEFAULT;
    if (n < FE_ELEMENTS_MIN || n > FE_ELEMENTS_MAX)
        return ci_fail(err, CI_EINVAL, "options.fe_elements",
                       "options.fe_elements = %d must be in [%d, %d]", n, FE_ELEMENTS_MIN,
                       FE_ELEMENTS_MAX);
    if (o->fe_scene == 1 || o->fe_scene == 2) {
        if (p->alpha != 0.0)
            return ci_fail(err, CI_ENOTIMPL, "params.alpha",
                           "the finite element drop test (options.fe_scene %d) has an axial "
                           "impact only (params.alpha = 0)",
                           o->fe_scene);
        return fe_solve_drop(p, o, tau_min_end, res, err, n);
    }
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
    fe_forces(&me);
    const double E0 = fe_kinetic(&me); /* impact energy */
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
    fe_point(&me, &un, 0.0, 0.0, 1, &pt);
    double ts;
    if (rec_want_sample(&rec, &ts))
        rec_sample(&rec, &pt);
    for (;;) {
        double dt;
        if ((st = fe_step_size(&me, &un, o, dt_fixed, steps, pt.tau, &dt, &hmax, err)))
            goto fail;
        fe_kick(&me, 0.5 * dt, awx);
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
        fe_forces(&me);
        if (fe_guard_step(&guard, &me, t * un.tscale, me.x[nn - 1] - me.x[0], un.xL0))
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
                fe_kick(&me, 0.5 * dt, 0.0);
                double imp = fe_chord_velocities(&me, 1, 1e-12 * un.v0);
                double push = -net - imp / (0.5 * dt); /* wall force, + = pushes */
                wall_held = push >= 0.0;
                R = wall_held ? push : 0.0;
                awx = wall_held ? 0.0 : net / me.mx[0];
            } else {
                wall_held = 0;
                awx = net / me.mx[0];
                fe_kick(&me, 0.5 * dt, awx);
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
            fe_kick(&me, 0.5 * dt, awx);
        }
        int now = me.x[0] <= 0.0 && (me.nc > 0 ? wall_held : awx == 0.0);
        double Rw = R + Rimp;
        double E = fe_kinetic(&me) + me.Ua + me.Ub + D;
        if ((divergent = fe_guard_energy(&guard, &rec, E, E0, t * un.tscale)) != 0)
            break;
        prev = pt;
        fe_point(&me, &un, t, Rw, now, &pt);
        int confirmed;
        if (fe_watch_step(&w, &rec, res, &prev, &pt, t, dt, t_round, now, &confirmed))
            fe_energy(&me, &un, prev.tau, &w.lift_en); /* the wall node leaves */
        if (confirmed && o->cr_only && pt.tau >= tau_min_end)
            break;
        if (!rec.in_contact && !w.pending && !w.contact && pt.tau >= tau_min_end &&
            t - w.t_lift > t_round && pt.u0 - w.lift.u0 > 1.0 && pt.du0 > 0.0 && me.vx[0] > 0.0) {
            res->tau_separation = w.lift.tau;
            break;
        }
        if (fe_past_cap(res, pt.tau, cap, tau_min_end))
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
        fe_energy(&me, &un, pt.tau, &res->energy_final);
        if (!res->cr_found)
            res->energy_rebound = res->energy_final;
    }
    fe_watch_warn(&w, res, "of the wall node");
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
