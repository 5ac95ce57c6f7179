/* test_boundary.c - the boundary points on a line (colimpact/boundary.h),
 * without JSON: each point against the test's own bisection of the
 * adaptive solve, the jump of the grazing corner, the closed linear lobe
 * at alpha 0.05, the map's curves read on the same line, the checks. */
#include "testutil.h"
#include "colimpact/boundary.h"

#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

TestSuite(boundary, .init = tu_setup);

/* Raw C_R of the adaptive solve at 1e-12 (the reference). */
static double cr_at(double m, double v, double e, double alpha)
{
    ci_params p = {m, v, e, alpha, 1, 0.0};
    ci_options o;
    ci_options_default(&o);
    o.history = 0;
    o.cr_only = 1;
    o.integrator = CI_INT_ADAPTIVE;
    o.tolerance = 1e-12;
    ci_result r;
    ci_error err;
    cr_assert_eq(ci_solve(CI_MODEL_FIRST_ORDER, &p, &o, &r, &err), CI_OK, "m %g v %g: %s", m, v,
                 err.message);
    return r.cr_raw;
}

/* The root (or jump) of C_R - level in m at v by bisection in [a, b],
   down to a relative bracket of 1e-9. */
static double bisect_m(double a, double b, double v, double e, double alpha, double level)
{
    double ga = cr_at(a, v, e, alpha) - level, gb = cr_at(b, v, e, alpha) - level;
    cr_assert((ga >= 0.0) != (gb >= 0.0), "no sign change in [%g, %g] at v %g", a, b, v);
    while (b / a - 1.0 > 1e-9) {
        double c = sqrt(a * b), gc = cr_at(c, v, e, alpha) - level;
        if ((gc >= 0.0) == (ga >= 0.0))
            a = c, ga = gc;
        else
            b = c;
    }
    return sqrt(a * b);
}

static ci_boundary find_at_v(double v, double e, double alpha)
{
    ci_boundary_req rq;
    ci_boundary_req_default(&rq);
    rq.e = e;
    rq.alpha = alpha;
    rq.fixed = v;
    rq.threads = 2;
    ci_boundary b;
    ci_error err;
    cr_assert_eq(ci_boundary_find(&rq, &b, &err), CI_OK, "v %g: %s", v, err.message);
    return b;
}

/* Every point at e = 0.01, alpha = 0 along m for seven v, against a
   bisection from +-1.5% around it: within 0.1% (the request's tolerance is
   1e-4); each level present; at v = 0.1 the C_R = 0 point is the jump near
   m = 200.7 (C_R from about +0.09 to -0.27). */
Test(boundary, points_match_a_bisection_of_the_adaptive_solve)
{
    static const double vs[] = {0.1, 0.2, 0.5, 1, 2, 5, 10};
    double worst = 0.0;
    for (size_t k = 0; k < sizeof vs / sizeof vs[0]; k++) {
        ci_boundary b = find_at_v(vs[k], 0.01, 0.0);
        int seen[2] = {0, 0};
        for (int i = 0; i < b.n; i++) {
            const ci_boundary_point *p = &b.pts[i];
            double lo = p->x * 0.985, hi = p->x * 1.015;
            if (i > 0)
                lo = fmax(lo, sqrt(b.pts[i - 1].x * p->x));
            if (i + 1 < b.n)
                hi = fmin(hi, sqrt(b.pts[i + 1].x * p->x));
            double ref = bisect_m(lo, hi, vs[k], 0.01, 0.0, p->level);
            double d = fabs(p->x / ref - 1.0);
            worst = fmax(worst, d);
            if (d > 1e-4)
                cr_log_info("v %g level %g %s: m %.8g, bisection %.8g", vs[k], p->level,
                            p->kind == CI_BOUNDARY_JUMP ? "jump" : "crossing", p->x, ref);
            cr_assert(d < 1e-3, "v %g level %g: m %.8g against the bisection's %.8g", vs[k],
                      p->level, p->x, ref);
            cr_assert(p->x_lo < p->x && p->x < p->x_hi);
            cr_assert_eq(p->region_lo, ci_region_of(p->cr_lo));
            cr_assert_eq(p->region_hi, ci_region_of(p->cr_hi));
            seen[p->level == 0.0] = 1;
        }
        cr_assert(seen[0] && seen[1], "v %g: a level is missing (%d points)", vs[k], b.n);
        if (vs[k] == 0.1) {
            const ci_boundary_point *z = NULL;
            for (int i = 0; i < b.n; i++)
                if (b.pts[i].level == 0.0)
                    z = &b.pts[i];
            cr_assert(z && z->kind == CI_BOUNDARY_JUMP, "v 0.1: the C_R = 0 point is no jump");
            cr_assert(fabs(z->x / 200.7 - 1.0) < 0.005, "the jump at m %g", z->x);
            cr_assert(z->cr_lo > 0.05 && z->cr_hi < -0.2, "C_R %g | %g", z->cr_lo, z->cr_hi);
        }
        ci_boundary_free(&b);
    }
    cr_log_info("boundary points against the bisection: worst relative difference %.2g", worst);
}

/* alpha = 0.05, v = 0.1: the linear region is a closed lobe; its left end
   (transition below, linear above) near m = 0.198. */
Test(boundary, closed_linear_lobe_left_end)
{
    ci_boundary b = find_at_v(0.1, 0.01, 0.05);
    cr_assert(b.n >= 2);
    const ci_boundary_point *p = &b.pts[0];
    cr_assert(p->level == CI_CR_LINEAR && p->region_lo == CI_REGION_TRANSITION &&
              p->region_hi == CI_REGION_LINEAR);
    double ref = bisect_m(p->x * 0.985, p->x * 1.015, 0.1, 0.01, 0.05, CI_CR_LINEAR);
    cr_assert(fabs(p->x / ref - 1.0) < 1e-3 && fabs(ref / 0.198 - 1.0) < 0.01, "m %g, ref %g", p->x,
              ref);
    ci_boundary_free(&b);
}

/* Along v at fixed m the same boundaries: at m = 11.71159 (the C_R = 0
   point of v = 1) the line along v crosses C_R = 0 at v = 1. */
Test(boundary, along_v_meets_along_m)
{
    ci_boundary a = find_at_v(1.0, 0.01, 0.0);
    double m0 = NAN;
    for (int i = 0; i < a.n; i++)
        if (a.pts[i].level == 0.0)
            m0 = a.pts[i].x;
    ci_boundary_req rq;
    ci_boundary_req_default(&rq);
    rq.e = 0.01;
    rq.vary = CI_VARY_V;
    rq.fixed = m0;
    rq.lo = 0.5;
    rq.hi = 2.0;
    rq.levels[0] = 0.0;
    rq.n_levels = 1;
    ci_boundary b;
    ci_error err;
    cr_assert_eq(ci_boundary_find(&rq, &b, &err), CI_OK, "%s", err.message);
    cr_assert_eq(b.n, 1);
    cr_assert(fabs(b.pts[0].x - 1.0) < 1e-3, "v %g", b.pts[0].x);
    ci_boundary_free(&a);
    ci_boundary_free(&b);
}

/* The default map's curves read on a line (ci_regions_on_line) agree with
   the boundary points within 1% where both see a crossing, and classify a
   point between them like its own solve. */
Test(boundary, map_curves_on_the_line)
{
    ci_regions_req rq;
    ci_regions_req_default(&rq);
    rq.e = 0.01;
    rq.threads = 2;
    ci_regions r;
    ci_error err;
    cr_assert_eq(ci_regions_compute(&rq, &r, &err), CI_OK, "%s", err.message);
    static const double vs[] = {0.2, 0.5, 1, 2, 5, 10};
    for (size_t k = 0; k < sizeof vs / sizeof vs[0]; k++) {
        ci_boundary b = find_at_v(vs[k], 0.01, 0.0);
        ci_boundary_point *c = NULL;
        int n = 0;
        cr_assert_eq(ci_regions_on_line(&r, CI_VARY_M, vs[k], &c, &n), CI_OK);
        cr_assert_eq(n, b.n, "v %g: %d map crossings, %d boundary points", vs[k], n, b.n);
        for (int i = 0; i < n; i++) {
            cr_assert_eq(c[i].level, b.pts[i].level);
            cr_assert(fabs(c[i].x / b.pts[i].x - 1.0) < 0.01, "v %g: map m %g, boundary m %g",
                      vs[k], c[i].x, b.pts[i].x);
            cr_assert_eq(c[i].region_lo, b.pts[i].region_lo);
            cr_assert_eq(c[i].region_hi, b.pts[i].region_hi);
        }
        /* a point halfway (in ln m) between the two boundaries: transition */
        double m = sqrt(b.pts[0].x * b.pts[n - 1].x), dist;
        ci_region reg;
        cr_assert_eq(ci_regions_classify(c, n, m, &reg, &dist), 0);
        cr_assert_eq(reg, ci_region_of(cr_at(m, vs[k], 0.01, 0.0)));
        free(c);
        ci_boundary_free(&b);
    }
    ci_regions_free(&r);
}

/* Bad requests name their field. */
Test(boundary, checks_name_the_field)
{
    ci_boundary_req rq;
    ci_boundary b;
    ci_error err;
#define EXPECT(stmt, fld)                                                                          \
    do {                                                                                           \
        ci_boundary_req_default(&rq);                                                              \
        stmt;                                                                                      \
        memset(&err, 0, sizeof err);                                                               \
        cr_assert_eq(ci_boundary_find(&rq, &b, &err), CI_EINVAL, "%s", #stmt);                     \
        cr_assert_str_eq(err.field, fld, "%s: %s", #stmt, err.field);                              \
        cr_assert(b.pts == NULL && b.n == 0);                                                      \
    } while (0)
    EXPECT(rq.lo = 2.0; rq.hi = 1.0, "range");
    EXPECT(rq.lo = 1e-9; rq.hi = 1.0, "range");
    EXPECT(rq.alpha = 0.1; rq.lo = 0.01; rq.hi = 1.0, "range");
    EXPECT(rq.vary = CI_VARY_V; rq.fixed = 0.01; rq.alpha = 0.1, "m");
    EXPECT(rq.fixed = -1.0, "v");
    EXPECT(rq.e = 1e3, "e");
    EXPECT(rq.N = 0, "N");
    EXPECT(rq.levels[0] = 1.5; rq.n_levels = 1, "levels");
    EXPECT(rq.n_levels = 9, "levels");
    EXPECT(rq.tol = 0.5, "tolerance");
    EXPECT(rq.scan = 2, "scan");
    EXPECT(rq.threads = -1, "threads");
#undef EXPECT
}

/* The estimate before any work covers the work a line does, in the core's
   units of work (ci_meter_seconds prices the metered counts as the
   estimate prices its own): over 40 random lines of the practical box
   (along m or v, e up to 0.1, alpha up to 0.05, parts of the default
   range, 1 to 4 levels, scan 10 to 80 per decade). */
Test(boundary, estimate_covers_the_work)
{
    unsigned long long s = 20261222ULL;
#define U()                                                                                        \
    ((double)((s = s * 6364136223846793005ULL + 1442695040888963407ULL) >> 11) / 9007199254740992.0)
    double worst = INFINITY;
    for (int k = 0; k < 40; k++) {
        ci_boundary_req rq;
        ci_boundary_req_default(&rq);
        rq.vary = U() < 0.5 ? CI_VARY_M : CI_VARY_V;
        rq.e = 0.1 * U();
        rq.alpha = U() < 0.5 ? 0.0 : 0.05 * U();
        rq.fixed = rq.vary == CI_VARY_M ? 0.03 * pow(1000.0, U()) : 0.05 * pow(2e4, U());
        if (U() < 0.5) {
            double a = U(), b = U();
            double lo = fmin(a, b), hi = fmax(a, b) + 0.05;
            rq.lo = rq.vary == CI_VARY_M ? fmax(0.01, 4 * rq.alpha * rq.alpha) * pow(1e5, lo / 1.05)
                                         : 0.03 * pow(1000.0, lo / 1.05);
            rq.hi = rq.vary == CI_VARY_M ? 1000.0 * pow(1e-5, 1.0 - hi / 1.05)
                                         : 30.0 * pow(1e-3, 1.0 - hi / 1.05);
        }
        rq.n_levels = 1 + (int)(U() * 4);
        for (int l = 0; l < rq.n_levels; l++)
            rq.levels[l] = 1.0 - 1.2 * U();
        rq.scan = 10 + (int)(U() * 70);
        if (rq.vary == CI_VARY_V && 2 * rq.alpha * rq.alpha >= rq.fixed)
            rq.alpha = 0.0;
        ci_work w;
        ci_boundary_estimate(&rq, &w);
        ci_meter mt;
        ci_meter_reset(&mt);
        rq.solve.meter = &mt;
        ci_boundary b;
        ci_error err;
        ci_status st = ci_boundary_find(&rq, &b, &err);
        if (st != CI_OK) {
            cr_log_info("line %d refused: %s (%s)", k, err.message, err.field);
            continue;
        }
        double r = w.seconds / ci_meter_seconds(&mt);
        worst = fmin(worst, r);
        cr_assert(r >= 1.0, "line %d (%s at %g, %d levels, scan %d): estimate %g s, work %g s", k,
                  rq.vary == CI_VARY_M ? "m" : "v", rq.fixed, rq.n_levels, rq.scan, w.seconds,
                  ci_meter_seconds(&mt));
        ci_boundary_free(&b);
    }
#undef U
    cr_log_info("boundary estimate / work: smallest %.3g over 40 lines", worst);
}
