/*
 * request.c - solve request: strict parsing, validation, canonical form.
 *
 * JSON checks (syntax, keys, types, integers) are done here; ranges of the
 * values are the core's (ci_params_check, ci_options_check,
 * ci_physical_to_params), so that the limits live in one place.  Two checks
 * stay here because the core cannot see them: damping ratios (the core gets
 * only the coefficients) and an explicit step of 0 (the core's "automatic").
 */
#include "fields.h"
#include "budget.h"
#include "request.h"
#include "jsonutil.h"
#include "jsonw.h"

#include <cjson/cJSON.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const top_keys[] = {"model", "params", "physical", "options", "format", NULL};
static const char *const params_keys[] = {"m", "v", "e", "alpha", "N", "eps_E", NULL};
static const char *const physical_keys[] = {
    "E", "rho", "A", "I", "r", "L", "N", "mass", "v0", "angle_deg", "imperfection", NULL};
static const char *const options_keys[] = {
    "history",   "integrator",        "step",        "tolerance",   "tau_end",
    "max_steps", "allow_unstable",    "damping",     "fe_elements", "fe_geometric",
    "fe_scene",  "fe_scaled_inertia", "max_seconds", NULL};
/* A solve's options: the core's, and what of the answer is written. */
static const char *const solve_options_keys[] = {
    "history",     "integrator",     "step",           "tolerance",
    "tau_end",     "max_steps",      "allow_unstable", "damping",
    "fe_elements", "fe_geometric",   "fe_scene",       "fe_scaled_inertia",
    "fields",      "history_series", "max_seconds",    NULL};
static const char *const damping_keys[] = {"c_u", "c_f", "zeta_u", "zeta_f", NULL};

static const char *model_name(int i)
{
    return ci_model_name((ci_model)i);
}
static const char *integrator_name(int i)
{
    return ci_integrator_name((ci_integrator)i);
}

int hd_parse_params(const cJSON *o, const char *path, const char *optional, ci_params *p,
                    hd_reply *err)
{
    int need_m = !optional || strcmp(optional, "m") != 0;
    int need_v = !optional || strcmp(optional, "v") != 0;
    p->e = 0;
    p->alpha = 0;
    p->N = 1;
    p->eps_E = 0;
    if (fd_check_keys(o, path, params_keys, err) < 0 ||
        fd_get_number(o, path, "m", need_m, &p->m, err) < 0 ||
        fd_get_number(o, path, "v", need_v, &p->v, err) < 0 ||
        fd_get_number(o, path, "e", 0, &p->e, err) < 0 ||
        fd_get_number(o, path, "alpha", 0, &p->alpha, err) < 0 ||
        fd_get_int(o, path, "N", &p->N, err) < 0 ||
        fd_get_number(o, path, "eps_E", 0, &p->eps_E, err) < 0)
        return -1;
    return 0;
}

int hd_parse_physical(const cJSON *o, int one_free, ci_physical *ph, ci_vary *free, hd_reply *err)
{
    static const char *const path = "physical";
    int has_I = 0, has_r = 0, has_mass = 0, has_v0 = 0;
    memset(ph, 0, sizeof *ph);
    ph->N = 1;
    if (fd_check_keys(o, path, physical_keys, err) < 0 ||
        fd_get_number(o, path, "E", 1, &ph->E, err) < 0 ||
        fd_get_number(o, path, "rho", 1, &ph->rho, err) < 0 ||
        fd_get_number(o, path, "A", 1, &ph->A, err) < 0 ||
        (has_I = fd_get_number(o, path, "I", 0, &ph->I, err)) < 0 ||
        (has_r = fd_get_number(o, path, "r", 0, &ph->r, err)) < 0 ||
        fd_get_number(o, path, "L", 1, &ph->L, err) < 0 ||
        fd_get_int(o, path, "N", &ph->N, err) < 0 ||
        (has_mass = fd_get_number(o, path, "mass", !one_free, &ph->mass, err)) < 0 ||
        (has_v0 = fd_get_number(o, path, "v0", !one_free, &ph->v0, err)) < 0 ||
        fd_get_number(o, path, "angle_deg", 0, &ph->angle_deg, err) < 0 ||
        fd_get_number(o, path, "imperfection", 0, &ph->imperfection, err) < 0)
        return -1;
    if (one_free == HD_PHYSICAL_PLANE && (has_mass || has_v0))
        return fd_bad(err, "invalid_value", has_mass ? "physical.mass" : "physical.v0",
                      "a region map in SI spans mass and v0: give mass_range and v0_range, not "
                      "physical.%s",
                      has_mass ? "mass" : "v0");
    if (one_free == 1 && has_mass == has_v0)
        return fd_bad(err, has_mass ? "invalid_value" : "missing_field",
                      has_mass ? "physical.v0" : "physical.mass",
                      "leave out exactly one of physical.v0 (then the allowable impact speed is "
                      "asked) and physical.mass (then the allowable mass)");
    if (free && one_free == 1)
        *free = !has_v0 ? CI_VARY_V : CI_VARY_M;
    if (has_I && has_r)
        return fd_bad(err, "invalid_value", "physical.I",
                      "give exactly one of physical.I (m^4) and physical.r (m), not both");
    if (!has_I && !has_r)
        return fd_bad(err, "missing_field", "physical.I",
                      "one of physical.I (second moment of area, m^4) and physical.r "
                      "(radius of gyration, m) is required");
    /* the core reads 0 as "not given": the one given must be positive */
    const char *field = has_I ? "physical.I" : "physical.r";
    double x = has_I ? ph->I : ph->r;
    char buf[CI_NUM_TEXT_LEN];
    if (!(x > 0.0))
        return fd_bad(err, "invalid_value", field, "%s = %s must be > 0", field,
                      ci_num_text(x, buf));
    return 0;
}

/* options.damping: either coefficients {c_u, c_f} or ratios {zeta_u, zeta_f}
   (c_u = 2 zeta_u v sqrt(m), c_f = zeta_f v); an omitted one is 0.
   *ratios is set to 1 when ratios were given. */
static int parse_damping(const cJSON *o, const ci_params *p, ci_options *opt, int *ratios,
                         hd_reply *err)
{
    static const char *const path = "options.damping";
    double zu = 0, zf = 0;
    int cu = 0, cf = 0, hu = 0, hf = 0;
    if (fd_check_keys(o, path, damping_keys, err) < 0 ||
        (cu = fd_get_number(o, path, "c_u", 0, &opt->c_u, err)) < 0 ||
        (cf = fd_get_number(o, path, "c_f", 0, &opt->c_f, err)) < 0 ||
        (hu = fd_get_number(o, path, "zeta_u", 0, &zu, err)) < 0 ||
        (hf = fd_get_number(o, path, "zeta_f", 0, &zf, err)) < 0)
        return -1;
    if ((cu || cf) && (hu || hf))
        return fd_bad(err, "invalid_value", path,
                      "give either coefficients (c_u, c_f) or ratios (zeta_u, zeta_f), not both");
    *ratios = hu || hf;
    if (!*ratios)
        return 0;
    if (!(zu >= 0))
        return fd_bad(err, "invalid_value", "options.damping.zeta_u", "zeta_u must be >= 0");
    if (!(zf >= 0))
        return fd_bad(err, "invalid_value", "options.damping.zeta_f", "zeta_f must be >= 0");
    opt->c_u = 2 * zu * p->v * sqrt(p->m);
    opt->c_f = zf * p->v;
    if (!isfinite(opt->c_u))
        return fd_bad(err, "invalid_value", "options.damping.zeta_u", "zeta_u is too large");
    if (!isfinite(opt->c_f))
        return fd_bad(err, "invalid_value", "options.damping.zeta_f", "zeta_f is too large");
    return 0;
}

static int parse_options(const cJSON *o, const char *const keys[], const ci_params *p,
                         ci_model model, ci_options *opt, int *ratios, hd_reply *err)
{
    static const char *const path = "options";
    const cJSON *damping = NULL;
    int integrator = (int)opt->integrator, max_steps = 0;
    int has_max = 0, has_step = 0, has_damping = 0, has_tol = 0, has_fe = 0;
    if (fd_check_keys(o, path, keys, err) < 0 ||
        fd_get_int(o, path, "history", &opt->history, err) < 0 ||
        fd_get_choice(o, path, "integrator", CI_INT_RK4 + 1, integrator_name, &integrator, err) <
            0 ||
        (has_step = fd_get_number(o, path, "step", 0, &opt->step, err)) < 0 ||
        (has_tol = fd_get_number(o, path, "tolerance", 0, &opt->tolerance, err)) < 0 ||
        fd_get_number(o, path, "tau_end", 0, &opt->tau_end, err) < 0 ||
        (has_max = fd_get_int(o, path, "max_steps", &max_steps, err)) < 0 ||
        fd_get_bool(o, path, "allow_unstable", &opt->allow_unstable, err) < 0 ||
        (has_fe = fd_get_int(o, path, "fe_elements", &opt->fe_elements, err)) < 0 ||
        fd_get_bool(o, path, "fe_geometric", &opt->fe_geometric, err) < 0 ||
        fd_get_int(o, path, "fe_scene", &opt->fe_scene, err) < 0 ||
        fd_get_bool(o, path, "fe_scaled_inertia", &opt->fe_scaled_inertia, err) < 0 ||
        fd_get_number(o, path, "max_seconds", 0, &opt->max_seconds, err) < 0 ||
        (has_damping = fd_get_object(o, path, "damping", &damping, err)) < 0)
        return -1;
    opt->integrator = (ci_integrator)integrator;
    /* For auto and fe the tolerance is the target on C_R (the model choice,
       the mesh); for first_order it steers the integrator. */
    if (has_tol && (model == CI_MODEL_AUTO || model == CI_MODEL_FE)) {
        opt->accuracy = opt->tolerance;
        opt->tolerance = CI_TOLERANCE_DEFAULT;
        if (!(opt->accuracy > 0)) { /* 0 would read as "not given": a range error */
            ci_error ce = {CI_EINVAL, "options.tolerance",
                           "options.tolerance (the target error on C_R) must be in [1e-08, 0.5]"};
            hd_reply_core_error(err, CI_EINVAL, &ce);
            return -1;
        }
        if (model == CI_MODEL_FE && !has_fe)
            opt->fe_elements = 0;
    }
    if (has_max)
        opt->max_steps = max_steps;
    if (has_step && !(opt->step > 0))
        return fd_bad(err, "invalid_value", "options.step",
                      "options.step must be > 0 (omit it for the automatic step)");
    if (has_damping && parse_damping(damping, p, opt, ratios, err) < 0)
        return -1;
    return 0;
}

/* A core validation failure of the options.  The core names the damping
   coefficients (options.damping.c_u, c_f); when the request gave ratios,
   name those instead. */
static void options_error(hd_reply *err, ci_status st, const ci_error *cerr, int ratios)
{
    ci_error e = *cerr;
    if (ratios && strcmp(cerr->field, "options.damping.c_u") == 0)
        strcpy(e.field, "options.damping.zeta_u");
    else if (ratios && strcmp(cerr->field, "options.damping.c_f") == 0)
        strcpy(e.field, "options.damping.zeta_f");
    hd_reply_core_error(err, st, &e);
}

static int parse_options_with(const cJSON *o, const char *const keys[], const ci_params *p,
                              ci_model model, ci_options *opt, hd_reply *err)
{
    int ratios = 0;
    ci_error cerr;
    ci_status st;
    memset(&cerr, 0, sizeof cerr);
    ci_options_default(opt);
    if (o && parse_options(o, keys, p, model, opt, &ratios, err) < 0)
        return -1;
    if ((st = ci_options_check(opt, &cerr)) != CI_OK) {
        options_error(err, st, &cerr, ratios);
        return -1;
    }
    return 0;
}

int hd_parse_options(const cJSON *o, const ci_params *p, ci_model model, ci_options *opt,
                     hd_reply *err)
{
    return parse_options_with(o, options_keys, p, model, opt, err);
}

/* options.fields or options.history_series: a non-empty array of distinct
   names among count, as a bit set. */
static int parse_name_list(const cJSON *o, const char *key, int count, const char *(*name)(int),
                           uint64_t *bits, hd_reply *err)
{
    const cJSON *a = o ? cJSON_GetObjectItemCaseSensitive(o, key) : NULL;
    char field[FIELD_LEN];
    int i = 0;
    if (!a)
        return 0;
    fd_join(field, "options", key);
    if (!cJSON_IsArray(a))
        return fd_bad(err, "invalid_type", field, "%s must be an array of names, not %s", field,
                      fd_type_name(a));
    if (!a->child)
        return fd_bad(err, "invalid_value", field, "%s must name at least one member", field);
    *bits = 0;
    for (const cJSON *x = a->child; x; x = x->next, i++) {
        int k = 0;
        if (!cJSON_IsString(x))
            return fd_bad(err, "invalid_type", field, "%s[%d] must be a string, not %s", field, i,
                          fd_type_name(x));
        while (k < count && strcmp(x->valuestring, name(k)) != 0)
            k++;
        if (k == count)
            return fd_bad(err, "invalid_value", field, "%s[%d] = \"%.*s\" is not a member%s", field,
                          i, KEY_SHOWN, x->valuestring,
                          count == HD_S_COUNT ? " (tau, u0, du0, f, P, P1, contact)"
                                              : " of the solve answer (see the API's fields)");
        if ((*bits >> k) & 1u)
            return fd_bad(err, "invalid_value", field, "%s[%d] = \"%s\" is named twice", field, i,
                          name(k));
        *bits |= UINT64_C(1) << k;
    }
    return 1;
}

static const char *field_name(int i)
{
    return hd_field_name((hd_field)i);
}
static const char *series_name(int i)
{
    return hd_series_name((hd_series)i);
}
static const char *format_name(int i)
{
    return i == HD_FORMAT_CSV ? "csv" : i == HD_FORMAT_SVG ? "svg" : "json";
}

/* The output part of a solve request (output.h). */
static int parse_output(const cJSON *root, const cJSON *options, hd_output *out, hd_reply *err)
{
    int format = HD_FORMAT_JSON, rc;
    uint64_t bits = 0;
    hd_output_default(out);
    if ((rc = fd_get_choice(root, "", "format", HD_FORMAT_SVG + 1, format_name, &format, err)) < 0)
        return -1;
    out->format_given = rc;
    out->format = (hd_format)format;
    if ((rc = parse_name_list(options, "fields", HD_F_COUNT, field_name, &bits, err)) < 0)
        return -1;
    if ((out->fields_given = rc) != 0)
        out->fields = bits | HD_FIELDS_ALWAYS;
    if ((rc = parse_name_list(options, "history_series", HD_S_COUNT, series_name, &bits, err)) < 0)
        return -1;
    if ((out->series_given = rc) != 0)
        out->series = (unsigned)bits;
    if (out->format == HD_FORMAT_CSV && out->fields_given)
        return fd_bad(err, "invalid_value", "options.fields",
                      "options.fields chooses the members of a JSON answer; a csv answer is the "
                      "history table (choose its columns with options.history_series)");
    if (out->format == HD_FORMAT_SVG && (out->fields_given || out->series_given))
        return fd_bad(err, "invalid_value",
                      out->fields_given ? "options.fields" : "options.history_series",
                      "an svg answer is the picture of the whole history: options.fields and "
                      "options.history_series choose parts of a JSON or csv answer");
    return 0;
}

static int parse_root(const cJSON *root, hd_solve_req *req, hd_reply *err)
{
    const cJSON *params = NULL, *physical = NULL, *options = NULL;
    int model = CI_MODEL_AUTO, has_params = 0, has_physical = 0;
    ci_error cerr;
    ci_status st;

    if (!cJSON_IsObject(root))
        return fd_bad(err, "invalid_type", "body", "the request must be a JSON object, not %s",
                      fd_type_name(root));
    if (fd_check_keys(root, "", top_keys, err) < 0 ||
        fd_get_choice(root, "", "model", CI_MODEL_FE + 1, model_name, &model, err) < 0 ||
        (has_params = fd_get_object(root, "", "params", &params, err)) < 0 ||
        (has_physical = fd_get_object(root, "", "physical", &physical, err)) < 0 ||
        fd_get_object(root, "", "options", &options, err) < 0)
        return -1;
    req->model = (ci_model)model;
    if (has_params && has_physical)
        return fd_bad(err, "invalid_value", "params",
                      "give exactly one of params (nondimensional) and physical (SI), not both");
    if (!has_params && !has_physical)
        return fd_bad(err, "missing_field", "params",
                      "one of params (nondimensional) and physical (SI) is required");

    memset(&cerr, 0, sizeof cerr);
    if (has_params) {
        if (hd_parse_params(params, "params", NULL, &req->params, err) < 0)
            return -1;
        if ((st = ci_params_check(&req->params, &cerr)) != CI_OK) {
            hd_reply_core_error(err, st, &cerr);
            return -1;
        }
    } else {
        req->physical = 1;
        if (hd_parse_physical(physical, 0, &req->phys, NULL, err) < 0)
            return -1;
        /* Checks the inputs and the derived parameters, naming the inputs. */
        st = ci_physical_to_params(&req->phys, &req->params, &req->scales, &cerr);
        if (st != CI_OK) {
            hd_reply_core_error(err, st, &cerr);
            return -1;
        }
    }

    if (parse_output(root, options, &req->output, err) < 0 ||
        parse_options_with(options, solve_options_keys, &req->params, req->model, &req->options,
                           err) < 0)
        return -1;
    return 0;
}

int hd_take_range(cJSON *obj, const char *path, const char *key, double *lo, double *hi,
                  hd_reply *err)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(obj, key);
    if (!cJSON_IsArray(v))
        return 0;
    char field[48];
    snprintf(field, sizeof field, "%s.%s", path, key);
    if (cJSON_GetArraySize(v) != 2 || !cJSON_IsNumber(v->child) || !cJSON_IsNumber(v->child->next))
        return fd_bad(err, "invalid_type", field,
                      "%s is a number or a range [min, max] of two numbers", field);
    if (!isfinite(v->child->valuedouble) || !isfinite(v->child->next->valuedouble) ||
        v->child->valuedouble > v->child->next->valuedouble)
        return fd_bad(err, "invalid_value", field, "%s = [min, max] needs finite min <= max",
                      field);
    *lo = v->child->valuedouble;
    *hi = v->child->next->valuedouble;
    if (!cJSON_ReplaceItemInObjectCaseSensitive(obj, key, cJSON_CreateNumber(*lo)))
        return fd_bad(err, "internal", field, "out of memory");
    return 1;
}

/* Ranges of e and alpha (params) or imperfection and angle_deg (physical). */
static int take_ranges(cJSON *root, hd_ranges *r, hd_reply *err)
{
    cJSON *params = cJSON_GetObjectItemCaseSensitive(root, "params");
    cJSON *physical = cJSON_GetObjectItemCaseSensitive(root, "physical");
    cJSON *o = cJSON_IsObject(params) ? params : cJSON_IsObject(physical) ? physical : NULL;
    if (!o || (cJSON_IsObject(params) && cJSON_IsObject(physical)))
        return 0; /* parse_root names what is wrong */
    const char *path = o == params ? "params" : "physical";
    const char *keys[2] = {o == params ? "e" : "imperfection", o == params ? "alpha" : "angle_deg"};
    for (int k = 0; k < 2; k++) {
        int rc = hd_take_range(o, path, keys[k], &r->lo[k], &r->hi[k], err);
        if (rc < 0)
            return -1;
        r->on[k] = rc;
    }
    return 0;
}

int hd_parse_request(const char *json, size_t len, const char *const keys[], cJSON **root,
                     hd_reply *err)
{
    if (hd_parse_json(json, len, root, err) < 0)
        return -1;
    if (!cJSON_IsObject(*root))
        return fd_bad(err, "invalid_type", "body", "the request must be a JSON object, not %s",
                      fd_type_name(*root));
    return fd_check_keys(*root, "", keys, err) < 0 ? -1 : 0;
}

int hd_parse_json(const char *json, size_t len, cJSON **root, hd_reply *err)
{
    const char *why = NULL, *end = NULL;
    size_t off = 0;

    *root = NULL;
    if (len > HD_MAX_BODY) {
        hd_reply_error(err, 413, "too_large", "body",
                       "the request body is larger than the limit of %u bytes (1 MiB)",
                       HD_MAX_BODY);
        return -1;
    }
    if (ju_check_syntax(json, len, &off, &why) != 0)
        return fd_bad(err, "bad_json", "body", "invalid JSON at byte %zu: %s", off, why);
    /* The text is known to be one value and whitespace: no NUL needed. */
    *root = cJSON_ParseWithLengthOpts(json, len, &end, 0);
    if (!*root)
        return fd_bad(err, "bad_json", "body", "invalid JSON at byte %zu",
                      end ? (size_t)(end - json) : (size_t)0);
    return 0;
}

int hd_parse_solve(const char *json, size_t len, hd_solve_req *req, hd_reply *err)
{
    cJSON *root;
    if (hd_parse_json(json, len, &root, err) < 0)
        return -1;
    memset(req, 0, sizeof *req);
    int rc = take_ranges(root, &req->ranges, err);
    if (rc == 0)
        rc = parse_root(root, req, err);
    cJSON_Delete(root);
    return rc;
}

/* ---- canonical form --------------------------------------------------------- */

void hd_put_physical(jwriter *w, const ci_physical *x)
{
    jw_obj(w, "physical");
    jw_num(w, "E", x->E);
    jw_num(w, "rho", x->rho);
    jw_num(w, "A", x->A);
    jw_num(w, "I", x->I);
    jw_num(w, "r", x->r);
    jw_num(w, "L", x->L);
    jw_long(w, "N", x->N);
    jw_num(w, "mass", x->mass);
    jw_num(w, "v0", x->v0);
    jw_num(w, "angle_deg", x->angle_deg);
    jw_num(w, "imperfection", x->imperfection);
    jw_end_obj(w);
}

/* The output choices, only when they differ from the default answer: the
   key of a request that gives none is what it was before they existed. */
static void put_output(jwriter *w, const hd_output *o)
{
    if (o->format == HD_FORMAT_JSON && !o->fields_given && !o->series_given)
        return;
    jw_obj(w, "output");
    jw_str(w, "format", format_name(o->format), 8);
    jw_arr(w, "fields");
    for (int f = 0; f < HD_F_COUNT; f++)
        if (o->fields_given && hd_want(o, (hd_field)f))
            jw_str(w, NULL, hd_field_name((hd_field)f), 64);
    jw_end_arr(w);
    jw_arr(w, "history_series");
    for (int k = 0; k < HD_S_COUNT; k++)
        if (o->series_given && hd_want_series(o, (hd_series)k))
            jw_str(w, NULL, hd_series_name((hd_series)k), 64);
    jw_end_arr(w);
    jw_end_obj(w);
}

char *hd_canonical_request(const hd_solve_req *req)
{
    const ci_params *p = &req->params;
    const ci_options *o = &req->options;
    strbuf b = STRBUF_INIT;
    jwriter w;

    jw_init(&w, &b);
    jw_obj(&w, NULL);
    jw_obj(&w, "versions");
    jw_str(&w, "service", CI_VERSION, 64);
    jw_str(&w, "linear", CI_MODEL_VERSION_LINEAR, 64);
    jw_str(&w, "fe", CI_MODEL_VERSION_FE, 64);
    jw_str(&w, "first_order", CI_MODEL_VERSION_FO, 64);
    jw_str(&w, "answer", HD_ANSWER_VERSION, 64);
    jw_end_obj(&w);
    jw_str(&w, "model", ci_model_name(req->model), 64);
    jw_obj(&w, "params");
    jw_num(&w, "m", p->m);
    jw_num(&w, "v", p->v);
    jw_num(&w, "e", p->e);
    jw_num(&w, "alpha", p->alpha);
    jw_long(&w, "N", p->N);
    jw_num(&w, "eps_E", p->eps_E);
    jw_end_obj(&w);
    jw_obj(&w, "options");
    jw_str(&w, "integrator", ci_integrator_name(o->integrator), 64);
    jw_num(&w, "step", o->step);
    jw_num(&w, "tolerance", o->tolerance);
    jw_num(&w, "tau_end", o->tau_end);
    jw_long(&w, "history", o->history);
    jw_num(&w, "c_u", o->c_u);
    jw_num(&w, "c_f", o->c_f);
    jw_long(&w, "max_steps", o->max_steps);
    jw_bool(&w, "allow_unstable", o->allow_unstable);
    jw_long(&w, "fe_elements", o->fe_elements);
    jw_bool(&w, "fe_geometric", o->fe_geometric);
    jw_long(&w, "fe_scene", o->fe_scene);
    jw_num(&w, "accuracy", o->accuracy);
    jw_bool(&w, "fe_scaled_inertia", o->fe_scaled_inertia);
    jw_end_obj(&w);
    if (req->physical) {
        hd_put_physical(&w, &req->phys);
    } else {
        jw_null(&w, "physical");
    }
    if (req->ranges.on[0] || req->ranges.on[1]) { /* only then: other keys stay as they were */
        double r[4] = {req->ranges.lo[0], req->ranges.hi[0], req->ranges.lo[1], req->ranges.hi[1]};
        jw_num_array(&w, "ranges", r, 4, 1.0);
        jw_long(&w, "range_samples", HD_RANGE_SAMPLES);
    }
    put_output(&w, &req->output);
    jw_end_obj(&w);
    return sb_finish(&b);
}
