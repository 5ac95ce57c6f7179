/* bench_solve.c - speed and accuracy of each first-order integrator on a
 * fixed set of scenes spread over the three regions and alpha in {0, 0.05}:
 * median and maximum microseconds per full solve (no history), and the C_R
 * error against the adaptive reference at tolerance 1e-12; the first line
 * is the default options' solve, checked against its target.
 * `make bench`.
 * A scene a method refuses (a model limit) is reported and counted as 0 us. */
#include "colimpact/colimpact.h"

#include "bench_util.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef struct {
    const char *name;
    ci_model model;
    ci_integrator integ;
    double tol;
    int as_default; /* 1: the default options, integrator included */
} method;

#define NPTS 64

int main(void)
{
    gsl_set_error_handler_off();
    const double ms[] = {1, 4.5, 10, 30}, vs[] = {0.3, 1, 3}, as[] = {0, 0.05};
    ci_options def;
    ci_options_default(&def);
    int refused_ok = 1; /* scenes the reference refuses, the default refuses too */
    ci_params pts[NPTS];
    double ref[NPTS];
    int n = 0, count[3] = {0, 0, 0};
    for (int ia = 0; ia < 2; ia++)
        for (int iv = 0; iv < 3; iv++)
            for (int im = 0; im < 4; im++) {
                ci_params p = {ms[im], vs[iv], 0.01, as[ia], 1, 0.0};
                ci_options o;
                ci_options_default(&o);
                o.history = 0;
                o.integrator = CI_INT_ADAPTIVE;
                o.tolerance = 1e-12;
                ci_result r;
                ci_error e;
                if (ci_solve(CI_MODEL_FIRST_ORDER, &p, &o, &r, &e) != CI_OK) {
                    printf("skipped m=%g v=%g alpha=%g: %s\n", p.m, p.v, p.alpha, e.message);
                    ci_status sd = ci_solve(CI_MODEL_FIRST_ORDER, &p, &def, &r, &e);
                    printf("  the default (%s) on it: %s\n", ci_integrator_name(def.integrator),
                           sd == CI_OK ? "answered" : e.message);
                    refused_ok &= sd == CI_EMODEL;
                    continue;
                }
                pts[n] = p;
                ref[n] = r.cr_raw;
                count[r.region]++;
                n++;
            }
    printf("%d scenes (e = 0.01; m in {1, 4.5, 10, 30}, v in {0.3, 1, 3}, alpha in {0, 0.05}):"
           " %d linear, %d transition, %d collapse\n\n",
           n, count[0], count[1], count[2]);
    char defname[64];
    snprintf(defname, sizeof defname, "default (%s)", ci_integrator_name(def.integrator));
    const method meth[] = {
        {defname, CI_MODEL_FIRST_ORDER, CI_INT_EXPLICIT, 0, 1},
        {"rk4 tol 1e-8", CI_MODEL_FIRST_ORDER, CI_INT_RK4, 1e-8, 0},
        {"explicit", CI_MODEL_FIRST_ORDER, CI_INT_EXPLICIT, 0, 0},
        {"explicit tol 1e-6", CI_MODEL_FIRST_ORDER, CI_INT_EXPLICIT, 1e-6, 0},
        {"paper (default step)", CI_MODEL_FIRST_ORDER, CI_INT_PAPER, 0, 0},
        {"adaptive (default)", CI_MODEL_FIRST_ORDER, CI_INT_ADAPTIVE, 0, 0},
        {"adaptive tol 1e-10", CI_MODEL_FIRST_ORDER, CI_INT_ADAPTIVE, 1e-10, 0},
        {"linear", CI_MODEL_LINEAR, CI_INT_EXPLICIT, 0, 0},
    };
    const int nm = (int)(sizeof meth / sizeof meth[0]);
    double med[16], worst0 = 0.0;
    printf("%-22s %10s %10s %12s %12s %10s\n", "method", "median_us", "max_us", "median_steps",
           "worst_CRerr", "vs_default");
    for (int k = 0; k < nm; k++) {
        double us[NPTS], steps[NPTS], worst = 0.0;
        for (int i = 0; i < n; i++) {
            ci_options o;
            ci_options_default(&o);
            o.history = 0;
            if (!meth[k].as_default)
                o.integrator = meth[k].integ;
            if (meth[k].tol > 0)
                o.tolerance = meth[k].tol;
            ci_result r;
            ci_error e;
            /* Best of 5 batches of at least 2 ms each: the minimum is what
               the code costs, the rest is the machine's noise. */
            double best = 1e30;
            int ok = 1;
            for (int b = 0; b < 5 && ok; b++) {
                long reps = 0;
                double t0 = now_s(), t1;
                do {
                    if (ci_solve(meth[k].model, &pts[i], &o, &r, &e) != CI_OK) {
                        printf("  %s failed at m=%g v=%g alpha=%g: %s\n", meth[k].name, pts[i].m,
                               pts[i].v, pts[i].alpha, e.message);
                        ok = 0;
                        break;
                    }
                    reps++;
                    t1 = now_s();
                } while (t1 - t0 < 0.002 || reps < 3);
                if (ok && 1e6 * (t1 - t0) / (double)reps < best)
                    best = 1e6 * (t1 - t0) / (double)reps;
            }
            us[i] = ok ? best : 0.0;
            steps[i] = (double)r.steps;
            double err = ok ? fabs(r.cr_raw - ref[i]) : 0.0;
            if (err > worst)
                worst = err;
        }
        qsort(us, (size_t)n, sizeof us[0], cmp_d);
        qsort(steps, (size_t)n, sizeof steps[0], cmp_d);
        med[k] = n % 2 ? us[n / 2] : 0.5 * (us[n / 2 - 1] + us[n / 2]);
        double ms_ = n % 2 ? steps[n / 2] : 0.5 * (steps[n / 2 - 1] + steps[n / 2]);
        printf("%-22s %10.2f %10.2f %12.0f %12.2e %10.2f\n", meth[k].name, med[k], us[n - 1], ms_,
               worst, med[k] / med[0]);
        if (k == 0)
            worst0 = worst;
    }
    printf("\ntarget: default median under 10 us at C_R error under 1e-4: %s\n",
           med[0] < 10.0 && worst0 < 1e-4 && refused_ok ? "met" : "NOT met");
    return 0;
}
