/* solve.c - ci_solve: model choice (auto), the two passes (the first finds
 * where the response ends, the second samples the history over it), the
 * linear prediction beside every answer, validity warnings (docs/model.md, where each model holds).
 */
#include "core_int.h"
#include "auto.h"
#include "fe_solve.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static void validity_warnings(const ci_params *p, ci_result *res)
{
    if (res->model != CI_MODEL_FIRST_ORDER && res->model != CI_MODEL_LINEAR)
        return;
    double a2m = p->alpha * p->alpha / p->m;
    if (a2m > 0.01)
        rec_warn(res, CI_WARN_ALPHA_NOT_SMALL,
                 "alpha^2/m = %.3g is not small: the model neglects O(alpha^2) terms", a2m);
    double af = p->alpha * res->f_max_primary;
    if (res->model == CI_MODEL_FIRST_ORDER && af > 0.1)
        rec_warn(res, CI_WARN_ALPHA_F_BEYOND_BOUND,
                 "alpha f reaches %.3g before the C_R moment: beyond 0.1 the first-order C_R "
                 "was measured up to 1.5 off finite elements (m = 100, v = 0.3, alpha = "
                 "0.05; 0.8 at m = 6, v = 1, alpha = 0.1); no error bound holds",
                 af);
    if (p->eps_E > 0.0) {
        double w = p->N * CI_PI * p->v * sqrt(p->eps_E);
        double transits = sqrt(p->m) / (p->N * sqrt(p->eps_E));
        if (w > 0.1)
            rec_warn(res, CI_WARN_AXIAL_WAVE_NOT_SMALL,
                     "axial wave parameter w = N pi v sqrt(eps_E) = %.3g: the impact "
                     "stress wave is not small against the Euler strain, axial inertia "
                     "(neglected here) matters",
                     w);
        if (transits < 5.0)
            rec_warn(res, CI_WARN_FEW_AXIAL_TRANSITS,
                     "only %.3g axial wave transits per contact: axial inertia "
                     "(neglected here) matters",
                     transits);
    }
    if (res->model == CI_MODEL_LINEAR && (p->e != 0.0 || p->alpha != 0.0))
        rec_warn(res, CI_WARN_LINEAR_IGNORES_NONLINEARITY,
                 "the linear solution ignores the flexural nonlinearity: exact only for "
                 "e = alpha = 0, within about 2%% on C_R in the linear region");
}

/* The measured bound (auto.h) of a result that auto did not choose:
   -1 where none is known (finite elements at a given mesh, the linear
   model asked for damping). */
static double error_estimate(ci_model model, const ci_params *p, const ci_options *o,
                             const ci_result *res)
{
    double ax = auto_axial_bound(p), b;
    /* With damping only the first-order model has it: its integration error
       is bounded, the linear model's error (it ignores damping) is not. */
    if (auto_damped(o)) {
        b = model == CI_MODEL_FIRST_ORDER && o->step == 0.0
                ? auto_fo_damped_bound(o->integrator, o->tolerance)
                : HUGE_VAL;
        if (!(b < HUGE_VAL))
            return -1.0;
        return auto_damped_stiff(p, o) ? auto_fo_damped_posterior(p, o, res->cr_raw, b) : b;
    }
    if (model == CI_MODEL_LINEAR)
        b = auto_linear_bound(p);
    else if (model == CI_MODEL_FIRST_ORDER && o->step == 0.0)
        b = auto_fo_bound(p, o->integrator, o->tolerance, res->f_max_primary);
    else
        return -1.0;
    if (!(b < HUGE_VAL))
        return -1.0;
    return b + (ax > 0.0 ? ax : 0.0);
}

ci_status ci_solve(ci_model model, const ci_params *p, const ci_options *opt, ci_result *res,
                   ci_error *err)
{
    ci_status st;
    res->h_tau = NULL; /* nothing owned until a model fills it */
    res->n_hist = 0;
    if ((st = ci_params_check(p, err)) || (st = ci_options_check(opt, err)))
        return st;
    auto_choice c = {.model = model, .run = *opt, .estimate = -1.0}; /* texts empty */
    ci_options *o = &c.run;
    if (model == CI_MODEL_AUTO) {
        if ((st = auto_choose(p, opt, &c, res, err)))
            return st;
        model = c.model;
    } else if (model == CI_MODEL_FE && opt->fe_elements == 0 && opt->accuracy > 0.0) {
        if ((st = auto_fe_mesh(p, opt, opt->accuracy, &c, err)))
            return st;
        snprintf(c.reason, sizeof c.reason,
                 "requested: fe, %d corotational beam elements per bay from the tolerance %.2g "
                 "(C_R moved %.2g from %d el/bay), geometric term %s",
                 o->fe_elements, opt->accuracy, c.estimate, o->fe_elements / 2,
                 opt->fe_geometric ? "on" : "off");
    } else if (model == CI_MODEL_FE) {
        snprintf(c.reason, sizeof c.reason,
                 "requested: fe, %d corotational beam elements per bay, geometric term %s",
                 opt->fe_elements ? opt->fe_elements : FE_ELEMENTS_DEFAULT,
                 opt->fe_geometric ? "on" : "off");
    } else if (model == CI_MODEL_LINEAR) {
        snprintf(c.reason, sizeof c.reason, "requested: linear");
    } else {
        snprintf(c.reason, sizeof c.reason, "requested: first_order, %s integrator",
                 ci_integrator_name(opt->integrator));
    }
    /* Pass 1 without history finds the end (auto may have run it already);
       pass 2 samples [0, end]. */
    o->history = 0;
    if (!c.have_pass1 && (st = dispatch_run(model, p, o, opt->tau_end, res, err)))
        return st;
    if (opt->history > 0) {
        double end = res->tau_end;
        ci_result_free(res);
        o->history = opt->history;
        if ((st = dispatch_run(model, p, o, end, res, err)))
            return st;
    }
    res->model = model;
    snprintf(res->reason, sizeof res->reason, "%s", c.reason);
    if (model == CI_MODEL_FIRST_ORDER || model == CI_MODEL_FE) {
        double lp = ci_linear_peak_load(p);
        res->linear_peak_load = lp > 0.0 ? lp : 0.0;
    }
    /* not chosen by a bound: the bound of the model run, where one is known */
    if (c.estimate < 0.0)
        c.estimate = error_estimate(model, p, o, res);
    res->error_estimate = c.estimate;
    if (c.warn.text[0])
        rec_warn(res, c.warn.code, "%s", c.warn.text);
    validity_warnings(p, res);
    return CI_OK;
}
