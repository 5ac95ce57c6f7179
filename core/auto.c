/* auto.c - measured error bounds and the `auto` model choice (auto.h).
 *
 * Where the constants come from (e = 0.01 unless said; C_R_FE at 16 el/bay,
 * first-order by the adaptive integrator at 1e-10; the tables are in the
 * issue notes and docs/failure_map.md):
 *  - axial inertia and the O(eps_E) terms the first-order model drops: over
 *    m in {1, 6, 15, 100}, v in {0.3, 1, 3, 10}, eps_E in {1e-4, 1e-3, 5e-3}
 *    (docs/failure_map.md part a, finite elements at 64 el/bay, less their
 *    own 32-vs-64 uncertainty), |cr_liftoff - C_R_FE| <= 0.04 w^2 +
 *    1.0/transits^2 + 0.7 eps_E at all 60 points where a bound is claimed
 *    (alpha 0 and 0.05), worst 0.76 of it (m = 6, v = 10, eps_E = 1e-3); the
 *    eps_E term carries heavy masses at small w (m = 100, v = 0.3, eps_E =
 *    5e-3: 0.0012);
 *  - linear against first-order, alpha = 0: |dC_R| <= 0.76 e^2/(1 - P)^2
 *    over e in [0.001, 0.5], m in [0.01, 1000], v in [0.03, 30] below the
 *    Euler line (K = 1 here);
 *  - first-order at alpha != 0 (eps_E = 1e-4, alpha in {0.01 .. 0.1}): the
 *    difference follows alpha f_max (f_max the largest |f| before the C_R
 *    moment) up to alpha f_max = 0.1 (0.0116 at 0.09, m = 3) and 2 alpha^2/m
 *    for light masses (0.0037 at m = 1, alpha = 0.05); beyond alpha f_max =
 *    0.15 it can be off by 0.14 to 1.5 (m = 100, v = 0.3, alpha = 0.05;
 *    m = 6 and 15, v = 1, alpha = 0.1), so no bound is claimed there;
 *  - finite element mesh: |C_R(n) - C_R(inf)| n^2 <= 0.2 for m >= 6 at
 *    eps_E <= 1e-3, n = 4..16, but up to 0.48 for m = 1 (eps_E = 1e-3), 0.39
 *    at eps_E = 5e-3 (m = 6) and 2.4 for m = 1 at 5e-3, whose C_R at the
 *    sustained lift-off jumps with the mesh: K = 0.25 only sets the first
 *    mesh, the refinement below measures rather than trusts it. */
#include "auto.h"
#include "fo_limit.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#define AX_W2    0.04
#define AX_TRANS 1.0
#define AX_EPS   0.7
#define LIN_K    1.0
#define FO_NUM   2.0 /* explicit/paper: measured worst 1.75 x tolerance (23 scenes) */
/* rk4 with damping, its integration error alone against adaptive at 1e-11
   (1e-13 to confirm): measured worst 11.8 x tolerance over 2700 damped
   scenes (m 0.1-1000, v 0.03-30, |e| 0.001-0.5, alpha up to 0.1, zeta up
   to 3, tolerance 1e-8-1e-3; the same scene undamped: 12 x), leaving out
   C_R taken at another moment (a grazing return of P1 to zero). */
#define FO_NUM_RK4_DAMPED 15.0
#define FO_ALPHA2         2.0
#define FO_AF             0.15
#define FO_AF_MAX         0.1
#define FE_MESH_K         0.25

double auto_axial_bound(const ci_params *p)
{
    if (!(p->eps_E > 0.0))
        return -1.0;
    double se = sqrt(p->eps_E);
    double w = p->N * CI_PI * p->v * se, tr = sqrt(p->m) / (p->N * se);
    return AX_W2 * w * w + AX_TRANS / (tr * tr) + AX_EPS * p->eps_E;
}

double auto_linear_bound(const ci_params *p)
{
    if (p->e == 0.0 && p->alpha == 0.0)
        return 0.0;
    double P = p->v * sqrt(p->m);
    if (p->alpha != 0.0 || P >= 1.0)
        return HUGE_VAL;
    return LIN_K * p->e * p->e / ((1.0 - P) * (1.0 - P));
}

double auto_fo_bound(const ci_params *p, ci_integrator integ, double tol, double f_max)
{
    double b = integ == CI_INT_ADAPTIVE ? (tol <= 1e-8 ? 0.0 : tol) : FO_NUM * tol;
    if (p->alpha == 0.0)
        return b;
    double af = p->alpha * f_max;
    if (af > FO_AF_MAX)
        return HUGE_VAL;
    return b + FO_ALPHA2 * p->alpha * p->alpha / p->m + FO_AF * af;
}

int auto_damped(const ci_options *o)
{
    return o->c_u != 0.0 || o->c_f != 0.0;
}

double auto_fo_damped_bound(ci_integrator integ, double tol)
{
    if (integ == CI_INT_ADAPTIVE)
        return tol;
    return integ == CI_INT_RK4 ? FO_NUM_RK4_DAMPED * tol : HUGE_VAL;
}

int auto_damped_stiff(const ci_params *p, const ci_options *o)
{
    if (!auto_damped(o))
        return 0;
    fo_sys sy;
    fo_sys_init(&sy, p, o);
    for (int contact = 0; contact <= 1; contact++) {
        double rho, w2 = fo_omega2_max(&sy, contact, 0.0, p->e);
        fo_rk4_damped_limit(&sy, contact, 0.0, p->e, w2, &rho);
        if (rho >= AUTO_STIFF_RATIO * sqrt(w2))
            return 1;
    }
    return 0;
}

double auto_fo_damped_posterior(const ci_params *p, const ci_options *run, double cr, double bound)
{
    ci_options q = *run;
    q.history = 0;
    q.meter = run->meter;
    q.tolerance = fmax(1e-13, run->tolerance / (run->integrator == CI_INT_ADAPTIVE ? 100.0 : 16.0));
    if (!(q.tolerance < run->tolerance))
        return -1.0; /* no tighter run is allowed (options.tolerance >= 1e-13) */
    ci_result r;
    if (dispatch_run(CI_MODEL_FIRST_ORDER, p, &q, q.tau_end, &r, NULL) != CI_OK)
        return -1.0;
    double d = fabs(r.cr_raw - cr);
    ci_result_free(&r);
    return fmax(bound, 2.0 * d);
}

int auto_fe_elements(double target)
{
    int n = (int)ceil(sqrt(FE_MESH_K / target));
    n += n % 2;
    if (n < 4)
        n = 4;
    return n > CI_FE_AUTO_MAX ? CI_FE_AUTO_MAX : n;
}

static ci_status fe_cr(const ci_params *p, const ci_options *o, int n, double *cr, ci_error *err)
{
    ci_options q = *o;
    q.history = 0;
    q.cr_only = 1;
    q.accuracy = 0.0;
    q.fe_elements = n;
    ci_result r;
    ci_status st = dispatch_run(CI_MODEL_FE, p, &q, q.tau_end, &r, err);
    if (st == CI_OK)
        *cr = r.cr_raw;
    ci_result_free(&r);
    return st;
}

ci_status auto_fe_refine(const ci_params *p, const ci_options *o, double target, int nmax,
                         int *n_out, double *est_out, ci_error *err)
{
    int n = auto_fe_elements(target);
    if (n > nmax)
        n = nmax;
    double c_half, c;
    ci_status st;
    if ((st = fe_cr(p, o, n / 2 >= 2 ? n / 2 : 2, &c_half, err)) || (st = fe_cr(p, o, n, &c, err)))
        return st;
    double est = fabs(c - c_half);
    while (est > target && 2 * n <= nmax) {
        n *= 2;
        c_half = c;
        if ((st = fe_cr(p, o, n, &c, err)))
            return st;
        est = fabs(c - c_half);
    }
    *n_out = n;
    *est_out = est;
    return CI_OK;
}

/* A bound for a reason text: its value, or "none" where no bound holds. */
static const char *bound_text(double b, char buf[32])
{
    if (!(b < HUGE_VAL))
        return "none";
    snprintf(buf, 32, "%.2g", b);
    return buf;
}

/* A text of the choice (its reason or its warning), cut to its buffer:
   through vsnprintf, so that a long one is cut as the texts may be. */
static void put_text(char *dst, size_t len, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

static void put_text(char *dst, size_t len, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(dst, len, fmt, ap);
    va_end(ap);
}

ci_status auto_fe_mesh(const ci_params *p, const ci_options *o, double target, auto_choice *c,
                       ci_error *err)
{
    int n;
    ci_status st = auto_fe_refine(p, o, target, CI_FE_AUTO_MAX, &n, &c->estimate, err);
    if (st)
        return st;
    c->run.fe_elements = n;
    if (c->estimate > target) {
        c->warn.code = CI_WARN_FE_MESH_TOLERANCE_NOT_MET;
        put_text(c->warn.text, sizeof c->warn.text,
                 "tolerance %.2g not met: C_R still moves %.2g at %d el/bay (the most tried)",
                 target, c->estimate, n);
    }
    return CI_OK;
}

/* What the steps of auto_choose share: the inputs, the target, the axial
   bound (ax, -1 when eps_E is unknown; axk, 0 then) and the texts of the
   bounds found so far. */
typedef struct {
    const ci_params *p;
    const ci_options *o;
    double target, ax, axk;
    double lin_total, fo_total; /* the bounds with axk, HUGE_VAL: none */
    char axs[96];               /* the axial part of a reason */
    char fos[200];              /* the first-order part of a reason */
} auto_ctx;

/* The drop tests exist only as finite elements. */
static ci_status choose_fe_scene(const auto_ctx *a, auto_choice *c, ci_error *err)
{
    ci_status st = auto_fe_mesh(a->p, a->o, a->target, c, err);
    if (st)
        return st;
    c->model = CI_MODEL_FE;
    put_text(c->reason, sizeof c->reason,
             "auto: fe (the drop test exists only as finite elements), %d el/bay: C_R "
             "moved %.2g from %d el/bay (tolerance %.2g)",
             c->run.fe_elements, c->estimate, c->run.fe_elements / 2, a->target);
    return CI_OK;
}

/* The first-order run whose f_max its bound needs (a->fo_total, a->fos),
   also the answer's first pass if it is chosen: then pass1 keeps it
   (c->have_pass1).  A model error leaves no bound; other errors fail. */
static ci_status fo_decide(auto_ctx *a, auto_choice *c, ci_result *pass1, ci_error *err)
{
    const ci_params *p = a->p;
    ci_options q = c->run;
    q.history = 0;
    ci_error fo_err;
    double fob = HUGE_VAL;
    c->have_pass1 = 0;
    ci_status st = dispatch_run(CI_MODEL_FIRST_ORDER, p, &q, a->o->tau_end, pass1, &fo_err);
    if (st == CI_OK) {
        /* a fixed step is not steered by the tolerance: no integration bound */
        fob = q.step > 0.0 ? HUGE_VAL
                           : auto_fo_bound(p, q.integrator, q.tolerance, pass1->f_max_primary);
        snprintf(a->fos, sizeof a->fos, "alpha f_max %.2g%s", p->alpha * pass1->f_max_primary,
                 q.step > 0.0 ? ", fixed step: no integration bound" : "");
        c->have_pass1 = fob + a->axk <= a->target; /* chosen below */
        if (!c->have_pass1)
            ci_result_free(pass1);
    } else if (st == CI_EMODEL) {
        snprintf(a->fos, sizeof a->fos, "first-order cannot answer: %.80s", fo_err.message);
    } else {
        if (err)
            *err = fo_err;
        return st;
    }
    a->fo_total = fob + a->axk;
    return CI_OK;
}

/* Finite elements refined to the target, chosen (*chosen = 1) when they
   meet it or beat the first-order bound.  Where they cannot answer (a
   model error, a mesh that diverges) the first-order answer stands: the
   reason says why (a->fos). */
static ci_status try_fe(auto_ctx *a, auto_choice *c, int *chosen, ci_error *err)
{
    auto_choice fe = {.run = c->run};
    ci_error fe_err;
    ci_status st = auto_fe_mesh(a->p, a->o, a->target, &fe, &fe_err);
    *chosen = 0;
    if (st == CI_EMODEL || st == CI_EUNSTABLE) {
        size_t k = strlen(a->fos);
        snprintf(a->fos + k, sizeof a->fos - k, "; fe cannot answer (%s: %.40s)",
                 ci_status_name(st), fe_err.message);
        return CI_OK;
    }
    if (st && err)
        *err = fe_err;
    if (st || !(fe.estimate <= a->target || fe.estimate < a->fo_total))
        return st;
    int n = fe.run.fe_elements;
    char buf[32];
    *chosen = 1;
    c->model = CI_MODEL_FE;
    c->run = fe.run;
    c->estimate = fe.estimate;
    c->warn = fe.warn;
    put_text(c->reason, sizeof c->reason,
             "auto: fe, %d el/bay: C_R moved %.2g from %d el/bay; first-order bound "
             "%s > tolerance %.2g (%s; %s)",
             n, fe.estimate, n / 2, bound_text(a->fo_total, buf), a->target, a->fos, a->axs);
    return CI_OK;
}

/* Damping given: the linear solution and the finite element model have
   none, so the first-order model answers; its estimate bounds the
   integration error against the converged first-order answer (no model
   error against finite elements is measured with damping). */
static ci_status choose_damped(const auto_ctx *a, auto_choice *c, ci_result *pass1, ci_error *err)
{
    ci_options q = c->run;
    q.history = 0;
    ci_error e1;
    ci_status st = dispatch_run(CI_MODEL_FIRST_ORDER, a->p, &q, a->o->tau_end, pass1, &e1);
    const char *how = "";
    if (st == CI_ELIMIT && q.step == 0.0 && q.integrator != CI_INT_ADAPTIVE &&
        strcmp(e1.field, "options.max_steps") == 0) {
        /* Heavy damping makes the system stiff: the fixed-ratio step
           resolves the fastest damped mode throughout, the error-controlled
           one steps past it once it has decayed. */
        q.integrator = CI_INT_ADAPTIVE;
        q.tolerance = AUTO_STIFF_TOL;
        c->run.integrator = q.integrator;
        c->run.tolerance = q.tolerance;
        how = "; stiff: adaptive, the fixed-ratio step needed over max_steps";
        st = dispatch_run(CI_MODEL_FIRST_ORDER, a->p, &q, a->o->tau_end, pass1, &e1);
    }
    if (st) {
        if (err)
            *err = e1;
        return st;
    }
    c->have_pass1 = 1;
    c->model = CI_MODEL_FIRST_ORDER;
    if (q.step > 0.0) { /* not steered by the tolerance: no integration bound */
        c->estimate = -1.0;
        put_text(c->reason, sizeof c->reason,
                 "auto: first_order, the only model with damping: fixed step %g, no "
                 "integration error bound (tolerance %.2g)",
                 q.step, a->target);
        c->warn.code = CI_WARN_NO_ERROR_BOUND;
        put_text(c->warn.text, sizeof c->warn.text,
                 "tolerance %.2g: no error bound holds for the fixed step %g; the answer is the "
                 "first-order model's, unverified",
                 a->target, q.step);
        return CI_OK;
    }
    c->estimate = auto_fo_damped_bound(q.integrator, q.tolerance);
    if (c->estimate < HUGE_VAL && auto_damped_stiff(a->p, &q))
        c->estimate = auto_fo_damped_posterior(a->p, &q, pass1->cr_raw, c->estimate);
    if (!(c->estimate >= 0.0 &&
          c->estimate < HUGE_VAL)) { /* explicit, paper: no bound measured with damping */
        c->estimate = -1.0;
        put_text(c->reason, sizeof c->reason,
                 "auto: first_order, the only model with damping: no integration error bound "
                 "for %s with damping here (tolerance %.2g)%s",
                 ci_integrator_name(q.integrator), a->target, how);
        c->warn.code = CI_WARN_NO_ERROR_BOUND;
        put_text(c->warn.text, sizeof c->warn.text,
                 "tolerance %.2g: no error bound holds for %s with damping; the answer is the "
                 "first-order model's, unverified",
                 a->target, ci_integrator_name(q.integrator));
        return CI_OK;
    }
    put_text(c->reason, sizeof c->reason,
             "auto: first_order, the only model with damping: integration error bound %.2g "
             "(tolerance %.2g) against the converged first-order answer, no model error "
             "measured with damping%s",
             c->estimate, a->target, how);
    if (c->estimate > a->target) {
        c->warn.code = CI_WARN_TOLERANCE_NOT_MET;
        put_text(c->warn.text, sizeof c->warn.text,
                 "tolerance %.2g not met: the integration error bound is %.2g (%s at tolerance "
                 "%.2g)",
                 a->target, c->estimate, ci_integrator_name(q.integrator), q.tolerance);
    }
    return CI_OK;
}

/* No model meets the target: the best one, with a warning. */
static void choose_best(const auto_ctx *a, auto_choice *c)
{
    if (a->fo_total < HUGE_VAL && a->fo_total <= a->lin_total) {
        c->model = CI_MODEL_FIRST_ORDER;
        c->estimate = a->fo_total;
    } else if (a->lin_total < HUGE_VAL) {
        c->model = CI_MODEL_LINEAR;
        c->estimate = a->lin_total;
    } else {
        c->model = CI_MODEL_FIRST_ORDER;
        c->estimate = -1.0;
    }
    put_text(c->reason, sizeof c->reason, "auto: %s, the best available: %s; %s%s",
             ci_model_name(c->model), a->fos, a->axs,
             a->ax < 0.0 ? " (give params.eps_E to let finite elements decide)" : "");
    c->warn.code = c->estimate >= 0.0 ? CI_WARN_TOLERANCE_NOT_MET : CI_WARN_NO_ERROR_BOUND;
    if (c->estimate >= 0.0)
        put_text(c->warn.text, sizeof c->warn.text,
                 "tolerance %.2g not met by any model here: best estimate %.2g (%s)", a->target,
                 c->estimate, ci_model_name(c->model));
    else
        put_text(c->warn.text, sizeof c->warn.text,
                 "tolerance %.2g: no measured error bound holds here (%s); the answer is the "
                 "first-order model's, unverified",
                 a->target, a->fos);
}

ci_status auto_choose(const ci_params *p, const ci_options *o, auto_choice *c, ci_result *pass1,
                      ci_error *err)
{
    auto_ctx a = {.p = p, .o = o};
    a.target = o->accuracy > 0.0 ? o->accuracy : CI_ACCURACY_DEFAULT;
    a.ax = auto_axial_bound(p);
    a.axk = a.ax < 0.0 ? 0.0 : a.ax;
    if (a.ax < 0.0)
        snprintf(a.axs, sizeof a.axs, "axial inertia assumed negligible: no eps_E given");
    else
        snprintf(a.axs, sizeof a.axs, "axial inertia %.2g (w = %.3g)", a.ax,
                 p->N * CI_PI * p->v * sqrt(p->eps_E));
    c->run = *o;
    c->warn.text[0] = '\0';
    c->have_pass1 = 0;

    if (o->fe_scene != 0)
        return choose_fe_scene(&a, c, err);

    /* first-order: its bound needs its own run, at a tenth of the target */
    if (c->run.integrator != CI_INT_ADAPTIVE && c->run.tolerance > 0.1 * a.target)
        c->run.tolerance = 0.1 * a.target;
    if (auto_damped(o))
        return choose_damped(&a, c, pass1, err);

    double lb = auto_linear_bound(p);
    a.lin_total = lb + a.axk; /* HUGE_VAL: no bound */
    if (a.lin_total <= a.target) {
        c->model = CI_MODEL_LINEAR;
        c->estimate = a.lin_total;
        put_text(c->reason, sizeof c->reason,
                 "auto: linear: error bound %.2g <= tolerance %.2g (flexure %.2g at linear peak "
                 "%.3g P_E; %s)",
                 a.lin_total, a.target, lb, p->v * sqrt(p->m), a.axs);
        return CI_OK;
    }

    ci_status st = fo_decide(&a, c, pass1, err);
    if (st)
        return st;
    char buf[32];
    if (a.fo_total <= a.target) {
        c->model = CI_MODEL_FIRST_ORDER;
        c->estimate = a.fo_total;
        put_text(c->reason, sizeof c->reason,
                 "auto: first_order: error bound %.2g <= tolerance %.2g (%s; %s; linear bound "
                 "%s)",
                 a.fo_total, a.target, a.fos, a.axs, bound_text(a.lin_total, buf));
        return CI_OK;
    }
    int chosen = 0;
    if (a.ax >= 0.0 && ((st = try_fe(&a, c, &chosen, err)) || chosen))
        return st;
    choose_best(&a, c);
    return CI_OK;
}
