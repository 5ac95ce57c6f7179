/* design.c - allowable impact speeds and masses in SI: the physical
 * column's line in the (m, v) plane, its boundary points (boundary.c), the
 * intervals where the target region holds, and the accuracy of their
 * ends.  See design.h. */
#include "colimpact/design.h"
#include "regions_int.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void ci_design_req_default(ci_design_req *rq)
{
    ci_boundary_req b;
    ci_boundary_req_default(&b);
    memset(rq, 0, sizeof *rq);
    rq->ph.N = 1;
    rq->free = CI_VARY_V;
    rq->target = CI_TARGET_LINEAR;
    rq->solve = b.solve;
}

ci_status ci_physical_line(const ci_physical *ph, ci_vary free, ci_params *unit, ci_scales *sc,
                           double *per_si, ci_error *err)
{
    ci_physical q = *ph;
    if (free == CI_VARY_V)
        q.v0 = 1.0;
    else
        q.mass = 1.0;
    ci_status st = ci_physical_to_params(&q, unit, sc, err);
    if (st == CI_OK)
        *per_si = free == CI_VARY_V ? unit->v : unit->m;
    return st;
}

/* The boundary search's fields as the design request names them. */
static void rename_field(ci_error *err)
{
    static const char *const from[] = {"e", "alpha", "N", "m", "v"};
    const char *to[] = {"physical.imperfection", "physical.angle_deg", "physical.N",
                        "physical.mass", "physical.v0"};
    if (!err)
        return;
    for (int k = 0; k < 5; k++)
        if (strcmp(err->field, from[k]) == 0) {
            snprintf(err->field, sizeof err->field, "%s", to[k]);
            return;
        }
}

static int target_holds(ci_target t, ci_region r)
{
    return t == CI_TARGET_LINEAR ? r == CI_REGION_LINEAR : r != CI_REGION_COLLAPSE;
}

/* The region at x of the line (a C_R-only solve as the scan's). */
static ci_status region_at(const ci_boundary_req *b, double x, ci_region *r, ci_error *err)
{
    ci_params p = {b->vary == CI_VARY_M ? x : b->fixed,
                   b->vary == CI_VARY_V ? x : b->fixed,
                   b->e,
                   b->alpha,
                   b->N,
                   0.0};
    ci_options o = rg_cr_options(&b->solve);
    ci_result res;
    ci_status st = ci_solve(CI_MODEL_FIRST_ORDER, &p, &o, &res, err);
    if (st == CI_OK) {
        *r = res.region;
        ci_result_free(&res);
    }
    return st;
}

/* The intervals where the target holds along the line's points. */
static ci_status walk(ci_design *d, ci_target target, double per_si, ci_error *err)
{
    const ci_boundary *L = &d->line;
    int cap = L->n / 2 + 2;
    d->ok = malloc((size_t)cap * sizeof *d->ok);
    d->ends = malloc((size_t)cap * 2 * sizeof *d->ends);
    if (!d->ok || !d->ends)
        return err_fail(err, CI_ENOMEM, "", "out of memory for the intervals");
    ci_region cur = d->region_lo;
    int open = target_holds(target, cur);
    ci_design_interval iv = {L->lo / per_si, 0.0, L->lo, 0.0, 1, 0};
    ci_design_end lo_end = {-1, -1.0, -1.0, -1};
    for (int i = 0; i <= L->n; i++) {
        int last = i == L->n;
        ci_region next = last ? cur : L->pts[i].region_hi;
        int holds = target_holds(target, next);
        double x = last ? L->hi : L->pts[i].x;
        if (open && (!holds || last)) {
            iv.hi_nd = x;
            iv.hi = x / per_si;
            iv.hi_end = last;
            d->ends[2 * d->n_ok] = lo_end;
            d->ends[2 * d->n_ok + 1] = (ci_design_end){last ? -1 : i, -1.0, -1.0, -1};
            d->ok[d->n_ok++] = iv;
            open = 0;
        } else if (!open && holds && !last) {
            iv = (ci_design_interval){x / per_si, 0.0, x, 0.0, 0, 0};
            lo_end = (ci_design_end){i, -1.0, -1.0, -1};
            open = 1;
        }
        cur = next;
    }
    return CI_OK;
}

/* An end's accuracy: the first-order bound at its point (eps_E known, so
   axial inertia counted), what it moves a crossing by, and the margin to
   the other level's next point beyond it (dir +1 above, -1 below). */
static void end_accuracy(const ci_design *d, const ci_boundary_req *b, ci_target target,
                         ci_design_end *e, int dir)
{
    const ci_boundary *L = &d->line;
    if (e->point < 0)
        return;
    const ci_boundary_point *p = &L->pts[e->point];
    ci_params q = d->unit;
    if (b->vary == CI_VARY_M)
        q.m = p->x;
    else
        q.v = p->x;
    ci_options o = rg_cr_options(&b->solve);
    ci_result r;
    if (ci_solve(CI_MODEL_FIRST_ORDER, &q, &o, &r, NULL) == CI_OK) {
        e->cr_error = r.error_estimate;
        ci_result_free(&r);
    }
    double slope = fabs(p->cr_hi - p->cr_lo) / log(p->x_hi / p->x_lo); /* C_R per unit ln x */
    if (p->kind == CI_BOUNDARY_CROSSING && e->cr_error >= 0.0 && slope > 0.0)
        e->x_error = expm1(e->cr_error / slope);
    double other = target == CI_TARGET_LINEAR ? 0.0 : CI_CR_LINEAR;
    for (int i = e->point + dir; i >= 0 && i < L->n; i += dir)
        if (L->pts[i].level == other) {
            e->other = i;
            break;
        }
}

/* The request checked, and the line's boundary request (d's line fields
   set: unit, scales, per_si). */
static ci_status design_line(const ci_design_req *rq, ci_design *d, ci_boundary_req *b,
                             ci_error *err)
{
    if (rq->target != CI_TARGET_LINEAR && rq->target != CI_TARGET_NO_COLLAPSE)
        return err_fail(err, CI_EINVAL, "target", "target must be linear or no_collapse");
    if (rq->free != CI_VARY_V && rq->free != CI_VARY_M)
        return err_fail(err, CI_EINVAL, "physical", "leave out physical.v0 or physical.mass");
    ci_status st = ci_physical_line(&rq->ph, rq->free, &d->unit, &d->scales, &d->per_si, err);
    if (st)
        return st;
    ci_boundary_req_default(b);
    b->e = d->unit.e;
    b->alpha = d->unit.alpha;
    b->N = d->unit.N;
    b->vary = rq->free;
    b->fixed = rq->free == CI_VARY_V ? d->unit.m : d->unit.v;
    b->lo = rq->lo * d->per_si;
    b->hi = rq->hi * d->per_si;
    b->tol = rq->tol;
    b->scan = rq->scan;
    b->threads = rq->threads;
    b->solve = rq->solve;
    return CI_OK;
}

ci_status ci_design_check(const ci_design_req *rq, ci_error *err)
{
    ci_design d;
    ci_boundary_req b;
    memset(&d, 0, sizeof d);
    ci_status st = design_line(rq, &d, &b, err);
    if (st == CI_OK && (st = ci_boundary_check(&b, err)))
        rename_field(err);
    return st;
}

ci_status ci_design_find(const ci_design_req *rq, ci_design *out, ci_error *err)
{
    ci_design d;
    memset(&d, 0, sizeof d);
    memset(out, 0, sizeof *out);
    ci_boundary_req b;
    ci_status st = design_line(rq, &d, &b, err);
    if (st)
        return st;
    if ((st = ci_boundary_find(&b, &d.line, err))) {
        rename_field(err);
        return st;
    }
    if (d.line.n > 0)
        d.region_lo = d.line.pts[0].region_lo;
    else
        st = region_at(&b, sqrt(d.line.lo * d.line.hi), &d.region_lo, err);
    if (st == CI_OK)
        st = walk(&d, rq->target, d.per_si, err);
    if (st != CI_OK) {
        ci_design_free(&d);
        return st;
    }
    for (int i = 0; i < 2 * d.n_ok; i++)
        end_accuracy(&d, &b, rq->target, &d.ends[i], i % 2 ? 1 : -1);
    *out = d;
    return CI_OK;
}

void ci_design_estimate(const ci_design_req *rq, ci_work *w)
{
    ci_params unit;
    ci_scales sc;
    double per = 1.0;
    ci_boundary_req b;
    ci_boundary_req_default(&b);
    if (ci_physical_line(&rq->ph, rq->free, &unit, &sc, &per, NULL) == CI_OK) {
        b.e = unit.e;
        b.alpha = unit.alpha;
        b.N = unit.N;
        b.fixed = rq->free == CI_VARY_V ? unit.m : unit.v;
    }
    b.vary = rq->free;
    b.lo = rq->lo * per;
    b.hi = rq->hi * per;
    b.scan = rq->scan;
    b.threads = rq->threads;
    b.solve = rq->solve;
    ci_boundary_estimate(&b, w);
    /* and the solves at the intervals' ends, priced like the line's */
    if (w->product > 0.0)
        w->seconds += 8.0 * w->seconds / w->product;
}

void ci_design_free(ci_design *d)
{
    ci_boundary_free(&d->line);
    free(d->ok);
    free(d->ends);
    memset(d, 0, sizeof *d);
}

/* ---- worst case over ranges of imperfection and angle -------------------- */

static ci_status check_ranges(const ci_design_ranges *rg, int *per, ci_error *err)
{
    if (!isfinite(rg->imp_lo) || !isfinite(rg->imp_hi) || rg->imp_lo > rg->imp_hi)
        return err_fail(err, CI_EINVAL, "physical.imperfection",
                        "physical.imperfection = [lo, hi] needs finite lo <= hi");
    if (!(rg->ang_lo >= 0.0) || !(rg->ang_hi < 90.0) || rg->ang_lo > rg->ang_hi)
        return err_fail(err, CI_EINVAL, "physical.angle_deg",
                        "physical.angle_deg = [lo, hi] needs 0 <= lo <= hi < 90");
    *per = rg->samples ? rg->samples : CI_DESIGN_SAMPLES_DEFAULT;
    if (*per < CI_DESIGN_SAMPLES_MIN || *per > CI_DESIGN_SAMPLES_MAX)
        return err_fail(err, CI_EINVAL, "samples",
                        "samples = %d must be 0 (default) or in [%d, %d]", rg->samples,
                        CI_DESIGN_SAMPLES_MIN, CI_DESIGN_SAMPLES_MAX);
    return CI_OK;
}

/* a intersected with b (both increasing, SI) into out (room for na + nb). */
static int intersect(const ci_design_interval *a, int na, const ci_design_interval *b, int nb,
                     ci_design_interval *out)
{
    int n = 0;
    for (int i = 0; i < na; i++)
        for (int j = 0; j < nb; j++) {
            double lo = fmax(a[i].lo, b[j].lo), hi = fmin(a[i].hi, b[j].hi);
            if (lo < hi) {
                ci_design_interval x = a[i].lo >= b[j].lo ? a[i] : b[j];
                const ci_design_interval *h = a[i].hi <= b[j].hi ? &a[i] : &b[j];
                x.hi = h->hi;
                x.hi_nd = h->hi_nd;
                x.hi_end = h->hi_end;
                out[n++] = x;
            }
        }
    return n;
}

/* Raw C_R of sample q at the free quantity x (SI): a C_R-only solve as the
   scan's. */
static double cr_at_si(const ci_design_req *q, double x)
{
    ci_physical ph = q->ph;
    if (q->free == CI_VARY_V)
        ph.v0 = x;
    else
        ph.mass = x;
    ci_params p;
    ci_scales sc;
    ci_options o = rg_cr_options(&q->solve);
    ci_result r;
    double cr = NAN;
    if (ci_physical_to_params(&ph, &p, &sc, NULL) == CI_OK &&
        ci_solve(CI_MODEL_FIRST_ORDER, &p, &o, &r, NULL) == CI_OK) {
        cr = r.cr_raw;
        ci_result_free(&r);
    }
    return cr;
}

/* The sample k of the per x per grid (per along each ranged quantity). */
static ci_design_req sample(const ci_design_req *rq, const ci_design_ranges *rg, int per, int k)
{
    ci_design_req q = *rq;
    int ne = rg->imp_hi > rg->imp_lo ? per : 1;
    int i = k % ne, j = k / ne;
    q.ph.imperfection =
        ne > 1 ? rg->imp_lo + (rg->imp_hi - rg->imp_lo) * i / (per - 1.0) : rg->imp_lo;
    q.ph.angle_deg = rg->ang_hi > rg->ang_lo
                         ? rg->ang_lo + (rg->ang_hi - rg->ang_lo) * j / (per - 1.0)
                         : rg->ang_lo;
    return q;
}

/* Every sample's design: the worst kept in out, the intersection of the
   allowable intervals narrowed. */
static ci_status worst_samples(const ci_design_req *rq, const ci_design_ranges *rg, int per,
                               ci_design_worst *out, ci_error *err)
{
    for (int k = 0; k < out->n_samples; k++) {
        ci_design_req q = sample(rq, rg, per, k);
        ci_design d;
        ci_status st = ci_design_find(&q, &d, err);
        if (st)
            return st;
        out->solves += d.line.solves + 2L * d.n_ok;
        double end = d.n_ok ? d.ok[0].hi : -INFINITY; /* no allowable value: the worst */
        double cur = out->worst.n_ok ? out->worst.ok[0].hi : -INFINITY;
        int keep = k == 0 || end < cur;
        ci_design_interval *both = malloc((size_t)(out->n_ok + d.n_ok + 1) * sizeof *both);
        if (!both) {
            ci_design_free(&d);
            return err_fail(err, CI_ENOMEM, "", "out of memory for the samples");
        }
        if (k == 0) {
            memcpy(both, d.ok, (size_t)d.n_ok * sizeof *d.ok);
            out->n_ok = d.n_ok;
        } else {
            out->n_ok = intersect(out->ok, out->n_ok, d.ok, d.n_ok, both);
        }
        free(out->ok);
        out->ok = both;
        if (keep) {
            ci_design_free(&out->worst);
            out->worst = d;
            out->imp = q.ph.imperfection;
            out->ang = q.ph.angle_deg;
        } else
            ci_design_free(&d);
    }
    return CI_OK;
}

ci_status ci_design_worst_case(const ci_design_req *rq, const ci_design_ranges *rg,
                               ci_design_worst *out, ci_error *err)
{
    int per = 0;
    memset(out, 0, sizeof *out);
    ci_status st = check_ranges(rg, &per, err);
    if (st)
        return st;
    out->n_samples = (rg->imp_hi > rg->imp_lo ? per : 1) * (rg->ang_hi > rg->ang_lo ? per : 1);
    if ((st = worst_samples(rq, rg, per, out, err))) {
        ci_design_worst_free(out);
        return st;
    }
    /* C_R across the ranges at the worst end */
    out->at = out->worst.n_ok && !out->worst.ok[0].hi_end ? out->worst.ok[0].hi : NAN;
    out->cr_min = INFINITY;
    out->cr_max = -INFINITY;
    for (int k = 0; isfinite(out->at) && k < out->n_samples; k++) {
        ci_design_req q = sample(rq, rg, per, k);
        double cr = cr_at_si(&q, out->at);
        out->solves++;
        out->cr_min = fmin(out->cr_min, cr);
        out->cr_max = fmax(out->cr_max, cr);
    }
    if (!isfinite(out->at))
        out->cr_min = out->cr_max = NAN;
    return CI_OK;
}

void ci_design_worst_free(ci_design_worst *w)
{
    ci_design_free(&w->worst);
    free(w->ok);
    memset(w, 0, sizeof *w);
}
