/* linear.c - the linear solution (docs/model.md, the linear solution).  Each phase is a
 * constant-coefficient 2-DOF system M q'' + K q = F solved exactly by modal
 * superposition (for alpha = 0 it is the closed form
 * u0 = -v sqrt(m) sin(tau / (v sqrt(m)))); contact ends when P = u0 returns
 * to zero and resumes when the end (u1 = u0) comes back to the wall. */
#include "core_int.h"
#include "roots.h"

#include <math.h>
#include <string.h>

/* Exact solution of q'' = -A (q - qs) from (q0, dq0) at t0. */
typedef struct {
    double t0;
    double qs[2];
    double phi[2][2]; /* columns: mode shapes */
    double lam[2];    /* eigenvalues of A = M^-1 K */
    double eta0[2], deta0[2];
} lin_phase;

static void lin_phase_init(lin_phase *ph, const double M[2][2], const double K[2][2],
                           const double qs[2], double t0, const double q0[2], const double dq0[2])
{
    double det = M[0][0] * M[1][1] - M[0][1] * M[1][0];
    /* A = M^-1 K */
    double A00 = (M[1][1] * K[0][0] - M[0][1] * K[1][0]) / det;
    double A01 = (M[1][1] * K[0][1] - M[0][1] * K[1][1]) / det;
    double A10 = (-M[1][0] * K[0][0] + M[0][0] * K[1][0]) / det;
    double A11 = (-M[1][0] * K[0][1] + M[0][0] * K[1][1]) / det;
    double tr = A00 + A11, dt = A00 * A11 - A01 * A10;
    double disc = fmax(0.0, 0.25 * tr * tr - dt);
    double l1 = 0.5 * tr + sqrt(disc), l2 = 0.5 * tr - sqrt(disc);
    double scale = fabs(A00) + fabs(A01) + fabs(A10) + fabs(A11);
    ph->t0 = t0;
    ph->qs[0] = qs[0];
    ph->qs[1] = qs[1];
    if (fabs(A01) <= 1e-15 * scale && fabs(A10) <= 1e-15 * scale) {
        /* uncoupled (alpha = 0): the closed form */
        ph->lam[0] = A00;
        ph->lam[1] = A11;
        ph->phi[0][0] = 1.0;
        ph->phi[1][0] = 0.0;
        ph->phi[0][1] = 0.0;
        ph->phi[1][1] = 1.0;
    } else {
        double lam[2] = {l1, l2};
        for (int k = 0; k < 2; k++) {
            double x, y;
            if (fabs(A01) >= fabs(A10)) {
                x = A01;
                y = lam[k] - A00;
            } else {
                x = lam[k] - A11;
                y = A10;
            }
            double n = hypot(x, y);
            ph->phi[0][k] = x / n;
            ph->phi[1][k] = y / n;
            ph->lam[k] = lam[k];
        }
    }
    double y0[2] = {q0[0] - qs[0], q0[1] - qs[1]};
    double pd = ph->phi[0][0] * ph->phi[1][1] - ph->phi[0][1] * ph->phi[1][0];
    ph->eta0[0] = (ph->phi[1][1] * y0[0] - ph->phi[0][1] * y0[1]) / pd;
    ph->eta0[1] = (-ph->phi[1][0] * y0[0] + ph->phi[0][0] * y0[1]) / pd;
    ph->deta0[0] = (ph->phi[1][1] * dq0[0] - ph->phi[0][1] * dq0[1]) / pd;
    ph->deta0[1] = (-ph->phi[1][0] * dq0[0] + ph->phi[0][0] * dq0[1]) / pd;
}

static void lin_phase_eval(const lin_phase *ph, double t, double q[2], double dq[2])
{
    double s = t - ph->t0, eta[2], deta[2];
    for (int k = 0; k < 2; k++) {
        double l = ph->lam[k];
        if (l > 1e-300) {
            double w = sqrt(l), c = cos(w * s), sn = sin(w * s);
            eta[k] = ph->eta0[k] * c + ph->deta0[k] / w * sn;
            deta[k] = -ph->eta0[k] * w * sn + ph->deta0[k] * c;
        } else if (l < -1e-300) {
            double w = sqrt(-l), c = cosh(w * s), sn = sinh(w * s);
            eta[k] = ph->eta0[k] * c + ph->deta0[k] / w * sn;
            deta[k] = ph->eta0[k] * w * sn + ph->deta0[k] * c;
        } else {
            eta[k] = ph->eta0[k] + ph->deta0[k] * s;
            deta[k] = ph->deta0[k];
        }
    }
    for (int i = 0; i < 2; i++) {
        q[i] = ph->qs[i] + ph->phi[i][0] * eta[0] + ph->phi[i][1] * eta[1];
        dq[i] = ph->phi[i][0] * deta[0] + ph->phi[i][1] * deta[1];
    }
}

static void lin_point(const lin_phase *ph, int contact, double t, rec_point *pt)
{
    double q[2], dq[2];
    lin_phase_eval(ph, t, q, dq);
    pt->tau = t;
    pt->u0 = q[0];
    pt->f = q[1];
    pt->du0 = dq[0];
    pt->df = dq[1];
    pt->contact = contact;
    pt->P = contact ? fmin(0.0, q[0]) : 0.0; /* P = u0 - u1, u1 = 0 in contact */
    pt->P1 = pt->P;
}

typedef struct {
    const lin_phase *ph;
    int which; /* 0: u0, 1: u0' */
    double sign;
} lin_g_ctx;

static double lin_g(double t, void *vctx)
{
    const lin_g_ctx *c = vctx;
    double q[2], dq[2];
    lin_phase_eval(c->ph, t, q, dq);
    return c->sign * (c->which ? dq[0] : q[0]);
}

static double lin_root(const lin_phase *ph, int which, double sign, double a, double b)
{
    lin_g_ctx c = {ph, which, sign};
    return roots_find(lin_g, &c, a, b, fmin(lin_g(a, &c), -1e-300), lin_g(b, &c),
                      1e-14 * (1.0 + fabs(b)));
}

double lin_tau_cap(const ci_params *p, double tau_min_end)
{
    return fmax(tau_min_end, 0.0) + fmax(200.0, 60.0 * CI_PI * p->v * sqrt(p->m));
}

/* What a scan step tells lin_run. */
typedef enum { LIN_CONTINUE, LIN_STOP, LIN_ERROR } lin_rc;

/* One linear run: the inputs (borrowed), the two phases' matrices, the
 * exact solution of the current phase and where the scan stands. */
typedef struct {
    const ci_params *p;
    const ci_options *o;
    double tau_min_end;
    int first_only; /* stop at the first lift-off (all the linear peak load needs) */
    ci_result *res;
    rec_state rec;
    double Mc[2][2], Kc[2][2]; /* contact */
    double Mf[2][2], Kf[2][2]; /* free flight */
    double qs[2];              /* static position */
    lin_phase ph;
    int contact, have_proof;
    double t, tau_proof, cap;
    rec_point pt; /* the point at t */
    long steps;
    int cancel_countdown;
    ci_status st; /* the status of a step that returned LIN_ERROR */
} lin_run_t;

/* The phases' matrices (docs/model.md, the linear solution). */
static void lin_run_init(lin_run_t *r)
{
    const ci_params *p = r->p;
    const double m = p->m, v2 = p->v * p->v, a = p->alpha;
    const double s = (p->N % 2 == 0) ? 1.0 : -1.0;
    const double Mc[2][2] = {{m * v2, s * a * v2}, {s * a * v2, 0.5 * v2}};
    const double Kc[2][2] = {{1.0, 0.0}, {0.0, 0.5}};
    const double Mf[2][2] = {{m * v2, s * a * v2}, {(s - 1.0) * a * v2, 0.5 * v2}};
    const double Kf[2][2] = {{0.0, 0.0}, {0.0, 0.5}};
    memcpy(r->Mc, Mc, sizeof Mc);
    memcpy(r->Kc, Kc, sizeof Kc);
    memcpy(r->Mf, Mf, sizeof Mf);
    memcpy(r->Kf, Kf, sizeof Kf);
    r->qs[0] = 0.0;
    r->qs[1] = p->e;
}

/* Events of the scan step [r->t, tsw] from pa to pb: velocity zeros,
 * samples, the load, the step's point. */
static void lin_step_events(lin_run_t *r, const rec_point *pa, const rec_point *pb, double tsw)
{
    const int contact = r->contact;
    if (pa->du0 < 0.0 && pb->du0 >= 0.0 && (contact || !r->res->deformation_found)) {
        rec_point pe;
        lin_point(&r->ph, contact, lin_root(&r->ph, 1, 1.0, r->t, tsw), &pe);
        rec_velocity_zero(&r->rec, &pe);
        if (contact)
            rec_load(&r->rec, &pe);
    }
    double ts;
    while (rec_want_sample(&r->rec, &ts) && ts <= tsw) {
        rec_point psm;
        lin_point(&r->ph, contact, ts, &psm);
        rec_sample(&r->rec, &psm);
    }
    if (contact)
        rec_load(&r->rec, pb);
    rec_step(&r->rec, pb, 0.0);
}

/* Lift-off at pb: the free phase from there and its separation bound
 * u0 = u0s + (p/m)(t - ts) - (s a/m)(f - fs), f within e +- R.  Returns 1
 * when the run stops here. */
static int lin_lift_off(lin_run_t *r, const rec_point *pb, const double q0[2], const double dq0[2])
{
    const ci_params *p = r->p;
    const double m = p->m, a = p->alpha, s = (p->N % 2 == 0) ? 1.0 : -1.0;
    rec_p1_zero(&r->rec, pb); /* P1 = P in the linear model */
    rec_contact_end(&r->rec, pb);
    if (r->first_only || r->o->cr_only)
        return 1;
    lin_phase *ph = &r->ph;
    lin_phase_init(ph, r->Mf, r->Kf, r->qs, r->t, q0, dq0);
    double pm = (m * pb->du0 + s * a * pb->df) / m;
    double R = 0.0;
    for (int k = 0; k < 2; k++)
        if (ph->lam[k] > 1e-300)
            R += fabs(ph->phi[1][k]) * hypot(ph->eta0[k], ph->deta0[k] / sqrt(ph->lam[k]));
    double lo = fmin(-(s * a / m) * (p->e - R), -(s * a / m) * (p->e + R));
    double base = pb->u0 + (s * a / m) * pb->f + lo;
    r->have_proof = pm > 0.0;
    r->tau_proof = r->have_proof ? r->t + fmax(0.0, -base + 1e-12) / pm : 0.0;
    return 0;
}

/* The wall switch at pb (r->t): lift-off or re-contact.  Returns 1 when the
 * run stops here. */
static int lin_switch(lin_run_t *r, const rec_point *pb)
{
    const double q0[2] = {pb->u0, pb->f}, dq0[2] = {pb->du0, pb->df};
    if (r->contact) {
        if (lin_lift_off(r, pb, q0, dq0))
            return 1;
    } else {
        rec_contact_start(&r->rec, pb);
        lin_phase_init(&r->ph, r->Mc, r->Kc, r->qs, r->t, q0, dq0);
        r->have_proof = 0;
    }
    r->contact = !r->contact;
    r->pt.contact = r->contact;
    r->pt.P = r->pt.P1 = 0.0;
    return 0;
}

/* One scan step: the exact phase solution at a fraction of its shortest
 * period checked for sign changes, each refined on the exact solution. */
static lin_rc lin_step(lin_run_t *r, ci_error *err)
{
    const lin_phase *ph = &r->ph;
    const int contact = r->contact;
    const double t = r->t;
    r->res->steps = r->steps; /* a failed run still reports its work (ci_meter) */
    double wmax = sqrt(fmax(fabs(ph->lam[0]), fabs(ph->lam[1])));
    double dt = 0.05 * 2.0 * CI_PI / wmax;
    double tb = t + dt;
    rec_point pa = r->pt, pb;
    lin_point(ph, contact, tb, &pb);
    r->steps++;
    double ua = pa.u0, ub = pb.u0;
    int leaves =
        contact ? (ua < 0.0 || t == ph->t0) && ub >= 0.0 && t + dt > ph->t0 : ua >= 0.0 && ub < 0.0;
    if (contact && t == ph->t0 && ub >= 0.0)
        leaves = 1;
    double tsw = tb;
    if (leaves) {
        tsw = lin_root(ph, 0, contact ? 1.0 : -1.0, t, tb);
        lin_point(ph, contact, tsw, &pb);
    }
    lin_step_events(r, &pa, &pb, tsw);
    r->t = tsw;
    r->pt = pb;
    if (leaves && lin_switch(r, &pb))
        return LIN_STOP;
    if (!r->contact && r->have_proof && r->t >= r->tau_proof && r->t >= r->tau_min_end)
        return LIN_STOP;
    if (r->t >= r->cap && r->t >= r->tau_min_end) {
        rec_warn(r->res, CI_WARN_SEPARATION_NOT_PROVEN, "separation not proven by tau = %.6g",
                 r->t);
        return LIN_STOP;
    }
    if (core_cancel_tick(r->o, &r->cancel_countdown, CI_CANCEL_EVERY)) {
        r->st = err_cancelled(err, "the linear solution", r->steps);
        return LIN_ERROR;
    }
    if (r->steps > r->o->max_steps) {
        r->st = err_fail(err, CI_ELIMIT, "options.max_steps",
                         "the linear solution needs more than %ld evaluations", r->o->max_steps);
        return LIN_ERROR;
    }
    return LIN_CONTINUE;
}

static ci_status lin_run(const ci_params *p, const ci_options *o, double tau_min_end,
                         int first_only, ci_result *res, ci_error *err)
{
    lin_run_t r = {.p = p,
                   .o = o,
                   .tau_min_end = tau_min_end,
                   .first_only = first_only,
                   .res = res,
                   .contact = 1,
                   .cancel_countdown = 1};
    ci_status st = rec_init(&r.rec, res, p, o, tau_min_end, err);
    if (st != CI_OK)
        return st;
    lin_run_init(&r);
    const double q0[2] = {0.0, p->e}, dq0[2] = {-1.0, 2.0 * p->alpha};
    if (o->c_u != 0.0 || o->c_f != 0.0)
        rec_warn(res, CI_WARN_LINEAR_IGNORES_DAMPING, "the linear model ignores damping");
    r.cap = lin_tau_cap(p, tau_min_end);
    lin_phase_init(&r.ph, r.Mc, r.Kc, r.qs, 0.0, q0, dq0);
    lin_point(&r.ph, 1, 0.0, &r.pt);
    rec_step(&r.rec, &r.pt, 0.0);
    double ts;
    if (rec_want_sample(&r.rec, &ts))
        rec_sample(&r.rec, &r.pt);
    lin_rc rc;
    while ((rc = lin_step(&r, err)) == LIN_CONTINUE)
        ;
    if (rc == LIN_ERROR) {
        ci_result_free(res);
        return r.st;
    }
    res->separated = !r.contact && r.have_proof;
    res->tau_proof = r.tau_proof;
    res->steps = r.steps;
    res->model = CI_MODEL_LINEAR;
    rec_finish(&r.rec, &r.pt);
    res->linear_peak_load = res->peak_load_primary;
    return CI_OK;
}

ci_status lin_solve(const ci_params *p, const ci_options *o, double tau_min_end, ci_result *res,
                    ci_error *err)
{
    return lin_run(p, o, tau_min_end, 0, res, err);
}

/* u0, u0', u0'' of the contact phase at s = t - t0 (phase with lam > 0). */
static void lin_u0(const lin_phase *ph, const double w[2], double s, double *u, double *du,
                   double *ddu)
{
    *u = ph->qs[0];
    *du = *ddu = 0.0;
    for (int k = 0; k < 2; k++) {
        double c = cos(w[k] * s), sn = sin(w[k] * s);
        double eta = ph->eta0[k] * c + ph->deta0[k] / w[k] * sn;
        *u += ph->phi[0][k] * eta;
        *du += ph->phi[0][k] * (-ph->eta0[k] * w[k] * sn + ph->deta0[k] * c);
        *ddu -= ph->phi[0][k] * ph->lam[k] * eta;
    }
}

/* The primary peak -min u0 over the first contact, as lin_run finds it (the
 * same scan of the exact solution, the minima at the zeros of u0'), without
 * the rest of a solve: the scan rotates each mode by a fixed angle instead
 * of calling cos and sin, and the zeros are refined by Newton in their
 * bracket.  Returns -1 when the phase is not oscillatory (never for
 * ci_params_check'd input). */
static double lin_peak_fast(const ci_params *p)
{
    const double m = p->m, v2 = p->v * p->v, a = p->alpha;
    const double s = (p->N % 2 == 0) ? 1.0 : -1.0;
    const double Mc[2][2] = {{m * v2, s * a * v2}, {s * a * v2, 0.5 * v2}};
    const double Kc[2][2] = {{1.0, 0.0}, {0.0, 0.5}};
    const double qs[2] = {0.0, p->e}, q0[2] = {0.0, p->e}, dq0[2] = {-1.0, 2.0 * a};
    lin_phase ph;
    lin_phase_init(&ph, Mc, Kc, qs, 0.0, q0, dq0);
    if (!(ph.lam[0] > 1e-300 && ph.lam[1] > 1e-300))
        return -1.0;
    double w[2] = {sqrt(ph.lam[0]), sqrt(ph.lam[1])};
    double dt = 0.05 * 2.0 * CI_PI / fmax(w[0], w[1]);
    double A[2], B[2], cd[2], sd[2], c[2] = {1.0, 1.0}, sn[2] = {0.0, 0.0};
    for (int k = 0; k < 2; k++) {
        A[k] = ph.phi[0][k] * ph.eta0[k];
        B[k] = ph.phi[0][k] * ph.deta0[k];
        cd[k] = cos(w[k] * dt);
        sd[k] = sin(w[k] * dt);
    }
    double peak = 0.0, ta = 0.0, dua = -1.0;
    for (int n = 1; n < 100000; n++) {
        double u = qs[0], du = 0.0;
        for (int k = 0; k < 2; k++) {
            double cn = c[k] * cd[k] - sn[k] * sd[k];
            sn[k] = sn[k] * cd[k] + c[k] * sd[k];
            c[k] = cn;
            u += A[k] * c[k] + B[k] / w[k] * sn[k];
            du += -A[k] * w[k] * sn[k] + B[k] * c[k];
        }
        double tb = n * dt;
        if (-u > peak)
            peak = -u;
        if (dua < 0.0 && du >= 0.0) { /* a minimum of u0 in [ta, tb] */
            double lo = ta, hi = tb, t = ta - dua * (tb - ta) / (du - dua);
            for (int it = 0; it < 60; it++) {
                double ut, dut, ddut;
                lin_u0(&ph, w, t, &ut, &dut, &ddut);
                if (-ut > peak)
                    peak = -ut;
                if (dut >= 0.0)
                    hi = t;
                else
                    lo = t;
                double tn = t - dut / ddut;
                if (hi - lo <= 1e-14 * (1.0 + tb) || fabs(tn - t) <= 1e-15 * (1.0 + tb))
                    break;
                t = (tn > lo && tn < hi) ? tn : 0.5 * (lo + hi);
            }
        }
        if (u >= 0.0)
            break; /* lift-off: the contact is over */
        ta = tb;
        dua = du;
    }
    return peak;
}

double ci_linear_peak_load(const ci_params *p)
{
    if (p->alpha == 0.0)
        return p->v * sqrt(p->m);
    double pk = lin_peak_fast(p);
    if (pk > 0.0)
        return pk;
    ci_options o;
    ci_options_default(&o);
    o.history = 0;
    ci_result r;
    if (lin_run(p, &o, 0.0, 1, &r, NULL) != CI_OK)
        return -1.0;
    return r.peak_load_primary;
}
