/* test_warnings.c - the warning codes: every code has its own stable name,
 * every recorded warning its code beside its text, and a scene for each
 * warning that one can provoke cheaply, asserting the code (not the text).
 * The finite element run's own limits are provoked in test_fe_limits.c, the
 * failure map's warnings in test_failures.c, auto's in test_auto.c; the
 * names against api/openapi.yaml in tests/integration/test_http.py. */
#include "testutil.h"

#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

TestSuite(warnings, .init = tu_setup);

Test(warnings, every_code_has_a_distinct_snake_case_name)
{
    for (int c = 0; c < CI_WARN_COUNT; c++) {
        const char *name = ci_warning_name((ci_warning_code)c);
        cr_assert_not_null(name, "code %d has no name", c);
        cr_assert(name[0] != '\0', "code %d has an empty name", c);
        cr_assert_str_neq(name, "unknown", "code %d reads as unknown", c);
        cr_assert(strspn(name, "abcdefghijklmnopqrstuvwxyz_") == strlen(name) && name[0] != '_',
                  "%s is not snake_case", name);
        for (int d = 0; d < c; d++)
            cr_assert_str_neq(name, ci_warning_name((ci_warning_code)d), "codes %d and %d", d, c);
    }
    cr_assert_str_eq(ci_warning_name(CI_WARN_COUNT), "unknown");
    cr_assert_str_eq(ci_warning_name((ci_warning_code)-1), "unknown");
}

/* A solve with the options o (history 0 unless o says otherwise). */
static ci_result solve(ci_model model, ci_params p, const ci_options *o)
{
    ci_result r;
    ci_error e;
    memset(&r, 0, sizeof r);
    cr_assert_eq(ci_solve(model, &p, o, &r, &e), CI_OK, "%s", e.message);
    return r;
}

static ci_options quiet(void)
{
    ci_options o;
    ci_options_default(&o);
    o.history = 0;
    return o;
}

/* The codes, one for each warning, in the order of the warnings. */
static void expect_codes(const ci_result *r, const ci_warning_code *want, int n)
{
    cr_assert_eq(r->n_warnings, n, "%d warnings, %d expected (first: %s)", r->n_warnings, n,
                 r->n_warnings ? r->warnings[0] : "none");
    for (int i = 0; i < n; i++)
        cr_expect_eq(r->warning_codes[i], want[i], "warning %d is %s, not %s: %s", i,
                     ci_warning_name(r->warning_codes[i]), ci_warning_name(want[i]),
                     r->warnings[i]);
}

Test(warnings, linear_ignores_damping)
{
    ci_options o = quiet();
    o.c_u = 0.1;
    ci_result r = solve(CI_MODEL_LINEAR, (ci_params){1.0, 0.3, 0.0, 0.0, 1, 0.0}, &o);
    expect_codes(&r, (ci_warning_code[]){CI_WARN_LINEAR_IGNORES_DAMPING}, 1);
    ci_result_free(&r);
}

Test(warnings, linear_ignores_nonlinearity_and_alpha_not_small)
{
    ci_options o = quiet();
    ci_result r = solve(CI_MODEL_LINEAR, (ci_params){0.5, 1.85, 0.0, 0.16, 1, 0.0}, &o);
    expect_codes(
        &r, (ci_warning_code[]){CI_WARN_ALPHA_NOT_SMALL, CI_WARN_LINEAR_IGNORES_NONLINEARITY}, 2);
    ci_result_free(&r);
}

/* Axial inertia: w = pi v sqrt(eps_E) = 0.094 stays below 0.1, but
   sqrt(m)/sqrt(eps_E) = 3.2 transits per contact are few. */
Test(warnings, few_axial_transits)
{
    ci_options o = quiet();
    ci_result r = solve(CI_MODEL_FIRST_ORDER, (ci_params){0.1, 0.3, 0.01, 0.0, 1, 0.01}, &o);
    expect_codes(&r, (ci_warning_code[]){CI_WARN_FEW_AXIAL_TRANSITS}, 1);
    ci_result_free(&r);
}

/* Overdamped (zeta_u = 3): the load decays without ever reaching zero, so
   the end stays on the wall up to the cap. */
Test(warnings, end_never_left_wall)
{
    ci_params p = {6.0, 0.3, 0.0, 0.0, 1, 0.0};
    ci_options o = quiet();
    o.c_u = 2.0 * 3.0 * p.v * sqrt(p.m);
    ci_result r = solve(CI_MODEL_FIRST_ORDER, p, &o);
    expect_codes(
        &r, (ci_warning_code[]){CI_WARN_SEPARATION_NOT_PROVEN, CI_WARN_END_NEVER_LEFT_WALL}, 2);
    cr_assert(!r.cr_found);
    ci_result_free(&r);
}

/* A heavy mass in collapse: the end rebounds more often than the contacts
   itemised. */
Test(warnings, contacts_truncated)
{
    ci_options o = quiet();
    ci_result r = solve(CI_MODEL_FIRST_ORDER, (ci_params){1000.0, 1.0, 0.01, 0.0, 1, 0.0}, &o);
    cr_assert(r.n_contacts > CI_MAX_CONTACTS, "%d contacts", r.n_contacts);
    cr_assert(tu_has_code(&r, CI_WARN_CONTACTS_TRUNCATED));
    ci_result_free(&r);
}

/* Forced just above rk4's limit with a light mass (m = 0.05), the run
   stays bounded: it answers, with the warning. */
Test(warnings, step_above_stability_limit)
{
    ci_params p = {0.05, 0.2, 0.01, 0.0, 1, 0.0};
    ci_options o = quiet();
    o.integrator = CI_INT_RK4;
    ci_result r0 = solve(CI_MODEL_FIRST_ORDER, p, &o);
    o.step = 1.0001 * r0.step_limit;
    o.allow_unstable = 1;
    ci_result r = solve(CI_MODEL_FIRST_ORDER, p, &o);
    expect_codes(&r, (ci_warning_code[]){CI_WARN_STEP_ABOVE_STABILITY_LIMIT}, 1);
    ci_result_free(&r);
    ci_result_free(&r0);
}

/* Finite elements refined to a tolerance they cannot reach within
   CI_FE_AUTO_MAX elements per bay. */
Test(warnings, fe_mesh_tolerance_not_met)
{
    ci_options o = quiet();
    o.accuracy = 1e-7;
    o.fe_elements = 0;
    ci_result r = solve(CI_MODEL_FE, (ci_params){6.0, 1.0, 0.01, 0.0, 1, 1e-3}, &o);
    cr_assert_eq(r.fe_elements, CI_FE_AUTO_MAX);
    cr_assert(tu_has_code(&r, CI_WARN_FE_MESH_TOLERANCE_NOT_MET));
    ci_result_free(&r);
}

/* Every finite element answer that ends off the wall says its separation
   was judged from the motion; the wall scene's short separations are
   counted as contact and said so. */
Test(warnings, fe_separation_judged_and_short_separations)
{
    ci_options o = quiet();
    o.fe_elements = 8;
    ci_result r = solve(CI_MODEL_FE, (ci_params){15.809, 0.74, 0.0, 0.05, 1, 1e-3}, &o);
    cr_assert(tu_has_code(&r, CI_WARN_SEPARATION_JUDGED_FROM_MOTION));
    cr_assert(tu_has_code(&r, CI_WARN_SHORT_SEPARATIONS_MERGED));
    ci_result_free(&r);
    o.fe_scene = 1;
    r = solve(CI_MODEL_FE, (ci_params){1.0, 0.3, 0.01, 0.0, 1, 1e-3}, &o);
    cr_assert(tu_has_code(&r, CI_WARN_SEPARATION_JUDGED_FROM_MOTION), "%d warnings", r.n_warnings);
    ci_result_free(&r);
}

/* A very fast impact on 3 el/bay: elements turn past 1 rad, the run stops
   there, before the end has left the wall. */
Test(warnings, fe_stopped_element_rotation)
{
    ci_options o = quiet();
    o.fe_elements = 3;
    ci_result r = solve(CI_MODEL_FE, (ci_params){3.0, 20.0, 0.01, 0.0, 1, 5e-3}, &o);
    cr_assert(tu_has_code(&r, CI_WARN_FE_STOPPED_ELEMENT_ROTATION));
    cr_assert(tu_has_code(&r, CI_WARN_FE_ELEMENT_ROTATION_LARGE));
    cr_assert(tu_has_code(&r, CI_WARN_END_NEVER_LEFT_WALL));
    cr_assert(tu_has_code(&r, CI_WARN_FE_MESH_TOO_COARSE_TO_BUCKLE));
    ci_result_free(&r);
}

/* The codes stand beside the texts one for one, whatever the model. */
Test(warnings, codes_beside_texts)
{
    ci_options o = quiet();
    ci_params p = {6.0, 10.0, 0.01, 0.0, 1, 1e-3};
    ci_model models[] = {CI_MODEL_LINEAR, CI_MODEL_FIRST_ORDER, CI_MODEL_AUTO};
    for (int k = 0; k < 3; k++) {
        ci_result r = solve(models[k], p, &o);
        cr_assert(r.n_warnings > 0, "%s: no warning", ci_model_name(models[k]));
        for (int i = 0; i < r.n_warnings; i++) {
            cr_assert(r.warnings[i][0] != '\0');
            cr_assert((int)r.warning_codes[i] >= 0 && r.warning_codes[i] < CI_WARN_COUNT);
        }
        ci_result_free(&r);
    }
}
