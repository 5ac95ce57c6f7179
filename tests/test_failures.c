/* test_failures.c - the failure map: for each place a method
 * stops being trustworthy, a scene that provokes it, the measured failure,
 * and the warning or error the service gives instead of a silent number.
 * Elsewhere: the explicit and paper steppers' stability limit
 * (test_first_order.c: a step over 2/omega_max is refused naming it, and
 * with allow_unstable reported as divergence), the first-order breakdown at
 * alpha f = 1 after the C_R moment (test_first_order.c: answered up to
 * there, with a warning naming the tau), the finite
 * element run's own limits (test_fe_limits.c: folding, late divergence,
 * element rotations, the critical step). */
#include "testutil.h"

#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

TestSuite(failures, .init = tu_setup);

/* First-order against finite elements where axial inertia matters: m = 6,
   v = 10, eps_E = 1e-3 (w = 0.99): the first-order lift-off velocity is off
   by 0.03; the answer warns with w and its error estimate exceeds 0.01. */
Test(failures, first_order_without_axial_inertia)
{
    ci_params p = {6.0, 10.0, 0.01, 0.0, 1, 1e-3};
    ci_result fo = tu_run(CI_MODEL_FIRST_ORDER, p, 8, 1, 0.0);
    ci_result fe = tu_run(CI_MODEL_FE, p, 16, 1, 0.0);
    double d = fabs(fo.cr_liftoff - fe.cr_raw);
    cr_log_info("w = 0.99: first-order %.4f, FE %.4f, estimate %.3g", fo.cr_liftoff, fe.cr_raw,
                fo.error_estimate);
    cr_assert(d > 0.01, "the failure no longer shows (%g)", d);
    cr_assert(tu_has_code(&fo, CI_WARN_AXIAL_WAVE_NOT_SMALL));
    cr_assert(fo.error_estimate >= d, "estimate %g below the measured %g", fo.error_estimate, d);
    /* the same first-order solve at eps_E = 1e-4 (w = 0.31) holds */
    p.eps_E = 1e-4;
    ci_result ok = tu_run(CI_MODEL_FIRST_ORDER, p, 8, 1, 0.0);
    cr_assert(ok.error_estimate < fo.error_estimate);
    ci_result_free(&fe);
}

/* The linear solution above the Euler line: C_R 1 against the first-order
   0.68 (m = 6, v = 1, e = 0.01); it warns and claims no error bound. */
Test(failures, linear_above_euler_line)
{
    ci_params p = {6.0, 1.0, 0.01, 0.0, 1, 0.0};
    ci_result lin = tu_run(CI_MODEL_LINEAR, p, 8, 1, 0.0);
    ci_result fo = tu_reference(p);
    cr_assert(fabs(lin.cr_raw - fo.cr_liftoff) > 0.2, "%g vs %g", lin.cr_raw, fo.cr_liftoff);
    cr_assert(tu_has_code(&lin, CI_WARN_LINEAR_IGNORES_NONLINEARITY));
    cr_assert_eq(lin.error_estimate, -1.0, "claims %g", lin.error_estimate);
    /* deep below the Euler line the bound is small and holds */
    ci_params q = {0.5, 0.3, 0.01, 0.0, 1, 0.0};
    lin = tu_run(CI_MODEL_LINEAR, q, 8, 1, 0.0);
    fo = tu_reference(q);
    cr_assert(fabs(lin.cr_raw - fo.cr_liftoff) <= lin.error_estimate && lin.error_estimate < 1e-3);
}

/* The first-order model with alpha f past 0.1 before the C_R moment (m = 6,
   v = 1, alpha = 0.1, eps_E = 1e-4): off by 0.8 against finite elements;
   it warns and claims no bound. */
Test(failures, first_order_alpha_f_not_small)
{
    ci_params p = {6.0, 1.0, 0.01, 0.1, 1, 1e-4};
    ci_result fo = tu_run(CI_MODEL_FIRST_ORDER, p, 8, 1, 0.0);
    ci_result fe = tu_run(CI_MODEL_FE, p, 16, 1, 0.0);
    cr_log_info("alpha 0.1: first-order %.4f, FE %.4f", fo.cr_liftoff, fe.cr_raw);
    cr_assert(fabs(fo.cr_liftoff - fe.cr_raw) > 0.1);
    cr_assert(tu_has_code(&fo, CI_WARN_ALPHA_F_BEYOND_BOUND));
    cr_assert_eq(fo.error_estimate, -1.0);
    ci_result_free(&fe);
}

/* alpha^2 not small against m (m = 0.1, v = 0.3, alpha = 0.05, eps_E = 1e-4:
   alpha^2/m = 0.025): the first-order C_R is 0.02 off the finite element
   one; it warns, and its estimate (2 alpha^2/m) covers the difference. */
Test(failures, first_order_alpha2_over_m)
{
    ci_params p = {0.1, 0.3, 0.01, 0.05, 1, 1e-4};
    ci_result fo = tu_run(CI_MODEL_FIRST_ORDER, p, 8, 1, 0.0);
    ci_result fe = tu_run(CI_MODEL_FE, p, 16, 1, 0.0);
    double d = fabs(fo.cr_liftoff - fe.cr_raw);
    cr_log_info("alpha^2/m = 0.025: first-order %.4f, FE %.4f, estimate %.3g", fo.cr_liftoff,
                fe.cr_raw, fo.error_estimate);
    cr_assert(d > 0.01, "the failure no longer shows (%g)", d);
    cr_assert(tu_has_code(&fo, CI_WARN_ALPHA_NOT_SMALL));
    cr_assert(tu_has_warning(&fo, "alpha^2/m = 0.025")); /* the ratio it names */
    cr_assert(fo.error_estimate >= d, "estimate %g below the measured %g", fo.error_estimate, d);
    ci_result_free(&fe);
}

/* Finite elements with too few elements per bay to buckle: 2 el/bay
   without the geometric term put m = 15, v = 1 (collapse, C_R -0.18) at
   the collapse boundary (C_R -0.01); the answer warns. */
Test(failures, fe_too_few_elements_to_buckle)
{
    ci_params p = {15.0, 1.0, 0.01, 0.0, 1, 1e-3};
    ci_result coarse = tu_run(CI_MODEL_FE, p, 2, 0, 0.0);
    ci_result fine = tu_run(CI_MODEL_FE, p, 32, 1, 0.0);
    cr_log_info("2 el/bay chord only: C_R %.4f, 32 el/bay %.4f", coarse.cr_raw, fine.cr_raw);
    cr_assert(fabs(coarse.cr_raw - fine.cr_raw) > 0.1);
    cr_assert(tu_has_code(&coarse, CI_WARN_FE_NO_GEOMETRIC_TERM_BUCKLES_LATE));
    ci_result r = tu_run(CI_MODEL_FE, p, 2, 1, 0.0);
    cr_assert(tu_has_code(&r, CI_WARN_FE_MESH_TOO_COARSE_TO_BUCKLE));
    ci_result_free(&r);
    r = tu_run(CI_MODEL_FE, p, 8, 1, 0.0);
    cr_assert(!tu_has_code(&r, CI_WARN_FE_MESH_TOO_COARSE_TO_BUCKLE) &&
                  !tu_has_code(&r, CI_WARN_FE_NO_GEOMETRIC_TERM_BUCKLES_LATE),
              "8 el/bay with the geometric term warns");
    ci_result_free(&r);
    ci_result_free(&coarse);
    ci_result_free(&fine);
}
