/* sv_oracle.c - see sv_oracle.h.
 *
 * Derivation.  With F = A * compression and u the velocity (away from the
 * wall > 0), the Riemann invariants a = F + Z u (carried at +c, toward the
 * mass) and b = F - Z u (at -c, toward the wall) are constant along their
 * characteristics; initially a = -Z v0, b = Z v0.
 *   Wall end in contact (u = 0):  F = b_in, a_out = b_in.
 *   Mass end:  M u' = F = a_in - Z u, i.e. u' + u/T = a_in/M with T = M/Z,
 *              and b_out = a_in - 2 Z u.
 * With tau = L/c, the wall force on [2k tau, 2(k+1) tau) is a signal
 * F_k(s) = p_k + Q_k(s) e^{-s/T} (s = t - 2k tau); it reaches the mass as
 * a_in on [(2k+1) tau, (2k+3) tau) with the same local s, where
 *   u = p_k/Z + R_k(s) e^{-s/T},  R_k = u_start - p_k/Z + int_0^s Q_k/M,
 * and the reflection b_out = -p_k + (Q_k - 2 Z R_k) e^{-s/T} is F_{k+1}.
 * F_0 = Z v0; F_1 = Z v0 (4 e^{-s/T} - 1).  M = 0: u = a_in/Z, b_out = -a_in. */
#include "sv_oracle.h"

#include <math.h>
#include <stdlib.h>

#define SV_NCOEF (SV_MAX_PIECES + 2)

typedef struct {
    double p;           /* constant part */
    int deg;            /* degree of Q, -1 when Q = 0 */
    double q[SV_NCOEF]; /* Q(s) = sum q[j] s^j */
} sv_piece;

typedef struct {
    double alpha; /* u = alpha + R(s) e^{-s/T} */
    int deg;
    double r[SV_NCOEF];
} sv_mpiece;

struct sv_solution {
    sv_rod rod;
    double tau, T;
    int n; /* wall pieces 0..n-1 computed (n-2 holds tc) */
    sv_piece w[SV_MAX_PIECES + 2];
    sv_mpiece m[SV_MAX_PIECES + 1];
    double tc, u_mass, impulse, momentum, energy;
};

static double pexp(double T, int deg, const double *q, double s)
{
    if (deg < 0)
        return 0.0;
    double v = q[deg];
    for (int j = deg - 1; j >= 0; j--)
        v = v * s + q[j];
    return v * exp(-s / T);
}

static double piece_eval(const sv_solution *S, int k, double s)
{
    return S->w[k].p + pexp(S->T, S->w[k].deg, S->w[k].q, s);
}

/* a leaving the wall at time t (t < tc), initial data for t < 0. */
static double a_wall(const sv_solution *S, double t)
{
    if (t < 0)
        return -S->rod.Z * S->rod.v0;
    int k = (int)floor(t / (2 * S->tau));
    if (k > S->n - 1)
        k = S->n - 1;
    return piece_eval(S, k, t - 2 * k * S->tau);
}

/* b leaving the mass at time t (t < tc + tau). */
static double b_mass(const sv_solution *S, double t)
{
    if (t < S->tau)
        return S->rod.Z * S->rod.v0;
    int k = (int)floor((t - S->tau) / (2 * S->tau));
    if (k > S->n - 2)
        k = S->n - 2;
    return piece_eval(S, k + 1, t - (2 * k + 1) * S->tau);
}

static double u_mass_at(const sv_solution *S, double t)
{
    if (t < S->tau)
        return -S->rod.v0;
    int k = (int)floor((t - S->tau) / (2 * S->tau));
    if (k > S->n - 2)
        k = S->n - 2;
    const sv_mpiece *m = &S->m[k];
    return m->alpha + pexp(S->T, m->deg, m->r, t - (2 * k + 1) * S->tau);
}

enum { F_WALL, F_MOM, F_ENERGY, F_GAP };

static double integrand(const sv_solution *S, int mode, double t)
{
    switch (mode) {
    case F_WALL:
        return a_wall(S, t); /* = wall force for 0 <= t < tc */
    case F_MOM:
        return 0.5 * (a_wall(S, t) - b_mass(S, t));
    case F_ENERGY: {
        double a = a_wall(S, t), b = b_mass(S, t);
        return (a * a + b * b) / (4 * S->rod.Z);
    }
    default:
        return -b_mass(S, t - S->tau) / S->rod.Z;
    }
}

static void gl_nodes(int n, double *x, double *wt)
{
    for (int i = 0; i < n; i++) {
        double z = cos(3.14159265358979323846 * (i + 0.75) / (n + 0.5)), pp = 1;
        for (int it = 0; it < 100; it++) {
            double p1 = 1, p2 = 0;
            for (int j = 1; j <= n; j++) {
                double p3 = p2;
                p2 = p1;
                p1 = ((2 * j - 1) * z * p2 - (j - 1) * p3) / j;
            }
            pp = n * (z * p1 - p2) / (z * z - 1);
            double dz = p1 / pp;
            z -= dz;
            if (fabs(dz) < 1e-16)
                break;
        }
        x[i] = z;
        wt[i] = 2 / ((1 - z * z) * pp * pp);
    }
}

/* int_t0^t1 of the integrand: breakpoints at multiples of tau, 20-point
 * Gauss-Legendre on chunks no longer than min(tau, T)/4. */
static double integrate(const sv_solution *S, int mode, double t0, double t1)
{
    enum { NG = 20 };
    double x[NG], wt[NG];
    gl_nodes(NG, x, wt);
    /* chunks graded from each breakpoint (where e^{-s/T} starts afresh):
     * widths min(tau, T)/8, growing by 1.25, at most tau/8. */
    double tau = S->tau, sum = 0;
    double h0 = 0.125 * (S->T > 0 && S->T < tau ? S->T : tau), hcap = 0.125 * tau;
    double a = t0;
    while (a < t1) {
        double b = (floor(a / tau + 1e-12) + 1) * tau;
        if (b <= a)
            b += tau;
        if (b > t1)
            b = t1;
        double lo = a, h = h0;
        while (lo < b) {
            double hi = lo + h > b ? b : lo + h, mid = 0.5 * (lo + hi), hh = 0.5 * (hi - lo);
            for (int i = 0; i < NG; i++)
                sum += hh * wt[i] * integrand(S, mode, mid + hh * x[i]);
            lo = hi;
            h = h * 1.25 > hcap ? hcap : h * 1.25;
        }
        a = b;
    }
    return sum;
}

/* Mass piece k from wall piece k (input a_in), producing wall piece k+1. */
static void reflect(sv_solution *S, int k, double u_start)
{
    const sv_piece *g = &S->w[k];
    sv_mpiece *m = &S->m[k];
    sv_piece *o = &S->w[k + 1];
    double Z = S->rod.Z, M = S->rod.M;
    o->p = -g->p;
    m->alpha = g->p / Z;
    if (M == 0) { /* u = a_in/Z, b_out = -a_in; Q stays 0 */
        m->deg = -1;
        o->deg = -1;
        return;
    }
    m->deg = g->deg + 1;
    m->r[0] = u_start - m->alpha;
    for (int j = 0; j <= g->deg; j++)
        m->r[j + 1] = g->q[j] / ((j + 1) * M);
    o->deg = m->deg;
    for (int j = 0; j <= o->deg; j++)
        o->q[j] = (j <= g->deg ? g->q[j] : 0.0) - 2 * Z * m->r[j];
}

/* First s in (0, 2 tau] where piece k reaches zero, or -1. */
static double first_zero(const sv_solution *S, int k)
{
    enum { NS = 4096 };
    double len = 2 * S->tau, prev = 0;
    if (piece_eval(S, k, 0) <= 0)
        return 0;
    for (int i = 1; i <= NS; i++) {
        double s = len * i / NS;
        if (piece_eval(S, k, s) <= 0) {
            double lo = prev, hi = s;
            for (int it = 0; it < 200; it++) {
                double mid = 0.5 * (lo + hi);
                if (mid <= lo || mid >= hi)
                    break;
                if (piece_eval(S, k, mid) > 0)
                    lo = mid;
                else
                    hi = mid;
            }
            return fabs(piece_eval(S, k, lo)) < fabs(piece_eval(S, k, hi)) ? lo : hi;
        }
        prev = s;
    }
    return -1;
}

sv_solution *sv_solve(const sv_rod *r)
{
    if (!r || !(r->L > 0) || !(r->c > 0) || !(r->Z > 0) || !(r->A > 0) || !(r->v0 > 0) ||
        !(r->M >= 0) || !isfinite(r->L + r->c + r->Z + r->A + r->M + r->v0))
        return NULL;
    sv_solution *S = calloc(1, sizeof *S);
    if (!S)
        return NULL;
    S->rod = *r;
    S->tau = r->L / r->c;
    S->T = r->M / r->Z;
    S->w[0].p = r->Z * r->v0;
    S->w[0].deg = -1;
    double u = -r->v0;
    S->tc = -1;
    for (int k = 0; k < SV_MAX_PIECES; k++) {
        double s0 = k == 0 ? -1 : first_zero(S, k);
        reflect(S, k, u);
        S->n = k + 2;
        const sv_mpiece *m = &S->m[k];
        u = m->alpha + pexp(S->T, m->deg, m->r, 2 * S->tau);
        if (s0 >= 0) {
            S->tc = 2 * k * S->tau + s0;
            break;
        }
    }
    if (S->tc < 0) {
        free(S);
        return NULL;
    }
    double tc = S->tc, tau = S->tau;
    S->u_mass = u_mass_at(S, tc);
    S->impulse = integrate(S, F_WALL, 0, tc);
    S->momentum = r->M * S->u_mass + integrate(S, F_MOM, tc - tau, tc);
    S->energy = 0.5 * r->M * S->u_mass * S->u_mass + integrate(S, F_ENERGY, tc - tau, tc);
    return S;
}

void sv_free(sv_solution *s)
{
    free(s);
}

double sv_sol_wall_force(const sv_solution *s, double t)
{
    if (!(t >= 0) || t >= s->tc)
        return 0.0;
    return a_wall(s, t);
}

double sv_sol_contact_time(const sv_solution *s)
{
    return s->tc;
}
double sv_sol_mass_velocity(const sv_solution *s)
{
    return s->u_mass;
}
double sv_sol_cm_velocity(const sv_solution *s)
{
    return s->momentum / (s->rod.M + s->rod.Z * s->tau);
}
double sv_sol_impulse(const sv_solution *s)
{
    return s->impulse;
}
double sv_sol_momentum(const sv_solution *s)
{
    return s->momentum;
}
double sv_sol_energy(const sv_solution *s)
{
    return s->energy;
}

double sv_sol_end_gap(const sv_solution *s, double t)
{
    if (t <= s->tc)
        return 0.0;
    if (t > s->tc + 2 * s->tau)
        t = s->tc + 2 * s->tau;
    return integrate(s, F_GAP, s->tc, t);
}

double sv_sol_recontact_time(const sv_solution *s)
{
    enum { NS = 2000 };
    double t0 = s->tc, h = 2 * s->tau / NS, g = 0, prev = t0;
    for (int k = 1; k <= NS; k++) {
        double t = t0 + k * h, gn = g + integrate(s, F_GAP, prev, t);
        if (gn <= 0 && k > 1) {
            double lo = prev, hi = t;
            for (int it = 0; it < 200; it++) {
                double mid = 0.5 * (lo + hi);
                if (mid <= lo || mid >= hi)
                    break;
                if (g + integrate(s, F_GAP, prev, mid) > 0)
                    lo = mid;
                else
                    hi = mid;
            }
            return 0.5 * (lo + hi);
        }
        g = gn;
        prev = t;
    }
    return -1;
}

double sv_wall_stress(const sv_rod *r, double t)
{
    sv_solution *s = sv_solve(r);
    if (!s)
        return NAN;
    double v = sv_sol_wall_force(s, t) / r->A;
    sv_free(s);
    return v;
}

double sv_contact_time(const sv_rod *r)
{
    sv_solution *s = sv_solve(r);
    if (!s)
        return NAN;
    double v = s->tc;
    sv_free(s);
    return v;
}

double sv_rebound_velocity(const sv_rod *r)
{
    sv_solution *s = sv_solve(r);
    if (!s)
        return NAN;
    double v = s->u_mass;
    sv_free(s);
    return v;
}

/* ---- The whole unilateral history: separations and re-contacts. ----
 * Signals as lists of pieces [t0, t1): p + Q(t - t0) e^{-(t - t0)/T}.
 * A(t): a leaving the wall at t; B(t): b leaving the mass at t (initial
 * states as pieces on [-tau, 0)).  The mass maps A(t - tau) to B(t) as
 * above; the wall maps B(t - tau) to A(t): A = b_in in contact (force b_in),
 * A = -b_in when free (end velocity -b_in/Z, gap = its integral).  Contact
 * ends where b_in reaches 0, starts again where the gap closes; those
 * instants split pieces (Taylor shift of Q), and the splits propagate. */

#define SVF_MAXDEG 320

typedef struct {
    double t0, t1, p;
    int deg;
    double q[SVF_MAXDEG + 1];
} svf_piece;

typedef struct {
    svf_piece *v;
    int n, cap;
} svf_list;

struct sv_full {
    sv_rod rod;
    double tau, T, t_end;
    svf_list A, B, F; /* F: wall force pieces (contact only) */
    int nc;
    double on[SV_MAX_CONTACTS], off[SV_MAX_CONTACTS];
    double u_mass, impulse, momentum, energy;
    int ok;
};

static int svf_push(svf_list *l, const svf_piece *pc)
{
    if (l->n == l->cap) {
        int cap = l->cap ? 2 * l->cap : 64;
        svf_piece *v = realloc(l->v, (size_t)cap * sizeof *v);
        if (!v)
            return -1;
        l->v = v;
        l->cap = cap;
    }
    l->v[l->n++] = *pc;
    return 0;
}

static double svf_eval(double T, const svf_piece *pc, double t)
{
    return pc->p + pexp(T, pc->deg, pc->q, t - pc->t0);
}

/* the piece of l holding t (last one at or before t). */
static const svf_piece *svf_find(const svf_list *l, double t)
{
    int lo = 0, hi = l->n - 1;
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        if (l->v[mid].t0 <= t)
            lo = mid;
        else
            hi = mid - 1;
    }
    return &l->v[lo];
}

/* Remainder of pc from local time s on, re-based at t0 + s. */
static void svf_shift(double T, const svf_piece *pc, double s, svf_piece *out)
{
    *out = *pc;
    out->t0 = pc->t0 + s;
    if (pc->deg < 0)
        return;
    /* Q(s + x) by repeated synthetic division, then times e^{-s/T} */
    for (int i = 0; i <= pc->deg; i++)
        for (int j = pc->deg - 1; j >= i; j--)
            out->q[j] += s * out->q[j + 1];
    double e = exp(-s / T);
    for (int j = 0; j <= pc->deg; j++)
        out->q[j] *= e;
}

/* int_0^s (Q(x) e^{-x/T}) dx = H(0) - H(s) e^{-s/T}, H = T sum_k T^k Q^(k). */
static double svf_int_exp(double T, const svf_piece *pc, double s)
{
    if (pc->deg < 0)
        return 0.0;
    double h[SVF_MAXDEG + 1];
    for (int j = 0; j <= pc->deg; j++)
        h[j] = 0;
    /* H = T Q + T H'  -> from the top degree down */
    for (int j = pc->deg; j >= 0; j--)
        h[j] = T * (pc->q[j] + (j < pc->deg ? (j + 1) * h[j + 1] : 0.0));
    return h[0] - pexp(T, pc->deg, h, s);
}

static double svf_gap(const sv_full *S, const svf_piece *b, double g0, double s)
{
    return g0 - (b->p * s + svf_int_exp(S->T, b, s)) / S->rod.Z;
}

/* first s in (0, len] with f(s) <= 0 by sampling + bisection; -1 if none.
 * kind 0: the force b_in; kind 1: the gap from g0. */
static double svf_root(const sv_full *S, const svf_piece *b, int kind, double g0, double len)
{
    enum { NS = 1024 };
    double prev = 0;
    for (int i = 1; i <= NS; i++) {
        double s = len * i / NS;
        double f = kind ? svf_gap(S, b, g0, s) : svf_eval(S->T, b, b->t0 + s);
        if (f <= 0) {
            double lo = prev, hi = s;
            for (int it = 0; it < 200; it++) {
                double mid = 0.5 * (lo + hi);
                if (mid <= lo || mid >= hi)
                    break;
                double fm = kind ? svf_gap(S, b, g0, mid) : svf_eval(S->T, b, b->t0 + mid);
                if (fm > 0)
                    lo = mid;
                else
                    hi = mid;
            }
            return hi;
        }
        prev = s;
    }
    return -1;
}

void sv_full_free(sv_full *S)
{
    if (!S)
        return;
    free(S->A.v);
    free(S->B.v);
    free(S->F.v);
    free(S);
}

/* the piece of l holding t from the left (last one starting before t). */
static const svf_piece *svf_find_left(const svf_list *l, double t)
{
    const svf_piece *pc = svf_find(l, t);
    return pc > l->v && pc->t0 >= t ? pc - 1 : pc;
}

static double svf_a(const sv_full *S, double t)
{
    return svf_eval(S->T, svf_find(&S->A, t), t);
}
static double svf_b(const sv_full *S, double t)
{
    return svf_eval(S->T, svf_find(&S->B, t), t);
}

enum { G_MOM, G_ENERGY };

/* int over [t0, t1] of the rod integrands, Gauss-Legendre on chunks graded
 * from each piece start of A and B. */
static double svf_integrate(const sv_full *S, int mode, double t0, double t1)
{
    enum { NG = 20 };
    double x[NG], wt[NG];
    gl_nodes(NG, x, wt);
    double tau = S->tau, sum = 0, h0 = 0.125 * (S->T > 0 && S->T < tau ? S->T : tau);
    double hcap = 0.125 * tau, a = t0;
    while (a < t1) {
        /* next breakpoint of either list after a */
        double b = t1;
        const svf_piece *pa = svf_find(&S->A, a), *pb = svf_find(&S->B, a);
        if (pa - S->A.v + 1 < S->A.n && pa[1].t0 < b)
            b = pa[1].t0;
        if (pb - S->B.v + 1 < S->B.n && pb[1].t0 < b)
            b = pb[1].t0;
        if (b <= a)
            b = t1;
        double lo = a, h = h0;
        while (lo < b) {
            double hi = lo + h > b ? b : lo + h, mid = 0.5 * (lo + hi), hh = 0.5 * (hi - lo);
            for (int i = 0; i < NG; i++) {
                double t = mid + hh * x[i], va = svf_a(S, t), vb = svf_b(S, t);
                sum += hh * wt[i] *
                       (mode == G_MOM ? 0.5 * (va - vb) : (va * va + vb * vb) / (4 * S->rod.Z));
            }
            lo = hi;
            h = h * 1.25 > hcap ? hcap : h * 1.25;
        }
        a = b;
    }
    return sum;
}

sv_full *sv_solve_full(const sv_rod *r, double horizon)
{
    if (!r || !(r->L > 0) || !(r->c > 0) || !(r->Z > 0) || !(r->A > 0) || !(r->v0 > 0) ||
        !(r->M >= 0) || !isfinite(r->L + r->c + r->Z + r->A + r->M + r->v0))
        return NULL;
    sv_full *S = calloc(1, sizeof *S);
    if (!S)
        return NULL;
    S->rod = *r;
    S->tau = r->L / r->c;
    S->T = r->M / r->Z;
    double tau = S->tau, T = S->T, Z = r->Z, M = r->M;
    if (!(horizon > 0))
        horizon = 40 * tau;
    svf_piece pc = {0};
    pc.t0 = -tau;
    pc.t1 = 0;
    pc.deg = -1;
    pc.p = -Z * r->v0;
    int err = svf_push(&S->A, &pc);
    pc.p = Z * r->v0;
    err |= svf_push(&S->B, &pc);
    double u = -r->v0, gap = 0, last_off = -1;
    int contact = 1, ia = 0, ib = 0,
        rounds = 0; /* next A piece for the mass, B piece for the wall */
    S->nc = 1;
    S->on[0] = 0;
    while (!err) {
        /* the mass: every A piece not yet reflected */
        for (; ia < S->A.n && !err; ia++) {
            svf_piece g = S->A.v[ia], o = {0};
            double len = g.t1 - g.t0, alpha = g.p / Z;
            o.t0 = g.t0 + tau;
            o.t1 = g.t1 + tau;
            o.p = -g.p;
            if (M == 0) {
                o.deg = -1;
                u = g.p / Z;
            } else {
                double rr[SVF_MAXDEG + 2];
                int deg = g.deg + 1;
                if (deg > SVF_MAXDEG) {
                    err = 1;
                    break;
                }
                rr[0] = u - alpha;
                for (int j = 0; j <= g.deg; j++)
                    rr[j + 1] = g.q[j] / ((j + 1) * M);
                o.deg = deg;
                for (int j = 0; j <= deg; j++)
                    o.q[j] = (j <= g.deg ? g.q[j] : 0.0) - 2 * Z * rr[j];
                u = alpha + pexp(T, deg, rr, len);
            }
            err |= svf_push(&S->B, &o);
        }
        if (err)
            break;
        /* the wall: every B piece not yet met, at wall times t0 + tau */
        int stop = 0;
        for (; ib < S->B.n && !err; ib++) {
            svf_piece b = S->B.v[ib];
            b.t0 += tau;
            b.t1 += tau;
            if (b.t1 <= 0)
                continue; /* before the impact */
            if (!contact && last_off >= 0 && b.t0 >= last_off + horizon) {
                stop = 1;
                break;
            }
            while (!err) {
                double len = b.t1 - b.t0, s;
                svf_piece o = b;
                if (contact) {
                    s = svf_root(S, &b, 0, 0, len);
                    if (svf_eval(T, &b, b.t0) <= 0)
                        s = 0;
                } else {
                    s = svf_root(S, &b, 1, gap, len);
                    if (s >= 0 && s < len && svf_eval(T, &b, b.t0 + s) <= 0)
                        s = -1; /* grazing, not an impact: ignore */
                }
                if (s < 0 || s >= len) { /* the whole piece in this state */
                    if (!contact) {
                        gap = svf_gap(S, &b, gap, len);
                        for (int j = 0; j <= o.deg; j++)
                            o.q[j] = -o.q[j];
                        o.p = -o.p;
                    } else
                        err |= svf_push(&S->F, &o);
                    err |= svf_push(&S->A, &o);
                    break;
                }
                o.t1 = b.t0 + s;
                if (s > 0) {
                    if (!contact) {
                        for (int j = 0; j <= o.deg; j++)
                            o.q[j] = -o.q[j];
                        o.p = -o.p;
                    } else
                        err |= svf_push(&S->F, &o);
                    err |= svf_push(&S->A, &o);
                }
                if (contact) {
                    S->off[S->nc - 1] = last_off = b.t0 + s;
                    gap = 0;
                } else {
                    if (S->nc == SV_MAX_CONTACTS) {
                        err = 1;
                        break;
                    }
                    S->on[S->nc++] = b.t0 + s;
                }
                contact = !contact;
                svf_piece rest;
                svf_shift(T, &b, s, &rest);
                b = rest;
            }
        }
        if (stop || err)
            break;
        if (++rounds > 20000)
            err = 1;
    }
    if (err || contact) {
        sv_full_free(S);
        return NULL;
    }
    /* the state at the last separation (momentum and energy are conserved
     * from then on; the high-degree pieces of the long free flight are not
     * needed); u from b_out = a_in - 2 Z u, left limits of both. */
    S->t_end = last_off;
    double te = S->t_end;
    {
        const svf_piece *pa = svf_find_left(&S->A, te - tau), *pb = svf_find_left(&S->B, te);
        S->u_mass = (svf_eval(T, pa, te - tau) - svf_eval(T, pb, te)) / (2 * Z);
    }
    S->momentum = M * S->u_mass + svf_integrate(S, G_MOM, te - tau, te);
    S->energy = 0.5 * M * S->u_mass * S->u_mass + svf_integrate(S, G_ENERGY, te - tau, te);
    S->ok = 1;
    for (int k = 0; k < S->F.n; k++) {
        const svf_piece *f = &S->F.v[k];
        double len = f->t1 - f->t0;
        S->impulse += f->p * len + svf_int_exp(T, f, len);
    }
    return S;
}

double sv_full_wall_force(const sv_full *S, double t)
{
    if (!(t >= 0) || S->F.n == 0 || t >= S->F.v[S->F.n - 1].t1)
        return 0.0;
    const svf_piece *f = svf_find(&S->F, t);
    if (t < f->t0 || t >= f->t1)
        return 0.0;
    return svf_eval(S->T, f, t);
}

int sv_full_contacts(const sv_full *S, double *on, double *off, int max)
{
    for (int k = 0; k < S->nc && k < max; k++) {
        on[k] = S->on[k];
        off[k] = S->off[k];
    }
    return S->nc;
}

double sv_full_impulse(const sv_full *S)
{
    return S->impulse;
}
double sv_full_momentum(const sv_full *S)
{
    return S->momentum;
}
double sv_full_energy(const sv_full *S)
{
    return S->energy;
}
double sv_full_end_time(const sv_full *S)
{
    return S->t_end;
}
double sv_full_mass_velocity(const sv_full *S)
{
    return S->u_mass;
}
double sv_full_cm_velocity(const sv_full *S)
{
    return S->momentum / (S->rod.M + S->rod.Z * S->tau);
}
