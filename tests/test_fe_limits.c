/* test_fe_limits.c - where the finite element model stops being right and
 * what it says then: a column folded under a heavy fast mass, a late
 * response that diverges after the C_R moment, elements turning far against
 * their chords (mesh too coarse), and the critical step in tension.  Each
 * case answers with the converged primary results and a warning naming the
 * limit, never an error that loses them and never silent numbers. */
#include "fe_beam.h"
#include "testutil.h"

#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

TestSuite(fe_limits, .init = tu_setup);

static ci_status fe_full(ci_params p, int n, int cr_only, ci_result *r, ci_error *e)
{
    ci_options o;
    ci_options_default(&o);
    o.history = 0;
    o.fe_elements = n;
    o.cr_only = cr_only;
    memset(e, 0, sizeof *e);
    return ci_solve(CI_MODEL_FE, &p, &o, r, e);
}

/* m = 100, v = 10, eps_E = 5e-3: deep collapse, the mass drives on at 97%
   of its speed and folds the column; without a stop it would pass through
   the wall (before the guard this full solve diverged with an error). */
Test(fe_limits, folded_column_stops_with_warning)
{
    ci_params p = {100.0, 10.0, 0.01, 0.0, 1, 5e-3};
    ci_result full, cr;
    ci_error e;
    cr_assert_eq(fe_full(p, 8, 0, &full, &e), CI_OK, "%s", e.message);
    cr_assert_eq(fe_full(p, 8, 1, &cr, &e), CI_OK, "%s", e.message);
    cr_log_info("folded: C_R %.5f, stopped at tau %.4g, %d warnings", full.cr_raw, full.tau_end,
                full.n_warnings);
    cr_assert(tu_has_code(&full, CI_WARN_FE_COLUMN_FOLDED), "no fold warning");
    cr_assert(full.cr_found && full.cr_raw < 0.0, "collapse C_R %g", full.cr_raw);
    cr_assert_eq(full.cr_raw, cr.cr_raw, "full %.17g vs cr_only %.17g", full.cr_raw, cr.cr_raw);
    cr_assert_eq(full.peak_load_primary, cr.peak_load_primary);
    /* the mass has come within half a column length of the wall: u_bar is in
       units of l eps_E, so its travel is -u0 eps_E l */
    cr_assert(-full.final_velocity > 0.9, "mass velocity at the stop %g", full.final_velocity);
    ci_result_free(&full);
    ci_result_free(&cr);
}

/* m = 100, v = 3, eps_E = 1e-4, 8 el/bay: after some 160 re-contacts of the
   wall node the late response loses its energy balance; the run stops there
   with a warning and keeps the primary answer. */
Test(fe_limits, late_divergence_keeps_primary_answer)
{
    ci_params p = {100.0, 3.0, 0.01, 0.0, 1, 1e-4};
    ci_result full, cr;
    ci_error e;
    cr_assert_eq(fe_full(p, 8, 0, &full, &e), CI_OK, "%s", e.message);
    cr_assert_eq(fe_full(p, 8, 1, &cr, &e), CI_OK, "%s", e.message);
    cr_log_info("late divergence: C_R %.5f, energy balance %.3g, tau_end %.4g", full.cr_raw,
                full.energy_drift, full.tau_end);
    /* the balance never exceeds the 25% the run stops at, so the warning is
       what says the run diverged */
    cr_assert(tu_has_code(&full, CI_WARN_FE_LATE_RESPONSE_DIVERGED), "no divergence warning");
    cr_assert(full.energy_drift > 0.1 && full.energy_drift <= 0.25, "energy balance %g",
              full.energy_drift);
    cr_assert(full.tau_end > full.tau_cr, "stopped before the C_R moment");
    cr_assert_eq(full.cr_raw, cr.cr_raw);
}

/* A run whose energy balance is lost before the C_R moment has no answer:
   a fixed step 1.5 times the critical one (allow_unstable) is an error
   naming options.step, never numbers. */
Test(fe_limits, early_divergence_is_an_error)
{
    ci_params p = {6.0, 1.0, 0.01, 0.0, 1, 1e-3};
    ci_options o;
    ci_options_default(&o);
    o.history = 0;
    ci_result r;
    ci_error e;
    cr_assert_eq(ci_solve(CI_MODEL_FE, &p, &o, &r, &e), CI_OK);
    o.step = 1.5 * r.step_limit;
    o.allow_unstable = 1;
    ci_result_free(&r);
    cr_assert_eq(ci_solve(CI_MODEL_FE, &p, &o, &r, &e), CI_EUNSTABLE);
    cr_assert_str_eq(e.field, "options.step");
    cr_assert(strstr(e.message, "diverged"), "%s", e.message);
}

/* Too coarse a mesh for the deformation: 4 el/bay in a fast collapse turns
   elements beyond 0.5 rad against their chords; the answer says from when. */
Test(fe_limits, coarse_mesh_rotation_warning)
{
    ci_params p = {6.0, 10.0, 0.01, 0.0, 1, 5e-3};
    ci_result r;
    ci_error e;
    cr_assert_eq(fe_full(p, 4, 0, &r, &e), CI_OK, "%s", e.message);
    cr_assert(tu_has_code(&r, CI_WARN_FE_ELEMENT_ROTATION_LARGE), "no rotation warning");
    ci_result_free(&r);
    /* a gentle linear-region impact never comes near the limit */
    ci_params q = {1.0, 0.3, 0.01, 0.0, 1, 1e-3};
    cr_assert_eq(fe_full(q, 4, 0, &r, &e), CI_OK, "%s", e.message);
    cr_assert(!tu_has_code(&r, CI_WARN_FE_ELEMENT_ROTATION_LARGE));
    ci_result_free(&r);
}

/* Tension stiffens the bending modes: the critical step shrinks with it and
   stays the chord-only value in compression and at rest. */
Test(fe_limits, critical_step_follows_tension)
{
    fe_beam el;
    const double r = 0.01, L = 0.125;
    fe_beam_init(&el, (fe_xy){0.0, 0.0}, (fe_xy){L, 0.0}, (fe_section){1.0, r * r, 1.0, r * r}, 1);
    double d0 = fe_beam_dt_crit(&el, L, 0.0);
    cr_assert_float_eq(fe_beam_dt_crit(&el, L, -0.05), d0, 1e-15);
    double d1 = fe_beam_dt_crit(&el, L, 0.05);
    cr_assert(d1 < d0, "tension %g vs rest %g", d1, d0);
    /* the bound is the largest eigenvalue of the element's lumped system with
       the geometric stiffness: check it by power iteration on the 6x6
       tangent of fe_beam_force (finite differences), at N = 0.05 */
    double q[6] = {0.0, 0.0, 0.0, L * (1.0 + 0.05), 0.0, 0.0}, K[6][6];
    for (int j = 0; j < 6; j++) { /* central differences of the internal force */
        double fp[6], fm[6], h = 1e-7 * (j % 3 == 2 ? 1.0 : L), save = q[j];
        q[j] = save + h;
        fe_beam_force(&el, q, q + 3, fp, NULL);
        q[j] = save - h;
        fe_beam_force(&el, q, q + 3, fm, NULL);
        q[j] = save;
        for (int i = 0; i < 6; i++)
            K[i][j] = (fp[i] - fm[i]) / (2.0 * h);
    }
    double mass[6] = {0.5 * L, 0.5 * L, 0.5 * r * r * L, 0.5 * L, 0.5 * L, 0.5 * r * r * L};
    double x[6] = {0.3, 1.0, -0.7, 0.2, -1.0, 0.9}, lam = 0.0;
    for (int it = 0; it < 2000; it++) {
        double y[6], nrm = 0.0;
        for (int i = 0; i < 6; i++) {
            y[i] = 0.0;
            for (int j = 0; j < 6; j++)
                y[i] += K[i][j] * x[j] / sqrt(mass[i] * mass[j]);
            nrm += y[i] * y[i];
        }
        nrm = sqrt(nrm);
        lam = nrm;
        for (int i = 0; i < 6; i++)
            x[i] = y[i] / nrm;
    }
    double dt_exact = 2.0 / sqrt(lam);
    double Lt = L * 1.05;
    cr_log_info("dt_crit at N = 0.05: bound %.6g, exact %.6g", fe_beam_dt_crit(&el, Lt, 0.05),
                dt_exact);
    cr_assert(fe_beam_dt_crit(&el, Lt, 0.05) <= dt_exact * (1.0 + 1e-9),
              "bound %g above the exact critical step %g", fe_beam_dt_crit(&el, Lt, 0.05),
              dt_exact);
}

/* The rotary inertia study (docs/model.md, the finite element model).  The physical rho I l0/2
   converges with the mesh; raising it so that the axial limit governs the
   step (options.fe_scaled_inertia) takes fewer steps but moves C_R by an
   amount that changes with the mesh (measured, m = 6, v = 1: +0.0014 at
   8 el/bay and +0.002 at 16 for eps_E = 1e-3; +0.012 at 8 for 5e-3, four
   times the mesh error there; none once elements are shorter than
   sqrt(12) r, where the option cannot act). */
Test(fe_limits, rotary_inertia_study)
{
    const double eps[] = {1e-3, 5e-3};
    for (int k = 0; k < 2; k++) {
        ci_params p = {6.0, 1.0, 0.01, 0.0, 1, eps[k]};
        double cr[2][3];
        long steps[2][3];
        const int ns[3] = {8, 16, 32};
        for (int sc = 0; sc < 2; sc++)
            for (int j = 0; j < 3; j++) {
                ci_options o;
                ci_options_default(&o);
                o.history = 0;
                o.cr_only = 1;
                o.fe_elements = ns[j];
                o.fe_scaled_inertia = sc;
                ci_result r;
                ci_error e;
                cr_assert_eq(ci_solve(CI_MODEL_FE, &p, &o, &r, &e), CI_OK, "%s", e.message);
                cr[sc][j] = r.cr_raw;
                steps[sc][j] = r.steps;
            }
        cr_log_info("eps_E %g: physical C_R %.5f %.5f %.5f (steps %ld %ld %ld); scaled %.5f %.5f "
                    "%.5f (steps %ld %ld %ld)",
                    eps[k], cr[0][0], cr[0][1], cr[0][2], steps[0][0], steps[0][1], steps[0][2],
                    cr[1][0], cr[1][1], cr[1][2], steps[1][0], steps[1][1], steps[1][2]);
        /* physical: the mesh differences shrink */
        cr_assert(fabs(cr[0][2] - cr[0][1]) < fabs(cr[0][1] - cr[0][0]));
        /* scaled: fewer steps at every mesh where it applies (8 el/bay) */
        cr_assert(steps[1][0] < 0.8 * steps[0][0], "steps %ld vs %ld", steps[1][0], steps[0][0]);
        /* its C_R shift at 8 el/bay, against the physical mesh's own error
           there (against 32 el/bay) */
        double shift = fabs(cr[1][0] - cr[0][0]), mesh = fabs(cr[0][0] - cr[0][2]);
        cr_log_info("eps_E %g, 8 el/bay: scaled-inertia shift %.2e, mesh error %.2e", eps[k], shift,
                    mesh);
        cr_assert(shift > 1e-4, "the scaled inertia changes nothing (%g)", shift);
        if (eps[k] > 2e-3)
            cr_assert(shift > mesh, "at eps_E %g the shift %g is below the mesh error %g", eps[k],
                      shift, mesh);
    }
}

/* A late response whose energy balance is off by more than 1% (but not
   diverged) says so, with the balance up to the C_R moment beside it
   (m = 6, v = 3, eps_E = 5e-3, 8 el/bay: 1.4% over the run, 0.03% before
   the primary rebound); a clean run does not warn. */
Test(fe_limits, late_energy_balance_warning)
{
    ci_result r;
    ci_error e;
    cr_assert_eq(fe_full((ci_params){6.0, 3.0, 0.01, 0.0, 1, 5e-3}, 8, 0, &r, &e), CI_OK, "%s",
                 e.message);
    cr_log_info("energy balance %.3g over the run", r.energy_drift);
    cr_assert(r.energy_drift > 0.01, "the case no longer shows the failure (%g)", r.energy_drift);
    cr_assert(tu_has_code(&r, CI_WARN_FE_ENERGY_BALANCE_OFF), "%g without a warning",
              r.energy_drift);
    ci_result_free(&r);
    cr_assert_eq(fe_full((ci_params){6.0, 1.0, 0.01, 0.0, 1, 1e-3}, 8, 0, &r, &e), CI_OK);
    cr_assert(r.energy_drift < 0.01 && !tu_has_code(&r, CI_WARN_FE_ENERGY_BALANCE_OFF));
    ci_result_free(&r);
}

/* C_R hanging on the sustained-lift-off threshold (m = 4.5, v = 1,
   alpha_bar = 0.05, eps_E = 5e-3, 8 el/bay): at the automatic step the
   separation that gives C_R (0.33) lasts 1.07 of 2l/c; at a quarter of the
   critical step it falls short and is merged, and C_R (0.64) comes from the
   next lift-off.  Both answers say so. */
Test(fe_limits, cr_near_the_lift_off_threshold)
{
    ci_params p = {4.5, 1.0, 0.01, 0.05, 1, 5e-3};
    ci_result a, b;
    ci_error e;
    cr_assert_eq(fe_full(p, 8, 0, &a, &e), CI_OK, "%s", e.message);
    ci_options o;
    ci_options_default(&o);
    o.history = 0;
    o.fe_elements = 8;
    o.step = 0.25 * a.step_limit;
    cr_assert_eq(ci_solve(CI_MODEL_FE, &p, &o, &b, &e), CI_OK, "%s", e.message);
    cr_log_info("automatic step C_R %.4f, quarter step C_R %.4f", a.cr_raw, b.cr_raw);
    cr_assert(fabs(a.cr_raw - b.cr_raw) > 0.1, "the case no longer flips (%g, %g)", a.cr_raw,
              b.cr_raw);
    cr_assert(tu_has_code(&a, CI_WARN_CR_SEPARATION_NEAR_THRESHOLD));
    cr_assert(tu_has_code(&b, CI_WARN_SHORT_SEPARATIONS_MERGED_NEAR_THRESHOLD));
    ci_result_free(&a);
    ci_result_free(&b);
}
