/* peer_gsl.c - the peer program of `make bench` (bench/bench_peer.sh): what a
 * competent engineer would write for colimpact's first-order job with GSL
 * alone, without the service.  It shares no code with core/; it is the
 * yardstick that says whether `colimpact batch` answers at a plain
 * program's speed.
 *
 * Input, one scene a line on stdin:   m v e alpha [history]
 *   nondimensional mass, velocity, imperfection and impact-angle parameters
 *   (one bay: N = 1); history = samples of the time history to print
 *   (0 or absent: none).  Blank lines and lines starting with '#' are skipped.
 * Output, per scene one line          C_R peak_load tau_d
 *   then, when a history was asked, that many lines
 *                                      tau u0 du0 f P P1 contact
 *   every number with %.17g.  A scene that cannot be solved prints
 *   "nan nan nan" (and its reason on stderr); the exit status is then 1.
 *
 * The model, in our words.  Two unknowns of the nondimensional time tau:
 * u0, the axial displacement of the mass end (the mass arrives at speed 1:
 * u0(0) = 0, u0'(0) = -1), and f, the amplitude of the column's flexural
 * half sine (f(0) = e, f'(0) = 2 alpha).  Shortening by bending moves the
 * load-free position of the wall end to uR = u0 + (f^2 - e^2)/4.  While the
 * end presses on the wall (uR < 0) the axial load is P = uR (negative is
 * compression) and the inertia matrix [[m v^2, s alpha v^2],
 * [s alpha v^2, v^2/2]] (s = (-1)^N = -1 here) times (u0'', f'') equals
 * (-P, e/2 - (1 + P) f/2): the mass is pushed back by the load, and the load
 * lowers the flexural stiffness (buckling when -P > 1).  When uR reaches 0
 * the end lifts off: P = 0, the mass equation keeps its left-hand side with
 * 0 on the right, and the flexural one loses the wall end's acceleration
 * alpha v^2 (u0'' + (f'^2 + f f'')/2) on its left-hand side, with e/2 - f/2
 * on the right.  Re-contact when uR falls back to 0.  Both phases are 2x2
 * linear systems, solved exactly (Cramer).
 *
 * Results.  C_R is the mass velocity u0' at the first moment the end stops
 * pressing after impact: where the wall-end load P1 = P + (f^2 - e^2)/4
 * returns to zero from compression, or where P does (lift-off) if that comes
 * first.  The peak load is the largest compression -P over the response,
 * tau_d the first zero of u0' (end of the deformation phase).
 *
 * End of the response.  In free flight the momentum p = m u0' + s alpha f'
 * is constant, so W = u0 + s alpha f/m grows linearly, and
 * uR = W + f^2/4 - s alpha f/m - e^2/4 >= W - (alpha/m)^2 - e^2/4 for any f.
 * Once W passes (alpha/m)^2 + e^2/4 with p > 0 the end never comes back:
 * the run stops there (or at tau = max(200, 60 pi v sqrt(m)) if that never
 * happens).  A history samples [0, end] evenly, so a scene with a history is
 * run twice: once to find the end, once to sample.
 *
 * Numerics: GSL gsl_odeiv2 rkf45 with gsl_odeiv2_control_y_new(1e-4, 1e-4);
 * events (lift-off, re-contact, P1 = 0, u0' = 0, dP/dtau = 0 for the peak)
 * are located inside an accepted step by Illinois regula falsi, the state at
 * a trial time being one rkf45 step from the start of the accepted step; the
 * history samples are taken the same way. */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TOL       1e-4
#define MAX_STEPS 1000000L
#define MAX_HIST  100000
#define PI        3.14159265358979323846

typedef struct {
    double m, v2, e, a, s;
    int contact;
} model;

/* y = (u0, f, u0', f') */
static int rhs(double t, const double y[], double dy[], void *par)
{
    (void)t;
    const model *md = par;
    double u0 = y[0], f = y[1], df = y[3];
    double a11 = md->m * md->v2, a12 = md->s * md->a * md->v2, a21, a22, b1, b2;
    if (md->contact) {
        double P = fmin(0.0, u0 + 0.25 * (f * f - md->e * md->e));
        a21 = a12;
        a22 = 0.5 * md->v2;
        b1 = -P;
        b2 = 0.5 * md->e - 0.5 * (1.0 + P) * f;
    } else {
        a21 = (md->s - 1.0) * md->a * md->v2;
        a22 = 0.5 * md->v2 * (1.0 - md->a * f);
        b1 = 0.0;
        b2 = 0.5 * (md->e - f) + 0.5 * md->a * md->v2 * df * df;
    }
    double det = a11 * a22 - a12 * a21;
    if (!(det > 0.0))
        return GSL_EBADFUNC; /* alpha f reached 1: the model breaks down */
    dy[0] = y[2];
    dy[1] = df;
    dy[2] = (b1 * a22 - a12 * b2) / det;
    dy[3] = (a11 * b2 - a21 * b1) / det;
    return GSL_SUCCESS;
}

static double u_rest(const model *md, const double y[])
{
    return y[0] + 0.25 * (y[1] * y[1] - md->e * md->e);
}

/* The event functions: each fires where it goes from < 0 to >= 0. */
enum { EV_SWITCH, EV_P1, EV_DU0, EV_PEAK, EV_N };

static double event_value(const model *md, int k, const double y[])
{
    double uR = u_rest(md, y);
    switch (k) {
    case EV_SWITCH: /* lift-off in contact, re-contact in flight */
        return md->contact ? uR : -uR;
    case EV_P1:
        return md->contact ? fmin(0.0, uR) + 0.25 * (y[1] * y[1] - md->e * md->e) : -1.0;
    case EV_DU0:
        return y[2];
    default: /* dP/dtau from < 0 to >= 0: a compression maximum */
        return md->contact ? y[2] + 0.5 * y[1] * y[3] : -1.0;
    }
}

typedef struct {
    model md;
    gsl_odeiv2_system sys;
    gsl_odeiv2_step *step, *probe;
    gsl_odeiv2_control *ctl;
    gsl_odeiv2_evolve *ev;
} solver;

/* y at time t of the accepted step that starts at (t0, y0). */
static int state_at(solver *sv, double t0, const double y0[4], double t, double y[4])
{
    double yerr[4];
    memcpy(y, y0, 4 * sizeof y[0]);
    if (t <= t0)
        return GSL_SUCCESS;
    gsl_odeiv2_step_reset(sv->probe);
    return gsl_odeiv2_step_apply(sv->probe, t0, t - t0, y, yerr, NULL, NULL, &sv->sys);
}

/* The time in (ta, tb] where event k crosses (ga < 0 <= gb); the state there
   in y.  Illinois regula falsi; the result is on the g >= 0 side. */
static double locate(solver *sv, int k, double t0, const double y0[4], double ta, double ga,
                     double tb, double gb, double y[4])
{
    int side = 0;
    for (int it = 0; it < 100 && tb - ta > 1e-13 * (1.0 + fabs(tb)); it++) {
        double tc = (ta * gb - tb * ga) / (gb - ga);
        if (!(tc > ta && tc < tb))
            tc = 0.5 * (ta + tb);
        state_at(sv, t0, y0, tc, y);
        double gc = event_value(&sv->md, k, y);
        if (gc < 0.0) {
            ta = tc;
            ga = gc;
            if (side == -1)
                gb *= 0.5;
            side = -1;
        } else {
            tb = tc;
            gb = gc;
            if (side == 1)
                ga *= 0.5;
            side = 1;
        }
    }
    state_at(sv, t0, y0, tb, y);
    return tb;
}

typedef struct {
    double cr, peak, tau_d, tau_end;
} answer;

static void print_sample(const model *md, double tau, const double y[4])
{
    double P = 0.0, P1 = 0.0;
    if (md->contact) {
        P = fmin(0.0, u_rest(md, y));
        P1 = P + 0.25 * (y[1] * y[1] - md->e * md->e);
    }
    printf("%.17g %.17g %.17g %.17g %.17g %.17g %d\n", tau, y[0], y[2], y[1], P, P1, md->contact);
}

/* One run from impact to the end; with n_hist > 0, prints n_hist samples
   evenly over [0, hist_end].  0, or -1 when the solve fails. */
static int run(solver *sv, int n_hist, double hist_end, answer *ans)
{
    model *md = &sv->md;
    const double m = md->m, v = sqrt(md->v2), a = md->a, s = md->s, e = md->e;
    const double cap = fmax(200.0, 60.0 * PI * v * sqrt(m));
    double y[4] = {0.0, e, -1.0, 2.0 * a}, t = 0.0, h = 1e-3 * v * fmin(1.0, sqrt(m));
    double stop = cap, dt = n_hist > 1 ? hist_end / (n_hist - 1) : 0.0;
    int cr_found = 0, du0_found = 0, k_hist = 0;

    md->contact = 1;
    gsl_odeiv2_step_reset(sv->step);
    gsl_odeiv2_evolve_reset(sv->ev);
    ans->peak = 0.0;
    ans->tau_d = NAN;
    for (long n = 0; t < stop; n++) {
        double y0[4], t0 = t, g0[EV_N], g1[EV_N];
        memcpy(y0, y, sizeof y);
        if (n >= MAX_STEPS || gsl_odeiv2_evolve_apply(sv->ev, sv->ctl, sv->step, &sv->sys, &t, stop,
                                                      &h, y) != GSL_SUCCESS)
            return -1;
        for (int k = 0; k < EV_N; k++) {
            g0[k] = event_value(md, k, y0);
            g1[k] = event_value(md, k, y);
        }
        /* A phase switch ends the step there. */
        int sw = g0[EV_SWITCH] < 0.0 && g1[EV_SWITCH] >= 0.0;
        if (sw) {
            t = locate(sv, EV_SWITCH, t0, y0, t0, g0[EV_SWITCH], t, g1[EV_SWITCH], y);
            for (int k = 0; k < EV_N; k++)
                g1[k] = event_value(md, k, y);
        }
        /* Events inside [t0, t], in time order (P1 before a lift-off wins). */
        double ye[4];
        if (!cr_found && g0[EV_P1] < 0.0 && g1[EV_P1] >= 0.0) {
            locate(sv, EV_P1, t0, y0, t0, g0[EV_P1], t, g1[EV_P1], ye);
            ans->cr = ye[2];
            cr_found = 1;
        }
        if (!du0_found && g0[EV_DU0] < 0.0 && g1[EV_DU0] >= 0.0) {
            ans->tau_d = locate(sv, EV_DU0, t0, y0, t0, g0[EV_DU0], t, g1[EV_DU0], ye);
            du0_found = 1;
        }
        if (g0[EV_PEAK] < 0.0 && g1[EV_PEAK] >= 0.0) {
            locate(sv, EV_PEAK, t0, y0, t0, g0[EV_PEAK], t, g1[EV_PEAK], ye);
            ans->peak = fmax(ans->peak, -fmin(0.0, u_rest(md, ye)));
        }
        if (md->contact)
            ans->peak = fmax(ans->peak, -fmin(0.0, u_rest(md, y)));
        /* History samples in (t0, t]; the first at tau = 0. */
        while (k_hist < n_hist) {
            double ts = k_hist == n_hist - 1 ? hist_end : k_hist * dt;
            if (ts > t)
                break;
            state_at(sv, t0, y0, ts, ye);
            print_sample(md, ts, ye);
            k_hist++;
        }
        if (sw) {
            if (md->contact && !cr_found) {
                ans->cr = y[2]; /* P reached zero before P1 */
                cr_found = 1;
            }
            md->contact = !md->contact;
            gsl_odeiv2_step_reset(sv->step);
            gsl_odeiv2_evolve_reset(sv->ev);
            stop = cap;
            if (!md->contact) { /* the bound of the header comment */
                double p = m * y[2] + s * a * y[3];
                double need = a * a / (m * m) + 0.25 * e * e - (y[0] + s * a * y[1] / m);
                if (p > 0.0)
                    stop = fmin(cap, t + fmax(need, 0.0) * m / p);
            }
        }
    }
    if (!cr_found)
        ans->cr = y[2];       /* never left the wall up to the cap */
    while (k_hist < n_hist) { /* samples lost to rounding at the very end */
        print_sample(md, k_hist == n_hist - 1 ? hist_end : k_hist * dt, y);
        k_hist++;
    }
    ans->tau_end = t;
    return 0;
}

int main(void)
{
    gsl_set_error_handler_off();
    solver sv;
    memset(&sv, 0, sizeof sv);
    sv.sys = (gsl_odeiv2_system){rhs, NULL, 4, &sv.md};
    sv.step = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rkf45, 4);
    sv.probe = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rkf45, 4);
    sv.ctl = gsl_odeiv2_control_y_new(TOL, TOL);
    sv.ev = gsl_odeiv2_evolve_alloc(4);
    if (!sv.step || !sv.probe || !sv.ctl || !sv.ev) {
        fprintf(stderr, "peer_gsl: out of memory\n");
        return 1;
    }
    char line[512];
    int rc = 0;
    long lineno = 0;
    while (fgets(line, sizeof line, stdin)) {
        lineno++;
        char *p = line + strspn(line, " \t\r\n");
        if (*p == '\0' || *p == '#')
            continue;
        double m, v, e, a;
        int n_hist = 0;
        int got = sscanf(p, "%lf %lf %lf %lf %d", &m, &v, &e, &a, &n_hist);
        answer ans;
        const char *why = NULL;
        if (got < 4)
            why = "expected: m v e alpha [history]";
        else if (!(m > 0.0 && v > 0.0 && e >= 0.0 && 2.0 * a * a < m && fabs(a) < 1.0))
            why = "need m > 0, v > 0, e >= 0, |alpha| < 1, 2 alpha^2 < m";
        else if (n_hist < 0 || n_hist == 1 || n_hist > MAX_HIST)
            why = "history must be 0 or in [2, 100000]";
        if (!why) {
            sv.md = (model){m, v * v, e, a, -1.0, 1};
            if (run(&sv, 0, 0.0, &ans) != 0)
                why = "the integration failed (alpha f reached 1, or too many steps)";
        }
        if (why) {
            fprintf(stderr, "peer_gsl: line %ld: %s\n", lineno, why);
            printf("nan nan nan\n");
            rc = 1;
            continue;
        }
        printf("%.17g %.17g %.17g\n", ans.cr, ans.peak, ans.tau_d);
        if (n_hist > 0) {
            answer again;
            if (run(&sv, n_hist, ans.tau_end, &again) != 0) { /* cannot differ: same steps */
                fprintf(stderr, "peer_gsl: line %ld: the sampling run failed\n", lineno);
                rc = 1;
            }
        }
    }
    gsl_odeiv2_evolve_free(sv.ev);
    gsl_odeiv2_control_free(sv.ctl);
    gsl_odeiv2_step_free(sv.probe);
    gsl_odeiv2_step_free(sv.step);
    return rc;
}
