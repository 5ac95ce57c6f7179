/* bench_fe.c - the finite element model at m = 6, v = 1, e = 0.01,
 * alpha = 0, eps_E = 1e-3: time per solve (no history, median of 5) at 8,
 * 16, 32 elements per bay and C_R against the finest mesh (64).  The
 * target: C_R within 1% of converged in under 5 ms.  `make bench`. */
#include "bench_util.h"

#include "colimpact/colimpact.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>

static double run(int ne, double *cr, long *steps)
{
    ci_params p = {6.0, 1.0, 0.01, 0.0, 1, 1e-3};
    ci_options o;
    ci_options_default(&o);
    o.history = 0;
    o.fe_elements = ne;
    double t[5];
    for (int k = 0; k < 5; k++) {
        ci_result r;
        ci_error e;
        double t0 = now_s();
        if (ci_solve(CI_MODEL_FE, &p, &o, &r, &e) != CI_OK) {
            printf("failed: %s\n", e.message);
            return -1;
        }
        t[k] = 1e3 * (now_s() - t0);
        *cr = r.cr_raw;
        *steps = r.steps;
        ci_result_free(&r);
    }
    return median_of(t, 5);
}

int main(void)
{
    gsl_set_error_handler_off();
    double cr_ref;
    long st;
    run(64, &cr_ref, &st);
    printf("finite elements, m = 6, v = 1, e = 0.01, alpha = 0, eps_E = 1e-3 (median of 5)\n");
    printf("%-10s %10s %12s %10s %14s\n", "el/bay", "ms", "C_R", "steps", "vs 64 el/bay");
    const int ne[] = {8, 16, 32};
    for (int i = 0; i < 3; i++) {
        double cr;
        double ms = run(ne[i], &cr, &st);
        printf("%-10d %10.2f %12.6f %10ld %13.3f%%\n", ne[i], ms, cr, st,
               100 * fabs(cr - cr_ref) / fabs(cr_ref));
    }
    printf("%-10d %10s %12.6f\n", 64, "(ref)", cr_ref);
    printf("target: C_R within 1%% of converged in under 5 ms\n");
    return 0;
}
