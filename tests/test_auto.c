/* test_auto.c - the `auto` model (core/auto.h): it picks linear, first-order
 * and finite elements each where that is the right choice, its answer lies
 * within the requested tolerance of the converged finite element answer on a
 * sample of scenes, an unreachable tolerance gives the best model with a
 * warning, and finite elements refine their mesh to a tolerance. */
#include "auto.h"
#include "testutil.h"

#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

TestSuite(auto_model, .init = tu_setup);

/* The like-for-like C_R against finite elements (docs/model.md, what a solve reports). */
static double cr_vs_fe(const ci_result *r)
{
    return r->model == CI_MODEL_FE ? r->cr_raw : r->cr_liftoff;
}

Test(auto_model, picks_each_model_where_it_is_right)
{
    /* deep in the linear region, far below the Euler line */
    ci_result r = tu_run(CI_MODEL_AUTO, (ci_params){0.5, 0.3, 0.01, 0.0, 1, 1e-3}, 8, 1, 0.0);
    cr_assert_eq(r.model, CI_MODEL_LINEAR, "%s", r.reason);
    cr_assert(r.error_estimate >= 0.0 && r.error_estimate <= CI_ACCURACY_DEFAULT);
    /* transition, small axial wave: first-order */
    r = tu_run(CI_MODEL_AUTO, (ci_params){6.0, 1.0, 0.01, 0.0, 1, 1e-3}, 8, 1, 0.0);
    cr_assert_eq(r.model, CI_MODEL_FIRST_ORDER, "%s", r.reason);
    cr_assert(strstr(r.reason, "w = 0.0993"), "%s", r.reason);
    /* a strong stress wave (w = 0.99): finite elements */
    r = tu_run(CI_MODEL_AUTO, (ci_params){6.0, 10.0, 0.01, 0.0, 1, 1e-3}, 8, 1, 0.0);
    cr_assert_eq(r.model, CI_MODEL_FE, "%s", r.reason);
    cr_assert(r.fe_elements >= 4);
    ci_result_free(&r);
    /* without eps_E the axial check is impossible and the reason says so */
    r = tu_run(CI_MODEL_AUTO, (ci_params){6.0, 10.0, 0.01, 0.0, 1, 0.0}, 8, 1, 0.0);
    cr_assert_eq(r.model, CI_MODEL_FIRST_ORDER, "%s", r.reason);
    cr_assert(strstr(r.reason, "no eps_E"), "%s", r.reason);
}

/* The sample: over the three regions, eps_E 1e-4 .. 5e-3, alpha 0 and
   0.05.  Reference: finite elements at 32 el/bay, whose own uncertainty is
   |C_R(32) - C_R(16)|. */
Test(auto_model, within_tolerance_of_converged_fe)
{
    const ci_params sample[] = {
        {0.5, 0.3, 0.01, 0.0, 1, 1e-3},   {6.0, 1.0, 0.01, 0.0, 1, 1e-3},
        {15.0, 1.0, 0.01, 0.0, 1, 1e-3},  {1.0, 3.0, 0.01, 0.0, 1, 1e-3},
        {6.0, 3.0, 0.01, 0.0, 1, 5e-3},   {6.0, 10.0, 0.01, 0.0, 1, 1e-3},
        {100.0, 1.0, 0.01, 0.0, 1, 1e-3}, {6.0, 1.0, 0.01, 0.05, 1, 1e-4},
        {15.0, 0.3, 0.01, 0.05, 1, 1e-4}, {3.0, 1.0, 0.01, 0.05, 1, 1e-4},
        {1.0, 0.3, 0.01, 0.05, 1, 1e-4},
    };
    const int n = (int)(sizeof sample / sizeof sample[0]);
    const double tols[] = {0.01, 0.003};
    int used[4] = {0, 0, 0, 0};
    for (int t = 0; t < 2; t++) {
        double worst = 0.0;
        for (int i = 0; i < n; i++) {
            ci_result a = tu_run(CI_MODEL_AUTO, sample[i], 8, 1, tols[t]);
            ci_result f32 = tu_run(CI_MODEL_FE, sample[i], 32, 1, 0.0);
            ci_result f16 = tu_run(CI_MODEL_FE, sample[i], 16, 1, 0.0);
            double ref_err = fabs(f32.cr_raw - f16.cr_raw);
            double d = fabs(cr_vs_fe(&a) - f32.cr_raw);
            used[a.model]++;
            cr_log_info("tol %g m %g v %g eps %g alpha %g: %s C_R %.5f vs FE32 %.5f (+-%.1e): "
                        "|d| %.2e, estimate %.2e",
                        tols[t], sample[i].m, sample[i].v, sample[i].eps_E, sample[i].alpha,
                        ci_model_name(a.model), cr_vs_fe(&a), f32.cr_raw, ref_err, d,
                        a.error_estimate);
            cr_assert(d <= tols[t] + ref_err, "m %g v %g eps %g alpha %g: %s off by %g (tol %g)",
                      sample[i].m, sample[i].v, sample[i].eps_E, sample[i].alpha,
                      ci_model_name(a.model), d, tols[t]);
            cr_assert(a.error_estimate >= 0.0 && a.error_estimate <= tols[t], "estimate %g",
                      a.error_estimate);
            if (d - ref_err > worst)
                worst = d - ref_err;
            ci_result_free(&a);
            ci_result_free(&f32);
            ci_result_free(&f16);
        }
        cr_log_info("tolerance %g: worst |C_R - C_R_FE32| - FE uncertainty %.2e", tols[t], worst);
    }
    cr_assert(used[CI_MODEL_LINEAR] && used[CI_MODEL_FIRST_ORDER] && used[CI_MODEL_FE],
              "the sample exercises every model (linear %d, first-order %d, fe %d)",
              used[CI_MODEL_LINEAR], used[CI_MODEL_FIRST_ORDER], used[CI_MODEL_FE]);
}

/* The first-order bound refuses the alpha f coupling past 0.1: at m = 6,
   v = 1, alpha = 0.1 (alpha f_max ~ 0.3) the first-order C_R is off by 0.8
   against finite elements; auto must not use it. */
Test(auto_model, refuses_first_order_at_large_alpha_f)
{
    ci_params p = {6.0, 1.0, 0.01, 0.1, 1, 1e-4};
    ci_result a = tu_run(CI_MODEL_AUTO, p, 8, 1, 0.0);
    cr_assert_eq(a.model, CI_MODEL_FE, "%s", a.reason);
    ci_result f = tu_run(CI_MODEL_FIRST_ORDER, p, 8, 1, 0.0);
    cr_assert(p.alpha * f.f_max_primary > 0.1, "alpha f_max %g", p.alpha * f.f_max_primary);
    cr_assert_eq(f.error_estimate, -1.0, "first-order claims %g here", f.error_estimate);
    cr_log_info("alpha 0.1: FE C_R %.4f, first-order lift-off %.4f", a.cr_raw, f.cr_liftoff);
    cr_assert(fabs(a.cr_raw - f.cr_liftoff) > 0.1, "the case no longer shows the failure");
    ci_result_free(&a);
    /* without eps_E nothing can answer within a bound: a warning says so */
    p.eps_E = 0.0;
    a = tu_run(CI_MODEL_AUTO, p, 8, 1, 0.0);
    cr_assert(tu_has_code(&a, CI_WARN_NO_ERROR_BOUND), "no warning");
}

Test(auto_model, unreachable_tolerance_gives_best_model_and_warning)
{
    ci_result a = tu_run(CI_MODEL_AUTO, (ci_params){6.0, 1.0, 0.01, 0.0, 1, 5e-3}, 8, 1, 1e-6);
    /* finite elements are the best: their mesh search says it fell short */
    cr_assert_eq(a.model, CI_MODEL_FE, "%s", a.reason);
    cr_assert(tu_has_code(&a, CI_WARN_FE_MESH_TOLERANCE_NOT_MET), "no warning; %s", a.reason);
    cr_assert(a.error_estimate > 1e-6);
    ci_result_free(&a);
    /* without eps_E the best of linear and first-order, with its bound */
    a = tu_run(CI_MODEL_AUTO, (ci_params){4.5, 0.809, 0.05, 0.05, 1, 0.0}, 8, 1, 0.0);
    cr_assert(a.error_estimate > CI_ACCURACY_DEFAULT, "%g", a.error_estimate);
    cr_assert(tu_has_code(&a, CI_WARN_TOLERANCE_NOT_MET), "no warning; %s", a.reason);
    ci_result_free(&a);
}

/* model fe with a tolerance and no fe_elements: the mesh is refined until
   C_R moves less than the tolerance, and the estimate is honest against a
   finer mesh. */
Test(auto_model, fe_mesh_from_tolerance)
{
    ci_params p = {6.0, 1.0, 0.01, 0.0, 1, 1e-3};
    ci_result r = tu_run(CI_MODEL_FE, p, 0, 1, 2e-3);
    cr_assert(r.error_estimate <= 2e-3, "estimate %g", r.error_estimate);
    ci_result fine = tu_run(CI_MODEL_FE, p, 64, 1, 0.0);
    cr_log_info("fe to 2e-3: %d el/bay, C_R %.5f, estimate %.2e, against 64 el/bay %.5f",
                r.fe_elements, r.cr_raw, r.error_estimate, fine.cr_raw);
    cr_assert(fabs(r.cr_raw - fine.cr_raw) <= 2e-3);
    cr_assert(r.fe_elements >= 8 && r.fe_elements <= CI_FE_AUTO_MAX);
    ci_result_free(&r);
    ci_result_free(&fine);
}

Test(auto_model, bounds)
{
    /* exact cases and refusals */
    cr_assert_eq(auto_linear_bound(&(ci_params){6, 1, 0, 0, 1, 0}), 0.0);
    cr_assert(isinf(auto_linear_bound(&(ci_params){6, 1, 0.01, 0, 1, 0})), "above the Euler line");
    cr_assert(isinf(auto_linear_bound(&(ci_params){0.5, 0.3, 0.01, 0.05, 1, 0})));
    cr_assert_eq(auto_axial_bound(&(ci_params){6, 1, 0.01, 0, 1, 0}), -1.0);
    cr_assert(auto_fe_elements(0.01) == 6 && auto_fe_elements(1e-9) == CI_FE_AUTO_MAX);
    /* the linear bound holds against the first-order model on a grid */
    double worst = 0.0;
    for (double lm = -2.0; lm <= 2.0; lm += 0.5)
        for (double lv = -1.5; lv <= 0.5; lv += 0.5) {
            ci_params p = {pow(10, lm), pow(10, lv), 0.1, 0.0, 1, 0.0};
            double b = auto_linear_bound(&p);
            if (isinf(b))
                continue;
            ci_result f = tu_reference(p);
            double d = fabs(f.cr_liftoff - 1.0);
            cr_assert(d <= b, "m %g v %g: linear off by %g, bound %g", p.m, p.v, d, b);
            if (d / b > worst)
                worst = d / b;
        }
    cr_log_info("linear bound, e = 0.1: worst measured/bound %.3f", worst);
}

/* The first-order bound against every measured point of the committed
   failure map (docs/failure_map.csv part a: first-order against finite
   elements at 64 el/bay over m, v, eps_E, alpha_bar), less the finite
   elements' own uncertainty.  Regenerating the map (make chart) with
   numbers the bound does not cover fails this test. */
static int csv_fields(char *line, char *f[], int nmax)
{
    int n = 0, q = 0;
    f[n++] = line;
    for (char *c = line; *c && n < nmax; c++) {
        if (*c == '"')
            q = !q;
        else if (*c == ',' && !q) {
            *c = '\0';
            f[n++] = c + 1;
        }
    }
    return n;
}

Test(auto_model, bound_covers_the_failure_map)
{
    const char *top = getenv("COLIMPACT_TOP");
    char path[4096], line[2048];
    snprintf(path, sizeof path, "%s/docs/failure_map.csv", top ? top : ".");
    FILE *fp = fopen(path, "r");
    cr_assert(fp, "cannot open %s", path);
    int checked = 0;
    double worst = 0.0;
    while (fgets(line, sizeof line, fp)) {
        char *f[32];
        if (line[0] != 'a' || line[1] != ',')
            continue;
        int n = csv_fields(line, f, 32);
        cr_assert(n >= 18, "short row");
        if (strcmp(f[10], "\"ok\"") != 0 && strcmp(f[10], "ok") != 0)
            continue;
        ci_params p = {atof(f[1]), atof(f[2]), atof(f[3]), atof(f[4]), 1, atof(f[5])};
        const char *af = strstr(f[17], "max alpha f "), *fe = strstr(f[17], "fe err ");
        cr_assert(af && fe, "note %s", f[17]);
        double f_max = p.alpha > 0.0 ? atof(af + 12) / p.alpha : 0.0;
        double b = auto_fo_bound(&p, CI_INT_ADAPTIVE, 1e-10, f_max);
        if (!(b < HUGE_VAL))
            continue;
        b += auto_axial_bound(&p);
        double d = fabs(atof(f[13])) - atof(fe + 7);
        cr_assert(d <= b, "m %g v %g alpha %g eps %g: measured %g, bound %g", p.m, p.v, p.alpha,
                  p.eps_E, d, b);
        worst = fmax(worst, d / b);
        checked++;
    }
    fclose(fp);
    cr_log_info("failure map: %d points under the bound, worst measured/bound %.2f", checked,
                worst);
    cr_assert(checked >= 40, "only %d points checked", checked);
}
