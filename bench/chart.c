/* chart.c - the speed-accuracy chart: every method and setting of the
 * service measured on one fixed set of scenes, cost against error.
 * `make chart` (or `build/chart [outdir]`) writes outdir/chart.csv and
 * outdir/chart.svg (outdir defaults to docs); `build/chart --svg-from CSV
 * [outdir]` (make chart-svg) draws outdir/chart.svg again from a chart.csv
 * without running anything.
 *
 * Scenes (54): e = 0.01, N = 1, alpha_bar in {0, 0.05}, eps_E in {1e-4,
 * 1e-3, 5e-3}, and three (m, v) pairs per region (regions as the first-order
 * model gives them at alpha_bar = 0; at 0.05 several move toward collapse,
 * the CSV lists each scene's region):
 *   linear     (1, 1)  (4.5, 0.3)  (10, 0.3)
 *   transition (4.5, 1)  (10, 1)  (4.5, 3)
 *   collapse   (10, 3)  (30, 1)  (100, 1)
 *
 * References per scene: the converged first-order answer (adaptive, rtol
 * 1e-12, full solve) and the converged finite element answer (FE_REF_EL
 * elements per bay, automatic step, cr_only; its own error is estimated by
 * its difference from FE_CHECK_EL elements and reported in the CSV header).
 *
 * Like with like (docs/model.md, what a solve reports): the finite element C_R is the mass
 * velocity at the sustained lift-off and compares with the first-order
 * cr_liftoff, so "C_R error vs FE" is |cr_liftoff - FE cr_raw| for the
 * first-order and linear methods and |cr_raw - FE cr_raw| for the finite
 * element ones; "vs FO" is |cr_raw - FO cr_raw| for first-order and linear,
 * |FE cr_raw - FO cr_liftoff| for finite elements.  Peak errors are
 * relative: |peak_load_primary / reference - 1|.
 *
 * Cost: median over the scenes of the best of 5 (FO) or 2 (FE) timed batches per
 * scene (as bench_solve does), microseconds per solve without history;
 * finite elements with cr_only = 1 (the same C_R and primary peak, it stops
 * at the C_R moment), the first-order methods with cr_only = 0, because
 * cr_only stops at the P1 zero, before the lift-off that cr_liftoff needs.
 * A setting refused or failed on some scene (a fixed step over the limit
 * reached during the run, max_steps) keeps its statistics over the scenes
 * it solved, shows n_ok < n_scenes, and is left off the chart's front.
 *
 * To add a method (say a new first-order integrator), add a row to the
 * family table in main(). */
#include "colimpact/colimpact.h"

#include "bench_util.h"
#include "chart_data.h"
#include "machine_info.h"
#include "pareto.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FE_REF_EL   128
#define FE_CHECK_EL 64
#define MAX_SET     96
#define MAX_SCENES  64
#define LIST_MAX    12

typedef enum { K_LINEAR, K_FO, K_FE } kind;

/* One method and its settings to sweep: each tolerance (automatic step),
 * each fixed step (a fraction of the scene's reported step_limit, with the
 * default tolerance), and for finite elements each mesh, with the automatic
 * step and each fixed step.  Lists end at the first 0. */
typedef struct {
    const char *name;
    kind k;
    ci_integrator integ;
    double tol[LIST_MAX];
    double frac[LIST_MAX];
    int el[LIST_MAX];
    int fe_auto_only[LIST_MAX]; /* meshes run with the automatic step only */
} family;

typedef struct {
    const char *method;
    char label[48];
    kind k;
    ci_integrator integ;
    double tol, frac;
    int el;
} setting;

typedef struct {
    ci_params p;
    ci_region region;                       /* first-order, from the reference */
    double fo_cr, fo_lift, fo_peak, fo_lim; /* first-order reference */
    double fe_cr, fe_peak, fe_chk_cr, fe_chk_peak;
    double *fe_lim; /* FE critical step at impact per mesh (index el), 0 = unknown */
} scene;

typedef struct {
    int n_ok;
    double us, steps;
    double cr_fe_med, cr_fe_max, cr_fo_med, cr_fo_max;
    double pk_fe_med, pk_fe_max, pk_fo_med, pk_fo_max;
} stats;

/* Best of `batches` timed batches of at least 1 ms each: the minimum is what
 * the code costs, the rest is the machine's noise.  Leaves the last result
 * in *r (no history, nothing to free). */
static ci_status timed(ci_model model, const ci_params *p, const ci_options *o, int batches,
                       ci_result *r, ci_error *e, double *us)
{
    double best = INFINITY;
    for (int b = 0; b < batches; b++) {
        long reps = 0;
        double t0 = now_s(), t1;
        do {
            ci_status st = ci_solve(model, p, o, r, e);
            if (st != CI_OK)
                return st;
            ci_result_free(r);
            reps++;
            t1 = now_s();
        } while (t1 - t0 < 1e-3);
        best = fmin(best, 1e6 * (t1 - t0) / (double)reps);
    }
    *us = best;
    return CI_OK;
}

static double rel(double x, double ref)
{
    return fabs(x / ref - 1.0);
}

static double med_max(double *x, int n, double *mx)
{
    *mx = 0.0;
    for (int i = 0; i < n; i++)
        *mx = fmax(*mx, x[i]);
    return n > 0 ? median_of(x, n) : NAN;
}

/* Solve every scene with setting s; statistics over the scenes it solved. */
static stats run_setting(const setting *s, scene *sc, int n)
{
    double us[MAX_SCENES], steps[MAX_SCENES], cfe[MAX_SCENES], cfo[MAX_SCENES], pfe[MAX_SCENES],
        pfo[MAX_SCENES];
    stats out = {0};
    int k = 0;
    for (int i = 0; i < n; i++) {
        ci_options o;
        ci_options_default(&o);
        o.history = 0;
        ci_model model = s->k == K_LINEAR ? CI_MODEL_LINEAR
                         : s->k == K_FO   ? CI_MODEL_FIRST_ORDER
                                          : CI_MODEL_FE;
        o.integrator = s->integ;
        if (s->tol > 0)
            o.tolerance = s->tol;
        if (s->k == K_FE) {
            o.cr_only = 1;
            o.fe_elements = s->el;
            if (s->frac > 0 && sc[i].fe_lim[s->el] == 0) {
                ci_result r;
                ci_error e;
                ci_options q = o;
                if (ci_solve(CI_MODEL_FE, &sc[i].p, &q, &r, &e) == CI_OK)
                    sc[i].fe_lim[s->el] = r.step_limit;
                ci_result_free(&r);
            }
            if (s->frac > 0)
                o.step = s->frac * sc[i].fe_lim[s->el];
        } else if (s->frac > 0) {
            o.step = s->frac * sc[i].fo_lim;
        }
        ci_result r;
        ci_error e;
        double t;
        ci_status st = timed(model, &sc[i].p, &o, s->k == K_FE ? 2 : 5, &r, &e, &t);
        if (st != CI_OK) {
            printf("  %s %s: m=%g v=%g alpha=%g eps_E=%g: %s: %s\n", s->method, s->label, sc[i].p.m,
                   sc[i].p.v, sc[i].p.alpha, sc[i].p.eps_E, ci_status_name(st), e.message);
            continue;
        }
        if (s->k == K_FE && s->frac == 0)
            sc[i].fe_lim[s->el] = r.step_limit;
        us[k] = t;
        steps[k] = (double)r.steps;
        if (s->k == K_FE) {
            cfe[k] = fabs(r.cr_raw - sc[i].fe_cr);
            cfo[k] = fabs(r.cr_raw - sc[i].fo_lift);
        } else {
            cfe[k] = fabs(r.cr_liftoff - sc[i].fe_cr);
            cfo[k] = fabs(r.cr_raw - sc[i].fo_cr);
        }
        pfe[k] = rel(r.peak_load_primary, sc[i].fe_peak);
        pfo[k] = rel(r.peak_load_primary, sc[i].fo_peak);
        k++;
    }
    out.n_ok = k;
    out.us = k ? median_of(us, k) : NAN;
    out.steps = k ? median_of(steps, k) : NAN;
    out.cr_fe_med = med_max(cfe, k, &out.cr_fe_max);
    out.cr_fo_med = med_max(cfo, k, &out.cr_fo_max);
    out.pk_fe_med = med_max(pfe, k, &out.pk_fe_max);
    out.pk_fo_med = med_max(pfo, k, &out.pk_fo_max);
    return out;
}

/* Expand the family table into settings. */
static int expand(const family *fam, int nf, setting *set)
{
    int n = 0;
    for (int f = 0; f < nf; f++) {
        const family *F = &fam[f];
        setting base = {F->name, "", F->k, F->integ, 0, 0, 0};
        if (F->k == K_LINEAR) {
            set[n] = base;
            snprintf(set[n++].label, sizeof base.label, "closed form");
            continue;
        }
        if (F->k == K_FO) {
            for (int i = 0; i < LIST_MAX && F->tol[i] > 0; i++) {
                set[n] = base;
                set[n].tol = F->tol[i];
                snprintf(set[n++].label, sizeof base.label, "tol %g", F->tol[i]);
            }
            for (int i = 0; i < LIST_MAX && F->frac[i] > 0; i++) {
                set[n] = base;
                set[n].frac = F->frac[i];
                snprintf(set[n++].label, sizeof base.label, "step %g x limit", F->frac[i]);
            }
            continue;
        }
        for (int j = 0; j < LIST_MAX && F->el[j] > 0; j++) {
            set[n] = base;
            set[n].el = F->el[j];
            snprintf(set[n++].label, sizeof base.label, "%d el/bay auto step", F->el[j]);
            for (int i = 0; i < LIST_MAX && F->frac[i] > 0 && !F->fe_auto_only[j]; i++) {
                set[n] = base;
                set[n].el = F->el[j];
                set[n].frac = F->frac[i];
                snprintf(set[n++].label, sizeof base.label, "%d el/bay step %g x crit", F->el[j],
                         F->frac[i]);
            }
        }
    }
    return n;
}

static int make_scenes(scene *sc)
{
    static const double pairs[9][2] = {{1, 1},   {4.5, 0.3}, {10, 0.3}, {4.5, 1}, {10, 1},
                                       {4.5, 3}, {10, 3},    {30, 1},   {100, 1}};
    const double alphas[2] = {0, 0.05}, eps[3] = {1e-4, 1e-3, 5e-3};
    int n = 0;
    for (int ia = 0; ia < 2; ia++)
        for (int ie = 0; ie < 3; ie++)
            for (int k = 0; k < 9; k++) {
                scene *s = &sc[n];
                memset(s, 0, sizeof *s);
                s->p = (ci_params){pairs[k][0], pairs[k][1], 0.01, alphas[ia], 1, eps[ie]};
                ci_options o;
                ci_options_default(&o);
                o.history = 0;
                o.integrator = CI_INT_ADAPTIVE;
                o.tolerance = 1e-12;
                ci_result r;
                ci_error e;
                if (ci_solve(CI_MODEL_FIRST_ORDER, &s->p, &o, &r, &e) != CI_OK) {
                    printf("scene skipped, m=%g v=%g alpha=%g eps_E=%g: %s\n", s->p.m, s->p.v,
                           s->p.alpha, s->p.eps_E, e.message);
                    continue;
                }
                s->fo_cr = r.cr_raw;
                s->fo_lift = r.cr_liftoff;
                s->fo_peak = r.peak_load_primary;
                s->fo_lim = r.step_limit;
                s->region = r.region;
                ci_result_free(&r);
                ci_options_default(&o);
                o.history = 0;
                o.cr_only = 1;
                o.fe_elements = FE_REF_EL;
                if (ci_solve(CI_MODEL_FE, &s->p, &o, &r, &e) != CI_OK) {
                    printf("scene skipped, m=%g v=%g alpha=%g eps_E=%g: FE: %s\n", s->p.m, s->p.v,
                           s->p.alpha, s->p.eps_E, e.message);
                    continue;
                }
                s->fe_cr = r.cr_raw;
                s->fe_peak = r.peak_load_primary;
                ci_result_free(&r);
                o.fe_elements = FE_CHECK_EL;
                if (ci_solve(CI_MODEL_FE, &s->p, &o, &r, &e) != CI_OK) {
                    printf("scene skipped: FE check: %s\n", e.message);
                    continue;
                }
                s->fe_chk_cr = r.cr_raw;
                s->fe_chk_peak = r.peak_load_primary;
                ci_result_free(&r);
                s->fe_lim = calloc(FE_REF_EL + 1, sizeof(double));
                if (!s->fe_lim)
                    exit(1);
                n++;
            }
    return n;
}

/* --svg-from CSV: the picture drawn again from a chart.csv (seconds, not
   the minutes of a run; the numbers as the CSV rounds them). */
static int svg_from(const char *csv_path, const char *dir)
{
    static chart_data d;
    FILE *csv = fopen(csv_path, "r");
    if (!csv) {
        perror(csv_path);
        return 1;
    }
    int bad = chart_data_read(csv, &d);
    fclose(csv);
    if (bad) {
        fprintf(stderr, "%s: not a chart.csv\n", csv_path);
        return 1;
    }
    FILE *svg = bench_open_out(dir, "chart.svg");
    int rc = chart_data_svg(&d, svg);
    fclose(svg);
    printf("wrote %s/chart.svg from %s\n", dir, csv_path);
    return rc ? 1 : 0;
}

int main(int argc, char **argv)
{
    gsl_set_error_handler_off();
    if (argc > 2 && strcmp(argv[1], "--svg-from") == 0)
        return svg_from(argv[2], argc > 3 ? argv[3] : "docs");
    const char *dir = argc > 1 ? argv[1] : "docs";
    const double t_start = now_s();
    /* The methods.  Fixed first-order steps are fractions of the scene's
       stability limit 2/omega_max at impact (about 0.6 to 6 here), finite
       element ones fractions of the mesh's critical step at impact. */
    const family fam[] = {
        {"linear", K_LINEAR, CI_INT_EXPLICIT, {0}, {0}, {0}, {0}},
        {"paper", K_FO, CI_INT_PAPER, {0}, {0.1, 0.03, 0.01, 0.003, 0.001, 3e-4}, {0}, {0}},
        {"rk4",
         K_FO,
         CI_INT_RK4,
         {1e-2, 1e-3, 1e-4, 3e-5, 1e-6, 1e-8, 1e-10},
         {0.1, 0.01},
         {0},
         {0}},
        {"explicit",
         K_FO,
         CI_INT_EXPLICIT,
         {1e-2, 1e-3, 1e-4, 3e-5, 1e-5, 1e-6, 1e-7, 1e-8},
         {0.01, 0.001},
         {0},
         {0}},
        {"adaptive",
         K_FO,
         CI_INT_ADAPTIVE,
         {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12},
         {0},
         {0},
         {0}},
        {"fe", K_FE, CI_INT_EXPLICIT, {0}, {0.5, 0.25}, {4, 8, 16, 32, 64}, {0, 0, 0, 0, 1}},
    };
    const int nf = (int)(sizeof fam / sizeof fam[0]);
    setting set[MAX_SET];
    int ns = expand(fam, nf, set);

    scene sc[MAX_SCENES];
    int n = make_scenes(sc);
    int count[3] = {0, 0, 0};
    double chk_cr[MAX_SCENES], chk_pk[MAX_SCENES], chk_cr_max, chk_pk_max;
    for (int i = 0; i < n; i++) {
        count[sc[i].region]++;
        chk_cr[i] = fabs(sc[i].fe_chk_cr - sc[i].fe_cr);
        chk_pk[i] = rel(sc[i].fe_chk_peak, sc[i].fe_peak);
    }
    double chk_cr_med = med_max(chk_cr, n, &chk_cr_max);
    double chk_pk_med = med_max(chk_pk, n, &chk_pk_max);
    printf("%d scenes: %d linear, %d transition, %d collapse; references ready in %.1f s\n", n,
           count[0], count[1], count[2], now_s() - t_start);
    printf("FE reference %d el/bay: |C_R(%d) - C_R(%d)| median %.2g worst %.2g, peak median "
           "%.2g worst %.2g\n",
           FE_REF_EL, FE_CHECK_EL, FE_REF_EL, chk_cr_med, chk_cr_max, chk_pk_med, chk_pk_max);

    stats st[MAX_SET];
    printf("%-9s %-28s %4s %10s %9s %9s %9s %9s %9s\n", "method", "setting", "ok", "median_us",
           "steps", "CRfe_max", "CRfo_max", "PKfe_max", "PKfo_max");
    for (int k = 0; k < ns; k++) {
        st[k] = run_setting(&set[k], sc, n);
        printf("%-9s %-28s %4d %10.1f %9.0f %9.2e %9.2e %9.2e %9.2e\n", set[k].method, set[k].label,
               st[k].n_ok, st[k].us, st[k].steps, st[k].cr_fe_max, st[k].cr_fo_max, st[k].pk_fe_max,
               st[k].pk_fo_max);
    }

    /* Fronts on the worst C_R error, over the settings that solved every scene. */
    double cost[MAX_SET], efe[MAX_SET], efo[MAX_SET];
    for (int k = 0; k < ns; k++) {
        int all = st[k].n_ok == n;
        cost[k] = all ? st[k].us : NAN;
        efe[k] = all ? st[k].cr_fe_max : NAN;
        efo[k] = all ? st[k].cr_fo_max : NAN;
    }
    int ffe[MAX_SET], ffo[MAX_SET], on_fe[MAX_SET] = {0}, on_fo[MAX_SET] = {0};
    int nfe = pareto_front(cost, efe, ns, ffe), nfo = pareto_front(cost, efo, ns, ffo);
    for (int i = 0; i < nfe; i++)
        on_fe[ffe[i]] = 1;
    for (int i = 0; i < nfo; i++)
        on_fo[ffo[i]] = 1;
    printf("\nPareto front, worst C_R error vs FE:\n");
    for (int i = 0; i < nfe; i++)
        printf("  %-9s %-28s %10.1f us  %.2e\n", set[ffe[i]].method, set[ffe[i]].label,
               cost[ffe[i]], efe[ffe[i]]);
    printf("Pareto front, worst C_R error vs FO:\n");
    for (int i = 0; i < nfo; i++)
        printf("  %-9s %-28s %10.1f us  %.2e\n", set[ffo[i]].method, set[ffo[i]].label,
               cost[ffo[i]], efo[ffo[i]]);

    char machine[256], cmd[300];
    machine_info(machine, sizeof machine);
    snprintf(cmd, sizeof cmd, "make chart (build/chart %s)", dir);

    FILE *csv = bench_open_out(dir, "chart.csv");
    fprintf(csv,
            "# colimpact speed-accuracy chart. Regenerate: %s. Machine: %s.\n"
            "# %d scenes, e = 0.01, N = 1: (m, v) in linear {(1,1) (4.5,0.3) (10,0.3)}, "
            "transition {(4.5,1) (10,1) (4.5,3)}, collapse {(10,3) (30,1) (100,1)} (regions at "
            "alpha_bar = 0) x alpha_bar {0, 0.05} x eps_E {1e-4, 1e-3, 5e-3}; regions: %d linear, "
            "%d transition, %d collapse.\n"
            "# References: FO = first-order adaptive rtol 1e-12 (full solve); FE = finite elements "
            "%d el/bay, automatic step (0.9 x critical), cr_only. FE reference's own error "
            "|%d - %d el/bay|: C_R median %.2g worst %.2g, peak median %.2g worst %.2g.\n"
            "# C_R errors are absolute: vs FE |cr_liftoff - FE cr_raw| (first-order, linear) or "
            "|cr_raw - FE cr_raw| (FE); vs FO |cr_raw - FO cr_raw| (first-order, linear) or "
            "|FE cr_raw - FO cr_liftoff| (FE). Peak errors: |peak_load_primary / reference - 1|.\n"
            "# median_us: median over the scenes of the best of 5 (FO) or 2 (FE) batches of >= 1 "
            "ms, no history; FE with cr_only = 1, FO and linear full solves. Fixed steps: "
            "fraction of the scene's step_limit (FO: 2/omega_max at impact; FE: the mesh's "
            "critical step at impact). n_ok < n_scenes: refused or failed on some scenes (stats "
            "over the rest; not on the fronts). front_fe/front_fo: on the Pareto front of worst "
            "C_R error vs FE/FO against median_us.\n",
            cmd, machine, n, count[0], count[1], count[2], FE_REF_EL, FE_CHECK_EL, FE_REF_EL,
            chk_cr_med, chk_cr_max, chk_pk_med, chk_pk_max);
    for (int i = 0; i < n; i++)
        fprintf(csv,
                "# scene %d: m=%g v=%g alpha_bar=%g eps_E=%g region=%s FO cr_raw=%.6f "
                "cr_liftoff=%.6f peak=%.5f; FE%d cr=%.6f peak=%.5f (FE%d cr=%.6f)\n",
                i, sc[i].p.m, sc[i].p.v, sc[i].p.alpha, sc[i].p.eps_E, ci_region_name(sc[i].region),
                sc[i].fo_cr, sc[i].fo_lift, sc[i].fo_peak, FE_REF_EL, sc[i].fe_cr, sc[i].fe_peak,
                FE_CHECK_EL, sc[i].fe_chk_cr);
    fprintf(csv, "method,setting,n_ok,n_scenes,median_us,median_steps,cr_err_fe_median,"
                 "cr_err_fe_worst,cr_err_fo_median,cr_err_fo_worst,peak_err_fe_median,"
                 "peak_err_fe_worst,peak_err_fo_median,peak_err_fo_worst,front_fe,front_fo\n");
    for (int k = 0; k < ns; k++)
        fprintf(csv, "%s,\"%s\",%d,%d,%.2f,%.0f,%.3e,%.3e,%.3e,%.3e,%.3e,%.3e,%.3e,%.3e,%d,%d\n",
                set[k].method, set[k].label, st[k].n_ok, n, st[k].us, st[k].steps, st[k].cr_fe_med,
                st[k].cr_fe_max, st[k].cr_fo_med, st[k].cr_fo_max, st[k].pk_fe_med, st[k].pk_fe_max,
                st[k].pk_fo_med, st[k].pk_fo_max, on_fe[k], on_fo[k]);
    fclose(csv);

    /* The picture: one series per method, the fronts as staircases. */
    static chart_data d;
    d.ns = ns;
    for (int k = 0; k < ns; k++) {
        snprintf(d.method[k], sizeof d.method[k], "%s", set[k].method);
        d.cost[k] = cost[k];
        d.efe[k] = efe[k];
        d.efo[k] = efo[k];
        d.on_fe[k] = on_fe[k];
        d.on_fo[k] = on_fo[k];
    }
    d.n_scenes = n;
    d.fe_ref = FE_REF_EL;
    d.fe_check = FE_CHECK_EL;
    d.chk_cr_max = chk_cr_max;
    snprintf(d.machine, sizeof d.machine, "%s", machine);
    snprintf(d.cmd, sizeof d.cmd, "%s", cmd);
    FILE *svg = bench_open_out(dir, "chart.svg");
    int rc = chart_data_svg(&d, svg);
    fclose(svg);
    for (int i = 0; i < n; i++)
        free(sc[i].fe_lim);
    printf("\nwrote %s/chart.csv and %s/chart.svg; chart run time %.1f s\n", dir, dir,
           now_s() - t_start);
    return rc ? 1 : 0;
}
