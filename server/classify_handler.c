/*
 * classify_handler.c - GET /v1/classify: the region of one point, read off
 * the cached boundaries of the default box, or solved where the map cannot
 * tell.
 */
#include "classify_handler.h"

#include "fields.h"
#include "jsonw.h"
#include "colimpact/regions.h"
#include "regions_handler.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A number member of a (trusted, self-made) JSON object. */
static double tp_num(const cJSON *o, const char *key)
{
    const cJSON *x = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsNumber(x) ? x->valuedouble : NAN;
}

/* A whole query value as a finite number. */
static int query_number(const char *s, const char *name, int required, double *out, hd_reply *err)
{
    if (!s || !*s) {
        if (required)
            return fd_bad(err, "missing_field", name, "query parameter %s is required", name);
        return 0;
    }
    char *end;
    double x = strtod(s, &end);
    if (end == s || *end || !isfinite(x))
        return fd_bad(err, "invalid_value", name, "%s must be a finite number", name);
    *out = x;
    return 1;
}

/* Where the horizontal line at v crosses the branches of one level: for
   each crossing its ln m, and whether C_R is above the level at smaller m
   (the curves keep the side above the level on their left). */
typedef struct {
    double lnm;
    int above_left;
} crossing;

static int line_crossings(const cJSON *branches, double v, crossing *out, int max)
{
    int n = 0;
    double lv = log(v);
    for (const cJSON *br = branches ? branches->child : NULL; br; br = br->next) {
        const cJSON *a = br->child;
        for (const cJSON *b = a ? a->next : NULL; b; a = b, b = b->next) {
            double va = log(tp_num(a, "v")), vb = log(tp_num(b, "v"));
            if ((va <= lv && lv < vb) || (vb <= lv && lv < va)) {
                double t = (lv - va) / (vb - va);
                double lm = log(tp_num(a, "m")) + t * (log(tp_num(b, "m")) - log(tp_num(a, "m")));
                if (n < max) {
                    out[n].lnm = lm;
                    out[n].above_left = vb > va; /* walking up: left is smaller m */
                    n++;
                }
            }
        }
    }
    return n;
}

/* What a classification found: the region, how, and why. */
typedef struct {
    ci_params p;
    ci_region region;
    const char *method; /* "boundaries" or "solved" */
    char why[256];      /* "" : from the cached boundaries */
    double cr, tol_m, nearest;
    int solved;
} verdict;

/* The five query values: 0 with vd->p checked, or -1 with out set. */
static int read_point(const char *const query[5], verdict *vd, hd_reply *out)
{
    static const char *const names[5] = {"m", "v", "e", "alpha", "N"};
    double x[5] = {0, 0, 0, 0, 1};
    for (int k = 0; k < 5; k++)
        if (query_number(query[k], names[k], k < 2, &x[k], out) < 0)
            return -1;
    if (x[4] != floor(x[4]) || x[4] < 1 || x[4] > CI_N_MAX)
        return fd_bad(out, "invalid_value", "N", "N must be an integer in [1, %d]", CI_N_MAX);
    vd->p = (ci_params){x[0], x[1], x[2], x[3], (int)x[4], 0.0};
    ci_error cerr;
    memset(&cerr, 0, sizeof cerr);
    ci_status st = ci_params_check(&vd->p, &cerr);
    if (st != CI_OK) {
        if (strncmp(cerr.field, "params.", 7) == 0)
            memmove(cerr.field, cerr.field + 7, strlen(cerr.field + 7) + 1);
        hd_reply_core_error(out, st, &cerr);
        return -1;
    }
    return 0;
}

/* For each level, the crossing of line v nearest to m decides the side:
   above[k] 1 (m below the boundary: the lower region), 0, or -1 when level
   k's curve does not cross v.  vd->nearest is the nearest distance in ln m. */
static void sides_of(const cJSON *doc, verdict *vd, int above[2])
{
    static const char *const levels[2] = {"linear_transition", "transition_collapse"};
    double lm = log(vd->p.m);
    for (int k = 0; k < 2; k++) {
        crossing cx[512];
        int n = line_crossings(cJSON_GetObjectItemCaseSensitive(doc, levels[k]), vd->p.v, cx, 512);
        double best = INFINITY;
        above[k] = -1;
        for (int i = 0; i < n; i++) {
            double d = fabs(lm - cx[i].lnm);
            if (d < best) {
                best = d;
                above[k] = (lm < cx[i].lnm) == cx[i].above_left;
            }
        }
        if (best < vd->nearest)
            vd->nearest = best;
    }
}

/* The region from the cached boundaries of the default box for (e, alpha,
   N) (the map computed and cached on a miss), or vd->solved with the
   reason when the map cannot tell.  -1 with out set on a failure. */
static int from_map(verdict *vd, int threads, struct cache_db *db, hd_reply *out,
                    hd_cache_state *state)
{
    char req[256];
    snprintf(req, sizeof req, "{\"e\":%.17g,\"alpha\":%.17g,\"N\":%d}", vd->p.e, vd->p.alpha,
             vd->p.N);
    hd_reply map;
    int svg = 0;
    hd_regions(req, strlen(req), threads, db, &map, state, &svg);
    if (map.http_status != 200) {
        *out = map;
        return -1;
    }
    cJSON *doc = cJSON_Parse(map.body);
    free(map.body);
    if (!doc) {
        hd_reply_error(out, 500, "internal", NULL, "cannot read the region map");
        return -1;
    }
    vd->tol_m = tp_num(doc, "tol_m");
    int above[2];
    sides_of(doc, vd, above);
    cJSON_Delete(doc);
    if (above[0] < 0 || above[1] < 0) {
        vd->solved = 1;
        snprintf(vd->why, sizeof vd->why, "a level's curve does not cross this v inside the box");
    } else if (vd->nearest < 2.0 * log1p(vd->tol_m)) {
        vd->solved = 1;
        snprintf(vd->why, sizeof vd->why,
                 "within %.3g%% in m of a boundary (the refinement tolerance is %.3g%%)",
                 100 * expm1(vd->nearest), 100 * vd->tol_m);
    } else {
        vd->region = above[0]   ? CI_REGION_LINEAR
                     : above[1] ? CI_REGION_TRANSITION
                                : CI_REGION_COLLAPSE;
    }
    return 0;
}

/* The point solved as the map's own solves are (adaptive, tolerance
   1e-10, C_R only), budgeted like any solve: refused over the limit,
   cancelled at the deadline (a point far outside the box can be dear). */
static int solve_point(verdict *vd, hd_reply *out)
{
    ci_options o;
    ci_options_default(&o);
    o.history = 0;
    o.cr_only = 1;
    o.integrator = CI_INT_ADAPTIVE;
    o.tolerance = 1e-10;
    ci_work work;
    ci_estimate_work(CI_MODEL_FIRST_ORDER, &vd->p, &o, &work);
    if (hd_budget_admit(&o, &work, out) < 0)
        return -1;
    ci_result r;
    ci_error cerr;
    memset(&cerr, 0, sizeof cerr);
    ci_status st = ci_solve(CI_MODEL_FIRST_ORDER, &vd->p, &o, &r, &cerr);
    if (st != CI_OK) {
        hd_reply_core_error(out, st, &cerr);
        return -1;
    }
    vd->method = "solved";
    vd->cr = r.cr_raw;
    vd->region = r.region;
    ci_result_free(&r);
    return 0;
}

static void write_verdict(const verdict *vd, hd_reply *out)
{
    strbuf b = STRBUF_INIT;
    jwriter w;
    jw_init(&w, &b);
    jw_obj(&w, NULL);
    jw_num(&w, "m", vd->p.m);
    jw_num(&w, "v", vd->p.v);
    jw_num(&w, "e", vd->p.e);
    jw_num(&w, "alpha", vd->p.alpha);
    jw_long(&w, "N", vd->p.N);
    jw_str(&w, "region", ci_region_name(vd->region), 16);
    jw_str(&w, "method", vd->method, 16);
    jw_str(&w, "reason", vd->why[0] ? vd->why : "from the cached boundaries", 256);
    if (vd->solved)
        jw_num(&w, "cr_raw", vd->cr);
    if (isfinite(vd->nearest))
        jw_num(&w, "boundary_distance_m", expm1(vd->nearest));
    jw_num(&w, "tol_m", vd->tol_m);
    jw_end_obj(&w);
    out->body = sb_finish(&b);
    out->http_status = out->body ? 200 : 500;
    if (!out->body)
        hd_reply_error(out, 500, "out_of_memory", NULL, "out of memory");
}

void hd_classify(const char *const query[5], int threads, struct cache_db *db, hd_reply *out,
                 hd_cache_state *state)
{
    ci_regions_req rq;
    ci_regions_req_default(&rq);
    verdict vd = {.region = CI_REGION_LINEAR,
                  .method = "boundaries",
                  .cr = NAN,
                  .tol_m = rq.tol_m,
                  .nearest = INFINITY};
    out->http_status = 500;
    out->body = NULL;
    if (state)
        *state = HD_CACHE_NONE;
    if (read_point(query, &vd, out) < 0)
        return;
    const ci_params *p = &vd.p;
    int in_box = p->m >= rq.m_lo && p->m <= rq.m_hi && p->v >= rq.v_lo && p->v <= rq.v_hi;
    if (in_box && 2 * p->alpha * p->alpha < rq.m_lo) {
        if (from_map(&vd, threads, db, out, state) < 0)
            return;
    } else {
        vd.solved = 1;
        snprintf(vd.why, sizeof vd.why, "outside the mapped box m [0.01, 1000] x v [0.03, 30]");
    }
    if (vd.solved && solve_point(&vd, out) < 0)
        return;
    write_verdict(&vd, out);
}
