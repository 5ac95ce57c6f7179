/* test_sweep.c - ci_sweep (parallel sweeps along m or v) against single
 * solves, its argument checks, the paper's sweeps (Figs. 8, 9, 12, 14 of
 * the source paper; docs/model.md, the paper's results), and Hoff's constant-rate problem
 * (ci_hoff_ultimate), the m -> infinity limit of the primary peak load.
 * The measured numbers are logged (run with --verbose to see them). */
#include "colimpact/hoff.h"
#include "colimpact/sweep.h"
#include "testutil.h"

#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

TestSuite(sweep, .init = tu_setup);

#define NMAX 128

static ci_options sweep_options(void)
{
    ci_options o;
    ci_options_default(&o);
    return o;
}

/* Sweep base along vary over values[0..n-1] (2 threads); asserts success. */
static void do_sweep(ci_model model, ci_params base, ci_vary vary, const double *values, int n,
                     ci_sweep_point *out)
{
    ci_options o = sweep_options();
    ci_error e;
    ci_status st = ci_sweep(&(ci_sweep_req){model, &base, &o, vary, values, n, 2}, out, &e);
    cr_assert_eq(st, CI_OK, "sweep failed: %s (%s)", e.message, e.field);
    for (int i = 0; i < n; i++)
        cr_assert_eq(out[i].status, CI_OK, "point %d (%g) failed: %s", i, values[i],
                     ci_status_name(out[i].status));
}

static void log_space(double lo, double hi, int n, double *x)
{
    for (int i = 0; i < n; i++)
        x[i] = lo * pow(hi / lo, (double)i / (n - 1));
}

static void lin_space(double lo, double hi, int n, double *x)
{
    for (int i = 0; i < n; i++)
        x[i] = lo + (hi - lo) * i / (n - 1);
}

/* Raw C_R of one cr_only solve (the sweep's own settings). */
static double cr_at(ci_params p, ci_vary vary, double x)
{
    if (vary == CI_VARY_M)
        p.m = x;
    else
        p.v = x;
    ci_options o = sweep_options();
    o.history = 0;
    o.cr_only = 1;
    ci_result r;
    ci_error e;
    ci_status st = ci_solve(CI_MODEL_FIRST_ORDER, &p, &o, &r, &e);
    cr_assert_eq(st, CI_OK, "solve failed: %s (%s)", e.message, e.field);
    return r.cr_raw;
}

/* Number of times C_R crosses level between consecutive points, and the
 * first crossing refined by bisection on single solves (to 1e-6 relative). */
static int crossing(ci_params base, ci_vary vary, const double *x, const ci_sweep_point *pt, int n,
                    double level, double *where)
{
    int count = 0;
    *where = NAN;
    for (int i = 1; i < n; i++) {
        int a = pt[i - 1].cr_raw >= level, b = pt[i].cr_raw >= level;
        if (a == b)
            continue;
        if (count++ == 0) {
            double lo = x[i - 1], hi = x[i];
            for (int it = 0; it < 60 && hi - lo > 1e-6 * hi; it++) {
                double mid = 0.5 * (lo + hi);
                if ((cr_at(base, vary, mid) >= level) == a)
                    lo = mid;
                else
                    hi = mid;
            }
            *where = 0.5 * (lo + hi);
        }
    }
    return count;
}

/* ---- ci_sweep against single solves ------------------------------------ */

static void check_matches_single(ci_model model, ci_params base, ci_vary vary, const double *values,
                                 int n, ci_options o)
{
    static ci_sweep_point out[NMAX];
    const int threads[] = {1, 2, 5};
    for (int k = 0; k < 3; k++) {
        memset(out, 0xa5, sizeof out); /* garbage: every field must be written */
        ci_error e;
        ci_status st =
            ci_sweep(&(ci_sweep_req){model, &base, &o, vary, values, n, threads[k]}, out, &e);
        cr_assert_eq(st, CI_OK, "sweep failed: %s (%s)", e.message, e.field);
        for (int i = 0; i < n; i++) {
            ci_params p = base;
            if (vary == CI_VARY_M)
                p.m = values[i];
            else
                p.v = values[i];
            ci_options so = o;
            so.history = 0;
            so.cr_only = 1;
            ci_result r;
            ci_status s1 = ci_solve(model, &p, &so, &r, &e);
            cr_assert_eq(out[i].status, s1, "%d threads, point %d: status %s vs %s", threads[k], i,
                         ci_status_name(out[i].status), ci_status_name(s1));
            cr_assert(out[i].m == p.m && out[i].v == p.v, "%d threads: point %d out of order",
                      threads[k], i);
            if (s1 != CI_OK)
                continue;
            cr_assert_eq(out[i].model, r.model, "%d threads, m=%g v=%g: model %s vs %s", threads[k],
                         p.m, p.v, ci_model_name(out[i].model), ci_model_name(r.model));
            cr_assert(memcmp(&out[i].cr_raw, &r.cr_raw, sizeof(double)) == 0,
                      "%d threads, m=%g v=%g: C_R %.17g vs %.17g", threads[k], p.m, p.v,
                      out[i].cr_raw, r.cr_raw);
            cr_assert(memcmp(&out[i].peak_load_primary, &r.peak_load_primary, sizeof(double)) == 0,
                      "%d threads, m=%g v=%g: peak %.17g vs %.17g", threads[k], p.m, p.v,
                      out[i].peak_load_primary, r.peak_load_primary);
            cr_assert(out[i].cr == r.cr && out[i].region == r.region && out[i].steps == r.steps);
            double lin = r.model == CI_MODEL_LINEAR ? r.peak_load_primary : r.linear_peak_load;
            cr_assert(out[i].linear_peak_load == lin);
            ci_result_free(&r);
        }
    }
}

Test(sweep, equals_single_solves_in_order)
{
    /* m across the three regions, oblique, default integrator */
    const double ms[] = {0.5, 3.0, 6.0, 12.0, 30.0, 100.0, 1000.0, 4.5, 0.05};
    ci_options o = sweep_options();
    check_matches_single(CI_MODEL_FIRST_ORDER, (ci_params){1, 1, 0.01, 0.05, 1, 0}, CI_VARY_M, ms,
                         9, o);
    /* v sweep, adaptive integrator, and auto picking the linear model */
    const double vs[] = {0.1, 0.3, 1.0, 3.0, 10.0};
    o.integrator = CI_INT_ADAPTIVE;
    check_matches_single(CI_MODEL_FIRST_ORDER, (ci_params){10, 1, 0.01, 0.0, 2, 0}, CI_VARY_V, vs,
                         5, o);
    check_matches_single(CI_MODEL_AUTO, (ci_params){10, 1, 0.0, 0.0, 1, 0}, CI_VARY_V, vs, 5,
                         sweep_options());
    /* finite elements (model fe of /v1/sweep), across the three regions */
    const double fe_ms[] = {2.0, 6.0, 15.0};
    o = sweep_options();
    o.fe_elements = 4;
    check_matches_single(CI_MODEL_FE, (ci_params){1, 1, 0.01, 0.0, 1, 1e-3}, CI_VARY_M, fe_ms, 3,
                         o);
}

/* With model auto each point says which model answered it: along m at
   v = 0.3, e = 0.01 the linear solution below the Euler line (its bound
   e^2/(1 - v sqrt(m))^2 meets 0.01 there), the first-order model above. */
Test(sweep, auto_names_the_model_of_each_point)
{
    double ms[12];
    log_space(0.01, 30.0, 12, ms);
    static ci_sweep_point out[12];
    ci_error e;
    ci_options o = sweep_options();
    cr_assert_eq(ci_sweep(&(ci_sweep_req){CI_MODEL_AUTO, &(ci_params){1, 0.3, 0.01, 0.0, 1, 0}, &o,
                                          CI_VARY_M, ms, 12, 2},
                          out, &e),
                 CI_OK);
    int lin = 0, fo = 0;
    for (int i = 0; i < 12; i++) {
        double P = 0.3 * sqrt(ms[i]);
        if (out[i].model == CI_MODEL_LINEAR) {
            lin++;
            cr_assert(0.01 * 0.01 / ((1 - P) * (1 - P)) <= CI_ACCURACY_DEFAULT, "m %g", ms[i]);
        } else {
            fo++;
            cr_assert_eq(out[i].model, CI_MODEL_FIRST_ORDER);
        }
    }
    cr_assert(lin > 0 && fo > 0, "linear %d, first-order %d", lin, fo);
}

/* A point the model cannot answer keeps its status; the sweep goes on. */
Test(sweep, failed_point_keeps_its_status)
{
    double ms[24];
    log_space(0.5, 30.0, 24, ms);
    ci_options o = sweep_options();
    o.integrator = CI_INT_EXPLICIT; /* its step counts grow with m from ~150 */
    o.max_steps = 200;              /* enough for small m, not for large */
    check_matches_single(CI_MODEL_FIRST_ORDER, (ci_params){1, 1, 0.01, 0.0, 1, 0}, CI_VARY_M, ms,
                         24, o);
    static ci_sweep_point out[24];
    ci_error e;
    cr_assert_eq(ci_sweep(&(ci_sweep_req){CI_MODEL_FIRST_ORDER, &(ci_params){1, 1, 0.01, 0.0, 1, 0},
                                          &o, CI_VARY_M, ms, 24, 2},
                          out, &e),
                 CI_OK);
    cr_assert_eq(out[0].status, CI_OK);
    cr_assert_eq(out[23].status, CI_ELIMIT);
}

/* ---- bad arguments ------------------------------------------------------ */

static void expect_einval(ci_vary vary, const double *values, int n, const char *field)
{
    static ci_sweep_point out[CI_SWEEP_MAX + 1];
    ci_params base = {6, 1, 0.01, 0.0, 1, 0};
    ci_options o = sweep_options();
    ci_error e;
    memset(&e, 0, sizeof e);
    ci_status st =
        ci_sweep(&(ci_sweep_req){CI_MODEL_FIRST_ORDER, &base, &o, vary, values, n, 2}, out, &e);
    cr_assert_eq(st, CI_EINVAL, "n=%d: status %s", n, ci_status_name(st));
    cr_assert_eq(e.status, CI_EINVAL);
    cr_assert_str_eq(e.field, field, "field %s, expected %s", e.field, field);
    cr_assert(e.message[0] != '\0');
}

Test(sweep, bad_arguments)
{
    static double many[CI_SWEEP_MAX + 1];
    for (int i = 0; i <= CI_SWEEP_MAX; i++)
        many[i] = 1.0;
    expect_einval(CI_VARY_M, many, 0, "values");
    expect_einval(CI_VARY_M, many, -3, "values");
    expect_einval(CI_VARY_M, many, CI_SWEEP_MAX + 1, "values");
    const double zero_m[] = {1.0, 2.0, 0.0, 4.0};
    expect_einval(CI_VARY_M, zero_m, 4, "values[2]");
    const double neg_v[] = {-1.0, 1.0};
    expect_einval(CI_VARY_V, neg_v, 2, "values[0]");
    const double nan_v[] = {1.0, NAN};
    expect_einval(CI_VARY_V, nan_v, 2, "values[1]");
    expect_einval((ci_vary)7, many, 2, "vary");
    /* bad options are named as such */
    static ci_sweep_point out[2];
    ci_params base = {6, 1, 0.01, 0.0, 1, 0};
    ci_options o = sweep_options();
    o.tolerance = -1.0;
    ci_error e;
    cr_assert_eq(
        ci_sweep(&(ci_sweep_req){CI_MODEL_FIRST_ORDER, &base, &o, CI_VARY_M, many, 2, 1}, out, &e),
        CI_EINVAL);
    cr_assert_str_eq(e.field, "options.tolerance");
}

Test(sweep, largest_sweep_accepted)
{
    static double ms[CI_SWEEP_MAX];
    static ci_sweep_point out[CI_SWEEP_MAX];
    log_space(0.01, 100.0, CI_SWEEP_MAX, ms);
    ci_params lin = {1, 1, 0.0, 0.0, 1, 0};
    ci_options o = sweep_options();
    ci_error e;
    cr_assert_eq(
        ci_sweep(&(ci_sweep_req){CI_MODEL_LINEAR, &lin, &o, CI_VARY_M, ms, CI_SWEEP_MAX, 2}, out,
                 &e),
        CI_OK);
    for (int i = 0; i < CI_SWEEP_MAX; i += 997)
        cr_assert(fabs(out[i].peak_load_primary - sqrt(ms[i])) < 1e-12 * sqrt(ms[i]));
}

/* ---- the paper's sweeps ------------------------------------------------- */

/* Fig. 8 (alpha = 0, e = 0.01, v = 1): C_R falls monotonically from about 1
 * to negative over m in [1, 30], crossing 0.98 and 0 once each. */
Test(sweep, fig_8_cr_against_m)
{
    double ms[59];
    static ci_sweep_point pt[59];
    lin_space(1.0, 30.0, 59, ms);
    ci_params base = {1, 1, 0.01, 0.0, 1, 0};
    do_sweep(CI_MODEL_FIRST_ORDER, base, CI_VARY_M, ms, 59, pt);
    cr_assert(pt[0].cr_raw > 0.999, "C_R(m=1) = %g", pt[0].cr_raw);
    cr_assert(pt[58].cr_raw < -0.5, "C_R(m=30) = %g", pt[58].cr_raw);
    for (int i = 1; i < 59; i++)
        cr_assert(pt[i].cr_raw < pt[i - 1].cr_raw, "not monotone at m = %g", ms[i]);
    double m98, m0;
    cr_assert_eq(crossing(base, CI_VARY_M, ms, pt, 59, CI_CR_LINEAR, &m98), 1);
    cr_assert_eq(crossing(base, CI_VARY_M, ms, pt, 59, 0.0, &m0), 1);
    cr_log_info("fig 8: C_R = 0.98 at m = %.4f, C_R = 0 at m = %.4f (C_R(1) = %.5f, "
                "C_R(30) = %.5f)",
                m98, m0, pt[0].cr_raw, pt[58].cr_raw);
    /* measured 3.658 and 11.712 */
    cr_assert(m98 > 3.5 && m98 < 3.75, "m98 = %g", m98);
    cr_assert(m0 > 11.55 && m0 < 11.9, "m0 = %g", m0);
}

/* Fig. 9 (alpha = 0.05, e = 0.01): the linear region closes at small m as
 * well: C_R < 0.98 below some m at low v, and for every m at v = 1; at
 * alpha = 0 C_R -> 1 as m -> 0 at every v. */
Test(sweep, fig_9_linear_region_closes_at_small_m)
{
    double ms[25];
    static ci_sweep_point pt[25], p0[25];
    log_space(0.1, 30.0, 25, ms);
    const double vs[] = {0.1, 0.3, 1.0};
    double low[3], high[3];
    for (int k = 0; k < 3; k++) {
        ci_params base = {1, vs[k], 0.01, 0.05, 1, 0}, b0 = base;
        b0.alpha = 0.0;
        do_sweep(CI_MODEL_FIRST_ORDER, base, CI_VARY_M, ms, 25, pt);
        do_sweep(CI_MODEL_FIRST_ORDER, b0, CI_VARY_M, ms, 25, p0);
        cr_assert(p0[0].cr_raw > 0.9999, "alpha = 0, v = %g, m = 0.1: C_R %g", vs[k], p0[0].cr_raw);
        cr_assert(pt[0].cr_raw < CI_CR_LINEAR, "alpha = 0.05, v = %g, m = 0.1: C_R %g", vs[k],
                  pt[0].cr_raw);
        low[k] = high[k] = NAN;
        int n = crossing(base, CI_VARY_M, ms, pt, 25, CI_CR_LINEAR, &low[k]);
        if (n == 2) { /* up through 0.98 at small m, down again at large m */
            double ms2[25 - 1];
            int j = 0;
            while (!(pt[j].cr_raw >= CI_CR_LINEAR))
                j++;
            int len = 25 - j;
            memcpy(ms2, ms + j, sizeof(double) * len);
            cr_assert_eq(crossing(base, CI_VARY_M, ms2, pt + j, len, CI_CR_LINEAR, &high[k]), 1);
        }
        cr_log_info("fig 9, v = %g: C_R(m = 0.1) = %.5f (alpha = 0: %.5f); linear region "
                    "m in [%.4g, %.4g] (%d crossings of 0.98)",
                    vs[k], pt[0].cr_raw, p0[0].cr_raw, low[k], high[k], n);
        /* v = 0.1: linear from small m on to past m = 30; v = 0.3: a window;
           v = 1: none */
        const int want[] = {1, 2, 0};
        cr_assert_eq(n, want[k], "v = %g: %d crossings of 0.98", vs[k], n);
    }
    /* measured: v = 0.1 from m = 0.198, v = 0.3 from m = 0.443 to 12.81 */
    cr_assert(low[0] > 0.17 && low[0] < 0.23, "v = 0.1: opens at m = %g", low[0]);
    cr_assert(low[1] > 0.40 && low[1] < 0.50, "v = 0.3: opens at m = %g", low[1]);
    cr_assert(high[1] > 12.2 && high[1] < 13.4, "v = 0.3: closes at m = %g", high[1]);
    for (int i = 0; i < 25; i++) /* v = 1: entirely below the linear threshold */
        cr_assert(pt[i].cr_raw < 0.97);
}

/* Fig. 12 (m = 10, e = 0): C_R against v is very sensitive to alpha even
 * for small alpha: alpha = 0 never leaves C_R = 1, alpha = 0.01 already
 * collapses at v near 1; further increases of alpha matter less. */
Test(sweep, fig_12_sensitivity_to_alpha)
{
    double vs[61];
    static ci_sweep_point pt[61];
    log_space(0.05, 3.0, 61, vs);
    const double as[] = {0.0, 0.01, 0.02, 0.05};
    double v98[4], v0[4], c06[4];
    for (int k = 0; k < 4; k++) {
        ci_params base = {10, 1, 0.0, as[k], 1, 0};
        do_sweep(CI_MODEL_FIRST_ORDER, base, CI_VARY_V, vs, 61, pt);
        c06[k] = cr_at(base, CI_VARY_V, 0.6);
        int n98 = crossing(base, CI_VARY_V, vs, pt, 61, CI_CR_LINEAR, &v98[k]);
        int n0 = crossing(base, CI_VARY_V, vs, pt, 61, 0.0, &v0[k]);
        cr_log_info("fig 12, alpha = %g: C_R(v = 0.6) = %.5f, C_R(3) = %.5f, C_R = 0.98 at v = "
                    "%.4f, C_R = 0 at v = %.4f",
                    as[k], c06[k], pt[60].cr_raw, v98[k], v0[k]);
        if (k == 0) { /* exactly 1 in the model; the default integrator's error is ~1e-6 */
            for (int i = 0; i < 61; i++)
                cr_assert(fabs(pt[i].cr_raw - 1.0) < 1e-4, "alpha = 0, v = %g: C_R %g", vs[i],
                          pt[i].cr_raw);
            cr_assert(n98 == 0 && n0 == 0);
        } else {
            cr_assert_eq(n98, 1, "alpha = %g", as[k]);
            cr_assert_eq(n0, 1, "alpha = %g", as[k]);
            cr_assert(pt[0].cr_raw > 0.9999);
            cr_assert(pt[60].cr_raw < -0.5);
        }
    }
    /* measured: C_R(0.6) = 1, 0.692, 0.510, 0.246; 0.98 at v = 0.466, 0.423, 0.370;
       zero at v = 1.073, 0.914, 0.733 */
    cr_assert(c06[1] < 0.8 && c06[1] > 0.6, "alpha = 0.01: C_R(0.6) = %g", c06[1]);
    cr_assert(v0[1] > 1.0 && v0[1] < 1.15, "alpha = 0.01: zero at v = %g", v0[1]);
    cr_assert(v0[2] > 0.85 && v0[2] < 0.97);
    cr_assert(v0[3] > 0.68 && v0[3] < 0.80);
    cr_assert(v98[1] > v98[2] && v98[2] > v98[3]);
    cr_assert(c06[1] > c06[2] && c06[2] > c06[3]);
    /* less sensitive as alpha grows: the shift per unit alpha falls */
    double s1 = (v0[1] - v0[2]) / 0.01, s2 = (v0[2] - v0[3]) / 0.03;
    cr_assert(s1 > 2.0 * s2, "dv0/dalpha %g then %g", s1, s2);
}

/* Fig. 14 (alpha = 0, e = 0.01): primary peak load against m.  Linear and
 * transition regions: the linear value v sqrt(m), to a few tenths of a
 * percent well inside, a few percent low near the collapse boundary;
 * collapse region: below the linear value, above P_E, rising towards the
 * ultimate (Hoff) load. */
Test(sweep, fig_14_peak_load_against_m)
{
    double ms[41];
    static ci_sweep_point pt[41];
    log_space(0.01, 1000.0, 41, ms);
    const double vs[] = {0.3, 1.0, 3.0, 10.0};
    for (int k = 0; k < 4; k++) {
        ci_params base = {1, vs[k], 0.01, 0.0, 1, 0};
        do_sweep(CI_MODEL_FIRST_ORDER, base, CI_VARY_M, ms, 41, pt);
        ci_hoff h;
        ci_error e;
        cr_assert_eq(ci_hoff_ultimate(&base, 1e-12, &h, &e), CI_OK, "%s", e.message);
        double lin_dev = 0.0, well_dev = 0.0, near_lo = 0.0, coll_lo = 1.0, prev = 0.0;
        int n_lin = 0, n_well = 0, n_near = 0, n_coll = 0;
        for (int i = 0; i < 41; i++) {
            double lin = vs[k] * sqrt(ms[i]), rel = pt[i].peak_load_primary / lin - 1.0;
            cr_assert(fabs(pt[i].linear_peak_load - lin) < 1e-12 * lin);
            double c = pt[i].cr_raw;
            if (c >= CI_CR_LINEAR) {
                n_lin++;
                lin_dev = fmax(lin_dev, fabs(rel));
                cr_assert(fabs(rel) < 2.5e-3, "v=%g m=%g linear: peak %g vs %g", vs[k], ms[i],
                          pt[i].peak_load_primary, lin);
            } else if (c >= 0.5) {
                n_well++;
                well_dev = fmax(well_dev, fabs(rel));
                cr_assert(fabs(rel) < 5e-3, "v=%g m=%g transition: %.3f%%", vs[k], ms[i],
                          100 * rel);
            } else if (c > 0.0) {
                n_near++;
                near_lo = fmin(near_lo, rel);
                cr_assert(rel < 0.0 && rel > -0.06, "v=%g m=%g near collapse: %.3f%%", vs[k], ms[i],
                          100 * rel);
            } else {
                double pk = pt[i].peak_load_primary;
                if (n_coll++ == 0)
                    coll_lo = rel;
                cr_assert(pk < lin && pk > 1.0, "v=%g m=%g collapse: peak %g, linear %g", vs[k],
                          ms[i], pk, lin);
                cr_assert(pk > prev, "v=%g m=%g: peak falls with m", vs[k], ms[i]);
                cr_assert(pk < h.peak_load * (1.0 + 1e-3), "v=%g m=%g: peak %g above Hoff %g",
                          vs[k], ms[i], pk, h.peak_load);
            }
            prev = pt[i].peak_load_primary;
        }
        double last = pt[40].peak_load_primary;
        cr_log_info("fig 14, v = %g: %d linear (max |dev| %.4f%%), %d transition C_R >= 0.5 "
                    "(%.3f%%), %d with 0 < C_R < 0.5 (down to %.2f%%), %d collapse (from "
                    "%.1f%%); peak(m = 1000) = %.5f, Hoff %.5f",
                    vs[k], n_lin, 100 * lin_dev, n_well, 100 * well_dev, n_near, 100 * near_lo,
                    n_coll, 100 * coll_lo, last, h.peak_load);
        cr_assert(n_lin > 5 && n_coll > 5);
        cr_assert(last < 0.5 * vs[k] * sqrt(1000.0));
        cr_assert(fabs(last / h.peak_load - 1.0) < 0.01, "v=%g: peak(1000) %g, Hoff %g", vs[k],
                  last, h.peak_load);
    }
}

/* ---- Hoff's problem: the ultimate load ---------------------------------- */

/* An independent check: fixed-step RK4 of the same equation, the maximum
 * from the parabola through the largest sample and its neighbours. */
static double hoff_rk4(double v, double e, double alpha, double h, double *tau_peak)
{
    double f = e, df = 2 * alpha, t = 0, v2 = v * v;
    double c[3] = {0, 0, 0}; /* -P at the last three samples */
#define ACC(tt, ff) ((e - (1.0 - (tt) + 0.25 * ((ff) * (ff)-e * e)) * (ff)) / v2)
    for (long i = 0; i < 100000000L; i++) {
        double k1f = df, k1d = ACC(t, f);
        double k2f = df + 0.5 * h * k1d, k2d = ACC(t + 0.5 * h, f + 0.5 * h * k1f);
        double k3f = df + 0.5 * h * k2d, k3d = ACC(t + 0.5 * h, f + 0.5 * h * k2f);
        double k4f = df + h * k3d, k4d = ACC(t + h, f + h * k3f);
        f += h / 6 * (k1f + 2 * k2f + 2 * k3f + k4f);
        df += h / 6 * (k1d + 2 * k2d + 2 * k3d + k4d);
        t += h;
        c[0] = c[1];
        c[1] = c[2];
        c[2] = t - 0.25 * (f * f - e * e);
        if (i >= 2 && c[2] < c[1]) { /* c[1] is the largest sample */
            double d2 = c[0] - 2 * c[1] + c[2], d1 = 0.5 * (c[2] - c[0]);
            *tau_peak = t - h - h * d1 / d2;
            return c[1] - 0.5 * d1 * d1 / d2;
        }
    }
#undef ACC
    return NAN;
}

Test(sweep, hoff_matches_fixed_step_rk4)
{
    const double cases[][3] = {{0.3, 0.01, 0}, {1, 0.01, 0},   {3, 0.01, 0},
                               {10, 0.01, 0},  {1, 0.0, 0.05}, {1, 0.01, 0.05}};
    for (int k = 0; k < 6; k++) {
        ci_params p = {0, cases[k][0], cases[k][1], cases[k][2], 0, 0}; /* m, N ignored */
        ci_hoff a, b;
        ci_error e;
        cr_assert_eq(ci_hoff_ultimate(&p, 1e-12, &a, &e), CI_OK, "%s (%s)", e.message, e.field);
        cr_assert_eq(ci_hoff_ultimate(&p, 1e-8, &b, &e), CI_OK);
        double tr = 0.0, r = hoff_rk4(p.v, p.e, p.alpha, 2e-4 * p.v, &tr);
        cr_log_info("Hoff v = %g e = %g alpha = %g: ultimate %.10f at tau %.6f (f %.5f, %ld "
                    "steps); RK4 %.10f at %.6f; tol 1e-8: %+.1e",
                    p.v, p.e, p.alpha, a.peak_load, a.tau_peak, a.f_peak, a.steps, r, tr,
                    b.peak_load / a.peak_load - 1.0);
        cr_assert(fabs(a.peak_load / r - 1.0) < 1e-8, "v=%g: %.12g vs RK4 %.12g", p.v, a.peak_load,
                  r);
        cr_assert(fabs(a.tau_peak - tr) < 1e-5 * tr);
        cr_assert(fabs(b.peak_load / a.peak_load - 1.0) < 1e-8);
        cr_assert(a.peak_load > 1.0 && a.peak_load < a.tau_peak); /* above P_E, below linear */
        /* at the maximum dP/dtau = 0: the load there is the largest nearby */
        double f = a.f_peak, lo = a.tau_peak - 0.25 * (f * f - p.e * p.e);
        cr_assert(fabs(lo - a.peak_load) < 1e-12 * a.peak_load);
        cr_assert(a.steps > 0 && a.steps < 1000);
    }
    /* the sign of e does not matter */
    ci_params p = {0, 1, 0.01, 0, 0, 0}, q = {0, 1, -0.01, 0, 0, 0};
    ci_hoff a, b;
    cr_assert_eq(ci_hoff_ultimate(&p, 1e-12, &a, NULL), CI_OK);
    cr_assert_eq(ci_hoff_ultimate(&q, 1e-12, &b, NULL), CI_OK);
    cr_assert(a.peak_load == b.peak_load && a.f_peak == -b.f_peak);
    /* a larger imperfection lowers the ultimate load; a faster end raises it */
    ci_params p2 = {0, 1, 0.1, 0, 0, 0}, p3 = {0, 3, 0.01, 0, 0, 0};
    ci_hoff c, d;
    cr_assert_eq(ci_hoff_ultimate(&p2, 1e-12, &c, NULL), CI_OK);
    cr_assert_eq(ci_hoff_ultimate(&p3, 1e-12, &d, NULL), CI_OK);
    cr_assert(c.peak_load < a.peak_load && d.peak_load > a.peak_load);
}

static void expect_hoff_error(ci_params p, double tol, ci_status want, const char *field)
{
    ci_hoff h;
    ci_error e;
    memset(&e, 0, sizeof e);
    ci_status st = ci_hoff_ultimate(&p, tol, &h, &e);
    cr_assert_eq(st, want, "v=%g e=%g alpha=%g: %s, expected %s (%s)", p.v, p.e, p.alpha,
                 ci_status_name(st), ci_status_name(want), e.message);
    cr_assert_str_eq(e.field, field, "field %s, expected %s", e.field, field);
    cr_assert(e.message[0] != '\0');
}

Test(sweep, hoff_errors)
{
    /* e = alpha = 0: f stays 0, the load grows linearly for ever */
    expect_hoff_error((ci_params){1, 1, 0.0, 0.0, 1, 0}, 1e-10, CI_EMODEL, "params.e");
    /* an imperfection so small that no maximum comes by CI_HOFF_TAU_MAX */
    expect_hoff_error((ci_params){1, 1000, 1e-300, 0.0, 1, 0}, 1e-10, CI_EMODEL, "params.e");
    /* e alpha >= 1: never compressed */
    expect_hoff_error((ci_params){1, 1, 10.0, 0.2, 1, 0}, 1e-10, CI_EMODEL, "params.alpha");
    expect_hoff_error((ci_params){1, 0.0, 0.01, 0.0, 1, 0}, 1e-10, CI_EINVAL, "params.v");
    expect_hoff_error((ci_params){1, 1, NAN, 0.0, 1, 0}, 1e-10, CI_EINVAL, "params.e");
    expect_hoff_error((ci_params){1, 1, 0.01, -0.1, 1, 0}, 1e-10, CI_EINVAL, "params.alpha");
    expect_hoff_error((ci_params){1, 1, 0.01, 0.0, 1, 0}, 0.0, CI_EINVAL, "tol");
    expect_hoff_error((ci_params){1, 1, 0.01, 0.0, 1, 0}, 0.1, CI_EINVAL, "tol");
    /* the step bound: v so small that the flexural oscillation needs too many steps */
    expect_hoff_error((ci_params){1, 1e-6, 0.01, 0.0, 1, 0}, 1e-10, CI_ELIMIT, "params.v");
}

/* Fig. 14 as m grows: the first-order primary peak approaches the ultimate
 * load (v = 1, e = 0.01), known independently to 3 digits at
 * m = 1e4.  Default explicit integrator (cr_only sweep) at m = 1e2, 1e3,
 * 1e4, and the adaptive one (tolerance 1e-12), whose error is O(1/m). */
Test(sweep, peak_approaches_hoff_ultimate_load)
{
    ci_params base = {1, 1, 0.01, 0.0, 1, 0};
    ci_hoff h;
    ci_error e;
    cr_assert_eq(ci_hoff_ultimate(&base, 1e-12, &h, &e), CI_OK);
    const double ms[] = {1e2, 1e3, 1e4};
    static ci_sweep_point pt[3];
    do_sweep(CI_MODEL_FIRST_ORDER, base, CI_VARY_M, ms, 3, pt);
    double d[3], da[3];
    for (int i = 0; i < 3; i++) {
        d[i] = fabs(pt[i].peak_load_primary / h.peak_load - 1.0);
        ci_params p = base;
        p.m = ms[i];
        ci_options o = sweep_options();
        o.integrator = CI_INT_ADAPTIVE;
        o.tolerance = 1e-12;
        o.history = 0;
        o.cr_only = 1;
        ci_result r;
        cr_assert_eq(ci_solve(CI_MODEL_FIRST_ORDER, &p, &o, &r, &e), CI_OK);
        da[i] = r.peak_load_primary / h.peak_load - 1.0;
        cr_assert(pt[i].cr_raw < -0.8, "m = %g: C_R %g (collapse)", ms[i], pt[i].cr_raw);
        cr_log_info("m = %g: primary peak %.8f (explicit, rel %.3e), %.8f (adaptive, rel "
                    "%+.3e, times m: %.4f); Hoff ultimate %.8f",
                    ms[i], pt[i].peak_load_primary, d[i], r.peak_load_primary, da[i], da[i] * ms[i],
                    h.peak_load);
    }
    cr_assert(d[1] < d[0] && d[2] < d[1], "differences %g %g %g", d[0], d[1], d[2]);
    cr_assert(d[2] < 1e-3, "m = 1e4: %g relative", d[2]);
    cr_assert(fabs(da[2]) < 1e-3, "adaptive m = 1e4: %g relative", da[2]);
    /* the adaptive peak is below the limit and converges at first order in 1/m;
       extrapolated to m = infinity it is Hoff's load */
    for (int i = 0; i < 3; i++)
        cr_assert(da[i] < 0.0);
    cr_assert(fabs(da[1] * 1e3 / (da[2] * 1e4) - 1.0) < 0.02);
    double ext = 1.0 + (1e4 * da[2] - 1e3 * da[1]) / 9e3;
    cr_assert(fabs(ext - 1.0) < 1e-6, "extrapolated peak / Hoff - 1 = %g", ext - 1.0);
}

/* POST /v1/sweep answered as a picture: the format chosen by the request,
   else by the transport's Accept; the refusals named. */
#include "sweep_handler.h"

static hd_reply sweep_as(const char *json, hd_accept accept)
{
    hd_reply r;
    hd_sweep_as(json, strlen(json), 1, accept, &r);
    cr_assert(r.body, "no body");
    return r;
}

static void expect_refusal(const char *json, hd_accept accept, const char *field)
{
    hd_reply r = sweep_as(json, accept);
    char want[96];
    snprintf(want, sizeof want, "\"field\":\"%s\"", field);
    cr_assert_eq(r.http_status, 400, "%s: %d %s", json, r.http_status, r.body);
    cr_assert(strstr(r.body, want), "%s: %s", json, r.body);
    cr_assert_null(r.content_type, "an error stays JSON");
    free(r.body);
}

#define SWEEP_M                                                                                    \
    "\"vary\":\"m\",\"values\":[1,2,4,6,8,12,16,24],\"fixed\":{\"v\":1,\"e\":0.01},"               \
    "\"model\":\"first_order\""

Test(sweep_format, svg_is_the_picture_in_its_groups)
{
    hd_reply r = sweep_as("{" SWEEP_M ",\"format\":\"svg\"}", HD_ACCEPT_JSON);
    cr_assert_eq(r.http_status, 200, "%s", r.body);
    cr_assert_str_eq(r.content_type, HD_SVG_TYPE);
    cr_assert(strncmp(r.body, "<svg", 4) == 0 && strstr(r.body, "</svg>\n"));
    static const char *const parts[] = {"<g class=\"title\">",
                                        "<g class=\"plot\" id=\"cr\">",
                                        "<g class=\"plot\" id=\"peak_load\">",
                                        "<g class=\"legend\">",
                                        "<g class=\"caption\">",
                                        "fill=\"#cfe8cf\"",
                                        "fill=\"#fbe3b4\"",
                                        "fill=\"#f4c7c3\"",
                                        "Model first_order; 8 points along m.",
                                        "Fixed: v = 1, e = 0.01",
                                        "linear prediction",
                                        "mass parameter m",
                                        "primary peak load / P_E"};
    for (size_t i = 0; i < sizeof parts / sizeof parts[0]; i++)
        cr_assert(strstr(r.body, parts[i]), "no %s in the picture", parts[i]);
    free(r.body);
}

Test(sweep_format, accept_chooses_only_when_the_request_does_not)
{
    hd_reply r = sweep_as("{" SWEEP_M "}", HD_ACCEPT_SVG);
    cr_assert_str_eq(r.content_type, HD_SVG_TYPE);
    cr_assert(strncmp(r.body, "<svg", 4) == 0);
    free(r.body);
    r = sweep_as("{" SWEEP_M ",\"format\":\"json\"}", HD_ACCEPT_SVG);
    cr_assert_null(r.content_type);
    cr_assert(r.body[0] == '{' && strstr(r.body, "\"points\""));
    free(r.body);
    r = sweep_as("{" SWEEP_M ",\"format\":\"csv\"}", HD_ACCEPT_SVG);
    cr_assert_str_eq(r.content_type, HD_CSV_TYPE);
    free(r.body);
    r = sweep_as("{" SWEEP_M ",\"format\":\"svg\"}", HD_ACCEPT_CSV);
    cr_assert_str_eq(r.content_type, HD_SVG_TYPE);
    free(r.body);
    r = sweep_as("{" SWEEP_M "}", HD_ACCEPT_JSON);
    cr_assert_null(r.content_type);
    free(r.body);
}

Test(sweep_format, refusals_name_the_field)
{
    expect_refusal("{" SWEEP_M ",\"format\":\"png\"}", HD_ACCEPT_JSON, "format");
    expect_refusal("{" SWEEP_M ",\"format\":\"SVG\"}", HD_ACCEPT_SVG, "format");
    expect_refusal("{" SWEEP_M ",\"format\":2}", HD_ACCEPT_JSON, "format");
    /* a transport of JSON lines takes no picture and no table */
    expect_refusal("{" SWEEP_M ",\"format\":\"svg\"}", HD_ACCEPT_JSON_ONLY, "format");
    expect_refusal("{" SWEEP_M ",\"format\":\"csv\"}", HD_ACCEPT_JSON_ONLY, "format");
    /* the sweep's own refusals come first as before */
    expect_refusal("{" SWEEP_M ",\"format\":\"svg\",\"options\":{\"history\":10}}", HD_ACCEPT_JSON,
                   "options.history");
}

Test(sweep_format, axis_is_log_when_the_values_span_a_decade_or_are_log_spaced)
{
    /* a linear axis labels 2.5 between 1 and 4; a log one labels 1, 2 and 5 only */
    hd_reply r = sweep_as("{\"vary\":\"m\",\"values\":[1,2,3,4],\"fixed\":{\"v\":1},"
                          "\"model\":\"linear\",\"format\":\"svg\"}",
                          HD_ACCEPT_JSON);
    cr_assert(strstr(r.body, ">2.5</text>"), "linear values on a linear axis");
    cr_assert(!strstr(r.body, "linear prediction"), "the linear model has no linear beside it");
    free(r.body);
    r = sweep_as("{\"vary\":\"m\",\"values\":{\"from\":1,\"to\":4,\"points\":4},"
                 "\"fixed\":{\"v\":1},\"model\":\"linear\",\"format\":\"svg\"}",
                 HD_ACCEPT_JSON);
    cr_assert(!strstr(r.body, ">2.5</text>") && strstr(r.body, ">2</text>"), "a log range");
    free(r.body);
    r = sweep_as("{\"vary\":\"m\",\"values\":[1,2,4,8],\"fixed\":{\"v\":1},"
                 "\"model\":\"linear\",\"format\":\"svg\"}",
                 HD_ACCEPT_JSON);
    cr_assert(!strstr(r.body, ">2.5</text>"), "values in a constant ratio are log-spaced");
    free(r.body);
}

Test(sweep_format, gaps_models_and_si_in_the_caption)
{
    hd_reply r =
        sweep_as("{" SWEEP_M ",\"options\":{\"max_steps\":35},\"format\":\"svg\"}", HD_ACCEPT_JSON);
    cr_assert_eq(r.http_status, 200, "%s", r.body);
    cr_assert(strstr(r.body, "3 without an answer (gaps)") && strstr(r.body, "no answer (gap)"),
              "%s", r.body);
    free(r.body);
    r = sweep_as("{\"vary\":\"m\",\"values\":[2,6,10],\"fixed\":{\"v\":1,\"e\":0.01,"
                 "\"eps_E\":0.001},\"options\":{\"tolerance\":0.001},\"format\":\"svg\"}",
                 HD_ACCEPT_JSON);
    cr_assert(strstr(r.body, "Model auto; 3 points along m; chosen per point: fe at 3."), "%s",
              r.body);
    cr_assert(strstr(r.body, "answered by fe"));
    free(r.body);
    r = sweep_as("{\"vary\":\"v0\",\"values\":{\"from\":0.02,\"to\":5,\"points\":6},"
                 "\"physical\":{\"E\":70e9,\"rho\":2700,\"A\":7.54e-5,\"r\":8.49e-3,\"L\":1,"
                 "\"mass\":50,\"imperfection\":1e-3},\"model\":\"first_order\",\"format\":\"svg\"}",
                 HD_ACCEPT_JSON);
    cr_assert_eq(r.http_status, 200, "%s", r.body);
    static const char *const si[] = {"impact speed v0 (m/s)", "primary peak load (kN)",
                                     "Column (SI): E = 70 GPa", "mass = 50 kg",
                                     "Nondimensional (derived): m = "};
    for (size_t i = 0; i < sizeof si / sizeof si[0]; i++)
        cr_assert(strstr(r.body, si[i]), "no %s in %s", si[i], r.body);
    cr_assert(!strstr(r.body, "v0 = "), "the varied quantity is not a fixed parameter");
    free(r.body);
}
