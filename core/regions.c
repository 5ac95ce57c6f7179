/* regions.c - the region map: request validation and defaults, the whole
 * computation (grid, edge refinement, chaining, added points, Euler line)
 * and its release.  The stages live in regions_*.c around regions_int.h;
 * see regions.h for the method. */
#include "regions_int.h"
#include "sweep.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- validation --------------------------------------------------------- */

static ci_status check_range_pair(ci_error *err, const char *field, double lo, double hi,
                                  double min, double max)
{
    if (!isfinite(lo) || !isfinite(hi))
        return ci_fail(err, CI_EINVAL, field, "%s must be two finite numbers", field);
    if (!(lo > 0.0) || !(hi > 0.0))
        return ci_fail(err, CI_EINVAL, field, "%s = [%g, %g] must be positive", field, lo, hi);
    if (!(lo < hi))
        return ci_fail(err, CI_EINVAL, field, "%s = [%g, %g] needs lo < hi", field, lo, hi);
    if (lo < min || hi > max)
        return ci_fail(err, CI_EINVAL, field, "%s = [%g, %g] must lie within [%g, %g]", field, lo,
                       hi, min, max);
    return CI_OK;
}

static ci_status check_request(const ci_regions_req *rq, ci_options *opt, ci_error *err)
{
    ci_status st;
    if (!isfinite(rq->e) || fabs(rq->e) > CI_E_MAX)
        return ci_fail(err, CI_EINVAL, "e", "e = %g must be finite, |e| <= %g", rq->e, CI_E_MAX);
    if (!isfinite(rq->alpha) || rq->alpha < 0.0 || rq->alpha > CI_ALPHA_MAX)
        return ci_fail(err, CI_EINVAL, "alpha", "alpha = %g must be in [0, %g]", rq->alpha,
                       CI_ALPHA_MAX);
    if (rq->N < 1 || rq->N > CI_N_MAX)
        return ci_fail(err, CI_EINVAL, "N", "N = %d must be in [1, %d]", rq->N, CI_N_MAX);
    if ((st = check_range_pair(err, "m_range", rq->m_lo, rq->m_hi, CI_M_MIN, CI_M_MAX)) ||
        (st = check_range_pair(err, "v_range", rq->v_lo, rq->v_hi, CI_V_MIN, CI_V_MAX)))
        return st;
    if (2.0 * rq->alpha * rq->alpha >= rq->m_lo)
        return ci_fail(err, CI_EINVAL, "alpha",
                       "alpha^2 = %g is not small against m_lo = %g (needs 2 alpha^2 < m_lo)",
                       rq->alpha * rq->alpha, rq->m_lo);
    int gs[2] = {rq->grid_m, rq->grid_v};
    for (int k = 0; k < 2; k++)
        if (gs[k] != 0 && (gs[k] < CI_REGIONS_GRID_MIN || gs[k] > CI_REGIONS_GRID_MAX))
            return ci_fail(err, CI_EINVAL, "grid",
                           "grid_%c = %d must be 0 (default) or in [%d, %d] nodes", "mv"[k], gs[k],
                           CI_REGIONS_GRID_MIN, CI_REGIONS_GRID_MAX);
    if (rq->tol_m != 0.0 &&
        !(rq->tol_m >= CI_REGIONS_TOL_M_MIN && rq->tol_m <= CI_REGIONS_TOL_M_MAX))
        return ci_fail(err, CI_EINVAL, "tol_m", "tol_m = %g must be 0 (default) or in [%g, %g]",
                       rq->tol_m, CI_REGIONS_TOL_M_MIN, CI_REGIONS_TOL_M_MAX);
    if (rq->threads < 0)
        return ci_fail(err, CI_EINVAL, "threads", "threads = %d must be >= 0", rq->threads);
    *opt = rq->solve;
    if (opt->tolerance == 0.0)
        opt->tolerance = opt->integrator == CI_INT_ADAPTIVE ? CI_REGIONS_TOLERANCE_DEFAULT
                                                            : CI_REGIONS_TOLERANCE_STEPPER;
    if (opt->max_steps == 0)
        opt->max_steps = CI_STEPS_DEFAULT_MAX;
    opt->history = 0;
    opt->cr_only = 1;
    return ci_options_check(opt, err);
}

static int default_nodes(double lo, double hi, double per_decade)
{
    int n = (int)ceil(per_decade * log10(hi / lo) - 1e-9) + 1;
    if (n < CI_REGIONS_GRID_DEFAULT_MIN)
        n = CI_REGIONS_GRID_DEFAULT_MIN;
    if (n > CI_REGIONS_GRID_MAX)
        n = CI_REGIONS_GRID_MAX;
    return n;
}

void ci_regions_req_default(ci_regions_req *rq)
{
    memset(rq, 0, sizeof *rq);
    rq->N = 1;
    rq->m_lo = 0.01;
    rq->m_hi = 1000.0;
    rq->v_lo = 0.03;
    rq->v_hi = 30.0;
    rq->tol_m = CI_REGIONS_TOL_M_DEFAULT;
    rq->threads = 1;
    ci_options_default(&rq->solve);
    rq->solve.integrator = CI_INT_ADAPTIVE;
    rq->solve.tolerance = 0.0; /* the integrator's default for regions */
    rq->solve.history = 0;
}

void ci_regions_free(ci_regions *r)
{
    ci_curve *sets[3] = {r->lt, r->tc, r->euler};
    int ns[3] = {r->n_lt, r->n_tc, r->n_euler};
    for (int k = 0; k < 3; k++) {
        for (int i = 0; sets[k] && i < ns[k]; i++)
            free(sets[k][i].pts);
        free(sets[k]);
    }
    free(r->jumps);
    free(r->m_nodes);
    free(r->v_nodes);
    free(r->cr_grid);
    memset(r, 0, sizeof *r);
}

/* ---- the whole computation --------------------------------------------- */

static ci_status regions_cancelled(ci_error *err, int gm, int gv)
{
    return ci_fail(err, CI_ECANCELLED, "options.max_seconds",
                   "the %d x %d region map was cancelled: the deadline passed or the client "
                   "went away",
                   gm, gv);
}

ci_status ci_regions_compute(const ci_regions_req *rq, ci_regions *out, ci_error *err)
{
    memset(out, 0, sizeof *out);
    ci_options opt;
    ci_status st = check_request(rq, &opt, err);
    if (st)
        return st;
    ci_params base = {rq->m_lo, rq->v_lo, rq->e, rq->alpha, rq->N, 0.0};
    if ((st = ci_params_check(&base, err)))
        return st;
    const double box[4] = {rq->m_lo, rq->m_hi, rq->v_lo, rq->v_hi};
    int gm =
        rq->grid_m ? rq->grid_m : default_nodes(rq->m_lo, rq->m_hi, CI_REGIONS_NODES_PER_DECADE_M);
    int gv =
        rq->grid_v ? rq->grid_v : default_nodes(rq->v_lo, rq->v_hi, CI_REGIONS_NODES_PER_DECADE_V);
    int threads = rq->threads < 1 ? 1 : rq->threads > CI_THREADS_MAX ? CI_THREADS_MAX : rq->threads;
    out->grid_m = gm;
    out->grid_v = gv;
    out->tol_m = rq->tol_m ? rq->tol_m : CI_REGIONS_TOL_M_DEFAULT;
    out->tolerance = opt.tolerance;
    out->integrator = opt.integrator;

    size_t nn = (size_t)gm * (size_t)gv;
    double *lm = malloc((size_t)gm * sizeof *lm), *lv = malloc((size_t)gv * sizeof *lv);
    ci_sweep_point *row = malloc((size_t)gm * sizeof *row);
    out->m_nodes = malloc((size_t)gm * sizeof *out->m_nodes);
    out->v_nodes = malloc((size_t)gv * sizeof *out->v_nodes);
    out->cr_grid = malloc(nn * sizeof *out->cr_grid);
    unsigned char *cell_ok = calloc((size_t)(gm - 1) * (size_t)(gv - 1), 1);
    int *task_of = NULL;
    rg_edge_task *tasks = NULL;
    if (!lm || !lv || !row || !out->m_nodes || !out->v_nodes || !out->cr_grid || !cell_ok) {
        st = ci_fail(err, CI_ENOMEM, "", "out of memory for a %d x %d grid", gm, gv);
        goto fail;
    }
    for (int i = 0; i < gm; i++) {
        lm[i] = log(rq->m_lo) + (log(rq->m_hi) - log(rq->m_lo)) * i / (gm - 1);
        out->m_nodes[i] = i == 0 ? rq->m_lo : i == gm - 1 ? rq->m_hi : exp(lm[i]);
    }
    for (int j = 0; j < gv; j++) {
        lv[j] = log(rq->v_lo) + (log(rq->v_hi) - log(rq->v_lo)) * j / (gv - 1);
        out->v_nodes[j] = j == 0 ? rq->v_lo : j == gv - 1 ? rq->v_hi : exp(lv[j]);
    }
    lm[0] = log(out->m_nodes[0]);
    lm[gm - 1] = log(out->m_nodes[gm - 1]);
    lv[0] = log(out->v_nodes[0]);
    lv[gv - 1] = log(out->v_nodes[gv - 1]);

    /* The grid: one sweep along m per row of v. */
    for (int j = 0; j < gv; j++) {
        ci_params p = base;
        p.v = out->v_nodes[j];
        if ((st = ci_sweep(CI_MODEL_FIRST_ORDER, &p, &opt, CI_VARY_M, out->m_nodes, gm, threads,
                           row, err)))
            goto fail;
        for (int i = 0; i < gm; i++) {
            double c = row[i].status == CI_OK ? row[i].cr_raw : NAN;
            if (!isfinite(c)) {
                c = NAN;
                out->failed_nodes++;
            }
            out->cr_grid[(size_t)j * gm + i] = c;
        }
    }
    out->solves = (long)nn;
    rg_grid g = {gm, gv, out->m_nodes, out->v_nodes, lm, lv, out->cr_grid, (gm - 1) * gv, 0};
    g.ne = g.nh + gm * (gv - 1);
    for (int j = 0; j + 1 < gv; j++)
        for (int i = 0; i + 1 < gm; i++) {
            const double *c = out->cr_grid;
            int ok = !isnan(c[rg_grid_node(&g, i, j)]) && !isnan(c[rg_grid_node(&g, i + 1, j)]) &&
                     !isnan(c[rg_grid_node(&g, i + 1, j + 1)]) &&
                     !isnan(c[rg_grid_node(&g, i, j + 1)]);
            cell_ok[j * (gm - 1) + i] = (unsigned char)ok;
            out->skipped_cells += !ok;
        }

    /* Crossing edges of a contoured cell, per level. */
    task_of = malloc((size_t)RG_N_LEVELS * g.ne * sizeof *task_of);
    if (!task_of) {
        st = ci_fail(err, CI_ENOMEM, "", "out of memory");
        goto fail;
    }
    int nt = 0, level_start[RG_N_LEVELS + 1];
    for (int pass = 0; pass < 2; pass++) {
        nt = 0;
        for (int l = 0; l < RG_N_LEVELS; l++) {
            level_start[l] = nt;
            for (int id = 0; id < g.ne; id++) {
                int a, b, fixed_v = rg_grid_edge_nodes(&g, id, &a, &b), in_cell = 0;
                task_of[l * g.ne + id] = -1;
                double ca = g.cr[a], cb = g.cr[b];
                if (isnan(ca) || isnan(cb) || (ca >= rg_grid_level(l)) == (cb >= rg_grid_level(l)))
                    continue;
                int i = a % gm, j = a / gm;
                if (fixed_v)
                    in_cell = (j > 0 && cell_ok[(j - 1) * (gm - 1) + i]) ||
                              (j + 1 < gv && cell_ok[j * (gm - 1) + i]);
                else
                    in_cell = (i > 0 && cell_ok[j * (gm - 1) + i - 1]) ||
                              (i + 1 < gm && cell_ok[j * (gm - 1) + i]);
                if (!in_cell)
                    continue;
                if (pass == 1) {
                    memset(&tasks[nt], 0, sizeof tasks[nt]);
                    tasks[nt].edge = id;
                    tasks[nt].level = l;
                    task_of[l * g.ne + id] = nt;
                }
                nt++;
            }
        }
        level_start[RG_N_LEVELS] = nt;
        if (pass == 0 && nt > 0 && !(tasks = malloc((size_t)nt * sizeof *tasks))) {
            st = ci_fail(err, CI_ENOMEM, "", "out of memory");
            goto fail;
        }
    }
    if (nt > 0) {
        rg_job job = {base, opt, &g, out->tol_m, tasks, NULL, nt};
        rg_refine_all(&job, threads);
    }
    if (ci_cancelled(&opt)) { /* its solves failed fast: the edges are not answers */
        st = regions_cancelled(err, gm, gv);
        goto fail;
    }
    for (int k = 0; k < nt; k++) {
        out->solves += tasks[k].solves;
        out->failed_edges += tasks[k].kind == RG_EDGE_FAILED;
        out->n_jumps += tasks[k].kind == RG_EDGE_JUMP;
    }
    if (out->n_jumps > 0) {
        if (!(out->jumps = malloc((size_t)out->n_jumps * sizeof *out->jumps))) {
            st = ci_fail(err, CI_ENOMEM, "", "out of memory");
            goto fail;
        }
        for (int k = 0, n = 0; k < nt; k++)
            if (tasks[k].kind == RG_EDGE_JUMP)
                out->jumps[n++] = (ci_jump){tasks[k].m, tasks[k].v, rg_grid_level(tasks[k].level),
                                            tasks[k].cr_a, tasks[k].cr_b};
    }
    ci_curve **sets[RG_N_LEVELS] = {&out->lt, &out->tc};
    int *counts[RG_N_LEVELS] = {&out->n_lt, &out->n_tc};
    rg_job proto = {base, opt, &g, out->tol_m, NULL, NULL, 0};
    for (int l = 0; l < RG_N_LEVELS; l++)
        if ((st = rg_chain_level(&g, cell_ok, task_of + (size_t)l * g.ne, tasks, level_start[l],
                                 level_start[l + 1], rg_grid_level(l), sets[l], counts[l])) ||
            (st = rg_densify(&proto, threads, *sets[l], *counts[l], l, &out->solves,
                             &out->failed_edges))) {
            ci_fail(err, st, "", "out of memory");
            goto fail;
        } else if (*counts[l] > 1)
            qsort(*sets[l], (size_t)*counts[l], sizeof **sets[l], rg_chain_order);
    if (ci_cancelled(&opt)) {
        st = regions_cancelled(err, gm, gv);
        goto fail;
    }
    if ((st = rg_euler_line(&base, &opt, &g, box, &out->euler, &out->n_euler,
                            &out->euler_skipped))) {
        if (st == CI_ECANCELLED)
            regions_cancelled(err, gm, gv);
        else
            ci_fail(err, st, "", "out of memory");
        goto fail;
    }
    free(lm);
    free(lv);
    free(row);
    free(cell_ok);
    free(task_of);
    free(tasks);
    return CI_OK;
fail:
    free(lm);
    free(lv);
    free(row);
    free(cell_ok);
    free(task_of);
    free(tasks);
    ci_regions_free(out);
    return st;
}
