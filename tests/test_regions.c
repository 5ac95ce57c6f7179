/* test_regions.c - the region boundaries (interaction curves, the paper's
 * Figs. 10-11): every boundary point checked against the converged
 * reference, the paper's statements about the curves, grid independence,
 * bad requests.  Measured numbers are logged (cr_log_info) and the bounds
 * asserted carry a margin over them, stated beside each. */
#include "colimpact/regions.h"
#include "testutil.h"

#include <criterion/criterion.h>
#include <criterion/logging.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

TestSuite(regions, .init = tu_setup);

static ci_regions_req request(double e, double alpha)
{
    ci_regions_req rq;
    ci_regions_req_default(&rq); /* the box m [0.01, 1000] x v [0.03, 30] */
    rq.e = e;
    rq.alpha = alpha;
    rq.threads = 2;
    return rq;
}

static ci_regions compute(const ci_regions_req *rq)
{
    ci_regions r;
    ci_error err;
    ci_status st = ci_regions_compute(rq, &r, &err);
    cr_assert_eq(st, CI_OK, "regions failed: %s (%s)", err.message, err.field);
    return r;
}

/* Raw C_R by the given integrator and tolerance, stopped at the C_R moment. */
static double cr_with(ci_integrator integ, double tol, double m, double v, double e, double alpha)
{
    ci_params p = {m, v, e, alpha, 1, 0.0};
    ci_options o;
    ci_options_default(&o);
    o.integrator = integ;
    o.tolerance = tol;
    o.history = 0;
    o.cr_only = 1;
    ci_result r;
    ci_error err;
    ci_status st = ci_solve(CI_MODEL_FIRST_ORDER, &p, &o, &r, &err);
    cr_assert_eq(st, CI_OK, "reference at m %g v %g: %s", m, v, err.message);
    double cr = r.cr_raw;
    ci_result_free(&r);
    return cr;
}

/* The converged reference: adaptive at 1e-12 (the regions solve at 1e-10). */
static double cr_ref(double m, double v, double e, double alpha)
{
    return cr_with(CI_INT_ADAPTIVE, 1e-12, m, v, e, alpha);
}

/* Every m where the branches cross the horizontal line v (log-log linear
 * along each segment, segments half-open in v so a vertex on the line
 * counts once), sorted.  Returns the count (at most max stored). */
static int m_at_v(const ci_curve *c, int n, double v, double *ms, int max)
{
    int k = 0;
    for (int b = 0; b < n; b++)
        for (int i = 0; i + 1 < c[b].n; i++) {
            ci_mv p = c[b].pts[i], q = c[b].pts[i + 1];
            int last = i + 2 == c[b].n && q.v == v; /* a branch ending on the line */
            if (!((p.v <= v && v < q.v) || (q.v <= v && v < p.v) || last))
                continue;
            double t = p.v == q.v ? 1.0 : (log(v) - log(p.v)) / (log(q.v) - log(p.v));
            if (k < max)
                ms[k] = exp(log(p.m) + t * (log(q.m) - log(p.m)));
            k++;
        }
    int s = k < max ? k : max;
    for (int i = 1; i < s; i++) /* insertion sort */
        for (int j = i; j > 0 && ms[j] < ms[j - 1]; j--) {
            double t = ms[j];
            ms[j] = ms[j - 1];
            ms[j - 1] = t;
        }
    return k;
}

/* The single crossing of the curve at v (asserts there is exactly one). */
static double m_one(const ci_curve *c, int n, double v, const char *what)
{
    double ms[8];
    int k = m_at_v(c, n, v, ms, 8);
    cr_assert_eq(k, 1, "%s: %d crossings at v = %g", what, k, v);
    return ms[0];
}

/* e = 0.01, alpha = 0 over the whole box (default grid 61 x 25, adaptive
 * solves at 1e-10).  Every boundary point (155), solved by the reference
 * (adaptive at 1e-12), has C_R within 1e-4 of its level (measured worst
 * 1.4e-6: the secant inside a bracket of tol_m), every fifth also by the
 * explicit integrator at 1e-8 (measured 1.0e-7), and every third lies within
 * tol_m = 1e-3 (relative) of the true crossing found by bisection in m at
 * the point's v (asked: 0.5%; measured worst 1.9e-6).  Walking along a
 * branch, C_R above the level lies on the left (checked 0.02 decades either
 * side of 110 segments for v >= 0.15).  Every jump (33, all points of the
 * curves, which run through them) is one for the reference too: C_R
 * differs by more than 0.02 at 0.2% either side (measured: by 0.134 at
 * least). */
Test(regions, alpha0_points_on_the_true_boundary, .timeout = 60)
{
    ci_regions_req rq = request(0.01, 0.0);
    ci_regions r = compute(&rq);
    cr_assert(r.n_lt >= 1 && r.n_tc >= 1, "lt %d tc %d branches", r.n_lt, r.n_tc);
    for (int b = 1; b < r.n_tc; b++) /* longest first */
        cr_assert(r.tc[b].n <= r.tc[b - 1].n);
    cr_assert_eq(r.failed_nodes, 0);
    cr_assert_eq(r.failed_edges, 0);
    cr_assert_eq(r.skipped_cells, 0);
    const ci_curve *sets[2] = {r.lt, r.tc};
    const int ns[2] = {r.n_lt, r.n_tc};
    const double levels[2] = {CI_CR_LINEAR, 0.0};
    double worst_cr = 0.0, worst_m = 0.0, worst_side = 1.0, worst_explicit = 0.0;
    int points = 0, sampled = 0, sides = 0, jump_points = 0;
    for (int l = 0; l < 2; l++)
        for (int b = 0; b < ns[l]; b++)
            for (int i = 0; i < sets[l][b].n; i++) {
                ci_mv p = sets[l][b].pts[i];
                if (p.jump) { /* the boundary runs through the jump: checked below */
                    jump_points++;
                    continue;
                }
                double g = cr_ref(p.m, p.v, 0.01, 0.0) - levels[l];
                worst_cr = fmax(worst_cr, fabs(g));
                cr_assert(fabs(g) < 1e-4, "level %g point m %g v %g: C_R off by %g", levels[l], p.m,
                          p.v, g);
                points++;
                if (i % 5 == 0) { /* an independent integrator: explicit at 1e-8 */
                    double ge = cr_with(CI_INT_EXPLICIT, 1e-8, p.m, p.v, 0.01, 0.0) - levels[l];
                    worst_explicit = fmax(worst_explicit, fabs(ge));
                    cr_assert(fabs(ge) < 1e-4, "explicit at m %g v %g: C_R off by %g", p.m, p.v,
                              ge);
                }
                if (i + 1 < sets[l][b].n && p.v >= 0.15 && sets[l][b].pts[i + 1].v >= 0.15 &&
                    !sets[l][b].pts[i + 1].jump) {
                    /* 0.02 decades either side of the segment's middle, normal to it */
                    ci_mv q = sets[l][b].pts[i + 1];
                    double x = 0.5 * log10(p.m * q.m), y = 0.5 * log10(p.v * q.v);
                    double dx = log10(q.m / p.m), dy = log10(q.v / p.v), h = hypot(dx, dy);
                    double nx = -0.02 * dy / h, ny = 0.02 * dx / h;
                    double gl = cr_ref(pow(10, x + nx), pow(10, y + ny), 0.01, 0.0) - levels[l];
                    double gr = cr_ref(pow(10, x - nx), pow(10, y - ny), 0.01, 0.0) - levels[l];
                    cr_assert(gl > 0.0 && gr < 0.0, "level %g at m %g v %g: left %g right %g",
                              levels[l], p.m, p.v, gl, gr);
                    worst_side = fmin(worst_side, fmin(gl, -gr));
                    sides++;
                }
                if (i % 3)
                    continue;
                /* the true crossing at this v: bisection in ln m within 1% */
                double a = log(p.m) - 0.01, c = log(p.m) + 0.01;
                double ga = cr_ref(exp(a), p.v, 0.01, 0.0) - levels[l];
                double gc = cr_ref(exp(c), p.v, 0.01, 0.0) - levels[l];
                cr_assert((ga < 0.0) != (gc < 0.0), "no crossing within 1%% of m %g v %g", p.m,
                          p.v);
                for (int k = 0; k < 22; k++) {
                    double x = 0.5 * (a + c), gx = cr_ref(exp(x), p.v, 0.01, 0.0) - levels[l];
                    if ((gx < 0.0) == (ga < 0.0))
                        a = x, ga = gx;
                    else
                        c = x;
                }
                double dm = fabs(exp(0.5 * (a + c)) / p.m - 1.0);
                worst_m = fmax(worst_m, dm);
                cr_assert(dm < r.tol_m, "point m %g v %g: true crossing %g%% away", p.m, p.v,
                          100 * dm);
                sampled++;
            }
    cr_assert(sides >= 20, "%d segments checked for orientation", sides);
    cr_log_info("alpha 0: %d points, worst |C_R - level| %.3g (explicit at 1e-8: %.3g); %d "
                "sampled, worst m error %.3g; %d segments oriented, smallest |C_R - level| "
                "beside them %.3g (grid %d x %d, %ld solves)",
                points, worst_cr, worst_explicit, sampled, worst_m, sides, worst_side, r.grid_m,
                r.grid_v, r.solves);
    cr_assert_eq(r.integrator, CI_INT_ADAPTIVE);
    cr_assert_eq(r.tolerance, CI_REGIONS_TOLERANCE_DEFAULT);
    /* Jumps: at low v and large m C_R drops from about 0.98 to about 0 at once. */
    cr_assert(r.n_jumps >= 1);
    double smallest_step = 2.0;
    for (int k = 0; k < r.n_jumps; k++) {
        ci_jump j = r.jumps[k];
        int fixed_v = 0;
        for (int n = 0; n < r.grid_v; n++)
            fixed_v |= j.v == r.v_nodes[n];
        double s = 1.0 + 2.0 * r.tol_m;
        double ca = fixed_v ? cr_ref(j.m / s, j.v, 0.01, 0.0) : cr_ref(j.m, j.v / s, 0.01, 0.0);
        double cb = fixed_v ? cr_ref(j.m * s, j.v, 0.01, 0.0) : cr_ref(j.m, j.v * s, 0.01, 0.0);
        cr_assert(fabs(j.cr_a - j.cr_b) > CI_REGIONS_JUMP);
        cr_assert((j.cr_a - j.level) * (j.cr_b - j.level) <= 0.0, "jump not across its level");
        cr_assert(fabs(ca - cb) > CI_REGIONS_JUMP, "jump at m %g v %g: reference %g -> %g", j.m,
                  j.v, ca, cb);
        smallest_step = fmin(smallest_step, fabs(ca - cb));
    }
    cr_log_info("%d jumps (%d of them points of the curves), the smallest step of the "
                "reference across one %.3g",
                r.n_jumps, jump_points, smallest_step);
    cr_assert(jump_points >= r.n_jumps && r.n_jumps >= 1, "%d jump points, %d jumps", jump_points,
              r.n_jumps);
    ci_regions_free(&r);
}

/* alpha = 0, e = 0.01: the Euler line lies inside the linear region over
 * the whole box; both curves approach it as v falls and the transition
 * band narrows; Figs. 4-7 (v = 1, m = 4.5 ... 10.1) lie between the
 * curves, Fig. 15 (m = 15) beyond the collapse curve (judged from the
 * curves, not by solving the points). */
Test(regions, alpha0_euler_line_inside_and_curves_approach_it, .timeout = 60)
{
    ci_regions_req rq = request(0.01, 0.0);
    ci_regions r = compute(&rq);
    cr_assert_eq(r.n_euler, 1);
    const ci_curve *eu = &r.euler[0];
    cr_assert(eu->n >= r.grid_m);
    cr_assert(fabs(eu->pts[0].m - 0.01) < 1e-12 && fabs(eu->pts[eu->n - 1].m - 1000) < 1e-9);
    double cr_min = 2.0;
    for (int i = 0; i < eu->n; i++) {
        ci_mv p = eu->pts[i];
        cr_assert(fabs(p.v * sqrt(p.m) - 1.0) < 1e-12, "Euler point m %g v %g", p.m, p.v);
        double c = cr_ref(p.m, p.v, 0.01, 0.0);
        cr_assert(c >= CI_CR_LINEAR, "Euler line at m %g v %g: C_R %g", p.m, p.v, c);
        cr_min = fmin(cr_min, c);
        if (i + 1 < eu->n) { /* and half way to the next point */
            double m = sqrt(p.m * eu->pts[i + 1].m);
            c = cr_ref(m, 1.0 / sqrt(m), 0.01, 0.0);
            cr_assert(c >= CI_CR_LINEAR, "Euler line at m %g: C_R %g", m, c);
            cr_min = fmin(cr_min, c);
        }
    }
    /* Distances in decades of m from the Euler line (m = 1/v^2), falling v. */
    const double vs[] = {20, 10, 3, 1, 0.5, 0.3, 0.2};
    const int nv = sizeof vs / sizeof vs[0];
    double d_lt[8], d_tc[8], band[8];
    for (int k = 0; k < nv; k++) {
        double le = -2.0 * log10(vs[k]);
        d_lt[k] = log10(m_one(r.lt, r.n_lt, vs[k], "lt")) - le;
        d_tc[k] = log10(m_one(r.tc, r.n_tc, vs[k], "tc")) - le;
        band[k] = d_tc[k] - d_lt[k];
        cr_log_info("v %5.2f: lt %.4f, tc %.4f decades right of the Euler line, band %.4f", vs[k],
                    d_lt[k], d_tc[k], band[k]);
        cr_assert(d_lt[k] > 0.0 && band[k] > 0.0);
        if (k > 0) {
            cr_assert(d_lt[k] < d_lt[k - 1], "lt does not approach at v %g", vs[k]);
            cr_assert(d_tc[k] < d_tc[k - 1], "tc does not approach at v %g", vs[k]);
            /* the band is about 0.53 decades wide for v >= 3 (measured 0.5324,
               0.5349, 0.5323 at v = 20, 10, 3), then narrows to 0.28 at 0.2 */
            if (vs[k - 1] <= 3.0)
                cr_assert(band[k] < band[k - 1], "band does not narrow at v %g", vs[k]);
        }
    }
    double lt1 = m_one(r.lt, r.n_lt, 1.0, "lt"), tc1 = m_one(r.tc, r.n_tc, 1.0, "tc");
    cr_log_info("v = 1: linear/transition at m %.4f, transition/collapse at m %.4f; C_R on the "
                "Euler line >= %.5f",
                lt1, tc1, cr_min);
    const double figs[] = {4.5, 6.0, 8.0, 10.1};
    for (int i = 0; i < 4; i++)
        cr_assert(lt1 < figs[i] && figs[i] < tc1, "Fig. point m %g not in transition", figs[i]);
    cr_assert(tc1 < 15.0, "Fig. 15 (m = 15) not beyond the collapse curve (%g)", tc1);
    /* measured: d_lt 2.27 -> 0.067, d_tc 2.81 -> 0.35 decades (v 20 -> 0.2),
       band 0.53 -> 0.28; at v = 1 lt at m 3.660, tc at m 11.71.  (Below
       v = 0.2 the collapse curve soon ends at the grazing jumps.) */
    cr_assert(d_lt[nv - 1] < 0.1 && band[nv - 1] < 0.32);
    ci_regions_free(&r);
}

/* Largest |log10 m| difference between two curves at the given v values,
 * over the v where both have the same number of crossings (the others
 * counted in *mismatch). */
static double curve_distance(const ci_curve *a, int na, const ci_curve *b, int nb, const double *vs,
                             int nv, int *compared, int *mismatch, double *v_worst)
{
    double worst = 0.0, ma[16], mb[16];
    *compared = *mismatch = 0;
    for (int k = 0; k < nv; k++) {
        int ka = m_at_v(a, na, vs[k], ma, 16), kb = m_at_v(b, nb, vs[k], mb, 16);
        if (ka != kb || ka > 16) {
            (*mismatch)++;
            continue;
        }
        for (int i = 0; i < ka; i++) {
            double d = fabs(log10(ma[i] / mb[i]));
            if (d > worst) {
                worst = d;
                *v_worst = vs[k];
            }
            (*compared)++;
        }
    }
    return worst;
}

/* alpha = 0.05 against alpha = 0 (e = 0.01): the linear region shrinks at
 * small m: it closes there (the C_R = 0.98 curve crosses each v twice,
 * its left end at m 0.20 ... 1.0 for v 0.1 ... 0.5), and it does not reach
 * v = 0.7 (alpha 0: linear at small m for every v of the box).  e = 0
 * against e = 0.01 at alpha = 0.05 (the grid's v nodes, which both share):
 * the collapse curve moves by at most 0.121 decades of m for v >= 0.2 and
 * by 0.021 for v >= 0.9, far less than alpha moves it (0.26 decades at
 * v = 1); the linear curve by up to 0.59 decades, at the left (small m)
 * end at v = 0.03, 0.11-0.16 on its right end.  Below v = 0.2 the two
 * differ in kind (jumps for e = 0.01, a collapse curve for e = 0).  The
 * bounds asserted carry a margin over those numbers.  e = 0 has solves
 * that fail (alpha f reaches 1 at m = 0.01, low v): counted, skipped. */
Test(regions, alpha005_linear_region_shrinks_and_e_matters_little, .timeout = 60)
{
    ci_regions_req rq = request(0.01, 0.0);
    ci_regions r0 = compute(&rq);
    rq.alpha = 0.05;
    ci_regions r5 = compute(&rq);
    rq.e = 0.0;
    ci_regions r5e = compute(&rq);
    const double vs[] = {0.1, 0.2, 0.3, 0.5};
    for (int k = 0; k < 4; k++) {
        double m0[8], m5[8];
        int k0 = m_at_v(r0.lt, r0.n_lt, vs[k], m0, 8), k5 = m_at_v(r5.lt, r5.n_lt, vs[k], m5, 8);
        cr_assert_eq(k0, 1, "alpha 0 at v %g: %d crossings", vs[k], k0);
        cr_assert_eq(k5, 2, "alpha 0.05 at v %g: %d crossings", vs[k], k5);
        cr_log_info("v %.2f: alpha 0 linear for m up to %.4g; alpha 0.05 for m in [%.4g, %.4g]",
                    vs[k], m0[0], m5[0], m5[1]);
        cr_assert(m5[0] > 10 * rq.m_lo, "alpha 0.05: linear region reaches m %g", m5[0]);
    }
    double vmax5 = 0.0;
    for (int b = 0; b < r5.n_lt; b++)
        for (int i = 0; i < r5.lt[b].n; i++)
            vmax5 = fmax(vmax5, r5.lt[b].pts[i].v);
    double m0[8], c0 = r0.cr_grid[(r0.grid_v - 1) * r0.grid_m]; /* m_lo, v_hi */
    cr_log_info("alpha 0.05: linear region up to v %.4g; alpha 0: C_R %.5f at m_lo, v_hi", vmax5,
                c0);
    cr_assert(vmax5 < 0.7);
    cr_assert(c0 >= CI_CR_LINEAR && m_at_v(r0.lt, r0.n_lt, 0.7, m0, 8) == 1);

    int compared, mismatch;
    double vw = 0.0, lt_d, tc_d, tc_hi;
    lt_d = curve_distance(r5.lt, r5.n_lt, r5e.lt, r5e.n_lt, r5.v_nodes, r5.grid_v, &compared,
                          &mismatch, &vw);
    cr_log_info("e 0 vs 0.01: lt max %.4f decades (at v %.3g), %d crossings, %d v unmatched", lt_d,
                vw, compared, mismatch);
    cr_assert(compared >= 10); /* unmatched: slivers near the grazing jumps, v < 0.1 */
    int j02 = 0, j09 = 0;      /* first v nodes >= 0.2 and >= 0.9 */
    while (r5.v_nodes[j02] < 0.2)
        j02++;
    while (r5.v_nodes[j09] < 0.9)
        j09++;
    tc_d = curve_distance(r5.tc, r5.n_tc, r5e.tc, r5e.n_tc, r5.v_nodes + j02, r5.grid_v - j02,
                          &compared, &mismatch, &vw);
    cr_log_info("e 0 vs 0.01: tc max %.4f decades for v >= 0.2 (at v %.3g), %d crossings, %d v "
                "unmatched",
                tc_d, vw, compared, mismatch);
    cr_assert(compared >= 10 && mismatch == 0);
    tc_hi = curve_distance(r5.tc, r5.n_tc, r5e.tc, r5e.n_tc, r5.v_nodes + j09, r5.grid_v - j09,
                           &compared, &mismatch, &vw);
    cr_log_info("e 0 vs 0.01: tc max %.4f decades for v >= 0.9", tc_hi);
    /* alpha's effect on the collapse curve at v = 1, for scale */
    double da = fabs(log10(m_one(r0.tc, r0.n_tc, 1.0, "tc") / m_one(r5.tc, r5.n_tc, 1.0, "tc")));
    cr_log_info("alpha 0 vs 0.05: tc %.4f decades apart at v = 1", da);
    cr_assert(lt_d < 0.7);                       /* measured 0.59 */
    cr_assert(tc_d < 0.15);                      /* measured 0.121 */
    cr_assert(tc_hi < 0.03 && tc_hi < 0.2 * da); /* measured 0.021, against 0.26 */
    /* alpha = 0.05: the Euler line by root finding, linear peak load 1 on it;
       it lies partly in the transition region (the paper: it may) */
    cr_assert_eq(r5.n_euler, 1);
    cr_assert_eq(r5.euler_skipped, 0);
    double eu_min = 2.0, eu_max = -2.0;
    for (int i = 0; i < r5.euler[0].n; i++) {
        ci_mv p = r5.euler[0].pts[i];
        ci_params pp = {p.m, p.v, 0.01, 0.05, 1, 0.0};
        cr_assert(fabs(ci_linear_peak_load(&pp) - 1.0) < 1e-8, "Euler point m %g v %g", p.m, p.v);
        if (i % 4 == 0) {
            double c = cr_ref(p.m, p.v, 0.01, 0.05);
            eu_min = fmin(eu_min, c);
            eu_max = fmax(eu_max, c);
        }
    }
    cr_log_info("alpha 0.05: the Euler line from (%.4g, %.4g) to (%.4g, %.4g), C_R on it in "
                "[%.4f, %.4f]",
                r5.euler[0].pts[0].m, r5.euler[0].pts[0].v, r5.euler[0].pts[r5.euler[0].n - 1].m,
                r5.euler[0].pts[r5.euler[0].n - 1].v, eu_min, eu_max);
    cr_assert(eu_min < CI_CR_LINEAR); /* partly in the transition region: measured 0.933 */
    /* e = 0: the free flights that reach alpha f = 1 do so after the C_R
       moment, so every node has its C_R */
    int nan = 0;
    for (int k = 0; k < r5e.grid_m * r5e.grid_v; k++)
        nan += isnan(r5e.cr_grid[k]);
    cr_log_info("e 0, alpha 0.05: %d failed nodes, %d skipped cells", r5e.failed_nodes,
                r5e.skipped_cells);
    cr_assert(r5e.failed_nodes == 0 && nan == 0 && r5e.skipped_cells == 0, "%d failed nodes",
              r5e.failed_nodes);
    ci_regions_free(&r0);
    ci_regions_free(&r5);
    ci_regions_free(&r5e);
}

/* Largest relative m difference between two curves at v (both must cross
 * v exactly once); counts the comparison. */
static double m_diff_at(const ci_curve *a, int na, const ci_curve *b, int nb, double v,
                        const char *what, int *count)
{
    double ma[4], mb[4];
    int ka = m_at_v(a, na, v, ma, 4), kb = m_at_v(b, nb, v, mb, 4);
    cr_assert(ka == 1 && kb == 1, "%s at v %g: %d and %d crossings", what, v, ka, kb);
    (*count)++;
    return fabs(ma[0] / mb[0] - 1.0);
}

/* The default grid against finer ones.  Twice as fine (2n - 1 nodes: it
 * holds every default node): at the default's v nodes both curves have a
 * refined vertex and agree within 2 tol_m (each within tol_m of the truth)
 * plus the solve accuracy (measured: 2e-7 relative); at the fine grid's
 * other v nodes the default polyline is interpolated, the fine one has a
 * vertex: within tol_m (measured 5.5e-4).  1.5 times as fine, at 60 v
 * between the nodes of both, interpolated along both polylines: within
 * tol_m (measured 4.9e-4).  Compared where the curves are single
 * valued: v >= 0.15 for C_R = 0.98, v >= 0.2 for C_R = 0 (it ends near
 * v = 0.14-0.19 at the grazing jumps; below, slivers of the linear region
 * and the jumps depend on the grid). */
Test(regions, grid_refinement_moves_the_curves_within_the_tolerance, .timeout = 60)
{
    ci_regions_req rq = request(0.01, 0.0);
    ci_regions c = compute(&rq);
    rq.grid_m = 2 * c.grid_m - 1;
    rq.grid_v = 2 * c.grid_v - 1;
    ci_regions f = compute(&rq);
    rq.grid_m = (3 * (c.grid_m - 1)) / 2 + 1;
    rq.grid_v = (3 * (c.grid_v - 1)) / 2 + 1;
    ci_regions h = compute(&rq);
    const ci_curve *cs[2] = {c.lt, c.tc}, *fs[2] = {f.lt, f.tc}, *hs[2] = {h.lt, h.tc};
    const int ncs[2] = {c.n_lt, c.n_tc}, nfs[2] = {f.n_lt, f.n_tc}, nhs[2] = {h.n_lt, h.n_tc};
    const char *names[2] = {"C_R = 0.98", "C_R = 0"};
    const double vmin[2] = {0.15, 0.2};
    double worst_node = 0.0, worst_mid = 0.0, worst_h = 0.0;
    int n_node = 0, n_mid = 0, n_h = 0;
    for (int l = 0; l < 2; l++) {
        for (int j = 0; j < f.grid_v - 1; j++) {
            double v = f.v_nodes[j];
            if (v < vmin[l])
                continue;
            double d =
                m_diff_at(cs[l], ncs[l], fs[l], nfs[l], v, names[l], j % 2 ? &n_mid : &n_node);
            if (j % 2)
                worst_mid = fmax(worst_mid, d);
            else
                worst_node = fmax(worst_node, d);
        }
        for (int k = 0; k < 60; k++) {
            double v = vmin[l] * pow(29.0 / vmin[l], (k + 0.5) / 60.0);
            worst_h = fmax(worst_h, m_diff_at(cs[l], ncs[l], hs[l], nhs[l], v, names[l], &n_h));
        }
    }
    cr_log_info("grid %d x %d vs %d x %d: at the default's v nodes %.3g (%d), between %.3g "
                "(%d); vs %d x %d: %.3g (%d v) (relative m)",
                c.grid_m, c.grid_v, f.grid_m, f.grid_v, worst_node, n_node, worst_mid, n_mid,
                h.grid_m, h.grid_v, worst_h, n_h);
    cr_assert(n_node >= 25 && n_mid >= 25);
    cr_assert(worst_node < 2.0 * c.tol_m + 1e-6, "nodes: %g", worst_node);
    cr_assert(worst_mid < c.tol_m, "between the nodes: %g", worst_mid);
    cr_assert(worst_h < c.tol_m, "1.5 times finer: %g", worst_h);
    ci_regions_free(&c);
    ci_regions_free(&f);
    ci_regions_free(&h);
}

/* 1 when (m, v) lies in a box the map flags as unresolved for level. */
static int flagged(const ci_regions *r, double level, double m, double v)
{
    for (int k = 0; k < r->n_unresolved; k++) {
        const ci_box *b = &r->unresolved[k];
        if (b->level == level && m >= b->m_lo && m <= b->m_hi && v >= b->v_lo && v <= b->v_hi)
            return 1;
    }
    return 0;
}

/* The crossings at v of one curve that the other has no crossing within
   tol of, outside the flagged boxes of r; counts the crossings looked at. */
static int unmatched(const ci_regions *r, double level, const double *a, int na, const double *b,
                     int nb, double v, double tol, int *looked)
{
    int bad = 0;
    for (int i = 0; i < na; i++) {
        double near = INFINITY;
        for (int j = 0; j < nb; j++)
            near = fmin(near, fabs(a[i] / b[j] - 1.0));
        (*looked)++;
        if (near > tol && !flagged(r, level, a[i], v)) {
            cr_log_error("level %g, v %g: m %g has no partner within %g (nearest %.3g)", level, v,
                         a[i], tol, near);
            bad++;
        }
    }
    return bad;
}

/* The whole box, the grazing corner too: the curves run through the jumps
   (every v has its crossings: at v = 0.1 C_R = 0 near m = 200.7, a jump),
   and on 200 lines of constant v every crossing of the default grid or of
   a 2x finer one has a partner within tol_m on the other, except inside
   the boxes the default map flags as unresolved (about the jumps, where
   the end grazes the wall, and where a segment strays), for alpha 0 and
   0.05. */
Test(regions, outside_the_flagged_boxes_a_finer_grid_agrees)
{
    static const double alphas[] = {0.0, 0.05};
    for (int a = 0; a < 2; a++) {
        ci_regions_req rq = request(0.01, alphas[a]);
        ci_regions c = compute(&rq);
        rq.grid_m = 2 * c.grid_m - 1;
        rq.grid_v = 2 * c.grid_v - 1;
        ci_regions f = compute(&rq);
        const ci_curve *cs[2] = {c.lt, c.tc}, *fs[2] = {f.lt, f.tc};
        const int ncs[2] = {c.n_lt, c.n_tc}, nfs[2] = {f.n_lt, f.n_tc};
        const double levels[2] = {CI_CR_LINEAR, 0.0};
        int bad = 0, looked = 0;
        for (int k = 0; k < 200; k++) {
            double v = 0.03 * pow(1000.0, (k + 0.5) / 200.0), mc[64], mf[64];
            for (int l = 0; l < 2; l++) {
                int kc = m_at_v(cs[l], ncs[l], v, mc, 64), kf = m_at_v(fs[l], nfs[l], v, mf, 64);
                cr_assert(kc <= 64 && kf <= 64);
                bad += unmatched(&c, levels[l], mc, kc, mf, kf, v, c.tol_m, &looked);
                bad += unmatched(&c, levels[l], mf, kf, mc, kc, v, c.tol_m, &looked);
            }
        }
        cr_log_info("alpha %g: %d crossings on 200 lines, %d unresolved boxes, %d off", alphas[a],
                    looked, c.n_unresolved, bad);
        cr_assert_eq(bad, 0, "alpha %g: %d crossings move by more than tol_m outside the boxes",
                     alphas[a], bad);
        if (alphas[a] == 0.0) {
            double ms[64];
            int n = m_at_v(c.tc, c.n_tc, 0.1, ms, 64);
            cr_assert(n >= 1 && fabs(ms[n - 1] / 200.7 - 1.0) < 0.01, "%d crossings, last %g", n,
                      n ? ms[n - 1] : 0.0);
            cr_assert(c.n_unresolved >= 1);
        }
        ci_regions_free(&c);
        ci_regions_free(&f);
    }
}

/* Bad requests: CI_EINVAL with the field, and the result owns nothing. */
Test(regions, bad_requests)
{
    struct {
        const char *field;
        ci_regions_req rq;
    } cases[24];
    int n = 0;
#define BAD(fieldname, stmt)                                                                       \
    do {                                                                                           \
        cases[n].rq = request(0.01, 0.0);                                                          \
        cases[n].field = fieldname;                                                                \
        ci_regions_req *q = &cases[n].rq;                                                          \
        stmt;                                                                                      \
        n++;                                                                                       \
    } while (0)
    BAD("m_range", q->m_lo = q->m_hi = 10);
    BAD("m_range", (q->m_lo = 100, q->m_hi = 10));
    BAD("m_range", q->m_lo = 0);
    BAD("m_range", q->m_lo = -1);
    BAD("m_range", q->m_hi = NAN);
    BAD("m_range", q->m_hi = 1e7);
    BAD("v_range", q->v_lo = 0);
    BAD("v_range", (q->v_lo = -2, q->v_hi = -1));
    BAD("v_range", q->v_hi = q->v_lo);
    BAD("v_range", q->v_hi = INFINITY);
    BAD("grid", q->grid_m = 3);
    BAD("grid", q->grid_v = 401);
    BAD("grid", q->grid_m = -1);
    BAD("alpha", q->alpha = 0.08); /* 2 alpha^2 = 0.0128 >= m_lo = 0.01 */
    BAD("alpha", q->alpha = -0.01);
    BAD("alpha", q->alpha = NAN);
    BAD("N", q->N = 0);
    BAD("N", q->N = CI_N_MAX + 1);
    BAD("e", q->e = NAN);
    BAD("e", q->e = 1e3);
    BAD("tol_m", q->tol_m = 0.5);
    BAD("tol_m", q->tol_m = -1e-3);
    BAD("threads", q->threads = -1);
    BAD("options.tolerance", q->solve.tolerance = -1);
#undef BAD
    for (int k = 0; k < n; k++) {
        ci_regions r;
        memset(&r, 0xff, sizeof r);
        ci_error err;
        ci_status st = ci_regions_compute(&cases[k].rq, &r, &err);
        cr_assert_eq(st, CI_EINVAL, "case %d (%s): status %d", k, cases[k].field, st);
        cr_assert_str_eq(err.field, cases[k].field, "case %d: field %s", k, err.field);
        cr_assert(r.lt == NULL && r.tc == NULL && r.euler == NULL && r.jumps == NULL &&
                  r.cr_grid == NULL && r.m_nodes == NULL);
        ci_regions_free(&r);
    }
    /* the edges of what is accepted, on a small box where solves are cheap */
    ci_regions_req rq;
    memset(&rq, 0, sizeof rq); /* zero = defaults everywhere */
    rq.e = 0.01;
    rq.N = 1;
    rq.m_lo = 0.01;
    rq.m_hi = 0.1;
    rq.v_lo = 1;
    rq.v_hi = 2;
    rq.alpha = 0.07; /* 2 alpha^2 = 0.0098 < m_lo */
    ci_regions r = compute(&rq);
    cr_assert_eq(r.grid_m, 13);                  /* 12 a decade */
    cr_assert_eq(r.grid_v, 9);                   /* the default minimum */
    cr_assert_eq(r.integrator, CI_INT_EXPLICIT); /* solve zeroed: integrator 0 */
    cr_assert_eq(r.tolerance, CI_REGIONS_TOLERANCE_STEPPER);
    cr_assert_eq(r.tol_m, CI_REGIONS_TOL_M_DEFAULT);
    ci_regions_free(&r);
    ci_regions_free(&r); /* twice is safe */
    rq.grid_m = CI_REGIONS_GRID_MAX;
    rq.grid_v = CI_REGIONS_GRID_MIN;
    r = compute(&rq);
    cr_assert(r.grid_m == 400 && r.grid_v == 4 && r.solves >= 1600);
    ci_regions_free(&r);
}
