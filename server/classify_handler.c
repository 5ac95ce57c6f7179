/*
 * classify_handler.c - GET /v1/classify: the region of one point, read off
 * the cached boundaries of the default box, or solved where the map cannot
 * tell.
 */
#include "classify_handler.h"

#include "fields.h"
#include "jsonw.h"
#include "regions.h"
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

void hd_classify(const char *const query[5], int threads, struct cache_db *db, hd_reply *out,
                 hd_cache_state *state)
{
    double m = 0, v = 0, e = 0, alpha = 0, Nd = 1;
    static const char *const names[5] = {"m", "v", "e", "alpha", "N"};
    out->http_status = 500;
    out->body = NULL;
    if (state)
        *state = HD_CACHE_NONE;
    if (query_number(query[0], names[0], 1, &m, out) < 0 ||
        query_number(query[1], names[1], 1, &v, out) < 0 ||
        query_number(query[2], names[2], 0, &e, out) < 0 ||
        query_number(query[3], names[3], 0, &alpha, out) < 0 ||
        query_number(query[4], names[4], 0, &Nd, out) < 0)
        return;
    if (Nd != floor(Nd) || Nd < 1 || Nd > CI_N_MAX) {
        fd_bad(out, "invalid_value", "N", "N must be an integer in [1, %d]", CI_N_MAX);
        return;
    }
    ci_params p = {m, v, e, alpha, (int)Nd, 0.0};
    ci_error cerr;
    memset(&cerr, 0, sizeof cerr);
    ci_status st = ci_params_check(&p, &cerr);
    if (st != CI_OK) {
        if (strncmp(cerr.field, "params.", 7) == 0)
            memmove(cerr.field, cerr.field + 7, strlen(cerr.field + 7) + 1);
        hd_reply_core_error(out, st, &cerr);
        return;
    }
    /* The boundaries of the default box for (e, alpha, N), cached. */
    ci_regions_req rq;
    ci_regions_req_default(&rq);
    char req[256];
    snprintf(req, sizeof req, "{\"e\":%.17g,\"alpha\":%.17g,\"N\":%d}", e, alpha, p.N);
    const char *method = "boundaries", *why = "";
    char whybuf[256] = "";
    double cr = NAN, tol_m = rq.tol_m;
    ci_region region = CI_REGION_LINEAR;
    int solved = 0, in_box = m >= rq.m_lo && m <= rq.m_hi && v >= rq.v_lo && v <= rq.v_hi;
    double nearest = INFINITY;
    if (in_box && 2 * alpha * alpha < rq.m_lo) {
        hd_reply map;
        int svg = 0;
        hd_regions(req, strlen(req), threads, db, &map, state, &svg);
        if (map.http_status != 200) {
            *out = map;
            return;
        }
        cJSON *doc = cJSON_Parse(map.body);
        free(map.body);
        if (!doc) {
            hd_reply_error(out, 500, "internal", NULL, "cannot read the region map");
            return;
        }
        tol_m = tp_num(doc, "tol_m");
        /* For each level: the crossing nearest to m decides the side. */
        const char *levels[2] = {"linear_transition", "transition_collapse"};
        int above[2] = {-1, -1};
        for (int k = 0; k < 2; k++) {
            crossing cx[512];
            int n = line_crossings(cJSON_GetObjectItemCaseSensitive(doc, levels[k]), v, cx, 512);
            double best = INFINITY;
            for (int i = 0; i < n; i++) {
                double d = fabs(log(m) - cx[i].lnm);
                if (d < best) {
                    best = d;
                    above[k] = (log(m) < cx[i].lnm) == cx[i].above_left;
                }
            }
            if (best < nearest)
                nearest = best;
        }
        cJSON_Delete(doc);
        if (above[0] < 0 || above[1] < 0) {
            solved = 1;
            why = "a level's curve does not cross this v inside the box";
        } else if (nearest < 2.0 * log1p(tol_m)) {
            solved = 1;
            snprintf(whybuf, sizeof whybuf,
                     "within %.3g%% in m of a boundary (the refinement tolerance is %.3g%%)",
                     100 * expm1(nearest), 100 * tol_m);
            why = whybuf;
        } else {
            region = above[0]   ? CI_REGION_LINEAR
                     : above[1] ? CI_REGION_TRANSITION
                                : CI_REGION_COLLAPSE;
        }
    } else {
        solved = 1;
        why = "outside the mapped box m [0.01, 1000] x v [0.03, 30]";
    }
    if (solved) {
        method = "solved";
        ci_options o; /* as the map's own solves: adaptive, tolerance 1e-10 */
        ci_options_default(&o);
        o.history = 0;
        o.cr_only = 1;
        o.integrator = CI_INT_ADAPTIVE;
        o.tolerance = 1e-10;
        /* budgeted like any solve: refused over the limit, cancelled at
           the deadline (a point far outside the box can be dear) */
        ci_work work;
        ci_estimate_work(CI_MODEL_FIRST_ORDER, &p, &o, &work);
        if (hd_budget_admit(&o, &work, out) < 0)
            return;
        ci_result r;
        st = ci_solve(CI_MODEL_FIRST_ORDER, &p, &o, &r, &cerr);
        if (st != CI_OK) {
            hd_reply_core_error(out, st, &cerr);
            return;
        }
        cr = r.cr_raw;
        region = r.region;
        ci_result_free(&r);
    }
    strbuf b = STRBUF_INIT;
    jwriter w;
    jw_init(&w, &b);
    jw_obj(&w, NULL);
    jw_num(&w, "m", m);
    jw_num(&w, "v", v);
    jw_num(&w, "e", e);
    jw_num(&w, "alpha", alpha);
    jw_long(&w, "N", p.N);
    jw_str(&w, "region", ci_region_name(region), 16);
    jw_str(&w, "method", method, 16);
    jw_str(&w, "reason", *why ? why : "from the cached boundaries", 256);
    if (solved)
        jw_num(&w, "cr_raw", cr);
    if (isfinite(nearest))
        jw_num(&w, "boundary_distance_m", expm1(nearest));
    jw_num(&w, "tol_m", tol_m);
    jw_end_obj(&w);
    out->body = sb_finish(&b);
    out->http_status = out->body ? 200 : 500;
    if (!out->body)
        hd_reply_error(out, 500, "out_of_memory", NULL, "out of memory");
}
