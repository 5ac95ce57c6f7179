/*
 * sweep_handler.c - POST /v1/sweep and `colimpact sweep`: strict parsing of
 * a sweep request, the core's parallel sweep, the answer as JSON, CSV or
 * a picture (svg_sweep.c).
 */
#include "sweep_handler.h"

#include "clock.h"
#include "fields.h"
#include "jsonw.h"
#include "svg_sweep.h"
#include "colimpact/design.h"
#include "colimpact/sweep.h"
#include "note.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const sweep_keys[] = {"vary",   "values",   "fixed", "model", "options",
                                         "format", "physical", "async", NULL};
static const char *const range_keys[] = {"from", "to", "points", "log", NULL};

/* The varied quantity: m, v (nondimensional, with fixed) or mass, v0 (SI,
   with physical). */
enum { VARY_M, VARY_V, VARY_MASS, VARY_V0 };
static const char *vary_name(int i)
{
    static const char *const names[] = {"m", "v", "mass", "v0"};
    return names[i];
}
static const char *model_name(int i)
{
    return ci_model_name((ci_model)i);
}

/* values: an array of numbers, or {from, to, points, log (default true)}.
 *vals is malloc'd (caller frees). */
static int parse_values(const cJSON *root, double **vals, int *n, hd_reply *err)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(root, "values");
    *vals = NULL;
    *n = 0;
    if (!v)
        return fd_bad(err, "missing_field", "values", "values is required");
    if (cJSON_IsArray(v)) {
        int count = cJSON_GetArraySize(v);
        if (count < 1 || count > CI_SWEEP_MAX)
            return fd_bad(err, "invalid_value", "values", "values takes 1 to %d numbers, not %d",
                          CI_SWEEP_MAX, count);
        double *x = malloc((size_t)count * sizeof *x);
        if (!x)
            return fd_bad(err, "invalid_value", "values", "out of memory");
        int i = 0;
        for (const cJSON *c = v->child; c; c = c->next, i++) {
            if (!cJSON_IsNumber(c) || !isfinite(c->valuedouble)) {
                char f[FIELD_LEN];
                snprintf(f, sizeof f, "values[%d]", i);
                free(x);
                return fd_bad(err, "invalid_type", f, "%s must be a finite number", f);
            }
            x[i] = c->valuedouble;
        }
        *vals = x;
        *n = count;
        return 0;
    }
    if (!cJSON_IsObject(v))
        return fd_bad(err, "invalid_type", "values",
                      "values must be an array of numbers or {from, to, points, log}, not %s",
                      fd_type_name(v));
    double from = 0, to = 0;
    int points = 0, logsp = 1;
    if (fd_check_keys(v, "values", range_keys, err) < 0 ||
        fd_get_number(v, "values", "from", 1, &from, err) < 0 ||
        fd_get_number(v, "values", "to", 1, &to, err) < 0 ||
        fd_get_int(v, "values", "points", &points, err) < 0 ||
        fd_get_bool(v, "values", "log", &logsp, err) < 0)
        return -1;
    if (points < 2 || points > CI_SWEEP_MAX)
        return fd_bad(err, "invalid_value", "values.points", "values.points must be in [2, %d]",
                      CI_SWEEP_MAX);
    if (logsp && !(from > 0 && to > 0))
        return fd_bad(err, "invalid_value", "values.from", "a log sweep needs from > 0 and to > 0");
    double *x = malloc((size_t)points * sizeof *x);
    if (!x)
        return fd_bad(err, "invalid_value", "values", "out of memory");
    for (int i = 0; i < points; i++) {
        double t = (double)i / (points - 1);
        x[i] = logsp ? exp(log(from) + t * (log(to) - log(from))) : from + t * (to - from);
    }
    x[points - 1] = to; /* exactly the end asked for */
    *vals = x;
    *n = points;
    return 0;
}

/* The options no point of this sweep reads (each is solved to its C_R
   moment, history 0; auto chooses its own mesh), refused rather than
   ignored: a 400 naming the option. */
static int refuse_unused(const cJSON *options, ci_model model, ci_integrator integ, hd_reply *err)
{
    static const fd_unused always[] = {
        {"history", "is not used by sweeps: a point has no history (each is solved to its C_R "
                    "moment only)"},
        {"tau_end", "is not used by sweeps: each point is solved to its C_R moment only (a later "
                    "end would add work, not answers)"},
    };
    static const fd_unused fe_mesh[] = {
        {"fe_elements", "is not used by this sweep: only model fe takes a mesh (auto chooses its "
                        "own from options.tolerance; the other models have no elements)"},
    };
    static const fd_unused fe_only[] = {
        {"fe_geometric", "is not used by this sweep: only finite elements read it (model fe, or "
                         "auto, which may choose them)"},
        {"fe_scene", "is not used by this sweep: only finite elements read it (model fe, or "
                     "auto, which may choose them)"},
        {"fe_scaled_inertia", "is not used by this sweep: only finite elements read it (model "
                              "fe, or auto, which may choose them)"},
    };
    static const fd_unused fe_model[] = {
        {"integrator", "is not used by the finite element model (central differences at its "
                       "own stable step)"},
        {"step", "is not used by the finite element model (central differences at its own "
                 "stable step)"},
        {"allow_unstable", "is not used by the finite element model (its step is always "
                           "stable)"},
        {"damping", "is not used by the finite element model (it has no damping)"},
    };
    static const fd_unused linear[] = {
        {"integrator", "is not used by the linear model (a closed-form or modal solution)"},
        {"step", "is not used by the linear model (a closed-form or modal solution)"},
        {"tolerance", "is not used by the linear model (a closed-form or modal solution)"},
        {"allow_unstable", "is not used by the linear model (a closed-form or modal solution)"},
        {"damping", "is not used by the linear model (it has no damping)"},
    };
    static const fd_unused adaptive[] = {
        {"step", "is not used by the adaptive integrator (it chooses its steps from "
                 "options.tolerance); give integrator rk4, explicit or paper for a fixed step"},
        {"allow_unstable", "is not used by the adaptive integrator (it has no fixed step to "
                           "force past a stability limit)"},
    };
#define N_OF(a) ((int)(sizeof(a) / sizeof((a)[0])))
    if (fd_refuse_unused(options, "options", always, N_OF(always), err) < 0)
        return -1;
    if (model != CI_MODEL_FE &&
        fd_refuse_unused(options, "options", fe_mesh, N_OF(fe_mesh), err) < 0)
        return -1;
    if (model != CI_MODEL_AUTO && model != CI_MODEL_FE &&
        fd_refuse_unused(options, "options", fe_only, N_OF(fe_only), err) < 0)
        return -1;
    if (model == CI_MODEL_FE)
        return fd_refuse_unused(options, "options", fe_model, N_OF(fe_model), err);
    if (model == CI_MODEL_LINEAR)
        return fd_refuse_unused(options, "options", linear, N_OF(linear), err);
    if (model == CI_MODEL_FIRST_ORDER && integ == CI_INT_ADAPTIVE)
        return fd_refuse_unused(options, "options", adaptive, N_OF(adaptive), err);
#undef N_OF
    return 0;
}

/* A computed sweep, for its writers. */
typedef struct {
    ci_model model;
    ci_vary vary;
    const ci_params *base;
    const ci_sweep_point *pts;
    int n, threads;
    double ms;               /* compute time */
    const double *si;        /* physical input: the varied quantity in SI per point, else NULL */
    const char *si_key;      /* its member: "mass_kg" or "v0_ms" */
    const ci_physical *phys; /* physical input: the column, else NULL */
    double load_N;           /* physical input: newtons per unit of P_E */
    int log_spaced;          /* the values are log-spaced (the picture's axis) */
} sweep_answer;

static void sweep_json(jwriter *w, const sweep_answer *a)
{
    ci_model model = a->model;
    ci_vary vary = a->vary;
    const ci_params *base = a->base;
    const ci_sweep_point *pts = a->pts;
    int n = a->n;
    long solves = 0, steps = 0;
    jw_obj(w, NULL);
    jw_str(w, "vary", a->si ? (vary == CI_VARY_M ? "mass" : "v0") : (vary == CI_VARY_M ? "m" : "v"),
           8);
    jw_str(w, "model", ci_model_name(model), 32);
    jw_obj(w, "fixed");
    if (vary != CI_VARY_M)
        jw_num(w, "m", base->m);
    if (vary != CI_VARY_V)
        jw_num(w, "v", base->v);
    jw_num(w, "e", base->e);
    jw_num(w, "alpha", base->alpha);
    jw_long(w, "N", base->N);
    jw_num(w, "eps_E", base->eps_E);
    jw_end_obj(w);
    jw_arr(w, "points");
    for (int i = 0; i < n; i++) {
        jw_obj(w, NULL);
        if (a->si)
            jw_num(w, a->si_key, a->si[i]);
        jw_num(w, "m", pts[i].m);
        jw_num(w, "v", pts[i].v);
        solves++;
        if (pts[i].status != CI_OK) {
            /* the error object a solve of this point answers */
            hd_core_error e;
            hd_core_error_of(pts[i].status, &pts[i].error, &e);
            jw_obj(w, "error");
            jw_str(w, "code", e.code, 64);
            jw_str(w, "message", e.message, sizeof e.message);
            jw_str_or_null(w, "field", e.field, sizeof e.field);
            jw_end_obj(w);
            jw_end_obj(w);
            continue;
        }
        steps += pts[i].steps;
        jw_num(w, "cr", pts[i].cr);
        jw_num(w, "cr_raw", pts[i].cr_raw);
        jw_str(w, "region", ci_region_name(pts[i].region), 16);
        jw_num(w, "peak_load", pts[i].peak_load_primary);
        jw_num(w, "linear_peak_load", pts[i].linear_peak_load);
        jw_str(w, "model", ci_model_name(pts[i].model), 16);
        jw_end_obj(w);
    }
    jw_end_arr(w);
    jw_obj(w, "cost");
    jw_long(w, "solves", solves);
    jw_long(w, "steps", steps);
    jw_long(w, "threads", a->threads);
    jw_num(w, "compute_ms", a->ms);
    jw_end_obj(w);
    jw_bool(w, "cached", 0);
    jw_obj(w, "versions");
    jw_str(w, "service", CI_VERSION, 32);
    jw_str(w, "linear", CI_MODEL_VERSION_LINEAR, 32);
    jw_str(w, "first_order", CI_MODEL_VERSION_FO, 32);
    jw_end_obj(w);
    jw_end_obj(w);
}

/* The points as a CSV table: the JSON point members as columns, empty
   cells where a point has none (a point the model cannot answer has only
   m, v and the error code). */
static void sweep_csv(strbuf *b, const ci_sweep_point *pts, int n)
{
    sb_puts(b, "m,v,cr,cr_raw,region,peak_load,linear_peak_load,model,error\n");
    for (int i = 0; i < n; i++) {
        const ci_sweep_point *p = &pts[i];
        sb_number(b, p->m);
        sb_putc(b, ',');
        sb_number(b, p->v);
        if (p->status != CI_OK) {
            hd_core_error e;
            hd_core_error_of(p->status, &p->error, &e);
            sb_puts(b, ",,,,,,,");
            sb_puts(b, e.code);
            sb_putc(b, '\n');
            continue;
        }
        sb_putc(b, ',');
        sb_number(b, p->cr);
        sb_putc(b, ',');
        sb_number(b, p->cr_raw);
        sb_putc(b, ',');
        sb_puts(b, ci_region_name(p->region));
        sb_putc(b, ',');
        sb_number(b, p->peak_load_primary);
        sb_putc(b, ',');
        sb_number(b, p->linear_peak_load);
        sb_putc(b, ',');
        sb_puts(b, ci_model_name(p->model));
        sb_puts(b, ",\n");
    }
}

/* The picture of a sweep (svg_sweep.h). */
static char *sweep_svg(const sweep_answer *a)
{
    const svg_sweep_in in = {.model = a->model,
                             .vary = a->vary,
                             .base = a->base,
                             .pts = a->pts,
                             .n = a->n,
                             .si = a->si,
                             .phys = a->phys,
                             .load_N = a->load_N,
                             .log_spaced = a->log_spaced};
    return svg_sweep(&in);
}

static char *sweep_response(const sweep_answer *a, int format)
{
    strbuf b = STRBUF_INIT;
    jwriter w;
    if (format == HD_FORMAT_SVG)
        return sweep_svg(a);
    sb_reserve(&b, 512 + (size_t)a->n * 200);
    if (format == HD_FORMAT_CSV) {
        sweep_csv(&b, a->pts, a->n);
    } else {
        jw_init(&w, &b);
        sweep_json(&w, a);
    }
    return sb_finish(&b);
}

static const char *format_name(int i)
{
    return i == HD_FORMAT_CSV ? "csv" : i == HD_FORMAT_SVG ? "svg" : "json";
}

/* The answer's format: the request's, else the transport's (Accept).  A
   transport of JSON lines only refuses the others (400 naming format). */
static int choose_format(int has_format, hd_accept accept, int *format, hd_reply *out)
{
    if (!has_format)
        *format = accept == HD_ACCEPT_CSV   ? HD_FORMAT_CSV
                  : accept == HD_ACCEPT_SVG ? HD_FORMAT_SVG
                                            : HD_FORMAT_JSON;
    if (*format != HD_FORMAT_JSON && accept == HD_ACCEPT_JSON_ONLY)
        return fd_bad(out, "invalid_value", "format",
                      "format \"%s\" is not available here: every answer is a JSON line",
                      format_name(*format));
    return 0;
}

/* The values are log-spaced: asked as a range with log (the default), or
   given as 3 or more positive values in a constant ratio other than 1. */
static int log_spaced(const cJSON *root, const double *x, int n)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(root, "values");
    if (cJSON_IsObject(v)) {
        const cJSON *lg = cJSON_GetObjectItemCaseSensitive(v, "log");
        return !lg || cJSON_IsTrue(lg);
    }
    if (n < 3 || !(x[0] > 0.0) || !(x[1] > 0.0) || x[1] == x[0])
        return 0;
    const double q = log(x[1] / x[0]);
    for (int i = 2; i < n; i++)
        if (!(x[i] > 0.0) || fabs(log(x[i] / x[i - 1]) - q) > 1e-6 * fabs(q))
            return 0;
    return 1;
}

/* SI input: the varied quantity's SI values, the column and its scales. */
typedef struct {
    double *si; /* malloc'd, the caller's to free */
    ci_physical ph;
    ci_scales sc;
} si_line;

/* physical (SI, without the varied quantity) and values in SI: the base
   point and the values nondimensional, *si the SI values (both the
   caller's to free).  -1 with out set. */
static int read_points_si(const cJSON *root, int vary, ci_params *base, double **vals,
                          si_line *line, int *n, hd_reply *out)
{
    const cJSON *physical = NULL;
    ci_physical *ph = &line->ph;
    ci_scales *sc = &line->sc;
    double **si = &line->si;
    ci_vary free;
    double per = 1.0;
    const char *other = vary == VARY_V0 ? "mass" : "v0";
    if (cJSON_GetObjectItemCaseSensitive(root, "fixed"))
        return fd_bad(out, "invalid_value", "fixed",
                      "a sweep along %s takes physical (SI), not fixed: give the column in "
                      "physical without %s",
                      vary_name(vary), vary_name(vary));
    if (fd_get_object(root, "", "physical", &physical, out) <= 0) {
        if (!out->body)
            fd_bad(out, "missing_field", "physical",
                   "physical (the column in SI, without %s) is required", vary_name(vary));
        return -1;
    }
    if (hd_parse_physical(physical, 1, ph, &free, out) < 0)
        return -1;
    if ((free == CI_VARY_V) != (vary == VARY_V0)) {
        char field[32];
        snprintf(field, sizeof field, "physical.%s", vary_name(vary));
        return fd_bad(out, "invalid_value", field,
                      "%s is given by values in a sweep along %s; give physical.%s instead", field,
                      vary_name(vary), other);
    }
    ci_error cerr;
    memset(&cerr, 0, sizeof cerr);
    ci_status st = ci_physical_line(ph, free, base, sc, &per, &cerr);
    if (st != CI_OK) {
        hd_reply_core_error(out, st, &cerr);
        return -1;
    }
    if (parse_values(root, si, n, out) < 0)
        return -1;
    if (!(*vals = malloc((size_t)*n * sizeof **vals))) {
        hd_reply_error(out, 500, "out_of_memory", NULL, "out of memory");
        return -1;
    }
    for (int i = 0; i < *n; i++)
        (*vals)[i] = (*si)[i] * per;
    if (vary == VARY_MASS)
        base->m = (*vals)[0];
    else
        base->v = (*vals)[0];
    memset(&cerr, 0, sizeof cerr);
    if ((st = ci_params_check(base, &cerr)) != CI_OK) {
        /* the nondimensional limit of a value, named as the request gives it */
        if (strcmp(cerr.field, vary == VARY_MASS ? "params.m" : "params.v") == 0)
            snprintf(cerr.field, sizeof cerr.field, "values");
        hd_reply_core_error(out, st, &cerr);
        return -1;
    }
    return 0;
}

/* fixed and values: the base point (the first value in place of the varied
   parameter), checked; *vals is the caller's to free.  -1 with out set. */
static int read_points(const cJSON *root, int vary, ci_params *base, double **vals, int *n,
                       hd_reply *out)
{
    const cJSON *fixed = NULL;
    if (fd_get_object(root, "", "fixed", &fixed, out) <= 0) {
        if (!out->body)
            fd_bad(out, "missing_field", "fixed", "fixed (the other parameters) is required");
        return -1;
    }
    if (cJSON_GetObjectItemCaseSensitive(root, "physical"))
        return fd_bad(out, "invalid_value", "physical",
                      "a sweep along %s takes fixed (nondimensional); for physical input vary "
                      "mass or v0",
                      vary_name(vary));
    if (cJSON_GetObjectItemCaseSensitive(fixed, vary_name(vary))) {
        char field[16];
        snprintf(field, sizeof field, "fixed.%s", vary_name(vary));
        fd_bad(out, "invalid_value", field, "%s is not used by a sweep along %s: values give %s",
               field, vary_name(vary), vary_name(vary));
        return -1;
    }
    if (hd_parse_params(fixed, "fixed", vary_name(vary), base, out) < 0 ||
        parse_values(root, vals, n, out) < 0)
        return -1;
    if (vary == CI_VARY_M)
        base->m = (*vals)[0];
    else
        base->v = (*vals)[0];
    ci_error cerr;
    memset(&cerr, 0, sizeof cerr);
    ci_status st = ci_params_check(base, &cerr);
    if (st != CI_OK) {
        /* name the fixed member, not params.* */
        char f[sizeof cerr.field];
        snprintf(f, sizeof f, "%s", cerr.field);
        if (strncmp(f, "params.", 7) == 0)
            snprintf(cerr.field, sizeof cerr.field, "%s.%s",
                     strcmp(f + 7, vary_name(vary)) == 0 ? "values" : "fixed", f + 7);
        if (strncmp(cerr.field, "values.", 7) == 0)
            snprintf(cerr.field, sizeof cerr.field, "values[0]");
        hd_reply_core_error(out, st, &cerr);
        return -1;
    }
    return 0;
}

/* The sweep's solve options: what its model can use, parsed.  -1 with out
   set. */
static int read_options(const cJSON *options, int vary, int model, const ci_params *base,
                        ci_options *opt, hd_reply *out)
{
    static const fd_unused ratios[] = {
        {"zeta_u", "is not used by sweeps: a damping ratio stands for c_u = 2 zeta_u v sqrt(m), "
                   "which changes from point to point; give the coefficients c_u, c_f"},
        {"zeta_f", "is not used by sweeps along v: a damping ratio stands for c_f = zeta_f v, "
                   "which changes from point to point; give the coefficients c_u, c_f"},
    };
    /* along m, c_f = zeta_f v stays what it was: only zeta_u must go */
    const cJSON *damping = cJSON_GetObjectItemCaseSensitive(options, "damping");
    if (fd_refuse_unused(damping, "options.damping", ratios, vary == CI_VARY_M ? 1 : 2, out) < 0 ||
        hd_parse_options(options, base, (ci_model)model, opt, out) < 0 ||
        refuse_unused(options, (ci_model)model, opt->integrator, out) < 0)
        return -1;
    return 0;
}

void hd_sweep_as(const char *json, size_t len, int threads, hd_accept accept, hd_reply *out)
{
    cJSON *root = NULL;
    const cJSON *options = NULL;
    double *vals = NULL;
    si_line line;
    int n = 0, vary = 0, model = CI_MODEL_AUTO, format = HD_FORMAT_JSON, has_format;
    int async = 0; /* the transport's (a job): checked here, not used */
    ci_params base;
    ci_options opt;
    ci_sweep_point *pts = NULL;
    ci_error cerr;

    out->http_status = 500;
    out->body = NULL;
    out->content_type = NULL;
    memset(&cerr, 0, sizeof cerr);
    memset(&line, 0, sizeof line);
    if (hd_parse_request(json, len, sweep_keys, &root, out) < 0 ||
        fd_get_choice(root, "", "vary", 4, vary_name, &vary, out) < 0 ||
        fd_get_choice(root, "", "model", CI_MODEL_FE + 1, model_name, &model, out) < 0 ||
        fd_get_object(root, "", "options", &options, out) < 0 ||
        fd_get_bool(root, "", "async", &async, out) < 0 ||
        (has_format =
             fd_get_choice(root, "", "format", HD_FORMAT_SVG + 1, format_name, &format, out)) < 0 ||
        choose_format(has_format, accept, &format, out) < 0)
        goto done;
    if (!cJSON_GetObjectItemCaseSensitive(root, "vary")) {
        fd_bad(out, "missing_field", "vary",
               "vary (\"m\" or \"v\"; \"mass\" or \"v0\" with physical) is required");
        goto done;
    }
    const ci_vary along = vary == VARY_M || vary == VARY_MASS ? CI_VARY_M : CI_VARY_V;
    if ((vary >= VARY_MASS ? read_points_si(root, vary, &base, &vals, &line, &n, out)
                           : read_points(root, vary, &base, &vals, &n, out)) < 0 ||
        read_options(options, along, model, &base, &opt, out) < 0)
        goto done;
    if (model == CI_MODEL_FE && !(base.eps_E > 0.0)) {
        fd_bad(out, "missing_field", "fixed.eps_E",
               "model fe needs fixed.eps_E (the Euler strain: it sets the column's slenderness "
               "and axial wave speed), or physical input");
        goto done;
    }
    const ci_sweep_req rq = {(ci_model)model, &base, &opt, along, vals, n, threads};
    ci_work work;
    ci_sweep_estimate(&rq, &work);
    if (hd_budget_admit(&opt, &work, out) < 0)
        goto done;
    pts = malloc((size_t)n * sizeof *pts);
    if (!pts) {
        hd_reply_error(out, 500, "out_of_memory", NULL, "out of memory");
        goto done;
    }
    double t0 = clock_ms();
    ci_status st = ci_sweep(&rq, pts, &cerr);
    double ms = clock_ms() - t0;
    if (st != CI_OK) {
        hd_reply_core_error(out, st, &cerr);
        goto done;
    }
    for (int i = 0; i < n; i++) /* every point was solved, answered or not */
        hd_note_solves(pts[i].model, 1);
    sweep_answer a = {.model = (ci_model)model,
                      .vary = along,
                      .base = &base,
                      .pts = pts,
                      .n = n,
                      .threads = threads,
                      .ms = ms,
                      .si = line.si,
                      .si_key = vary == VARY_MASS ? "mass_kg" : "v0_ms",
                      .phys = line.si ? &line.ph : NULL,
                      .load_N = line.sc.load_N,
                      .log_spaced = log_spaced(root, vals, n)};
    out->body = sweep_response(&a, format);
    if (out->body) {
        out->http_status = 200;
        out->content_type = format == HD_FORMAT_CSV   ? HD_CSV_TYPE
                            : format == HD_FORMAT_SVG ? HD_SVG_TYPE
                                                      : NULL;
    } else
        hd_reply_error(out, 500, "out_of_memory", NULL, "the response could not be allocated");
done:
    free(pts);
    free(vals);
    free(line.si);
    cJSON_Delete(root);
}

void hd_sweep(const char *json, size_t len, int threads, hd_reply *out)
{
    hd_sweep_as(json, len, threads, HD_ACCEPT_JSON, out);
}
