/*
 * classify_handler.c - GET /v1/classify: the region of one point, read off
 * the cached boundaries of the default box, or solved where the map cannot
 * tell.
 */
#include "classify_handler.h"

#include "fields.h"
#include "jsonutil.h"
#include "jsonw.h"
#include "colimpact/boundary.h"
#include "colimpact/regions.h"
#include "note.h"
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

/* s[0..n) for a message: bytes outside printable ASCII percent-encoded
   (a decoded parameter may hold any byte), cut at KEY_SHOWN with "...". */
static const char *shown(const char *s, size_t n, char out[4 * KEY_SHOWN])
{
    size_t o = 0;
    for (size_t i = 0; i < n; i++) {
        unsigned char c = (unsigned char)s[i];
        if (i == KEY_SHOWN) {
            memcpy(out + o, "...", 3);
            o += 3;
            break;
        }
        if (c > 0x20 && c < 0x7f)
            out[o++] = (char)c;
        else
            o += (size_t)snprintf(out + o, 4, "%%%02X", c);
    }
    out[o] = '\0';
    return out;
}

/* A query value as a finite number: the JSON number syntax, nothing more
   (strtod alone would take " 6", "0x10", "inf" and "nan"). */
static int query_number(const char *s, const char *name, int required, double *out, hd_reply *err)
{
    char text[4 * KEY_SHOWN];
    size_t n = s ? strlen(s) : 0;
    size_t off;
    const char *why;
    if (!s) {
        if (required)
            return fd_bad(err, "missing_field", name, "query parameter %s is required", name);
        return 0;
    }
    if (n == 0)
        return fd_bad(err, "invalid_value", name,
                      "query parameter %s is empty: give a number, or leave %s out%s", name, name,
                      required ? "" : " for its default");
    int digit_end = s[n - 1] >= '0' && s[n - 1] <= '9';
    int sign_start = s[0] == '-' || (s[0] >= '0' && s[0] <= '9');
    if (!sign_start || !digit_end || ju_check_syntax(s, n, &off, &why) != 0)
        return fd_bad(err, "invalid_value", name, "%s = \"%s\" is not a number", name,
                      shown(s, n, text));
    double x = strtod(s, NULL);
    if (!isfinite(x))
        return fd_bad(err, "invalid_value", name,
                      "%s = %s must be a finite number (this one overflows a double)", name,
                      shown(s, n, text));
    *out = x == 0 ? 0.0 : x;
    return 1;
}

/* The branches of one level of a map's JSON answer as curves (*out
   allocated, *n its count; 0, or -1 when out of memory). */
static int curves_of(const cJSON *branches, ci_curve **out, int *n)
{
    int nb = cJSON_IsArray(branches) ? cJSON_GetArraySize(branches) : 0, k = 0;
    *n = 0;
    *out = nb ? calloc((size_t)nb, sizeof **out) : NULL;
    if (nb && !*out)
        return -1;
    for (const cJSON *br = nb ? branches->child : NULL; br; br = br->next, k++) {
        int np = cJSON_GetArraySize(br), i = 0;
        ci_mv *pts = np ? malloc((size_t)np * sizeof *pts) : NULL;
        if (np && !pts)
            return -1;
        for (const cJSON *pt = br->child; pt; pt = pt->next, i++)
            pts[i] = (ci_mv){.m = tp_num(pt, "m"), .v = tp_num(pt, "v")};
        (*out)[k] = (ci_curve){np, pts};
        *n = k + 1;
    }
    return 0;
}

static void curves_free(ci_curve *c, int n)
{
    for (int k = 0; k < n; k++)
        free(c[k].pts);
    free(c);
}

/* What a classification found: the region, how, and why. */
typedef struct {
    ci_params p;
    ci_region region;
    const char *method; /* "boundaries" or "solved" */
    char why[256];      /* "" : from the cached boundaries */
    double cr, tol_m, nearest;
    int solved;
    int defaulted[5]; /* m, v, e, alpha, N: 1 where the query left it to its default */
} verdict;

/* The five query values: 0 with vd->p checked, or -1 with out set. */
static int read_point(const char *const query[5], verdict *vd, hd_reply *out)
{
    static const char *const names[5] = {"m", "v", "e", "alpha", "N"};
    double x[5] = {0, 0, 0, 0, 1};
    for (int k = 0; k < 5; k++) {
        if (query_number(query[k], names[k], k < 2, &x[k], out) < 0)
            return -1;
        vd->defaulted[k] = query[k] == NULL;
    }
    if (x[4] != floor(x[4]) || x[4] < 1 || x[4] > CI_N_MAX) {
        char b[CI_NUM_TEXT_LEN];
        return fd_bad(out, "invalid_value", "N", "N = %s must be an integer in [1, %d]",
                      ci_num_text(x[4], b), CI_N_MAX);
    }
    vd->p = (ci_params){x[0], x[1], x[2], x[3], (int)x[4], 0.0};
    ci_error cerr;
    memset(&cerr, 0, sizeof cerr);
    ci_status st = ci_params_check(&vd->p, &cerr);
    if (st != CI_OK) {
        static const char *const core_names[5] = {"params.m", "params.v", "params.e",
                                                  "params.alpha", "params.N"};
        for (int k = 0; k < 5; k++)
            hd_core_error_rename(&cerr, core_names[k], names[k], names[k]);
        hd_reply_core_error(out, st, &cerr);
        return -1;
    }
    return 0;
}

/* The region of vd->p from the map's curves (doc, its JSON answer) on the
   line at v, through the core (ci_regions_on_line, ci_regions_classify):
   0 with vd->region and vd->nearest, 1 when a level's curve does not cross
   v, -1 when out of memory. */
static int sides_of(const cJSON *doc, verdict *vd)
{
    ci_regions map;
    memset(&map, 0, sizeof map);
    ci_boundary_point *pts = NULL;
    int n = 0, rc = -1;
    if (curves_of(cJSON_GetObjectItemCaseSensitive(doc, "linear_transition"), &map.lt, &map.n_lt) ==
            0 &&
        curves_of(cJSON_GetObjectItemCaseSensitive(doc, "transition_collapse"), &map.tc,
                  &map.n_tc) == 0 &&
        ci_regions_on_line(&map, CI_VARY_M, vd->p.v, &pts, &n) == CI_OK) {
        double d = INFINITY;
        rc = ci_regions_classify(pts, n, vd->p.m, &vd->region, &d) == 0 ? 0 : 1;
        vd->nearest = d;
    }
    free(pts);
    curves_free(map.lt, map.n_lt);
    curves_free(map.tc, map.n_tc);
    return rc;
}

/* 1 when an error answer says the work was over the budget (limit_exceeded). */
static int over_budget(const char *body)
{
    cJSON *doc = body ? cJSON_Parse(body) : NULL;
    const cJSON *code =
        cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(doc, "error"), "code");
    int over = cJSON_IsString(code) && strcmp(code->valuestring, "limit_exceeded") == 0;
    cJSON_Delete(doc);
    return over;
}

/* The region from the cached boundaries of the default box for (e, alpha,
   N) (the map computed and cached on a miss; its m range starts at m_lo),
   or vd->solved with the reason when the map cannot tell.  -1 with out set
   on a failure. */
static int from_map(verdict *vd, double m_lo, int threads, struct cache_db *db, hd_reply *out,
                    hd_cache_state *state)
{
    char req[256];
    if (m_lo == CI_BOUNDARY_M_LO) /* the default box: the key of the plain request */
        snprintf(req, sizeof req, "{\"e\":%.17g,\"alpha\":%.17g,\"N\":%d}", vd->p.e, vd->p.alpha,
                 vd->p.N);
    else
        snprintf(req, sizeof req,
                 "{\"e\":%.17g,\"alpha\":%.17g,\"N\":%d,\"m_range\":[%.17g,%.17g]}", vd->p.e,
                 vd->p.alpha, vd->p.N, m_lo, CI_BOUNDARY_M_HI);
    hd_reply map;
    int svg = 0;
    hd_regions(req, strlen(req), threads, db, &map, state, &svg);
    if (map.http_status == 422 && over_budget(map.body)) {
        /* the map would cost more than a request may: the point alone is
           cheap, and its region is what was asked */
        free(map.body);
        vd->solved = 1;
        snprintf(vd->why, sizeof vd->why,
                 "the region map for these e, alpha, N is over the work budget");
        return 0;
    }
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
    int rc = sides_of(doc, vd);
    cJSON_Delete(doc);
    if (rc < 0) {
        hd_reply_error(out, 500, "out_of_memory", NULL, "out of memory for the region map");
        return -1;
    }
    if (rc == 1) {
        vd->solved = 1;
        snprintf(vd->why, sizeof vd->why, "a level's curve does not cross this v inside the box");
    } else if (vd->nearest < 2.0 * log1p(vd->tol_m)) {
        vd->solved = 1;
        snprintf(vd->why, sizeof vd->why,
                 "within %.3g%% in m of a boundary (the refinement tolerance is %.3g%%)",
                 100 * expm1(vd->nearest), 100 * vd->tol_m);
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
    hd_note_solves(CI_MODEL_FIRST_ORDER, 1);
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
    static const char *const names[5] = {"m", "v", "e", "alpha", "N"};
    jw_arr(&w, "defaults"); /* the parameters the query left out, at their defaults */
    for (int k = 2; k < 5; k++)
        if (vd->defaulted[k])
            jw_str(&w, NULL, names[k], 8);
    jw_end_arr(&w);
    jw_end_obj(&w);
    out->body = sb_finish(&b);
    out->http_status = out->body ? 200 : 500;
    if (!out->body)
        hd_reply_error(out, 500, "out_of_memory", NULL, "out of memory");
    else /* the same bytes for the same point: the same tag */
        hd_note_answer(out->body, strlen(out->body));
}

/* The region of the checked point vd->p. */
static void classify_point(verdict *vd0, int threads, struct cache_db *db, hd_reply *out,
                           hd_cache_state *state)
{
    ci_regions_req rq;
    ci_regions_req_default(&rq);
    verdict vd = *vd0;
    vd.tol_m = rq.tol_m;
    const ci_params *p = &vd.p;
    /* the map's box starts above 2 alpha^2, where the model holds (as a
       boundary line's default range) */
    double m_lo = fmax(rq.m_lo, 4.0 * p->alpha * p->alpha);
    int in_box = p->m >= m_lo && p->m <= rq.m_hi && p->v >= rq.v_lo && p->v <= rq.v_hi;
    if (in_box) {
        if (from_map(&vd, m_lo, threads, db, out, state) < 0)
            return;
    } else {
        char t[CI_NUM_TEXT_LEN];
        vd.solved = 1;
        snprintf(vd.why, sizeof vd.why, "outside the mapped box m [%s, 1000] x v [0.03, 30]",
                 ci_num_text(m_lo, t));
    }
    if (vd.solved && solve_point(&vd, out) < 0)
        return;
    write_verdict(&vd, out);
}

static verdict verdict_start(void)
{
    return (verdict){
        .region = CI_REGION_LINEAR, .method = "boundaries", .cr = NAN, .nearest = INFINITY};
}

void hd_classify(const char *const query[5], int threads, struct cache_db *db, hd_reply *out,
                 hd_cache_state *state)
{
    verdict vd = verdict_start();
    out->http_status = 500;
    out->body = NULL;
    if (state)
        *state = HD_CACHE_NONE;
    if (read_point(query, &vd, out) < 0)
        return;
    classify_point(&vd, threads, db, out, state);
}

/* The SI query: the column and the point (E, rho, A, I or r, L, N, mass,
   v0, angle_deg, imperfection; query[k] for k = 4 (N) and 5.. as
   SI_NAMES), converted as a solve's physical input.  0 with vd->p, or -1
   with out set (fields named as the query names them). */
static const char *const SI_NAMES[] = {"E", "rho",  "A",  "I",         "r",
                                       "L", "mass", "v0", "angle_deg", "imperfection"};
static int read_point_si(const char *const query[15], verdict *vd, hd_reply *out)
{
    double x[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0}, n = 1;
    static const int required[10] = {1, 1, 1, 0, 0, 1, 1, 1, 0, 0};
    for (int k = 0; k < 10; k++)
        if (query_number(query[5 + k], SI_NAMES[k], required[k], &x[k], out) < 0)
            return -1;
    if (query_number(query[4], "N", 0, &n, out) < 0)
        return -1;
    if ((query[8] != NULL) == (query[9] != NULL))
        return fd_bad(out, query[8] ? "invalid_value" : "missing_field", "I",
                      "give exactly one of I (m^4) and r (m)");
    if (n != floor(n) || n < 1 || n > CI_N_MAX)
        return fd_bad(out, "invalid_value", "N", "N must be an integer in [1, %d]", CI_N_MAX);
    const ci_physical ph = {x[0], x[1], x[2], x[3], x[4], x[5], (int)n, x[6], x[7], x[8], x[9]};
    ci_scales sc;
    ci_error cerr;
    memset(&cerr, 0, sizeof cerr);
    ci_status st = ci_physical_to_params(&ph, &vd->p, &sc, &cerr);
    if (st != CI_OK) {
        if (strncmp(cerr.field, "physical.", 9) == 0) /* the query's own name */
            memmove(cerr.field, cerr.field + 9, strlen(cerr.field + 9) + 1);
        hd_reply_core_error(out, st, &cerr);
        return -1;
    }
    vd->p.eps_E = 0.0; /* the map and the direct solve are the first-order model's */
    vd->defaulted[2] = query[14] == NULL; /* imperfection: e */
    vd->defaulted[3] = query[13] == NULL; /* angle_deg: alpha */
    vd->defaulted[4] = query[4] == NULL;
    return 0;
}

void hd_query_add(hd_query *q, const char *key, size_t key_len, const char *value, size_t value_len)
{
    if (q->oom)
        return;
    if (q->n == q->cap) {
        int cap = q->cap ? 2 * q->cap : 8;
        hd_query_arg *a = realloc(q->args, (size_t)cap * sizeof *a);
        if (!a) {
            q->oom = 1;
            return;
        }
        q->args = a;
        q->cap = cap;
    }
    hd_query_arg *a = &q->args[q->n];
    a->key = malloc(key_len + 1);
    a->value = value ? malloc(value_len + 1) : NULL;
    if (!a->key || (value && !a->value)) {
        free(a->key);
        free(a->value);
        q->oom = 1;
        return;
    }
    memcpy(a->key, key, key_len);
    a->key[key_len] = '\0';
    a->key_len = key_len;
    if (value) {
        memcpy(a->value, value, value_len);
        a->value[value_len] = '\0';
    }
    q->n++;
}

void hd_query_free(hd_query *q)
{
    for (int i = 0; i < q->n; i++) {
        free(q->args[i].key);
        free(q->args[i].value);
    }
    free(q->args);
    memset(q, 0, sizeof *q);
}

/* Which of the five parameters a decoded key is (the whole key, so that
   "m\0x" is not m), or -1. */
static int param_index(const hd_query_arg *a)
{
    static const char *const names[5] = {"m", "v", "e", "alpha", "N"};
    for (int k = 0; k < 15; k++) {
        const char *name = k < 5 ? names[k] : SI_NAMES[k - 5];
        if (a->key_len == strlen(name) && memcmp(a->key, name, a->key_len) == 0)
            return k;
    }
    return -1;
}

void hd_classify_query(const hd_query *q, int threads, struct cache_db *db, hd_reply *out,
                       hd_cache_state *state)
{
    const char *query[15] = {NULL};
    int seen[15] = {0};
    char text[4 * KEY_SHOWN];
    if (state)
        *state = HD_CACHE_NONE;
    if (q->oom) {
        hd_reply_error(out, 500, "out_of_memory", NULL, "out of memory for the query");
        return;
    }
    for (int i = 0; i < q->n; i++) {
        const hd_query_arg *a = &q->args[i];
        int k = param_index(a);
        if (a->key_len == 0 && !a->value) /* "&&" or a leading '&', as a trailing one */
            continue;
        if (a->key_len == 0) {
            fd_bad(out, "unknown_field", "query", "a query parameter without a name (\"=%s\")",
                   shown(a->value, strlen(a->value), text));
            return;
        }
        if (k < 0) {
            const char *key = shown(a->key, a->key_len, text);
            fd_bad(out, "unknown_field", key,
                   "unknown query parameter \"%s\"; /v1/classify accepts: m, v, e, alpha, N "
                   "(nondimensional) or E, rho, A, I or r, L, N, mass, v0, angle_deg, "
                   "imperfection (SI)",
                   key);
            return;
        }
        if (seen[k]++) {
            fd_bad(out, "duplicate_field", a->key, "query parameter %s is given twice", a->key);
            return;
        }
        /* Given without '=': a value that is not there (not a default). */
        query[k] = a->value ? a->value : "";
    }
    int si = 0, nd = -1;
    for (int k = 5; k < 15; k++)
        si |= query[k] != NULL;
    for (int k = 0; k < 4; k++)
        if (query[k] && nd < 0)
            nd = k;
    if (!si) {
        hd_classify(query, threads, db, out, state);
        return;
    }
    if (nd >= 0) {
        static const char *const names[4] = {"m", "v", "e", "alpha"};
        fd_bad(out, "invalid_value", names[nd],
               "give the point nondimensional (m, v, e, alpha, N) or in SI (E, rho, A, I or r, "
               "L, N, mass, v0, angle_deg, imperfection), not both");
        return;
    }
    verdict vd = verdict_start();
    out->http_status = 500;
    out->body = NULL;
    if (read_point_si(query, &vd, out) < 0)
        return;
    classify_point(&vd, threads, db, out, state);
}
