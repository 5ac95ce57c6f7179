/*
 * regions_handler.c - POST /v1/regions and `colimpact regions`: the region
 * map request parsed, looked up in the cache, computed by the core and
 * written as JSON (the interaction curves) or SVG (the map).
 */
#include "regions_handler.h"

#include "cache.h"
#include "clock.h"
#include "fields.h"
#include "note.h"
#include "request.h"
#include "jsonw.h"
#include "colimpact/regions.h"
#include "svg.h"
#include "colimpact/sweep.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int hd_threads(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : n > CI_THREADS_MAX ? CI_THREADS_MAX : (int)n;
}

static const char *const regions_keys[] = {
    "e",      "alpha",   "N",        "m_range",    "v_range",  "grid",  "tol_m",
    "format", "options", "physical", "mass_range", "v0_range", "async", NULL};

/* A map given in SI: m per kg of mass and v per m/s of impact speed. */
typedef struct {
    int on;
    double m_per_kg, v_per_ms, eps_E;
} si_plane;

/* physical (without mass and v0) instead of e, alpha, N, m_range,
   v_range: the column's plane, its box from mass_range and v0_range (SI;
   default the nondimensional default box).  0, or -1 with err set. */
static int get_physical_plane(const cJSON *root, const cJSON *physical, ci_regions_req *rq,
                              si_plane *si, hd_reply *err)
{
    static const char *const nd[] = {"e", "alpha", "N", "m_range", "v_range"};
    if (fd_refuse_present(root, nd, 5,
                          "give the map nondimensional (e, alpha, N, m_range, v_range) or in SI "
                          "(physical, mass_range, v0_range), not both",
                          err) < 0)
        return -1;
    ci_physical ph;
    if (hd_parse_physical(physical, HD_PHYSICAL_PLANE, &ph, NULL, err) < 0)
        return -1;
    ph.mass = 1.0; /* m and v are proportional to them */
    ph.v0 = 1.0;
    ci_params unit;
    ci_scales sc;
    ci_error cerr;
    memset(&cerr, 0, sizeof cerr);
    ci_status st = ci_physical_to_params(&ph, &unit, &sc, &cerr);
    if (st != CI_OK) {
        hd_reply_core_error(err, st, &cerr);
        return -1;
    }
    *si = (si_plane){1, unit.m, unit.v, unit.eps_E};
    rq->e = unit.e;
    rq->alpha = unit.alpha;
    rq->N = unit.N;
    double lo, hi;
    int got = fd_get_range(root, "mass_range", &lo, &hi, err);
    if (got < 0)
        return -1;
    if (got)
        rq->m_lo = lo * si->m_per_kg, rq->m_hi = hi * si->m_per_kg;
    if ((got = fd_get_range(root, "v0_range", &lo, &hi, err)) < 0)
        return -1;
    if (got)
        rq->v_lo = lo * si->v_per_ms, rq->v_hi = hi * si->v_per_ms;
    return 0;
}

static const char *format_name(int i)
{
    return i == 0 ? "json" : "svg";
}

static int get_grid(const cJSON *root, int *gm, int *gv, hd_reply *err)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(root, "grid");
    if (!v)
        return 0;
    if (!cJSON_IsArray(v) || cJSON_GetArraySize(v) != 2 || !cJSON_IsNumber(v->child) ||
        !cJSON_IsNumber(v->child->next))
        return fd_bad(err, "invalid_type", "grid", "grid must be [nodes in m, nodes in v]");
    double a = v->child->valuedouble, b = v->child->next->valuedouble;
    if (a != floor(a) || b != floor(b) || a < CI_REGIONS_GRID_MIN || b < CI_REGIONS_GRID_MIN ||
        a > CI_REGIONS_GRID_MAX || b > CI_REGIONS_GRID_MAX)
        return fd_bad(err, "invalid_value", "grid", "grid nodes must be integers in [%d, %d]",
                      CI_REGIONS_GRID_MIN, CI_REGIONS_GRID_MAX);
    *gm = (int)a;
    *gv = (int)b;
    return 1;
}

#define N_OF(a) ((int)(sizeof(a) / sizeof((a)[0])))

/* The solve options no solve of a map reads (first-order model only, each
   solve to its C_R moment, history 0), refused rather than ignored. */
static int refuse_unused(const cJSON *options, ci_integrator integ, hd_reply *err)
{
    static const fd_unused always[] = {
        {"history", "is not used by region maps: their solves have no history (each stops at "
                    "its C_R moment)"},
        {"tau_end", "is not used by region maps: each solve stops at its C_R moment (a later end "
                    "would add work, not answers)"},
        {"fe_elements", "is not used by region maps: they solve the first-order model only"},
        {"fe_geometric", "is not used by region maps: they solve the first-order model only"},
        {"fe_scene", "is not used by region maps: they solve the first-order model only"},
        {"fe_scaled_inertia", "is not used by region maps: they solve the first-order model only"},
    };
    static const fd_unused adaptive[] = {
        {"step", "is not used by the adaptive integrator (the region maps' default; it chooses "
                 "its steps from options.tolerance): give integrator rk4, explicit or paper for "
                 "a fixed step"},
        {"allow_unstable", "is not used by the adaptive integrator (the region maps' default): "
                           "it has no fixed step to force past a stability limit"},
    };
    if (fd_refuse_unused(options, "options", always, N_OF(always), err) < 0)
        return -1;
    if (integ == CI_INT_ADAPTIVE)
        return fd_refuse_unused(options, "options", adaptive, N_OF(adaptive), err);
    return 0;
}

/* The map's parameters against a solve's limits (ci_params_check) at both
   corners of the box, so that a refusal quotes the value as a solve's does
   (exactly), named as the request names it; and tol_m.  The core checks the
   same limits again (ci_regions_compute), for callers of the C API. */
static int check_values(const ci_regions_req *rq, hd_reply *out)
{
    static const char *const ranges[2][2] = {{"m_range[0]", "v_range[0]"},
                                             {"m_range[1]", "v_range[1]"}};
    const double corner[2][2] = {{rq->m_lo, rq->v_lo}, {rq->m_hi, rq->v_hi}};
    for (int k = 0; k < 2; k++) {
        ci_params p = {corner[k][0], corner[k][1], rq->e, rq->alpha, rq->N, 0.0};
        ci_error cerr;
        memset(&cerr, 0, sizeof cerr);
        ci_status st = ci_params_check(&p, &cerr);
        if (st == CI_OK)
            continue;
        hd_core_error_rename(&cerr, "params.m", "m_range", ranges[k][0]);
        hd_core_error_rename(&cerr, "params.v", "v_range", ranges[k][1]);
        hd_core_error_rename(&cerr, "params.e", "e", "e");
        hd_core_error_rename(&cerr, "params.alpha", "alpha", "alpha");
        hd_core_error_rename(&cerr, "params.N", "N", "N");
        hd_reply_core_error(out, st, &cerr);
        return -1;
    }
    if (rq->tol_m != 0.0 &&
        !(rq->tol_m >= CI_REGIONS_TOL_M_MIN && rq->tol_m <= CI_REGIONS_TOL_M_MAX)) {
        char b[CI_NUM_TEXT_LEN];
        return fd_bad(out, "invalid_request", "tol_m",
                      "tol_m = %s must be 0 (default) or in [%g, %g]", ci_num_text(rq->tol_m, b),
                      CI_REGIONS_TOL_M_MIN, CI_REGIONS_TOL_M_MAX);
    }
    return 0;
}

/* The canonical text of a validated regions request (the cache key). */
static char *regions_key(const ci_regions_req *rq, const si_plane *si, int svg)
{
    const ci_options *s = &rq->solve;
    strbuf b = STRBUF_INIT;
    jwriter w;
    jw_init(&w, &b);
    jw_obj(&w, NULL);
    jw_str(&w, "request", "regions", 16);
    jw_obj(&w, "versions");
    jw_str(&w, "service", CI_VERSION, 64);
    jw_str(&w, "first_order", CI_MODEL_VERSION_FO, 64);
    jw_str(&w, "linear", CI_MODEL_VERSION_LINEAR, 64);
    jw_end_obj(&w);
    jw_num(&w, "e", rq->e);
    jw_num(&w, "alpha", rq->alpha);
    jw_long(&w, "N", rq->N);
    jw_num(&w, "m_lo", rq->m_lo);
    jw_num(&w, "m_hi", rq->m_hi);
    jw_num(&w, "v_lo", rq->v_lo);
    jw_num(&w, "v_hi", rq->v_hi);
    jw_long(&w, "grid_m", rq->grid_m);
    jw_long(&w, "grid_v", rq->grid_v);
    jw_num(&w, "tol_m", rq->tol_m);
    jw_str(&w, "format", svg ? "svg" : "json", 8);
    if (si->on) { /* only then: the keys of other maps stay as they were */
        jw_num(&w, "m_per_kg", si->m_per_kg);
        jw_num(&w, "v_per_ms", si->v_per_ms);
        jw_num(&w, "eps_E", si->eps_E);
    }
    jw_obj(&w, "options");
    jw_str(&w, "integrator", ci_integrator_name(s->integrator), 32);
    jw_num(&w, "step", s->step);
    jw_num(&w, "tolerance", s->tolerance);
    jw_num(&w, "c_u", s->c_u);
    jw_num(&w, "c_f", s->c_f);
    jw_long(&w, "max_steps", s->max_steps);
    if (s->allow_unstable) /* only when set: the keys of other maps stay as they were */
        jw_bool(&w, "allow_unstable", 1);
    jw_end_obj(&w);
    jw_end_obj(&w);
    return sb_finish(&b);
}

/* A level's curves (kinds 1: each point flagged crossing or jump, a jump
   with C_R on both sides) or the Euler line's (kinds 0). */
static void put_curves(jwriter *w, const char *name, const ci_curve *c, int n, int kinds,
                       const si_plane *si)
{
    jw_arr(w, name);
    for (int k = 0; k < n; k++) {
        jw_arr(w, NULL);
        for (int i = 0; i < c[k].n; i++) {
            const ci_mv *p = &c[k].pts[i];
            jw_obj(w, NULL);
            jw_num(w, "m", p->m);
            jw_num(w, "v", p->v);
            if (si->on) {
                jw_num(w, "mass_kg", p->m / si->m_per_kg);
                jw_num(w, "v0_ms", p->v / si->v_per_ms);
            }
            if (kinds)
                jw_str(w, "kind", p->jump ? "jump" : "crossing", 16);
            if (kinds && p->jump) {
                jw_num(w, "cr_a", p->cr_a);
                jw_num(w, "cr_b", p->cr_b);
            }
            jw_end_obj(w);
        }
        jw_end_arr(w);
    }
    jw_end_arr(w);
}

static char *regions_json(const ci_regions_req *rq, const si_plane *si, const ci_regions *r,
                          int threads, double ms)
{
    strbuf b = STRBUF_INIT;
    jwriter w;
    double mr[2] = {rq->m_lo, rq->m_hi}, vr[2] = {rq->v_lo, rq->v_hi};
    jw_init(&w, &b);
    jw_obj(&w, NULL);
    jw_num(&w, "e", rq->e);
    jw_num(&w, "alpha", rq->alpha);
    jw_long(&w, "N", rq->N);
    jw_num_array(&w, "m_range", mr, 2, 1.0);
    jw_num_array(&w, "v_range", vr, 2, 1.0);
    if (si->on) {
        double kg[2] = {rq->m_lo / si->m_per_kg, rq->m_hi / si->m_per_kg};
        double ms_[2] = {rq->v_lo / si->v_per_ms, rq->v_hi / si->v_per_ms};
        jw_obj(&w, "physical_plane");
        jw_num(&w, "m_per_kg", si->m_per_kg);
        jw_num(&w, "v_per_ms", si->v_per_ms);
        jw_num(&w, "eps_E", si->eps_E);
        jw_num_array(&w, "mass_range", kg, 2, 1.0);
        jw_num_array(&w, "v0_range", ms_, 2, 1.0);
        jw_end_obj(&w);
    }
    put_curves(&w, "linear_transition", r->lt, r->n_lt, 1, si);
    put_curves(&w, "transition_collapse", r->tc, r->n_tc, 1, si);
    put_curves(&w, "euler", r->euler, r->n_euler, 0, si);
    jw_arr(&w, "jumps");
    for (int k = 0; k < r->n_jumps; k++) {
        jw_obj(&w, NULL);
        jw_num(&w, "m", r->jumps[k].m);
        jw_num(&w, "v", r->jumps[k].v);
        jw_num(&w, "level", r->jumps[k].level);
        jw_num(&w, "cr_a", r->jumps[k].cr_a);
        jw_num(&w, "cr_b", r->jumps[k].cr_b);
        jw_end_obj(&w);
    }
    jw_end_arr(&w);
    jw_arr(&w, "unresolved");
    for (int k = 0; k < r->n_unresolved; k++) {
        const ci_box *x = &r->unresolved[k];
        double bm[2] = {x->m_lo, x->m_hi}, bv[2] = {x->v_lo, x->v_hi};
        jw_obj(&w, NULL);
        jw_num(&w, "level", x->level);
        jw_num_array(&w, "m_range", bm, 2, 1.0);
        jw_num_array(&w, "v_range", bv, 2, 1.0);
        jw_end_obj(&w);
    }
    jw_end_arr(&w);
    jw_num(&w, "tol_m", r->tol_m);
    jw_num(&w, "tolerance", r->tolerance);
    jw_obj(&w, "grid");
    jw_long(&w, "m", r->grid_m);
    jw_long(&w, "v", r->grid_v);
    jw_end_obj(&w);
    jw_obj(&w, "diagnostics");
    jw_long(&w, "failed_nodes", r->failed_nodes);
    jw_long(&w, "skipped_cells", r->skipped_cells);
    jw_long(&w, "failed_edges", r->failed_edges);
    jw_long(&w, "euler_skipped", r->euler_skipped);
    jw_end_obj(&w);
    hd_put_analysis_tail(&w, r->solves, threads, ms);
    return sb_finish(&b);
}

/* Parse and validate a regions request into rq (and *svg). */
static int parse_regions(const char *json, size_t len, ci_regions_req *rq, si_plane *si, int *svg,
                         hd_reply *out)
{
    cJSON *root = NULL;
    const cJSON *options = NULL, *physical = NULL;
    int fmt = 0, rc = -1, has_physical = 0, async = 0; /* async: the transport's (a job) */
    ci_regions_req_default(rq);
    memset(si, 0, sizeof *si);
    if (hd_parse_request(json, len, regions_keys, &root, out) < 0 ||
        (has_physical = fd_get_object(root, "", "physical", &physical, out)) < 0)
        goto done;
    if (has_physical) {
        if (get_physical_plane(root, physical, rq, si, out) < 0)
            goto done;
    } else if (cJSON_GetObjectItemCaseSensitive(root, "mass_range") ||
               cJSON_GetObjectItemCaseSensitive(root, "v0_range")) {
        const char *f =
            cJSON_GetObjectItemCaseSensitive(root, "mass_range") ? "mass_range" : "v0_range";
        fd_bad(out, "invalid_value", f,
               "%s is the SI box of a map of a physical column: give physical too (or m_range "
               "and v_range, nondimensional)",
               f);
        goto done;
    } else if (fd_get_number(root, "", "e", 0, &rq->e, out) < 0 ||
               fd_get_number(root, "", "alpha", 0, &rq->alpha, out) < 0 ||
               fd_get_int(root, "", "N", &rq->N, out) < 0 ||
               fd_get_range(root, "m_range", &rq->m_lo, &rq->m_hi, out) < 0 ||
               fd_get_range(root, "v_range", &rq->v_lo, &rq->v_hi, out) < 0)
        goto done;
    if (get_grid(root, &rq->grid_m, &rq->grid_v, out) < 0 ||
        fd_get_number(root, "", "tol_m", 0, &rq->tol_m, out) < 0 ||
        fd_get_choice(root, "", "format", 2, format_name, &fmt, out) < 0 ||
        fd_get_bool(root, "", "async", &async, out) < 0 ||
        fd_get_object(root, "", "options", &options, out) < 0)
        goto done;
    ci_params p0 = {rq->m_lo, rq->v_lo, rq->e, rq->alpha, rq->N, 0.0};
    ci_options own = rq->solve; /* the regions' defaults (adaptive, its tolerance) */
    static const fd_unused ratios[] = {
        {"zeta_u", "is not used by region maps: a damping ratio stands for c_u = 2 zeta_u v "
                   "sqrt(m), which changes over the map; give the coefficients c_u, c_f"},
        {"zeta_f", "is not used by region maps: a damping ratio stands for c_f = zeta_f v, "
                   "which changes over the map; give the coefficients c_u, c_f"},
    };
    if (fd_refuse_unused(cJSON_GetObjectItemCaseSensitive(options, "damping"), "options.damping",
                         ratios, 2, out) < 0 ||
        hd_parse_options(options, &p0, CI_MODEL_FIRST_ORDER, &rq->solve, out) < 0)
        goto done;
    if (!options || !cJSON_GetObjectItemCaseSensitive(options, "integrator"))
        rq->solve.integrator = own.integrator;
    if (!options || !cJSON_GetObjectItemCaseSensitive(options, "tolerance"))
        rq->solve.tolerance = own.tolerance; /* 0: the integrator's region default */
    if (refuse_unused(options, rq->solve.integrator, out) < 0 || check_values(rq, out) < 0)
        goto done;
    *svg = fmt == 1;
    rc = 0;
done:
    cJSON_Delete(root);
    return rc;
}

void hd_regions(const char *json, size_t len, int threads, struct cache_db *db, hd_reply *out,
                hd_cache_state *state, int *svg)
{
    ci_regions_req rq;
    si_plane si;
    ci_regions r;
    ci_error cerr;
    char *key = NULL;

    out->http_status = 500;
    out->body = NULL;
    *svg = 0;
    if (state)
        *state = HD_CACHE_NONE;
    if (parse_regions(json, len, &rq, &si, svg, out) < 0)
        return;
    rq.threads = threads;
    if (db && (key = regions_key(&rq, &si, *svg)) != NULL) {
        char *hit = NULL;
        size_t hit_len = 0;
        if (cache_get(db, key, &hit, &hit_len) == CACHE_OK) {
            free(key);
            hd_note_answer(hit, hit_len);
            out->body = *svg ? hit : hd_mark_cached(hit);
            out->http_status = 200;
            hd_note_cache_hit();
            if (state)
                *state = HD_CACHE_HIT;
            return;
        }
        if (state)
            *state = HD_CACHE_MISS;
    }
    ci_work work;
    ci_regions_estimate(&rq, &work);
    if (hd_budget_admit(&rq.solve, &work, out) < 0) {
        free(key);
        if (state)
            *state = HD_CACHE_NONE;
        return;
    }
    memset(&cerr, 0, sizeof cerr);
    double t0 = clock_ms();
    ci_status st = ci_regions_compute(&rq, &r, &cerr);
    double ms = clock_ms() - t0;
    if (st != CI_OK) {
        free(key);
        hd_reply_core_error(out, st, &cerr);
        return;
    }
    out->body = *svg ? svg_regions(&r, &rq) : regions_json(&rq, &si, &r, threads, ms);
    if (*svg) /* the JSON answer's tail notes its solves */
        hd_note_solves(CI_MODEL_FIRST_ORDER, r.solves);
    ci_regions_free(&r);
    if (!out->body) {
        free(key);
        hd_reply_error(out, 500, "out_of_memory", NULL, "the response could not be allocated");
        return;
    }
    out->http_status = 200;
    hd_cache_keep(db, key, out, state);
    free(key);
}
