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

void tu_fe_tangent(const fe_beam *el, int n, const double *x, double *y, double *ph, double h,
                   double *K)
{
    const int nd = 2 * n;
    for (int j = 0; j < nd; j++) {
        double *q = j < n - 1 ? &y[j + 1] : &ph[j - (n - 1)];
        double fpm[2][2 * TU_FE_NMAX];
        for (int side = 0; side < 2; side++) {
            double save = *q;
            *q = save + (side ? -h : h);
            double fy[TU_FE_NMAX + 1] = {0}, fm[TU_FE_NMAX + 1] = {0};
            for (int k = 0; k < n; k++) {
                double q1[3] = {x[k], y[k], ph[k]}, q2[3] = {x[k + 1], y[k + 1], ph[k + 1]}, f[6];
                fe_beam_force(&el[k], q1, q2, f, NULL);
                fy[k] += f[1];
                fm[k] += f[2];
                fy[k + 1] += f[4];
                fm[k + 1] += f[5];
            }
            for (int i = 0; i < nd; i++)
                fpm[side][i] = i < n - 1 ? fy[i + 1] : fm[i - (n - 1)];
            *q = save;
        }
        for (int i = 0; i < nd; i++)
            K[i * nd + j] = (fpm[0][i] - fpm[1][i]) / (2.0 * h);
    }
}

ci_result tu_run(ci_model model, ci_params p, int fe_elements, int geometric, double accuracy)
{
    ci_options o;
    ci_options_default(&o);
    o.history = 0;
    o.fe_elements = fe_elements;
    o.fe_geometric = geometric;
    o.accuracy = accuracy;
    ci_result r;
    ci_error e;
    memset(&e, 0, sizeof e);
    ci_status st = ci_solve(model, &p, &o, &r, &e);
    cr_assert_eq(st, CI_OK, "%s m %g v %g alpha %g: %s", ci_model_name(model), p.m, p.v, p.alpha,
                 e.message);
    return r;
}

int tu_has_warning(const ci_result *r, const char *needle)
{
    for (int k = 0; k < r->n_warnings; k++)
        if (strstr(r->warnings[k], needle))
            return 1;
    return 0;
}

int tu_has_code(const ci_result *r, ci_warning_code c)
{
    for (int k = 0; k < r->n_warnings; k++)
        if (r->warning_codes[k] == c)
            return 1;
    return 0;
}
