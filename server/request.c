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
#include "handler.h"
#include "jsonutil.h"

#include <cjson/cJSON.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const top_keys[] = {"model", "params", "physical", "options", NULL};
static const char *const params_keys[] = {"m", "v", "e", "alpha", "N", "eps_E", NULL};
static const char *const physical_keys[] = {
    "E", "rho", "A", "I", "r", "L", "N", "mass", "v0", "angle_deg", "imperfection", NULL};
static const char *const options_keys[] = {
    "history",   "integrator",        "step",    "tolerance",   "tau_end",
    "max_steps", "allow_unstable",    "damping", "fe_elements", "fe_geometric",
    "fe_scene",  "fe_scaled_inertia", NULL};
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

static int parse_physical(const cJSON *o, ci_physical *ph, hd_reply *err)
{
    static const char *const path = "physical";
    int has_I = 0, has_r = 0;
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
        fd_get_number(o, path, "mass", 1, &ph->mass, err) < 0 ||
        fd_get_number(o, path, "v0", 1, &ph->v0, err) < 0 ||
        fd_get_number(o, path, "angle_deg", 0, &ph->angle_deg, err) < 0 ||
        fd_get_number(o, path, "imperfection", 0, &ph->imperfection, err) < 0)
        return -1;
    if (has_I && has_r)
        return fd_bad(err, "invalid_value", "physical.I",
                      "give exactly one of physical.I (m^4) and physical.r (m), not both");
    if (!has_I && !has_r)
        return fd_bad(err, "missing_field", "physical.I",
                      "one of physical.I (second moment of area, m^4) and physical.r "
                      "(radius of gyration, m) is required");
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

static int parse_options(const cJSON *o, const ci_params *p, ci_model model, ci_options *opt,
                         int *ratios, hd_reply *err)
{
    static const char *const path = "options";
    const cJSON *damping = NULL;
    int integrator = (int)opt->integrator, max_steps = 0;
    int has_max = 0, has_step = 0, has_damping = 0, has_tol = 0, has_fe = 0;
    if (fd_check_keys(o, path, options_keys, err) < 0 ||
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

int hd_parse_options(const cJSON *o, const ci_params *p, ci_model model, ci_options *opt,
                     hd_reply *err)
{
    int ratios = 0;
    ci_error cerr;
    ci_status st;
    memset(&cerr, 0, sizeof cerr);
    ci_options_default(opt);
    if (o && parse_options(o, p, model, opt, &ratios, err) < 0)
        return -1;
    if ((st = ci_options_check(opt, &cerr)) != CI_OK) {
        options_error(err, st, &cerr, ratios);
        return -1;
    }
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
        if (parse_physical(physical, &req->phys, err) < 0)
            return -1;
        /* Checks the inputs and the derived parameters, naming the inputs. */
        st = ci_physical_to_params(&req->phys, &req->params, &req->scales, &cerr);
        if (st != CI_OK) {
            hd_reply_core_error(err, st, &cerr);
            return -1;
        }
    }

    return hd_parse_options(options, &req->params, req->model, &req->options, err);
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
    int rc = parse_root(root, req, err);
    cJSON_Delete(root);
    return rc;
}

/* ---- canonical form --------------------------------------------------------- */

char *hd_canonical_request(const hd_solve_req *req)
{
    const ci_params *p = &req->params;
    const ci_options *o = &req->options;
    cJSON *root = cJSON_CreateObject(), *v, *pp, *op, *ph;
    char *text = NULL;
    int fail = 0;

    if (!root)
        return NULL;
    fail |= !(v = ju_add_object(root, "versions"));
    if (v) {
        fail |= ju_add_string(v, "service", CI_VERSION, 64);
        fail |= ju_add_string(v, "linear", CI_MODEL_VERSION_LINEAR, 64);
        fail |= ju_add_string(v, "fe", CI_MODEL_VERSION_FE, 64);
        fail |= ju_add_string(v, "first_order", CI_MODEL_VERSION_FO, 64);
    }
    fail |= ju_add_string(root, "model", ci_model_name(req->model), 64);
    fail |= !(pp = ju_add_object(root, "params"));
    if (pp) {
        fail |= ju_add_number(pp, "m", p->m);
        fail |= ju_add_number(pp, "v", p->v);
        fail |= ju_add_number(pp, "e", p->e);
        fail |= ju_add_number(pp, "alpha", p->alpha);
        fail |= ju_add_long(pp, "N", p->N);
        fail |= ju_add_number(pp, "eps_E", p->eps_E);
    }
    fail |= !(op = ju_add_object(root, "options"));
    if (op) {
        fail |= ju_add_string(op, "integrator", ci_integrator_name(o->integrator), 64);
        fail |= ju_add_number(op, "step", o->step);
        fail |= ju_add_number(op, "tolerance", o->tolerance);
        fail |= ju_add_number(op, "tau_end", o->tau_end);
        fail |= ju_add_long(op, "history", o->history);
        fail |= ju_add_number(op, "c_u", o->c_u);
        fail |= ju_add_number(op, "c_f", o->c_f);
        fail |= ju_add_long(op, "max_steps", o->max_steps);
        fail |= ju_add_bool(op, "allow_unstable", o->allow_unstable);
        fail |= ju_add_long(op, "fe_elements", o->fe_elements);
        fail |= ju_add_bool(op, "fe_geometric", o->fe_geometric);
        fail |= ju_add_long(op, "fe_scene", o->fe_scene);
        fail |= ju_add_number(op, "accuracy", o->accuracy);
        fail |= ju_add_bool(op, "fe_scaled_inertia", o->fe_scaled_inertia);
    }
    if (req->physical) {
        const ci_physical *x = &req->phys;
        fail |= !(ph = ju_add_object(root, "physical"));
        if (ph) {
            fail |= ju_add_number(ph, "E", x->E);
            fail |= ju_add_number(ph, "rho", x->rho);
            fail |= ju_add_number(ph, "A", x->A);
            fail |= ju_add_number(ph, "I", x->I);
            fail |= ju_add_number(ph, "r", x->r);
            fail |= ju_add_number(ph, "L", x->L);
            fail |= ju_add_long(ph, "N", x->N);
            fail |= ju_add_number(ph, "mass", x->mass);
            fail |= ju_add_number(ph, "v0", x->v0);
            fail |= ju_add_number(ph, "angle_deg", x->angle_deg);
            fail |= ju_add_number(ph, "imperfection", x->imperfection);
        }
    } else {
        fail |= !cJSON_AddNullToObject(root, "physical");
    }
    if (!fail)
        text = cJSON_PrintUnformatted(root);
    cJSON_Delete(root);
    return text;
}
