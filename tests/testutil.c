/* testutil.c - helpers for the tests (not a test file itself). */
#include "testutil.h"

#include <criterion/criterion.h>
#include <math.h>

void tu_setup(void)
{
    gsl_set_error_handler_off();
}

/* Every test process (forked from the runner) inherits this. */
ReportHook(PRE_ALL)(struct criterion_test_set *set)
{
    (void)set;
    gsl_set_error_handler_off();
}

ci_result tu_solve(ci_model model, ci_params p, ci_integrator integ, double step, double tol,
                   int history)
{
    ci_options o;
    ci_options_default(&o);
    o.integrator = integ;
    o.step = step;
    if (tol > 0.0)
        o.tolerance = tol;
    o.history = history;
    ci_result r;
    ci_error e;
    ci_status st = ci_solve(model, &p, &o, &r, &e);
    cr_assert_eq(st, CI_OK, "solve failed: %s (%s)", e.message, e.field);
    return r;
}

ci_result tu_reference(ci_params p)
{
    return tu_solve(CI_MODEL_FIRST_ORDER, p, CI_INT_ADAPTIVE, 0.0, 1e-12, 0);
}

double tu_order(double err_h, double err_h2)
{
    return log2(err_h / err_h2);
}
