/* regions.c - the region map: request validation and defaults, the whole
 * computation (grid, edge refinement, chaining, added points, Euler line)
 * and its release.  The stages live in regions_*.c around regions_int.h;
 * see regions.h for the method. */
#include "regions_int.h"
#include "colimpact/sweep.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- validation --------------------------------------------------------- */

static ci_status check_range_pair(ci_error *err, const char *field, double lo, double hi,
                                  double min, double max)
{
    if (!isfinite(lo) || !isfinite(hi))
        return err_fail(err, CI_EINVAL, field, "%s must be two finite numbers", field);
    if (!(lo > 0.0) || !(hi > 0.0))
        return err_fail(err, CI_EINVAL, field, "%s = [%g, %g] must be positive", field, lo, hi);
    if (!(lo < hi))
        return err_fail(err, CI_EINVAL, field, "%s = [%g, %g] needs lo < hi", field, lo, hi);
    if (lo < min || hi > max)
        return err_fail(err, CI_EINVAL, field, "%s = [%g, %g] must lie within [%g, %g]", field, lo,
                        hi, min, max);
    return CI_OK;
}

static ci_status check_request(const ci_regions_req *rq, ci_options *opt, ci_error *err)
{
    ci_status st;
    if (!isfinite(rq->e) || fabs(rq->e) > CI_E_MAX)
        return err_fail(err, CI_EINVAL, "e", "e = %g must be finite, |e| <= %g", rq->e, CI_E_MAX);
    if (!isfinite(rq->alpha) || rq->alpha < 0.0 || rq->alpha > CI_ALPHA_MAX)
        return err_fail(err, CI_EINVAL, "alpha", "alpha = %g must be in [0, %g]", rq->alpha,
                        CI_ALPHA_MAX);
    if (rq->N < 1 || rq->N > CI_N_MAX)
        return err_fail(err, CI_EINVAL, "N", "N = %d must be in [1, %d]", rq->N, CI_N_MAX);
    if ((st = check_range_pair(err, "m_range", rq->m_lo, rq->m_hi, CI_M_MIN, CI_M_MAX)) ||
        (st = check_range_pair(err, "v_range", rq->v_lo, rq->v_hi, CI_V_MIN, CI_V_MAX)))
        return st;
    if (2.0 * rq->alpha * rq->alpha >= rq->m_lo)
        return err_fail(err, CI_EINVAL, "alpha",
                        "alpha^2 = %g is not small against m_lo = %g (needs 2 alpha^2 < m_lo)",
                        rq->alpha * rq->alpha, rq->m_lo);
    int gs[2] = {rq->grid_m, rq->grid_v};
    for (int k = 0; k < 2; k++)
        if (gs[k] != 0 && (gs[k] < CI_REGIONS_GRID_MIN || gs[k] > CI_REGIONS_GRID_MAX))
            return err_fail(err, CI_EINVAL, "grid",
                            "grid_%c = %d must be 0 (default) or in [%d, %d] nodes", "mv"[k], gs[k],
                            CI_REGIONS_GRID_MIN, CI_REGIONS_GRID_MAX);
    if (rq->tol_m != 0.0 &&
        !(rq->tol_m >= CI_REGIONS_TOL_M_MIN && rq->tol_m <= CI_REGIONS_TOL_M_MAX))
        return err_fail(err, CI_EINVAL, "tol_m", "tol_m = %g must be 0 (default) or in [%g, %g]",
                        rq->tol_m, CI_REGIONS_TOL_M_MIN, CI_REGIONS_TOL_M_MAX);
    if (rq->threads < 0)
        return err_fail(err, CI_EINVAL, "threads", "threads = %d must be >= 0", rq->threads);
    *opt = rg_cr_options(&rq->solve);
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
    free(r->unresolved);
    free(r->m_nodes);
    free(r->v_nodes);
    free(r->cr_grid);
    memset(r, 0, sizeof *r);
}

/* ---- the whole computation --------------------------------------------- */

static ci_status regions_cancelled(ci_error *err, int gm, int gv)
{
    return err_fail(err, CI_ECANCELLED, "options.max_seconds",
                    "the %d x %d region map was cancelled: the deadline passed or the client "
                    "went away",
                    gm, gv);
}

/* One map's computation: the request, the answer being built, and the
 * scratch arrays every stage below shares (freed at the one exit). */
typedef struct {
    const ci_regions_req *rq;
    ci_regions *out;
    ci_error *err;
    ci_options opt;
    ci_params base;
    double box[4]; /* m_lo, m_hi, v_lo, v_hi */
    int gm, gv, threads;
    double *lm, *lv;     /* the nodes' logarithms */
    ci_sweep_point *row; /* one row of the grid's sweep */
    unsigned char *cell_ok;
    int *task_of;        /* per level and edge: its task, or -1 */
    rg_edge_task *tasks; /* crossing edges, level by level */
    int nt, level_start[RG_N_LEVELS + 1];
    rg_grid g;
} rg_map;

/* The request checked; the grid's size and the answer's settings. */
static ci_status map_setup(rg_map *M)
{
    const ci_regions_req *rq = M->rq;
    ci_status st = check_request(rq, &M->opt, M->err);
    if (st)
        return st;
    M->base = (ci_params){rq->m_lo, rq->v_lo, rq->e, rq->alpha, rq->N, 0.0};
    if ((st = ci_params_check(&M->base, M->err)))
        return st;
    M->box[0] = rq->m_lo;
    M->box[1] = rq->m_hi;
    M->box[2] = rq->v_lo;
    M->box[3] = rq->v_hi;
    M->gm =
        rq->grid_m ? rq->grid_m : default_nodes(rq->m_lo, rq->m_hi, CI_REGIONS_NODES_PER_DECADE_M);
    M->gv =
        rq->grid_v ? rq->grid_v : default_nodes(rq->v_lo, rq->v_hi, CI_REGIONS_NODES_PER_DECADE_V);
    M->threads = rq->threads < 1 ? 1 : rq->threads > CI_THREADS_MAX ? CI_THREADS_MAX : rq->threads;
    M->out->grid_m = M->gm;
    M->out->grid_v = M->gv;
    M->out->tol_m = rq->tol_m ? rq->tol_m : CI_REGIONS_TOL_M_DEFAULT;
    M->out->tolerance = M->opt.tolerance;
    M->out->integrator = M->opt.integrator;
    return CI_OK;
}

/* The node arrays and their logarithms (the box's corners exactly). */
static ci_status map_nodes(rg_map *M)
{
    const ci_regions_req *rq = M->rq;
    ci_regions *out = M->out;
    int gm = M->gm, gv = M->gv;
    size_t nn = (size_t)gm * (size_t)gv;
    M->lm = malloc((size_t)gm * sizeof *M->lm);
    M->lv = malloc((size_t)gv * sizeof *M->lv);
    M->row = malloc((size_t)gm * sizeof *M->row);
    out->m_nodes = malloc((size_t)gm * sizeof *out->m_nodes);
    out->v_nodes = malloc((size_t)gv * sizeof *out->v_nodes);
    out->cr_grid = malloc(nn * sizeof *out->cr_grid);
    M->cell_ok = calloc((size_t)(gm - 1) * (size_t)(gv - 1), 1);
    if (!M->lm || !M->lv || !M->row || !out->m_nodes || !out->v_nodes || !out->cr_grid ||
        !M->cell_ok)
        return err_fail(M->err, CI_ENOMEM, "", "out of memory for a %d x %d grid", gm, gv);
    double *lm = M->lm, *lv = M->lv;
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
    return CI_OK;
}

/* The grid: one sweep along m per row of v; then which cells have four
 * good corners. */
static ci_status map_sweep(rg_map *M)
{
    ci_regions *out = M->out;
    int gm = M->gm, gv = M->gv;
    ci_status st;
    for (int j = 0; j < gv; j++) {
        ci_params p = M->base;
        p.v = out->v_nodes[j];
        const ci_sweep_req rq = {CI_MODEL_FIRST_ORDER, &p, &M->opt,   CI_VARY_M,
                                 out->m_nodes,         gm, M->threads};
        if ((st = ci_sweep(&rq, M->row, M->err)))
            return st;
        for (int i = 0; i < gm; i++) {
            double c = M->row[i].status == CI_OK ? M->row[i].cr_raw : NAN;
            if (!isfinite(c)) {
                c = NAN;
                out->failed_nodes++;
            }
            out->cr_grid[(size_t)j * gm + i] = c;
        }
    }
    out->solves = (long)((size_t)gm * (size_t)gv);
    M->g =
        (rg_grid){gm, gv, out->m_nodes, out->v_nodes, M->lm, M->lv, out->cr_grid, (gm - 1) * gv, 0};
    rg_grid *g = &M->g;
    g->ne = g->nh + gm * (gv - 1);
    for (int j = 0; j + 1 < gv; j++)
        for (int i = 0; i + 1 < gm; i++) {
            const double *c = out->cr_grid;
            int ok = !isnan(c[rg_grid_node(g, i, j)]) && !isnan(c[rg_grid_node(g, i + 1, j)]) &&
                     !isnan(c[rg_grid_node(g, i + 1, j + 1)]) &&
                     !isnan(c[rg_grid_node(g, i, j + 1)]);
            M->cell_ok[j * (gm - 1) + i] = (unsigned char)ok;
            out->skipped_cells += !ok;
        }
    return CI_OK;
}

/* Whether edge id (nodes a, b) borders a contoured cell. */
static int edge_in_cell(const rg_map *M, int id, int a)
{
    const unsigned char *ok = M->cell_ok;
    int gm = M->gm, gv = M->gv, i = a % gm, j = a / gm;
    if (id < M->g.nh)
        return (j > 0 && ok[(j - 1) * (gm - 1) + i]) || (j + 1 < gv && ok[j * (gm - 1) + i]);
    return (i > 0 && ok[j * (gm - 1) + i - 1]) || (i + 1 < gm && ok[j * (gm - 1) + i]);
}

/* The crossing edges of contoured cells, per level: counted, then listed. */
static ci_status map_edges(rg_map *M)
{
    const rg_grid *g = &M->g;
    if (!(M->task_of = malloc((size_t)RG_N_LEVELS * g->ne * sizeof *M->task_of)))
        return err_fail(M->err, CI_ENOMEM, "", "out of memory");
    int nt = 0;
    for (int pass = 0; pass < 2; pass++) {
        nt = 0;
        for (int l = 0; l < RG_N_LEVELS; l++) {
            M->level_start[l] = nt;
            for (int id = 0; id < g->ne; id++) {
                int a, b;
                rg_grid_edge_nodes(g, id, &a, &b);
                M->task_of[l * g->ne + id] = -1;
                double ca = g->cr[a], cb = g->cr[b], L = rg_grid_level(l);
                if (isnan(ca) || isnan(cb) || (ca >= L) == (cb >= L) || !edge_in_cell(M, id, a))
                    continue;
                if (pass == 1) {
                    memset(&M->tasks[nt], 0, sizeof M->tasks[nt]);
                    M->tasks[nt].edge = id;
                    M->tasks[nt].level = l;
                    M->task_of[l * g->ne + id] = nt;
                }
                nt++;
            }
        }
        M->level_start[RG_N_LEVELS] = nt;
        if (pass == 0 && nt > 0 && !(M->tasks = malloc((size_t)nt * sizeof *M->tasks)))
            return err_fail(M->err, CI_ENOMEM, "", "out of memory");
    }
    M->nt = nt;
    return CI_OK;
}

/* Every crossing edge refined; the counts and the jumps. */
static ci_status map_refine(rg_map *M)
{
    ci_regions *out = M->out;
    const rg_edge_task *tasks = M->tasks;
    int nt = M->nt;
    if (nt > 0) {
        rg_job job = {M->base, M->opt, &M->g, out->tol_m, M->tasks, NULL, nt};
        rg_refine_all(&job, M->threads);
    }
    if (core_cancelled(&M->opt)) /* its solves failed fast: the edges are not answers */
        return regions_cancelled(M->err, M->gm, M->gv);
    for (int k = 0; k < nt; k++) {
        out->solves += tasks[k].solves;
        out->failed_edges += tasks[k].kind == RG_EDGE_FAILED;
    }
    return CI_OK;
}

/* The jumps: every jump point of the curves (edges' and added ones), a
   closed loop's repeated first point once. */
static ci_status map_jumps(rg_map *M)
{
    ci_regions *out = M->out;
    const ci_curve *sets[RG_N_LEVELS] = {out->lt, out->tc};
    const int counts[RG_N_LEVELS] = {out->n_lt, out->n_tc};
    for (int pass = 0; pass < 2; pass++) {
        int n = 0;
        for (int l = 0; l < RG_N_LEVELS; l++)
            for (int b = 0; b < counts[l]; b++) {
                const ci_curve *c = &sets[l][b];
                int closed = c->n > 1 && c->pts[0].m == c->pts[c->n - 1].m &&
                             c->pts[0].v == c->pts[c->n - 1].v;
                for (int i = 0; i < c->n - closed; i++) {
                    const ci_mv *p = &c->pts[i];
                    if (p->jump && pass == 1)
                        out->jumps[n] = (ci_jump){p->m, p->v, rg_grid_level(l), p->cr_a, p->cr_b};
                    n += p->jump;
                }
            }
        if (pass == 0 && n > 0 && !(out->jumps = malloc((size_t)n * sizeof *out->jumps)))
            return err_fail(M->err, CI_ENOMEM, "", "out of memory");
        out->n_jumps = n;
        if (n == 0)
            break;
    }
    return CI_OK;
}

/* Each level's branches: chained, points added, longest first. */
static ci_status map_branches(rg_map *M)
{
    ci_regions *out = M->out;
    ci_curve **sets[RG_N_LEVELS] = {&out->lt, &out->tc};
    int *counts[RG_N_LEVELS] = {&out->n_lt, &out->n_tc};
    rg_job proto = {M->base, M->opt, &M->g, out->tol_m, NULL, NULL, 0};
    rg_boxes unres = {NULL, 0, 0};
    const rg_tally tally = {&out->solves, &out->failed_edges, &unres};
    ci_status st;
    for (int l = 0; l < RG_N_LEVELS; l++) {
        rg_chain_in in = {&M->g,           M->cell_ok,        M->task_of + (size_t)l * M->g.ne,
                          M->tasks,        M->level_start[l], M->level_start[l + 1],
                          rg_grid_level(l)};
        if ((st = rg_chain_level(&in, sets[l], counts[l])) ||
            (st = rg_densify(&proto, M->threads, *sets[l], *counts[l], l, &tally))) {
            free(unres.boxes);
            return err_fail(M->err, st, "", "out of memory");
        }
        if (*counts[l] > 1)
            qsort(*sets[l], (size_t)*counts[l], sizeof **sets[l], rg_chain_order);
    }
    /* About a jump the end grazes the wall: C_R has structure there (lobes
       of the other side, oscillations about a level) finer than a grid
       cell, and the jump's own place moves with the solve error.  Both
       levels are flagged two cells around every jump point. */
    for (int l = 0; l < RG_N_LEVELS; l++)
        for (int b = 0; b < *counts[l]; b++)
            for (int i = 0; i < (*sets[l])[b].n; i++) {
                const ci_mv P = (*sets[l])[b].pts[i];
                for (int k = 0; P.jump && k < RG_N_LEVELS; k++)
                    if (rg_boxes_add(&unres, &M->g, k, P, P, 2) != CI_OK) {
                        free(unres.boxes);
                        return err_fail(M->err, CI_ENOMEM, "", "out of memory");
                    }
            }
    rg_boxes_merge(&unres);
    out->unresolved = unres.boxes;
    out->n_unresolved = unres.n;
    if (core_cancelled(&M->opt))
        return regions_cancelled(M->err, M->gm, M->gv);
    return CI_OK;
}

static ci_status map_euler(rg_map *M)
{
    ci_regions *out = M->out;
    ci_status st = rg_euler_line(&M->base, &M->opt, &M->g, M->box, &out->euler, &out->n_euler,
                                 &out->euler_skipped);
    if (st == CI_ECANCELLED)
        return regions_cancelled(M->err, M->gm, M->gv);
    if (st)
        return err_fail(M->err, st, "", "out of memory");
    return CI_OK;
}

ci_status ci_regions_compute(const ci_regions_req *rq, ci_regions *out, ci_error *err)
{
    memset(out, 0, sizeof *out);
    rg_map M = {.rq = rq, .out = out, .err = err};
    ci_status st;
    if (!(st = map_setup(&M)) && !(st = map_nodes(&M)) && !(st = map_sweep(&M)) &&
        !(st = map_edges(&M)) && !(st = map_refine(&M)) && !(st = map_branches(&M)) &&
        !(st = map_jumps(&M)))
        st = map_euler(&M);
    free(M.lm);
    free(M.lv);
    free(M.row);
    free(M.cell_ok);
    free(M.task_of);
    free(M.tasks);
    if (st)
        ci_regions_free(out);
    return st;
}
