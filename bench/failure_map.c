/* failure_map.c - where each method stops being trustworthy, measured.
 * `make chart` (or `build/failure_map [outdir]`) writes outdir/failure_map.csv
 * (every row of every table, long format) and outdir/failure_map.md (the
 * tables and the envelope fit); outdir defaults to docs.
 *
 *  (a) first-order (adaptive rtol 1e-10, full solve: cr_liftoff and
 *      peak_load_primary) against finite elements (MAP_EL el/bay, cr_only;
 *      its own error shown as |C_R(MAP_EL/2) - C_R(MAP_EL)|) over m in
 *      {1, 6, 15, 100}, v in {0.3, 1, 3, 10}, eps_E in {1e-4, 1e-3, 5e-3},
 *      alpha_bar in {0, 0.05}, e = 0.01, N = 1; with w = N pi v sqrt(eps_E)
 *      and transits = sqrt(m)/(N sqrt(eps_E)), and the envelope
 *      |dC_R| <= a w^2 + b / transits^2 that bounds every measured point;
 *  (b) linear against first-order (cr_raw both; primary peaks) over the same
 *      m, v and e in {0.01, 0.1}, alpha_bar in {0, 0.05};
 *  (c) rk4, explicit and paper at fixed steps of 0.25 .. 1.5 x res.step_limit
 *      (allow_unstable = 1 above 1): the C_R error against adaptive 1e-12, or
 *      what the service answers;
 *  (d) the first-order model near alpha_bar f = 1 (refusals and their
 *      neighbours) and where alpha_bar^2/m is not small, against FE at N = 1;
 *  (e) finite elements with 2, 3, 4 el/bay, with and without the local
 *      geometric term, against the converged FE (REF_EL el/bay): does the
 *      column buckle at all? */
#include "colimpact/colimpact.h"

#include "bench_util.h"
#include "machine_info.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAP_EL 64
#define REF_EL 64
#define PI     3.14159265358979323846
#define FLOOR  1e-3 /* resolution of the FO-FE comparison, see part (a) */

typedef struct {
    ci_status st;
    char msg[300];
    double cr, lift, peak, max_af, step_limit;
    int n_warn;
    char warn[CI_WARNING_LEN];
} answer;

static answer solve(ci_model model, const ci_params *p, const ci_options *o)
{
    answer a;
    memset(&a, 0, sizeof a);
    ci_result r;
    ci_error e;
    a.st = ci_solve(model, p, o, &r, &e);
    if (a.st != CI_OK) {
        snprintf(a.msg, sizeof a.msg, "%s: %.256s", ci_status_name(a.st), e.message);
        a.cr = a.lift = a.peak = NAN;
        return a;
    }
    snprintf(a.msg, sizeof a.msg, "ok");
    a.cr = r.cr_raw;
    a.lift = r.cr_liftoff;
    a.peak = r.peak_load_primary;
    a.step_limit = r.step_limit;
    a.n_warn = r.n_warnings;
    if (r.n_warnings > 0)
        snprintf(a.warn, sizeof a.warn, "%.200s", r.warnings[0]);
    for (int i = 0; i < r.n_hist; i++)
        a.max_af = fmax(a.max_af, fabs(p->alpha * r.h_f[i]));
    ci_result_free(&r);
    return a;
}

static answer fo(const ci_params *p, double tol, int history)
{
    ci_options o;
    ci_options_default(&o);
    o.history = history;
    o.integrator = CI_INT_ADAPTIVE;
    o.tolerance = tol;
    return solve(CI_MODEL_FIRST_ORDER, p, &o);
}

static answer fe(const ci_params *p, int el, int geometric)
{
    ci_options o;
    ci_options_default(&o);
    o.history = 0;
    o.cr_only = 1;
    o.fe_elements = el;
    o.fe_geometric = geometric;
    return solve(CI_MODEL_FE, p, &o);
}

/* The CSV row every table shares (blank = not applicable). */
static void csv_row(FILE *f, const char *part, const ci_params *p, double w, double tr,
                    const char *method, const char *setting, const char *status, double cr,
                    double cr_ref, double peak, double peak_ref, const char *note)
{
    fprintf(f, "%s,%g,%g,%g,%g,%g,%.4g,%.4g,%s,%s,\"%s\",%.6f,%.6f,%.3e,%.5f,%.5f,%.3f,\"%s\"\n",
            part, p->m, p->v, p->e, p->alpha, p->eps_E, w, tr, method, setting, status, cr, cr_ref,
            cr - cr_ref, peak, peak_ref, 100.0 * (peak / peak_ref - 1.0), note);
}

/* Tightest conservative envelope d_i <= a x_i + b y_i (a, b >= 0) in the
 * sense of the smallest mean bound over the points: a two-variable linear
 * program, solved at its vertices (pairs of binding points, or one binding
 * point on an axis). Returns 0, or -1 if no point is given. */
static int envelope(const double *x, const double *y, const double *d, int n, double *a, double *b)
{
    double X = 0, Y = 0, best = INFINITY;
    for (int i = 0; i < n; i++) {
        X += x[i];
        Y += y[i];
    }
    *a = *b = NAN;
    for (int i = 0; i < n; i++)
        for (int j = i; j < n + 2; j++) {
            double ca, cb;
            if (j == n) { /* b = 0, point i binding */
                ca = d[i] / x[i];
                cb = 0;
            } else if (j == n + 1) { /* a = 0 */
                ca = 0;
                cb = d[i] / y[i];
            } else if (j > i) {
                double det = x[i] * y[j] - x[j] * y[i];
                if (fabs(det) < 1e-300)
                    continue;
                ca = (d[i] * y[j] - d[j] * y[i]) / det;
                cb = (x[i] * d[j] - x[j] * d[i]) / det;
            } else {
                continue;
            }
            if (!(ca >= 0 && cb >= 0))
                continue;
            int ok = 1;
            for (int k = 0; k < n && ok; k++)
                ok = ca * x[k] + cb * y[k] >= d[k] * (1 - 1e-12);
            if (ok && ca * X + cb * Y < best) {
                best = ca * X + cb * Y;
                *a = ca;
                *b = cb;
            }
        }
    return n > 0 ? 0 : -1;
}

/* Least squares d ~ a x + b y with a, b >= 0 (a negative one is dropped). */
static void lsq(const double *x, const double *y, const double *d, int n, double *a, double *b)
{
    double sxx = 0, syy = 0, sxy = 0, sxd = 0, syd = 0;
    for (int i = 0; i < n; i++) {
        sxx += x[i] * x[i];
        syy += y[i] * y[i];
        sxy += x[i] * y[i];
        sxd += x[i] * d[i];
        syd += y[i] * d[i];
    }
    double det = sxx * syy - sxy * sxy;
    *a = (sxd * syy - syd * sxy) / det;
    *b = (sxx * syd - sxy * sxd) / det;
    if (*a < 0 || *b < 0) {
        double a1 = sxd / sxx, b1 = syd / syy; /* best single term */
        double r1 = 0, r2 = 0;
        for (int i = 0; i < n; i++) {
            r1 += (d[i] - a1 * x[i]) * (d[i] - a1 * x[i]);
            r2 += (d[i] - b1 * y[i]) * (d[i] - b1 * y[i]);
        }
        *a = r1 <= r2 ? a1 : 0;
        *b = r1 <= r2 ? 0 : b1;
    }
}

static const double M4[4] = {1, 6, 15, 100}, V4[4] = {0.3, 1, 3, 10};
static const double EPS3[3] = {1e-4, 1e-3, 5e-3}, AL2[2] = {0, 0.05};

#define NA_MAX 96

/* Worst |dC_R| and |dpeak| per band of w, over the points with alpha flag al. */
static void bands(FILE *md, const double *w, const double *dcr, const double *dpk, const double *al,
                  int n, double alpha)
{
    const double wb[5] = {0.0, 0.1, 0.3, 1.0, 3.0};
    fprintf(md,
            "\nalpha_bar = %g:\n\n| w band | scenes | worst abs dC_R | worst abs dpeak %% |\n"
            "|---|---|---|---|\n",
            alpha);
    for (int k = 0; k < 4; k++) {
        int c = 0;
        double wc = 0, wp = 0;
        for (int i = 0; i < n; i++)
            if (al[i] == alpha && w[i] > wb[k] && w[i] <= wb[k + 1]) {
                c++;
                wc = fmax(wc, dcr[i]);
                wp = fmax(wp, dpk[i]);
            }
        fprintf(md, "| %g < w <= %g | %d | %.4f | %.2f |\n", wb[k], wb[k + 1], c, wc, 100 * wp);
    }
}

/* (a) first-order against finite elements. */
static void part_a(FILE *csv, FILE *md)
{
    double w[NA_MAX], tr[NA_MAX], dcr[NA_MAX], dpk[NA_MAX], al[NA_MAX], af[NA_MAX];
    int n = 0, refused = 0;
    fprintf(md,
            "## (a) First-order against finite elements\n\n"
            "First-order: adaptive rtol 1e-10, full solve, `cr_liftoff` and `peak_load_primary`, "
            "`max af` = max |alpha_bar f| over a 2000-sample history. Finite elements: %d "
            "el/bay, automatic step, `cr_only` (its own error estimate: `FE err` = |C_R(%d "
            "el/bay) - C_R(%d)|). e = 0.01, N = 1. `w` = N pi v sqrt(eps_E), `transits` = "
            "sqrt(m)/(N sqrt(eps_E)); dC_R = FO - FE, dpeak = FO/FE - 1.\n\n"
            "| alpha_bar | eps_E | m | v | w | transits | max af | FO cr_liftoff | FE C_R | dC_R "
            "| FE err | FO peak | FE peak | dpeak %% |\n"
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
            MAP_EL, MAP_EL / 2, MAP_EL);
    for (int ia = 0; ia < 2; ia++)
        for (int ie = 0; ie < 3; ie++)
            for (int im = 0; im < 4; im++)
                for (int iv = 0; iv < 4; iv++) {
                    ci_params p = {M4[im], V4[iv], 0.01, AL2[ia], 1, EPS3[ie]};
                    double ww = PI * p.v * sqrt(p.eps_E), tt = sqrt(p.m) / sqrt(p.eps_E);
                    answer f = fo(&p, 1e-10, 2000), g = fe(&p, MAP_EL, 1),
                           h = fe(&p, MAP_EL / 2, 1);
                    if (f.st != CI_OK || g.st != CI_OK) {
                        refused++;
                        fprintf(md, "| %g | %g | %g | %g | %.3g | %.3g | | %s | %s | | | | | |\n",
                                p.alpha, p.eps_E, p.m, p.v, ww, tt, f.st ? f.msg : "ok",
                                g.st ? g.msg : "ok");
                        csv_row(csv, "a", &p, ww, tt, "first_order adaptive 1e-10",
                                "vs fe 64 el/bay", f.st ? f.msg : g.msg, f.lift, g.cr, f.peak,
                                g.peak, "");
                        continue;
                    }
                    double d = f.lift - g.cr, dp = 100.0 * (f.peak / g.peak - 1.0);
                    char note[80];
                    snprintf(note, sizeof note, "fe err %.2e; max alpha f %.3f", fabs(h.cr - g.cr),
                             f.max_af);
                    csv_row(csv, "a", &p, ww, tt, "first_order adaptive 1e-10", "vs fe 64 el/bay",
                            "ok", f.lift, g.cr, f.peak, g.peak, note);
                    fprintf(md,
                            "| %g | %g | %g | %g | %.3g | %.3g | %.3f | %.4f | %.4f | %+.4f | "
                            "%.1e | %.4f | %.4f | %+.2f |\n",
                            p.alpha, p.eps_E, p.m, p.v, ww, tt, f.max_af, f.lift, g.cr, d,
                            fabs(h.cr - g.cr), f.peak, g.peak, dp);
                    w[n] = ww;
                    tr[n] = tt;
                    dcr[n] = fabs(d);
                    dpk[n] = fabs(dp) / 100.0;
                    al[n] = p.alpha;
                    af[n] = f.max_af;
                    n++;
                }
    fprintf(md, "\n%d scenes answered by both, %d refused by one (listed above).\n", n, refused);
    bands(md, w, dcr, dpk, al, n, 0.0);
    bands(md, w, dcr, dpk, al, n, 0.05);
    /* The axial-inertia envelope from the alpha_bar = 0 points. */
    double x[NA_MAX] = {0}, y[NA_MAX] = {0}, d0[NA_MAX] = {0}, p0[NA_MAX] = {0}, ratios[NA_MAX];
    int n0 = 0;
    for (int i = 0; i < n; i++)
        if (al[i] == 0.0) {
            x[n0] = w[i] * w[i];
            y[n0] = 1.0 / (tr[i] * tr[i]);
            d0[n0] = dcr[i];
            p0[n0] = dpk[i];
            n0++;
        }
    /* Differences under FLOOR are within the comparison's resolution (the
       FE err column reaches it): the envelope bounds what exceeds it. */
    double e0[NA_MAX] = {0}, q0[NA_MAX] = {0};
    for (int i = 0; i < n0; i++) {
        e0[i] = fmax(0.0, d0[i] - FLOOR);
        q0[i] = fmax(0.0, p0[i] - FLOOR);
    }
    double a, b, ap, bp, la, lb, a2, b2;
    envelope(x, y, e0, n0, &a, &b);
    envelope(x, y, q0, n0, &ap, &bp);
    envelope(x, y, d0, n0, &a2, &b2);
    lsq(x, y, d0, n0, &la, &lb);
    double worst_env = 0, worst_lsq = 0;
    int iw = 0;
    for (int i = 0; i < n0; i++) {
        ratios[i] = d0[i] / (a * x[i] + b * y[i] + FLOOR);
        worst_env = fmax(worst_env, ratios[i]);
        double rl = d0[i] / (la * x[i] + lb * y[i]);
        if (rl > worst_lsq) {
            worst_lsq = rl;
            iw = i;
        }
    }
    char binding[256] = "";
    for (int i = 0; i < n0; i++)
        if (ratios[i] > 0.999) {
            size_t l = strlen(binding);
            snprintf(binding + l, sizeof binding - l,
                     "%s(w = %.3g, transits = %.3g, |dC_R| = %.4f)", l ? ", " : "", sqrt(x[i]),
                     1 / sqrt(y[i]), d0[i]);
        }
    double med_ratio = median_of(ratios, n0);
    /* How the alpha_bar = 0.05 points sit against that bound. */
    double worst_a = 0, worst_a_small = 0, af_worst = 0;
    int na = 0, na_small = 0;
    for (int i = 0; i < n; i++)
        if (al[i] != 0.0) {
            double r = dcr[i] / (a * w[i] * w[i] + b / (tr[i] * tr[i]) + FLOOR);
            na++;
            if (r > worst_a) {
                worst_a = r;
                af_worst = af[i];
            }
            if (af[i] <= 0.1) {
                na_small++;
                worst_a_small = fmax(worst_a_small, r);
            }
        }
    fprintf(md,
            "\n### Envelope for the `auto` model\n\n"
            "Axial inertia alone (the %d answered alpha_bar = 0 scenes): the tightest a, b >= 0 "
            "(smallest mean bound over the points) with every point under the bound, above a "
            "floor c = %g for the comparison's own resolution (the finite element error, column "
            "`FE err`, reaches it):\n\n"
            "    |dC_R| <= a w^2 + b / transits^2 + c,   a = %.4g,  b = %.4g,  c = %g\n\n"
            "worst measured/bound = %.3f at the binding points %s; median measured/bound = %.3f. "
            "The same for the primary peak (fraction): |dpeak| <= %.4g w^2 + %.4g / transits^2 "
            "+ %g. Without the floor (c = 0) the tightest envelope is a = %.4g, b = %.4g: the "
            "differences of order 1e-5 at small w and many transits (under the comparison's "
            "resolution) then set it. Least squares (c = 0) for comparison: |dC_R| ~ %.4g w^2 + "
            "%.4g / transits^2, "
            "worst measured/fit = %.2f (at w = %.3g, transits = %.3g).\n\n"
            "alpha_bar = 0.05 does not fit under it: over its %d answered scenes the worst "
            "measured/bound is %.1f (max |alpha_bar f| = %.3f there); over the %d with max "
            "|alpha_bar f| <= 0.1 it is %.2f. The oblique scenes need their own criterion (the "
            "first-order expansion in alpha_bar, max |alpha_bar f|), not w and transits.\n\n",
            n0, FLOOR, a, b, FLOOR, worst_env, binding, med_ratio, ap, bp, FLOOR, a2, b2, la, lb,
            worst_lsq, sqrt(x[iw]), 1 / sqrt(y[iw]), na, worst_a, af_worst, na_small,
            worst_a_small);
    printf("(a) %d scenes, %d refused; alpha 0: |dC_R| <= %.4g w^2 + %.4g / transits^2 + c (worst "
           "ratio %.3f, median %.3f); peak: %.4g w^2 + %.4g / transits^2; lsq %.4g, %.4g "
           "(worst %.2f); alpha 0.05 worst ratio %.1f (max af %.3f), af <= 0.1: %.2f\n",
           n, refused, a, b, worst_env, med_ratio, ap, bp, la, lb, worst_lsq, worst_a, af_worst,
           worst_a_small);
}

/* (b) linear against first-order. */
static void part_b(FILE *csv, FILE *md)
{
    fprintf(md, "## (b) Linear against first-order\n\n"
                "Both `cr_raw` and `peak_load_primary`; first-order adaptive rtol 1e-10; N = 1, no "
                "eps_E needed. dC_R = linear - FO, dpeak = linear/FO - 1.\n\n"
                "| e | alpha_bar | m | v | v sqrt(m) | linear C_R | FO C_R | FO region | dC_R | "
                "linear peak | FO peak | dpeak %% |\n|---|---|---|---|---|---|---|---|---|---|---|"
                "---|\n");
    const double es[2] = {0.01, 0.1};
    double worst_lin_region = 0;
    int n_lin = 0;
    for (int ie = 0; ie < 2; ie++)
        for (int ia = 0; ia < 2; ia++)
            for (int im = 0; im < 4; im++)
                for (int iv = 0; iv < 4; iv++) {
                    ci_params p = {M4[im], V4[iv], es[ie], AL2[ia], 1, 0.0};
                    ci_options o;
                    ci_options_default(&o);
                    o.history = 0;
                    answer l = solve(CI_MODEL_LINEAR, &p, &o), f = fo(&p, 1e-10, 0);
                    double vm = p.v * sqrt(p.m);
                    if (l.st != CI_OK || f.st != CI_OK) {
                        fprintf(md, "| %g | %g | %g | %g | %.3g | %s | %s | | | | | |\n", p.e,
                                p.alpha, p.m, p.v, vm, l.st ? l.msg : "ok", f.st ? f.msg : "ok");
                        csv_row(csv, "b", &p, NAN, NAN, "linear", "vs first_order 1e-10",
                                l.st ? l.msg : f.msg, l.cr, f.cr, l.peak, f.peak, "");
                        continue;
                    }
                    ci_region rg = ci_region_of(f.cr);
                    if (rg == CI_REGION_LINEAR) {
                        n_lin++;
                        worst_lin_region = fmax(worst_lin_region, fabs(l.cr - f.cr));
                    }
                    char note[64];
                    snprintf(note, sizeof note, "v sqrt(m) %.4g; FO region %s", vm,
                             ci_region_name(rg));
                    csv_row(csv, "b", &p, NAN, NAN, "linear", "vs first_order 1e-10", "ok", l.cr,
                            f.cr, l.peak, f.peak, note);
                    fprintf(md,
                            "| %g | %g | %g | %g | %.3g | %.4f | %.4f | %s | %+.4f | %.4f | %.4f "
                            "| %+.2f |\n",
                            p.e, p.alpha, p.m, p.v, vm, l.cr, f.cr, ci_region_name(rg), l.cr - f.cr,
                            l.peak, f.peak, 100.0 * (l.peak / f.peak - 1.0));
                }
    fprintf(md,
            "\nIn the first-order linear region (%d scenes) the linear C_R is within %.4f "
            "of the first-order one.\n\n",
            n_lin, worst_lin_region);
    printf("(b) linear region: %d scenes, worst |dC_R| %.4f\n", n_lin, worst_lin_region);
}

/* (c) fixed-step stability of rk4, explicit and paper. */
static void part_c(FILE *csv, FILE *md)
{
    fprintf(md, "## (c) Fixed-step stability of `rk4`, `explicit` and `paper`\n\n"
                "options.step = ratio x res.step_limit (the integrator's own limit at impact: "
                "2 sqrt(2)/omega_max for rk4, 2/omega_max for the others, from a default solve), "
                "allow_unstable = 1 above ratio 1; e = 0.01, N = 1. C_R error: |cr_raw - "
                "adaptive 1e-12 cr_raw|, or what the service answered.\n\n"
                "| integrator | m | v | alpha_bar | step_limit | ratio | answer | C_R error |\n"
                "|---|---|---|---|---|---|---|---|\n");
    const double pairs[3][2] = {{4.5, 0.3}, {10, 1}, {30, 1}};
    const double ratios[8] = {0.25, 0.5, 0.75, 0.9, 1.0, 1.1, 1.25, 1.5};
    const ci_integrator ig[3] = {CI_INT_RK4, CI_INT_EXPLICIT, CI_INT_PAPER};
    char summary[18][160];
    int ns = 0;
    for (int g = 0; g < 3; g++)
        for (int ia = 0; ia < 2; ia++)
            for (int k = 0; k < 3; k++) {
                ci_params p = {pairs[k][0], pairs[k][1], 0.01, AL2[ia], 1, 0.0};
                answer ref = fo(&p, 1e-12, 0);
                {
                    ci_options d;
                    ci_options_default(&d);
                    d.history = 0;
                    d.integrator = ig[g];
                    ref.step_limit = solve(CI_MODEL_FIRST_ORDER, &p, &d).step_limit;
                }
                double largest_ok = 0;
                int over_ok = 0;
                for (int r = 0; r < 8; r++) {
                    ci_options o;
                    ci_options_default(&o);
                    o.history = 0;
                    o.integrator = ig[g];
                    o.step = ratios[r] * ref.step_limit;
                    o.allow_unstable = ratios[r] > 1.0;
                    answer a = solve(CI_MODEL_FIRST_ORDER, &p, &o);
                    char ans[600];
                    if (a.st != CI_OK)
                        snprintf(ans, sizeof ans, "%s", a.msg);
                    else if (a.n_warn > 0)
                        snprintf(ans, sizeof ans, "ok, warning: %s", a.warn);
                    else
                        snprintf(ans, sizeof ans, "ok");
                    char setting[48];
                    snprintf(setting, sizeof setting, "step %g x limit%s", ratios[r],
                             o.allow_unstable ? " allow_unstable" : "");
                    csv_row(csv, "c", &p, NAN, NAN, ci_integrator_name(ig[g]), setting, ans, a.cr,
                            ref.cr, a.peak, ref.peak, "");
                    fprintf(md, "| %s | %g | %g | %g | %.4g | %g | %s | ",
                            ci_integrator_name(ig[g]), p.m, p.v, p.alpha, ref.step_limit, ratios[r],
                            ans);
                    if (a.st == CI_OK && ratios[r] <= 1.0)
                        largest_ok = ratios[r];
                    over_ok += a.st == CI_OK && ratios[r] > 1.0;
                    if (a.st == CI_OK)
                        fprintf(md, "%.2e |\n", fabs(a.cr - ref.cr));
                    else
                        fprintf(md, "- |\n");
                }
                snprintf(summary[ns++], sizeof summary[0], "| %s | %g | %g | %g | %g | %d |",
                         ci_integrator_name(ig[g]), p.m, p.v, p.alpha, largest_ok, over_ok);
            }
    fprintf(md, "\nSummary: the largest ratio <= 1 that ran (0: none did; the limit shrinks "
                "under compression, so the impact-time step_limit over-promises), and how many "
                "ratios > 1 came back with numbers instead of a divergence report.\n\n"
                "| integrator | m | v | alpha_bar | largest ratio that ran | ratios > 1 answered "
                "|\n|---|---|---|---|---|---|\n");
    for (int i = 0; i < ns; i++)
        fprintf(md, "%s\n", summary[i]);
    fputs("\n", md);
}

/* (d) near alpha_bar f = 1, and alpha_bar^2/m not small. */
static void part_d(FILE *csv, FILE *md)
{
    fprintf(md,
            "## (d) First-order breakdown: alpha_bar f near 1, alpha_bar^2/m not small\n\n"
            "First-order adaptive rtol 1e-10 (full solve; max |alpha_bar f| read off a "
            "2000-sample history) and with cr_only = 1; finite elements %d el/bay, N = 1. "
            "e = 0.01. dC_R = FO cr_liftoff - FE C_R.\n\n"
            "| m | v | alpha_bar | eps_E | alpha^2/m | w | transits | FO full | max alpha f | "
            "FO cr_only | FE C_R | dC_R | FO peak | FE peak | dpeak %% |\n"
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
            MAP_EL);
    typedef struct {
        double m, v, a, eps;
    } sc;
    sc s[40];
    int n = 0;
    const double md_[4] = {10, 20, 30, 45}, vd[3] = {2, 3, 4.5};
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 3; j++)
            s[n++] = (sc){md_[i], vd[j], 0.05, 1e-3};
    s[n++] = (sc){30, 3, 0.1, 1e-3};
    s[n++] = (sc){30, 3, 0.02, 1e-3};
    const double ms[4] = {0.1, 0.3, 1, 3}, as[2] = {0.1, 0.3}, es[2] = {1e-3, 5e-3};
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 2; j++)
            for (int k = 0; k < 2; k++)
                s[n++] = (sc){ms[i], 1, as[j], es[k]};
    for (int i = 0; i < n; i++) {
        ci_params p = {s[i].m, s[i].v, 0.01, s[i].a, 1, s[i].eps};
        double ww = PI * p.v * sqrt(p.eps_E), tt = sqrt(p.m) / sqrt(p.eps_E);
        answer f = fo(&p, 1e-10, 2000);
        ci_options o;
        ci_options_default(&o);
        o.history = 0;
        o.integrator = CI_INT_ADAPTIVE;
        o.tolerance = 1e-10;
        o.cr_only = 1;
        answer c = solve(CI_MODEL_FIRST_ORDER, &p, &o);
        answer g = fe(&p, MAP_EL, 1);
        char fo_s[64], co_s[64], fe_s[64];
        snprintf(fo_s, sizeof fo_s, "%.60s", f.st ? f.msg : "ok");
        if (f.st == CI_OK)
            snprintf(fo_s, sizeof fo_s, "%.4f", f.lift);
        else if (strstr(f.msg, "alpha f"))
            snprintf(fo_s, sizeof fo_s, "refused (alpha f = 1)");
        snprintf(co_s, sizeof co_s, "%s", c.st ? "refused" : "");
        if (c.st == CI_OK)
            snprintf(co_s, sizeof co_s, "%.4f", c.cr);
        snprintf(fe_s, sizeof fe_s, "%.60s", g.st ? g.msg : "");
        if (g.st == CI_OK)
            snprintf(fe_s, sizeof fe_s, "%.4f", g.cr);
        fprintf(md, "| %g | %g | %g | %g | %.3g | %.3g | %.3g | %s | ", p.m, p.v, p.alpha, p.eps_E,
                p.alpha * p.alpha / p.m, ww, tt, fo_s);
        if (f.st == CI_OK)
            fprintf(md, "%.3f", f.max_af);
        fprintf(md, " | %s | %s | ", co_s, fe_s);
        if (f.st == CI_OK && g.st == CI_OK)
            fprintf(md, "%+.4f | %.4f | %.4f | %+.2f |\n", f.lift - g.cr, f.peak, g.peak,
                    100.0 * (f.peak / g.peak - 1.0));
        else
            fprintf(md, " | %s | %s | |\n", f.st ? "" : "", g.st == CI_OK ? "" : "");
        char note[480];
        snprintf(note, sizeof note, "FO cr_only: %.300s%.60s; max alpha f %.3f; alpha^2/m %.3g",
                 c.st ? c.msg : "", c.st ? "" : co_s, f.max_af, p.alpha * p.alpha / p.m);
        csv_row(csv, "d", &p, ww, tt, "first_order adaptive 1e-10", "vs fe 64 el/bay",
                f.st ? f.msg : (g.st ? g.msg : "ok"), f.lift, g.cr, f.peak, g.peak, note);
    }
    fputs("\n", md);
}

/* (e) finite elements too coarse to buckle. */
static void part_e(FILE *csv, FILE *md)
{
    fprintf(md,
            "## (e) Finite elements with too few elements per bay\n\n"
            "Against the converged finite elements (%d el/bay, geometric term on); e = 0.01, "
            "alpha_bar = 0, N = 1, eps_E = 1e-3, cr_only. Region from C_R; `peak/linear` = "
            "primary peak over the linear v sqrt(m) (near 1: no buckling).\n\n"
            "| m | v | el/bay | geometric | C_R | region | converged C_R | region | dC_R | "
            "peak/linear | converged peak/linear |\n|---|---|---|---|---|---|---|---|---|---|"
            "---|\n",
            REF_EL);
    const double pairs[8][2] = {{15, 0.3}, {6, 1},  {10, 1}, {4.5, 3},
                                {6, 3},    {10, 3}, {30, 1}, {100, 1}};
    const int els[3] = {2, 3, 4};
    double worst[2][3] = {{0}};
    int flips[2][3] = {{0}};
    for (int k = 0; k < 8; k++) {
        ci_params p = {pairs[k][0], pairs[k][1], 0.01, 0.0, 1, 1e-3};
        answer ref = fe(&p, REF_EL, 1);
        double lin = p.v * sqrt(p.m);
        for (int g = 1; g >= 0; g--)
            for (int j = 0; j < 3; j++) {
                answer a = fe(&p, els[j], g);
                char setting[48];
                snprintf(setting, sizeof setting, "%d el/bay geometric %d", els[j], g);
                csv_row(csv, "e", &p, NAN, NAN, "fe", setting, a.st ? a.msg : "ok", a.cr, ref.cr,
                        a.peak, ref.peak, a.st ? "" : ci_region_name(ci_region_of(a.cr)));
                if (a.st != CI_OK) {
                    fprintf(md, "| %g | %g | %d | %d | %s | | | | | | |\n", p.m, p.v, els[j], g,
                            a.msg);
                    continue;
                }
                worst[g][j] = fmax(worst[g][j], fabs(a.cr - ref.cr));
                flips[g][j] += ci_region_of(a.cr) != ci_region_of(ref.cr);
                fprintf(md, "| %g | %g | %d | %d | %.4f | %s | %.4f | %s | %+.4f | %.3f | %.3f |\n",
                        p.m, p.v, els[j], g, a.cr, ci_region_name(ci_region_of(a.cr)), ref.cr,
                        ci_region_name(ci_region_of(ref.cr)), a.cr - ref.cr, a.peak / lin,
                        ref.peak / lin);
            }
    }
    fprintf(md, "\n| el/bay | geometric | worst abs dC_R | region differs from converged |\n"
                "|---|---|---|---|\n");
    for (int g = 1; g >= 0; g--)
        for (int j = 0; j < 3; j++)
            fprintf(md, "| %d | %d | %.4f | %d of 8 scenes |\n", els[j], g, worst[g][j],
                    flips[g][j]);
    fputs("\n", md);
}

int main(int argc, char **argv)
{
    gsl_set_error_handler_off();
    const char *dir = argc > 1 ? argv[1] : "docs";
    const double t0 = now_s();
    char machine[256];
    machine_info(machine, sizeof machine);
    FILE *csv = bench_open_out(dir, "failure_map.csv"), *md = bench_open_out(dir, "failure_map.md");
    fprintf(csv,
            "# colimpact failure map. Regenerate: make chart (build/failure_map %s). Machine: "
            "%s.\n# part: a FO vs FE, b linear vs FO, c fixed-step stability, d alpha f near 1 "
            "and alpha^2/m, e coarse FE; see %s/failure_map.md for what each reference is. "
            "d_cr = cr - cr_ref, d_peak_pct = 100 (peak / peak_ref - 1).\n"
            "part,m,v,e,alpha_bar,eps_E,w,transits,method,setting,status,cr,cr_ref,d_cr,peak,"
            "peak_ref,d_peak_pct,note\n",
            dir, machine, dir);
    fprintf(md,
            "# Failure map: where each method stops being trustworthy\n\n"
            "Generated by `make chart` (`build/failure_map %s`) on %s. Every number below is "
            "measured by that command; the CSV beside this file holds every row.\n\n",
            dir, machine);
    part_a(csv, md);
    part_b(csv, md);
    part_c(csv, md);
    part_d(csv, md);
    part_e(csv, md);
    fprintf(md, "Run time: %.1f s.\n", now_s() - t0);
    fclose(csv);
    fclose(md);
    printf("wrote %s/failure_map.csv and %s/failure_map.md; run time %.1f s\n", dir, dir,
           now_s() - t0);
    return 0;
}
