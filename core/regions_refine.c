/* regions_refine.c - one crossing's refinement on its edge (bracketed
 * root finding, jump detection), an added point's search for a bracket,
 * and the workers that run a batch of them. */
#include "regions_int.h"
#include "parallel.h"
#include "roots.h"

#include <math.h>

#define RF_ITMAX    100  /* iterations of one edge root find */
#define JUMP_BISECT 4    /* bisections that confirm a jump */
#define MID_STEPS   4    /* steps of an added point's search for a bracket */
#define TOL_V_PER_M 1e-4 /* fixed-m searches: ln v bracket = 1e-4 tol_m */

typedef struct {
    const rg_job *job;
    int fixed_v;  /* 1: x = ln m at v fixed; 0: x = ln v at m fixed */
    double fixed; /* the fixed parameter */
    double level;
    int solves;
    double tol, tol_jump; /* the final bracket; the bracket checked for a jump */
} edge_fn;

/* A bracket: g(xn) = gn < 0 <= gp = g(xp). */
typedef struct {
    double xn, gn, xp, gp;
} bracket;

/* C_R - level at x; 0 on success. */
static int edge_eval(edge_fn *f, double x, double *g)
{
    ci_params p = f->job->base;
    if (f->fixed_v) {
        p.m = exp(x);
        p.v = f->fixed;
    } else {
        p.m = f->fixed;
        p.v = exp(x);
    }
    ci_result r;
    ci_error e;
    f->solves++;
    if (ci_solve(CI_MODEL_FIRST_ORDER, &p, &f->job->opt, &r, &e) != CI_OK)
        return -1;
    *g = r.cr_raw - f->level;
    ci_result_free(&r);
    return isfinite(*g) ? 0 : -1;
}

/* Shrink the bracket [xn, xp] (g(xn) = gn < 0 <= gp = g(xp)) by bisection,
 * k times.  0 on success. */
static int bisect_k(edge_fn *f, double *xn, double *gn, double *xp, double *gp, int k)
{
    for (; k > 0; k--) {
        double c = 0.5 * (*xn + *xp), gc;
        if (edge_eval(f, c, &gc))
            return -1;
        if (gc >= 0.0)
            *xp = c, *gp = gc;
        else
            *xn = c, *gn = gc;
    }
    return 0;
}

static void set_result(const edge_fn *f, int kind, double x, bracket br, rg_edge_task *t)
{
    t->kind = kind;
    t->m = f->fixed_v ? exp(x) : f->fixed;
    t->v = f->fixed_v ? f->fixed : exp(x);
    t->cr_a = (br.xn < br.xp ? br.gn : br.gp) + f->level;
    t->cr_b = (br.xn < br.xp ? br.gp : br.gn) + f->level;
    t->x_a = exp(fmin(br.xn, br.xp));
    t->x_b = exp(fmax(br.xn, br.xp));
}

/* The bracket [b, c] as its below and above ends. */
static bracket brent_bracket(const roots_brent *s)
{
    int b_below = s->fb < 0.0;
    return (bracket){b_below ? s->b : s->c, b_below ? s->fb : s->fc, b_below ? s->c : s->b,
                     b_below ? s->fc : s->fb};
}

enum { JUMP_NONE, JUMP_DONE, JUMP_RESTART };

/* The jump check of a bracket [b, c] of tol_jump: JUMP_NONE if C_R differs
 * by no more than CI_REGIONS_JUMP across it; else JUMP_BISECT bisections,
 * then JUMP_DONE with the jump (or the failure) in t if it still does, or
 * JUMP_RESTART with Brent's state on the smaller bracket (steep but
 * continuous). */
static int jump_check(edge_fn *f, roots_brent *s, rg_edge_task *t)
{
    if (!(fabs(s->fc - s->fb) > CI_REGIONS_JUMP))
        return JUMP_NONE;
    bracket br = brent_bracket(s);
    if (bisect_k(f, &br.xn, &br.gn, &br.xp, &br.gp, JUMP_BISECT)) {
        t->kind = RG_EDGE_FAILED;
        return JUMP_DONE;
    }
    if (br.gp - br.gn > CI_REGIONS_JUMP) {
        set_result(f, RG_EDGE_JUMP, 0.5 * (br.xn + br.xp), br, t);
        return JUMP_DONE;
    }
    s->b = br.xp, s->fb = br.gp, s->a = s->c = br.xn, s->fa = s->fc = br.gn;
    s->d = s->e = s->b - s->a;
    return JUMP_RESTART;
}

/* Bracketed root of g = C_R - level between xa and xb (g of opposite
 * sides, g >= 0 counting as above) by Brent's method (inverse quadratic
 * and secant steps, bisection when they do not shrink the bracket fast
 * enough; steps of at least tol/2), down to a bracket of tol.  A bracket
 * of tol_jump across which C_R still differs by more than CI_REGIONS_JUMP
 * after JUMP_BISECT more bisections is a jump (checked once). */
static void refine_edge(edge_fn *f, double a, double fa, double b, double fb, rg_edge_task *t)
{
    const double tol = f->tol, tol_jump = f->tol_jump;
    roots_brent s = {a, fa, b, fb, a, fa, b - a, b - a};
    int jump_checked = 0;
    for (int it = 0;; it++) {
        roots_brent_orient(&s);
        if (fabs(s.c - s.b) <= tol_jump && !jump_checked) {
            jump_checked = 1;
            int jc = jump_check(f, &s, t);
            if (jc == JUMP_DONE)
                return;
            if (jc == JUMP_RESTART)
                continue;
        }
        double tol1 = 0.5 * tol, xm = 0.5 * (s.c - s.b);
        if (fabs(xm) <= tol1)
            break;
        if (it >= RF_ITMAX) {
            t->kind = RG_EDGE_FAILED;
            return;
        }
        roots_brent_advance(&s, tol1, xm);
        if (edge_eval(f, s.b, &s.fb)) {
            t->kind = RG_EDGE_FAILED;
            return;
        }
    }
    bracket br = brent_bracket(&s);
    set_result(f, RG_EDGE_POINT, br.xn - br.gn * (br.xp - br.xn) / (br.gp - br.gn), br, t);
}

static void refine_task(const rg_job *job, rg_edge_task *t)
{
    const rg_grid *g = job->g;
    int a, b;
    edge_fn f = {job, rg_grid_edge_nodes(g, t->edge, &a, &b), 0.0, rg_grid_level(t->level), 0, 0.0,
                 0.0};
    double xa, xb;
    if (f.fixed_v) {
        f.fixed = g->vn[a / g->gm];
        xa = g->lm[a % g->gm];
        xb = g->lm[b % g->gm];
    } else {
        f.fixed = g->mn[a % g->gm];
        xa = g->lv[a / g->gm];
        xb = g->lv[b / g->gm];
    }
    double ga = g->cr[a] - f.level, gb = g->cr[b] - f.level;
    double tol = f.fixed_v ? job->tol_m : TOL_V_PER_M * job->tol_m;
    f.tol = tol;
    f.tol_jump = job->tol_m;
    refine_edge(&f, xa, ga, xb, gb, t);
    t->solves = f.solves;
}

void rg_refine_line(const rg_job *job, const rg_line *ln, double tol, rg_edge_task *t)
{
    edge_fn f = {job, ln->fixed_v, ln->fixed, ln->level, 0, tol, tol};
    t->kind = 0;
    refine_edge(&f, ln->xa, ln->ga, ln->xb, ln->gb, t);
    t->solves = f.solves;
}

/* Step from the guess toward the level (secant predictions with some
 * overshoot, else growing steps) until the sign changes, then refine the
 * bracket like an edge. */
static void mid_run(const rg_job *job, rg_mid_task *mt)
{
    const rg_grid *gr = job->g; /* the search stays inside the box */
    double mlo = gr->lm[0], mhi = gr->lm[gr->gm - 1], vlo = gr->lv[0], vhi = gr->lv[gr->gv - 1];
    double lo = mt->fixed_v ? mlo : vlo, hi = mt->fixed_v ? mhi : vhi;
    double fixed = mt->fixed_v ? fmin(fmax(mt->y0, vlo), vhi) : fmin(fmax(mt->x0, mlo), mhi);
    edge_fn f = {job, mt->fixed_v, exp(fixed), rg_grid_level(mt->level), 0, 0.0, 0.0};
    double tol = mt->fixed_v ? job->tol_m : TOL_V_PER_M * job->tol_m, h = job->tol_m;
    double x0 = fmin(fmax(mt->fixed_v ? mt->x0 : mt->y0, lo), hi), x = x0, g, xp, gp;
    mt->t.kind = 0;
    if (edge_eval(&f, x, &g))
        goto failed;
    int dir = g < 0.0 ? mt->s : -mt->s; /* toward the level */
    double step = h;
    for (int k = 0; k < MID_STEPS; k++) {
        xp = x, gp = g;
        x = xp + dir * step;
        if (fabs(x - x0) > mt->reach || x < lo || x > hi)
            break;
        if (edge_eval(&f, x, &g))
            goto failed;
        if ((g >= 0.0) != (gp >= 0.0)) {
            f.tol = tol;
            f.tol_jump = job->tol_m;
            refine_edge(&f, xp, gp, x, g, &mt->t);
            mt->t.solves = f.solves;
            return;
        }
        double pred = g * (x - xp) / (gp - g); /* secant: the level lies pred further on */
        step = pred * dir > 0.0 ? fmax(1.5 * fabs(pred), h) : 4.0 * step;
    }
    mt->t.solves = f.solves;
    return; /* no crossing within reach: nothing added */
failed:
    mt->t.kind = RG_EDGE_FAILED;
    mt->t.solves = f.solves;
}

static void refine_item(void *ctx, int i)
{
    const rg_job *job = ctx;
    if (core_cancelled(&job->opt)) { /* the rest is not refined (the caller stops) */
        if (job->mids)
            job->mids[i].t.kind = RG_EDGE_FAILED;
        else
            job->tasks[i].kind = RG_EDGE_FAILED;
        return;
    }
    if (job->mids)
        mid_run(job, &job->mids[i]);
    else
        refine_task(job, &job->tasks[i]);
}

void rg_refine_all(rg_job *job, int threads)
{
    par_for(job->n, threads, refine_item, job);
}
