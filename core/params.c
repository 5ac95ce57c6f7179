/* params.c - defaults, validation with a reason per field, physical SI
 * input -> nondimensional parameters (docs/model.md), names. */
#include "core_int.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void ci_options_default(ci_options *opt)
{
    memset(opt, 0, sizeof *opt);
    opt->integrator = CI_INT_RK4;
    opt->step = 0.0;
    opt->tolerance = CI_TOLERANCE_DEFAULT;
    opt->tau_end = 0.0;
    opt->history = CI_HISTORY_DEFAULT;
    opt->max_steps = CI_STEPS_DEFAULT_MAX;
    opt->fe_elements = 8;
    opt->fe_geometric = 1;
}

/* A number that must be finite and within [lo, hi]. */
static ci_status check_range(ci_error *err, const char *field, double x, double lo, double hi,
                             int lo_open)
{
    char b[CI_NUM_TEXT_LEN];
    if (!isfinite(x))
        return err_fail(err, CI_EINVAL, field, "%s must be a finite number", field);
    if ((lo_open && x <= lo) || (!lo_open && x < lo))
        return err_fail(err, CI_EINVAL, field, "%s = %s must be %s %g", field, ci_num_text(x, b),
                        lo_open ? ">" : ">=", lo);
    if (x > hi)
        return err_fail(err, CI_EINVAL, field, "%s = %s exceeds the limit %g", field,
                        ci_num_text(x, b), hi);
    return CI_OK;
}

ci_status ci_params_check(const ci_params *p, ci_error *err)
{
    ci_status st;
    char b[CI_NUM_TEXT_LEN], b2[CI_NUM_TEXT_LEN];
    if ((st = check_range(err, "params.m", p->m, 0.0, CI_M_MAX, 1)))
        return st;
    if (p->m < CI_M_MIN)
        return err_fail(err, CI_EINVAL, "params.m", "params.m = %s is below the limit %g",
                        ci_num_text(p->m, b), CI_M_MIN);
    if ((st = check_range(err, "params.v", p->v, 0.0, CI_V_MAX, 1)))
        return st;
    if (p->v < CI_V_MIN)
        return err_fail(err, CI_EINVAL, "params.v", "params.v = %s is below the limit %g",
                        ci_num_text(p->v, b), CI_V_MIN);
    if ((st = check_range(err, "params.e", p->e, -CI_E_MAX, CI_E_MAX, 0)))
        return st;
    if ((st = check_range(err, "params.alpha", p->alpha, 0.0, CI_ALPHA_MAX, 0)))
        return st;
    if (p->N < 1 || p->N > CI_N_MAX)
        return err_fail(err, CI_EINVAL, "params.N", "params.N = %d must be an integer in [1, %d]",
                        p->N, CI_N_MAX);
    if (!isfinite(p->eps_E) || p->eps_E < 0.0 || p->eps_E >= 1.0)
        return err_fail(err, CI_EINVAL, "params.eps_E",
                        "params.eps_E = %s must be in (0, 1), or 0 when unknown",
                        ci_num_text(p->eps_E, b));
    /* The 2x2 mass matrix [[m, s a],[s a, 1/2]] v^2 must stay positive definite. */
    if (2.0 * p->alpha * p->alpha >= p->m)
        return err_fail(err, CI_EINVAL, "params.alpha",
                        "alpha^2 = %s is not small against m = %s (needs 2 alpha^2 < m; "
                        "the first-order model assumes alpha^2 << m)",
                        ci_num_text(p->alpha * p->alpha, b), ci_num_text(p->m, b2));
    return CI_OK;
}

ci_status ci_options_check(const ci_options *o, ci_error *err)
{
    ci_status st;
    if (o->integrator != CI_INT_EXPLICIT && o->integrator != CI_INT_PAPER &&
        o->integrator != CI_INT_ADAPTIVE && o->integrator != CI_INT_RK4)
        return err_fail(err, CI_EINVAL, "options.integrator", "unknown integrator");
    if (o->step != 0.0 && (st = check_range(err, "options.step", o->step, 0.0, 1e3, 1)))
        return st;
    if ((st = check_range(err, "options.tolerance", o->tolerance, 1e-13, 0.1, 0)))
        return st;
    if ((st = check_range(err, "options.tau_end", o->tau_end, 0.0, CI_TAU_END_MAX, 0)))
        return st;
    if (o->history < 0 || o->history > CI_HISTORY_MAX)
        return err_fail(err, CI_EINVAL, "options.history",
                        "options.history = %d must be in [0, %d]", o->history, CI_HISTORY_MAX);
    if (o->history == 1)
        return err_fail(err, CI_EINVAL, "options.history",
                        "options.history must be 0 (none) or at least 2 samples");
    if ((st = check_range(err, "options.damping.c_u", o->c_u, 0.0, 1e6, 0)))
        return st;
    if ((st = check_range(err, "options.damping.c_f", o->c_f, 0.0, 1e6, 0)))
        return st;
    if (o->max_steps < 1 || o->max_steps > CI_STEPS_HARD_MAX)
        return err_fail(err, CI_EINVAL, "options.max_steps",
                        "options.max_steps = %ld must be in [1, %ld]", o->max_steps,
                        CI_STEPS_HARD_MAX);
    if (o->fe_elements != 0 && (o->fe_elements < 2 || o->fe_elements > 256))
        return err_fail(err, CI_EINVAL, "options.fe_elements",
                        "options.fe_elements = %d must be in [2, 256] (0 = default 8)",
                        o->fe_elements);
    if (o->fe_geometric != 0 && o->fe_geometric != 1)
        return err_fail(err, CI_EINVAL, "options.fe_geometric",
                        "options.fe_geometric = %d must be 0 or 1", o->fe_geometric);
    if (o->fe_scaled_inertia != 0 && o->fe_scaled_inertia != 1)
        return err_fail(err, CI_EINVAL, "options.fe_scaled_inertia",
                        "options.fe_scaled_inertia = %d must be 0 or 1", o->fe_scaled_inertia);
    if (o->accuracy != 0.0 &&
        (st = check_range(err, "options.tolerance", o->accuracy, 1e-8, 0.5, 0)))
        return st;
    if ((st = check_range(err, "options.max_seconds", o->max_seconds, 0.0, CI_MAX_SECONDS_MAX, 0)))
        return st;
    if (o->fe_scene < 0 || o->fe_scene > 2)
        return err_fail(err, CI_EINVAL, "options.fe_scene",
                        "options.fe_scene = %d must be 0 (the paper's scene), 1 (drop test, "
                        "pinned base) or 2 (drop test, clamped base)",
                        o->fe_scene);
    return CI_OK;
}

ci_status ci_physical_to_params(const ci_physical *ph, ci_params *p, ci_scales *sc, ci_error *err)
{
    ci_status st;
    char b[CI_NUM_TEXT_LEN];
    const double BIG = 1e30;
    if ((st = check_range(err, "physical.E", ph->E, 0.0, BIG, 1)) ||
        (st = check_range(err, "physical.rho", ph->rho, 0.0, BIG, 1)) ||
        (st = check_range(err, "physical.A", ph->A, 0.0, BIG, 1)) ||
        (st = check_range(err, "physical.L", ph->L, 0.0, BIG, 1)) ||
        (st = check_range(err, "physical.mass", ph->mass, 0.0, BIG, 1)) ||
        (st = check_range(err, "physical.v0", ph->v0, 0.0, BIG, 1)) ||
        (st = check_range(err, "physical.imperfection", ph->imperfection, -BIG, BIG, 0)))
        return st;
    if (!isfinite(ph->angle_deg) || ph->angle_deg < 0.0 || ph->angle_deg >= 90.0)
        return err_fail(err, CI_EINVAL, "physical.angle_deg",
                        "physical.angle_deg = %s must be in [0, 90)",
                        ci_num_text(ph->angle_deg, b));
    if (ph->N < 1 || ph->N > CI_N_MAX)
        return err_fail(err, CI_EINVAL, "physical.N",
                        "physical.N = %d must be an integer in [1, %d]", ph->N, CI_N_MAX);
    int have_I = ph->I != 0.0, have_r = ph->r != 0.0;
    if (have_I == have_r)
        return err_fail(err, CI_EINVAL, "physical.I",
                        "give exactly one of physical.I and physical.r");
    double r;
    if (have_I) {
        if ((st = check_range(err, "physical.I", ph->I, 0.0, BIG, 1)))
            return st;
        r = sqrt(ph->I / ph->A);
    } else {
        if ((st = check_range(err, "physical.r", ph->r, 0.0, BIG, 1)))
            return st;
        r = ph->r;
    }
    double ca = cos(ph->angle_deg * CI_PI / 180.0);
    double ta = tan(ph->angle_deg * CI_PI / 180.0);
    double c = sqrt(ph->E / ph->rho);
    double m_c = ph->rho * ph->A * ph->L;
    double npr = ph->N * CI_PI * r / ph->L;
    double eps_E = npr * npr;
    if (!(eps_E > 0.0) || eps_E >= 1.0)
        return err_fail(err, CI_EINVAL, "physical.L",
                        "Euler strain (N pi r / L)^2 = %s must be below 1: the column is too "
                        "short for its radius of gyration",
                        ci_num_text(eps_E, b));
    double Npi = ph->N * CI_PI;
    p->v = ph->v0 * ca / (Npi * c * pow(eps_E, 1.5));
    p->m = Npi * Npi * eps_E * (ph->mass / m_c) / (ca * ca);
    p->alpha = sqrt(eps_E) * ta;
    p->e = ph->imperfection / r;
    p->N = ph->N;
    p->eps_E = eps_E;

    sc->r = r;
    sc->c = c;
    sc->m_c = m_c;
    sc->eps_E = eps_E;
    sc->P_E = ph->E * ph->A * eps_E;
    sc->w = ph->v0 * ca / (c * eps_E);
    sc->time_s = ph->L * eps_E / (ph->v0 * ca);
    sc->disp_m = ph->L * eps_E / ca;
    sc->flex_m = r;
    sc->vel_ms = ph->v0;
    sc->load_N = sc->P_E;
    /* Report the derived parameters against the same limits, naming the
       physical inputs they come from. */
    ci_error sub;
    if (ci_params_check(p, &sub) != CI_OK) {
        const char *f = strcmp(sub.field, "params.m") == 0       ? "physical.mass"
                        : strcmp(sub.field, "params.v") == 0     ? "physical.v0"
                        : strcmp(sub.field, "params.e") == 0     ? "physical.imperfection"
                        : strcmp(sub.field, "params.alpha") == 0 ? "physical.angle_deg"
                                                                 : sub.field;
        return err_fail(err, CI_EINVAL, f, "derived %s", sub.message);
    }
    return CI_OK;
}

const char *ci_region_name(ci_region r)
{
    switch (r) {
    case CI_REGION_LINEAR:
        return "linear";
    case CI_REGION_TRANSITION:
        return "transition";
    case CI_REGION_COLLAPSE:
        return "collapse";
    }
    return "unknown";
}

const char *ci_model_name(ci_model m)
{
    switch (m) {
    case CI_MODEL_AUTO:
        return "auto";
    case CI_MODEL_LINEAR:
        return "linear";
    case CI_MODEL_FIRST_ORDER:
        return "first_order";
    case CI_MODEL_FE:
        return "fe";
    }
    return "unknown";
}

const char *ci_integrator_name(ci_integrator i)
{
    switch (i) {
    case CI_INT_EXPLICIT:
        return "explicit";
    case CI_INT_PAPER:
        return "paper";
    case CI_INT_ADAPTIVE:
        return "adaptive";
    case CI_INT_RK4:
        return "rk4";
    }
    return "unknown";
}

const char *ci_status_name(ci_status s)
{
    switch (s) {
    case CI_OK:
        return "ok";
    case CI_EINVAL:
        return "invalid_request";
    case CI_EUNSTABLE:
        return "unstable_step";
    case CI_ELIMIT:
        return "limit_exceeded";
    case CI_EMODEL:
        return "model_error";
    case CI_ENOMEM:
        return "out_of_memory";
    case CI_ENOTIMPL:
        return "not_implemented";
    case CI_ECANCELLED:
        return "cancelled";
    }
    return "unknown";
}

ci_region ci_region_of(double cr_raw)
{
    if (cr_raw >= CI_CR_LINEAR)
        return CI_REGION_LINEAR;
    if (cr_raw <= 0.0)
        return CI_REGION_COLLAPSE;
    return CI_REGION_TRANSITION;
}
