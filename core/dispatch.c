/* dispatch.c - one run of one model (dispatch_run, core_int.h): the
 * linear solution, finite elements, or the first-order model by its
 * integrator; the work it did added to the caller's meter.  Its own file so
 * that ci_solve (solve.c) and auto (auto.c), which both run models, depend
 * on it and not on each other. */
#include "core_int.h"
#include "fe_solve.h"

/* The work of one successful run, into the caller's meter. */
static void meter_add(ci_meter *mt, ci_model model, const ci_params *p, const ci_options *o,
                      const ci_result *res)
{
    const memory_order rl = memory_order_relaxed;
    atomic_fetch_add_explicit(&mt->runs, 1, rl);
    if (model == CI_MODEL_LINEAR) {
        atomic_fetch_add_explicit(&mt->lin_steps, res->steps, rl);
    } else if (model == CI_MODEL_FE) {
        long long el = (long long)p->N * res->fe_elements;
        atomic_fetch_add_explicit(&mt->fe_elsteps, el * res->steps, rl);
        atomic_fetch_add_explicit(&mt->fe_elements, el, rl);
    } else {
        int i = (int)o->integrator;
        atomic_fetch_add_explicit(&mt->fo_steps[i >= 0 && i < CI_INT_COUNT ? i : 0], res->steps,
                                  rl);
    }
}

ci_status dispatch_run(ci_model model, const ci_params *p, const ci_options *o, double tau_min_end,
                       ci_result *res, ci_error *err)
{
    ci_status st;
    res->steps = 0; /* the solvers count from here, failing or not */
    res->fe_elements = 0;
    if (model == CI_MODEL_LINEAR)
        st = lin_solve(p, o, tau_min_end, res, err);
    else if (model == CI_MODEL_FE)
        st = fe_solve(p, o, tau_min_end, res, err);
    else if (o->integrator == CI_INT_ADAPTIVE)
        st = fo_solve_adaptive(p, o, tau_min_end, res, err);
    else if (o->integrator == CI_INT_RK4)
        st = fo_solve_rk4(p, o, tau_min_end, res, err);
    else
        st = fo_solve_stepper(p, o, tau_min_end, res, err);
    if (o->meter && st != CI_EINVAL)
        meter_add(o->meter, model, p, o, res);
    return st;
}
