/* test_design.c - allowable impact speed and mass in SI (colimpact/design.h)
 * without JSON, for the README's aluminium tube: each interval end solved
 * at 0.99x and 1.01x in SI lands in the regions the answer names, the
 * mass and speed lines agree, a column given in SI is on the same line as
 * its nondimensional point. */
#include "testutil.h"
#include "colimpact/design.h"

#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

TestSuite(design, .init = tu_setup);

/* The README's tube: aluminium, 25 mm outside, 1 mm wall, 1 m long, with
   50 kg attached, imperfection 1 mm (L/1000). */
static ci_physical tube(void)
{
    ci_physical ph;
    memset(&ph, 0, sizeof ph);
    ph.E = 70e9;
    ph.rho = 2700.0;
    ph.A = 7.54e-5;
    ph.r = 8.49e-3;
    ph.L = 1.0;
    ph.N = 1;
    ph.mass = 50.0;
    ph.v0 = 1.0;
    ph.imperfection = 1e-3;
    return ph;
}

/* The region of the tube at speed v0 (m/s) and mass (kg), solved in SI by
   the first-order model (adaptive, 1e-10, as the design's solves). */
static ci_region region_si(double v0, double mass)
{
    ci_physical ph = tube();
    ph.v0 = v0;
    ph.mass = mass;
    ci_params p;
    ci_scales sc;
    ci_error err;
    cr_assert_eq(ci_physical_to_params(&ph, &p, &sc, &err), CI_OK, "%s", err.message);
    ci_options o;
    ci_options_default(&o);
    o.history = 0;
    o.cr_only = 1;
    o.integrator = CI_INT_ADAPTIVE;
    o.tolerance = 1e-10;
    ci_result r;
    cr_assert_eq(ci_solve(CI_MODEL_FIRST_ORDER, &p, &o, &r, &err), CI_OK, "%s", err.message);
    return r.region;
}

static ci_design design(ci_vary free, ci_target target)
{
    ci_design_req rq;
    ci_design_req_default(&rq);
    rq.ph = tube();
    rq.free = free;
    rq.target = target;
    rq.threads = 2;
    ci_design d;
    ci_error err;
    cr_assert_eq(ci_design_find(&rq, &d, &err), CI_OK, "%s", err.message);
    return d;
}

/* Each boundary end of each interval: inside at 0.99x (or 1.01x below), the
   region across at the other side. */
static void check_ends(ci_vary free, ci_target target)
{
    ci_design d = design(free, target);
    cr_assert(d.n_ok >= 1, "no allowable interval");
    int checked = 0;
    for (int i = 0; i < d.n_ok; i++) {
        const ci_design_interval *iv = &d.ok[i];
        cr_assert(iv->lo < iv->hi && fabs(iv->hi_nd / iv->hi / d.per_si - 1.0) < 1e-12);
        for (int k = 0; k < 2; k++) {
            const ci_design_end *e = &d.ends[2 * i + k];
            if (e->point < 0)
                continue;
            const ci_boundary_point *p = &d.line.pts[e->point];
            double x = (k ? iv->hi : iv->lo), in = k ? 0.99 : 1.01, out = k ? 1.01 : 0.99;
            ci_region a = free == CI_VARY_V ? region_si(x * in, 50.0) : region_si(1.0, x * in);
            ci_region b = free == CI_VARY_V ? region_si(x * out, 50.0) : region_si(1.0, x * out);
            int a_ok = target == CI_TARGET_LINEAR ? a == CI_REGION_LINEAR : a != CI_REGION_COLLAPSE;
            int b_ok = target == CI_TARGET_LINEAR ? b == CI_REGION_LINEAR : b != CI_REGION_COLLAPSE;
            cr_assert(a_ok && !b_ok, "end %g (%s): %s inside, %s outside", x, k ? "upper" : "lower",
                      ci_region_name(a), ci_region_name(b));
            cr_assert_eq(k ? p->region_lo : p->region_hi, a);
            cr_assert_eq(k ? p->region_hi : p->region_lo, b);
            checked++;
        }
    }
    cr_assert(checked >= 1);
    ci_design_free(&d);
}

Test(design, speed_for_linear)
{
    check_ends(CI_VARY_V, CI_TARGET_LINEAR);
}

Test(design, speed_for_no_collapse)
{
    check_ends(CI_VARY_V, CI_TARGET_NO_COLLAPSE);
}

Test(design, mass_for_linear)
{
    check_ends(CI_VARY_M, CI_TARGET_LINEAR);
}

Test(design, mass_for_no_collapse)
{
    check_ends(CI_VARY_M, CI_TARGET_NO_COLLAPSE);
}

/* The speed line's no-collapse end (at 50 kg) and the mass line's at that
   speed meet: the same point of the (m, v) plane within 0.1%. */
Test(design, speed_and_mass_lines_meet)
{
    ci_design s = design(CI_VARY_V, CI_TARGET_NO_COLLAPSE);
    double v0 = s.ok[0].hi;
    ci_design_req rq;
    ci_design_req_default(&rq);
    rq.ph = tube();
    rq.ph.v0 = v0;
    rq.free = CI_VARY_M;
    rq.target = CI_TARGET_NO_COLLAPSE;
    rq.lo = 5.0;
    rq.hi = 500.0;
    ci_design m;
    ci_error err;
    cr_assert_eq(ci_design_find(&rq, &m, &err), CI_OK, "%s", err.message);
    cr_assert(m.n_ok >= 1 && m.ok[0].hi_end == 0);
    cr_assert(fabs(m.ok[0].hi / 50.0 - 1.0) < 1e-3, "mass %g at v0 %g", m.ok[0].hi, v0);
    ci_design_free(&s);
    ci_design_free(&m);
}

/* Bad input names the physical field or the target. */
Test(design, checks_name_the_field)
{
    ci_design_req rq;
    ci_design d;
    ci_error err;
    ci_design_req_default(&rq);
    rq.ph = tube();
    rq.ph.E = -1.0;
    cr_assert_eq(ci_design_find(&rq, &d, &err), CI_EINVAL);
    cr_assert_str_eq(err.field, "physical.E");
    rq.ph = tube();
    rq.target = (ci_target)7;
    cr_assert_eq(ci_design_find(&rq, &d, &err), CI_EINVAL);
    cr_assert_str_eq(err.field, "target");
    rq.target = CI_TARGET_LINEAR;
    rq.lo = 10.0;
    rq.hi = 1.0;
    cr_assert_eq(ci_design_find(&rq, &d, &err), CI_EINVAL);
    cr_assert_str_eq(err.field, "range");
}

/* Imperfection 0.2-2 mm and angle 0-2 degrees: the worst sample's first
   interval ends at or below every sample's own end (the corners checked
   one by one), the intervals that hold everywhere end there, C_R across
   the samples at the worst end spans the target's edge; a range of one
   value is the plain design. */
Test(design, worst_case_over_imperfection_and_angle)
{
    ci_design_req rq;
    ci_design_req_default(&rq);
    rq.ph = tube();
    rq.free = CI_VARY_V;
    rq.target = CI_TARGET_NO_COLLAPSE;
    rq.threads = 2;
    ci_design_ranges rg = {0.2e-3, 2e-3, 0.0, 2.0, 3};
    ci_design_worst w;
    ci_error err;
    cr_assert_eq(ci_design_worst_case(&rq, &rg, &w, &err), CI_OK, "%s", err.message);
    cr_assert_eq(w.n_samples, 9);
    cr_assert(w.worst.n_ok >= 1 && w.n_ok >= 1);
    double worst_end = w.worst.ok[0].hi;
    cr_assert_eq(w.ok[0].hi, worst_end, "everywhere %g, worst %g", w.ok[0].hi, worst_end);
    const double imps[2] = {0.2e-3, 2e-3}, angs[2] = {0.0, 2.0};
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            ci_design_req q = rq;
            q.ph.imperfection = imps[i];
            q.ph.angle_deg = angs[j];
            ci_design d;
            cr_assert_eq(ci_design_find(&q, &d, &err), CI_OK, "%s", err.message);
            cr_assert(d.n_ok >= 1 && d.ok[0].hi >= worst_end, "corner (%g, %g): %g below %g",
                      imps[i], angs[j], d.ok[0].hi, worst_end);
            ci_design_free(&d);
        }
    cr_assert(w.cr_min <= 1e-6 && w.cr_max > w.cr_min, "C_R across: %g .. %g", w.cr_min, w.cr_max);
    cr_log_info("worst at imperfection %g m, angle %g deg: v0 <= %g m/s; C_R there %g .. %g", w.imp,
                w.ang, worst_end, w.cr_min, w.cr_max);
    ci_design_worst_free(&w);
    /* a range of one value: the plain design */
    ci_design_ranges one = {1e-3, 1e-3, 0.0, 0.0, 0};
    cr_assert_eq(ci_design_worst_case(&rq, &one, &w, &err), CI_OK);
    ci_design plain;
    cr_assert_eq(ci_design_find(&rq, &plain, &err), CI_OK);
    cr_assert_eq(w.n_samples, 1);
    cr_assert_eq(w.ok[0].hi, plain.ok[0].hi);
    ci_design_free(&plain);
    ci_design_worst_free(&w);
    ci_design_ranges bad = {2e-3, 1e-3, 0.0, 0.0, 0};
    cr_assert_eq(ci_design_worst_case(&rq, &bad, &w, &err), CI_EINVAL);
    cr_assert_str_eq(err.field, "physical.imperfection");
}

/* The estimate before any work covers a design's work (the line and the
   solves at its ends), in the core's units of work: the four designs of
   the tube, and the mass line over a wide range. */
Test(design, estimate_covers_the_work)
{
    for (int k = 0; k < 5; k++) {
        ci_design_req rq;
        ci_design_req_default(&rq);
        rq.ph = tube();
        rq.free = k % 2 ? CI_VARY_M : CI_VARY_V;
        rq.target = k / 2 % 2 ? CI_TARGET_NO_COLLAPSE : CI_TARGET_LINEAR;
        if (k == 4) { /* the mass line, 0.1 kg to 5 t */
            rq.free = CI_VARY_M;
            rq.lo = 0.1;
            rq.hi = 5000.0;
        }
        ci_work w;
        ci_design_estimate(&rq, &w);
        ci_meter mt;
        ci_meter_reset(&mt);
        rq.solve.meter = &mt;
        ci_design d;
        ci_error err;
        cr_assert_eq(ci_design_find(&rq, &d, &err), CI_OK, "%s", err.message);
        cr_assert(w.seconds >= ci_meter_seconds(&mt), "design %d: estimate %g, work %g", k,
                  w.seconds, ci_meter_seconds(&mt));
        cr_log_info("design %d: estimate / work %.3g", k, w.seconds / ci_meter_seconds(&mt));
        ci_design_free(&d);
    }
}
