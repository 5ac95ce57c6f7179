/*
 * test_handler.c - the request handler called directly (no process):
 * physical and nondimensional input agree, SI histories are the scaled
 * nondimensional ones, key order and number spelling do not change the
 * answer, the canonical request, status mapping, non-finite guard.
 */
#include <criterion/criterion.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "handler.h"
#include "response.h"
#include "jsonutil.h"
#include "test_proc.h"

#define PATH_LEN 4096
#define PI       3.14159265358979323846

static char *read_example(const char *name)
{
    char rel[256], path[PATH_LEN];
    snprintf(rel, sizeof rel, "api/examples/%s", name);
    tp_path(path, sizeof path, rel);
    char *text = tp_read_file(path, NULL);
    cr_assert_not_null(text, "cannot read %s", path);
    return text;
}

/* hd_solve on json, expecting 200; returns the body (caller frees). */
static char *solve_body(const char *json)
{
    hd_reply r;
    hd_solve(json, strlen(json), &r);
    cr_assert_eq(r.http_status, 200, "status %d: %s", r.http_status, r.body ? r.body : "");
    cr_assert_not_null(r.body);
    return r.body;
}

static cJSON *solve_json(const char *json)
{
    char *body = solve_body(json);
    cJSON *o = cJSON_Parse(body);
    free(body);
    cr_assert_not_null(o, "response is not JSON");
    return o;
}

static double num(const cJSON *o, const char *key)
{
    const cJSON *v = tp_get(o, key);
    cr_assert(cJSON_IsNumber(v), "%s is not a number", key);
    return v->valuedouble;
}

static void expect_close(const char *what, double a, double b, double rel)
{
    cr_expect(tp_close(a, b, rel), "%s: %.17g vs %.17g (rel tol %g)", what, a, b, rel);
}

Test(handler, physical_matches_nondimensional)
{
    char *phys_req = read_example("solve_physical.json");
    cJSON *req = cJSON_Parse(phys_req);
    cJSON *a = solve_json(phys_req);
    cr_assert_not_null(req);

    /* The equivalent nondimensional request, from the response's params
       (written exactly, as the response writes them). */
    const cJSON *p = tp_get(a, "params");
    cJSON *nd = cJSON_CreateObject(), *np = cJSON_AddObjectToObject(nd, "params");
    const cJSON *model = tp_get(req, "model");
    if (cJSON_IsString(model))
        cJSON_AddStringToObject(nd, "model", model->valuestring);
    const char *keys[] = {"m", "v", "e", "alpha", "N", "eps_E"};
    for (int i = 0; i < 6; i++) {
        char digits[JU_NUMBER_BUF];
        ju_format_number(num(p, keys[i]), digits);
        cr_assert_not_null(cJSON_AddRawToObject(np, keys[i], digits));
    }
    char *nd_text = cJSON_PrintUnformatted(nd);
    cJSON *b = solve_json(nd_text);

    cr_expect_str_eq(tp_get(a, "model")->valuestring, tp_get(b, "model")->valuestring);
    cr_expect_str_eq(tp_get(a, "region")->valuestring, tp_get(b, "region")->valuestring);
    const char *same[] = {"cr",
                          "cr_raw",
                          "peak_load",
                          "peak_load_primary",
                          "tau_deformation",
                          "tau_separation",
                          "final_velocity",
                          "n_contacts"};
    for (int i = 0; i < 8; i++)
        expect_close(same[i], num(a, same[i]), num(b, same[i]), 1e-9);
    cr_expect_null(tp_get(b, "derived"), "nondimensional input gave derived");
    cr_expect_null(tp_get(b, "history_si"), "nondimensional input gave history_si");

    free(nd_text);
    cJSON_Delete(nd);
    cJSON_Delete(a);
    cJSON_Delete(b);
    cJSON_Delete(req);
    free(phys_req);
}

/* docs/model.md, nondimensional form, recomputed here from the request. */
Test(handler, physical_derived_values)
{
    char *text = read_example("solve_physical.json");
    cJSON *req = cJSON_Parse(text), *o = solve_json(text);
    const cJSON *ph = tp_get(req, "physical"), *p = tp_get(o, "params"), *d = tp_get(o, "derived");
    cr_assert(ph && p && d);
    double E = num(ph, "E"), rho = num(ph, "rho"), A = num(ph, "A"), r = num(ph, "r"),
           L = num(ph, "L"), N = num(ph, "N"), ma = num(ph, "mass"), v0 = num(ph, "v0"),
           a = num(ph, "angle_deg") * PI / 180, e = num(ph, "imperfection");
    double eps = pow(N * PI * r / L, 2), c = sqrt(E / rho), mc = rho * A * L;
    expect_close("eps_E", num(p, "eps_E"), eps, 1e-12);
    expect_close("v", num(p, "v"), v0 * cos(a) / (N * PI * c * pow(eps, 1.5)), 1e-12);
    expect_close("m", num(p, "m"), pow(N * PI, 2) * eps * (ma / mc) / pow(cos(a), 2), 1e-12);
    expect_close("alpha", num(p, "alpha"), sqrt(eps) * tan(a), 1e-12);
    expect_close("e", num(p, "e"), e / r, 1e-12);
    expect_close("c_ms", num(d, "c_ms"), c, 1e-12);
    expect_close("m_c_kg", num(d, "m_c_kg"), mc, 1e-12);
    expect_close("P_E_N", num(d, "P_E_N"), E * A * eps, 1e-12);
    expect_close("time_s", num(d, "time_s"), L * eps / (v0 * cos(a)), 1e-12);
    expect_close("disp_m", num(d, "disp_m"), L * eps / cos(a), 1e-12);
    expect_close("flex_m", num(d, "flex_m"), r, 1e-12);
    expect_close("w", num(d, "w"), N * PI * num(p, "v") * sqrt(eps), 1e-12);
    expect_close("peak_load_N", num(o, "peak_load_N"), num(o, "peak_load") * E * A * eps, 1e-12);
    expect_close("rebound_velocity_ms", num(o, "rebound_velocity_ms"), num(o, "cr_raw") * v0,
                 1e-12);
    cJSON_Delete(o);
    cJSON_Delete(req);
    free(text);
}

Test(handler, history_si_is_scaled_history)
{
    char *text = read_example("solve_physical.json");
    cJSON *req = cJSON_Parse(text), *o = solve_json(text);
    const cJSON *h = tp_get(o, "history"), *hs = tp_get(o, "history_si"), *d = tp_get(o, "derived");
    cr_assert(cJSON_IsObject(h) && cJSON_IsObject(hs) && cJSON_IsObject(d));
    double v0 = num(tp_get(req, "physical"), "v0");
    struct {
        const char *nd, *si;
        double scale;
    } pairs[] = {
        {"tau", "t_s", num(d, "time_s")},
        {"u0", "u0_m", num(d, "disp_m")},
        {"du0", "du0_ms", v0},
        {"f", "f_m", num(d, "flex_m")},
        {"P", "P_N", num(d, "P_E_N")},
        {"P1", "P1_N", num(d, "P_E_N")},
    };
    int n = cJSON_GetArraySize(tp_get(h, "tau"));
    cr_expect_eq(n, CI_HISTORY_DEFAULT, "default history has %d samples", n);
    for (size_t k = 0; k < sizeof pairs / sizeof pairs[0]; k++) {
        const cJSON *x = tp_get(h, pairs[k].nd), *y = tp_get(hs, pairs[k].si);
        cr_assert(cJSON_IsArray(x) && cJSON_IsArray(y), "%s / %s missing", pairs[k].nd,
                  pairs[k].si);
        cr_assert_eq(cJSON_GetArraySize(x), n, "%s length", pairs[k].nd);
        cr_assert_eq(cJSON_GetArraySize(y), n, "%s length", pairs[k].si);
        const cJSON *xi = x->child, *yi = y->child;
        int bad = 0;
        for (int i = 0; i < n; i++, xi = xi->next, yi = yi->next)
            if (!tp_close(xi->valuedouble * pairs[k].scale, yi->valuedouble, 1e-12))
                bad++;
        cr_expect_eq(bad, 0, "%s: %d samples differ from %s * %g", pairs[k].si, bad, pairs[k].nd,
                     pairs[k].scale);
    }
    char *c1 = cJSON_PrintUnformatted(tp_get(h, "contact"));
    char *c2 = cJSON_PrintUnformatted(tp_get(hs, "contact"));
    cr_expect_str_eq(c1, c2);
    free(c1);
    free(c2);
    cJSON_Delete(o);
    cJSON_Delete(req);
    free(text);
}

/* body with the value of "compute_ms" replaced by 0 (the one field that may
   differ between two runs). */
static char *mask_compute_ms(const char *body)
{
    const char *k = strstr(body, "\"compute_ms\":");
    cr_assert_not_null(k, "no compute_ms in the body");
    const char *v = k + strlen("\"compute_ms\":"), *end = v;
    while (*end && strchr("0123456789+-.eE", *end))
        end++;
    size_t pre = (size_t)(v - body);
    char *out = malloc(pre + 2 + strlen(end));
    memcpy(out, body, pre);
    out[pre] = '0';
    strcpy(out + pre + 1, end);
    return out;
}

static const char *const same_question[] = {
    "{\"model\":\"first_order\",\"params\":{\"m\":6,\"v\":1,\"e\":0.01,\"alpha\":0},"
    "\"options\":{\"history\":20}}",
    "{\"options\":{\"history\":2e1},\"params\":{\"alpha\":0.0,\"e\":1e-2,\"v\":1.0,"
    "\"m\":6e0},\"model\":\"first_order\"}",
    " {\n \"params\" : { \"N\" : 1, \"m\" : 60e-1 , \"v\" : 0.1E1 , \"e\" : 0.010 } ,"
    " \"model\" : \"first_order\" , \"options\" : { \"integrator\" : \"rk4\","
    " \"history\" : 20.0 } }\n",
};

Test(handler, spelling_and_order_do_not_matter)
{
    char *first = solve_body(same_question[0]), *ref = mask_compute_ms(first);
    free(first);
    for (int i = 1; i < 3; i++) {
        char *body = solve_body(same_question[i]);
        char *masked = mask_compute_ms(body);
        cr_expect_str_eq(masked, ref, "request %d gives a different body", i);
        free(masked);
        free(body);
    }
    free(ref);
}

static char *canonical(const char *json)
{
    hd_solve_req req;
    hd_reply err = {0, NULL, NULL};
    int rc = hd_parse_solve(json, strlen(json), &req, &err);
    cr_assert_eq(rc, 0, "%s -> %s", json, err.body ? err.body : "");
    char *c = hd_canonical_request(&req);
    cr_assert_not_null(c);
    return c;
}

Test(handler, canonical_request)
{
    char *ref = canonical(same_question[0]);
    for (int i = 1; i < 3; i++) {
        char *c = canonical(same_question[i]);
        cr_expect_str_eq(c, ref, "canonical form %d differs", i);
        free(c);
    }
    cJSON *o = cJSON_Parse(ref);
    cr_assert_not_null(o, "canonical form is not JSON: %s", ref);
    cr_expect(cJSON_IsObject(tp_get(o, "versions")), "no versions in %s", ref);
    cr_expect(cJSON_IsNull(tp_get(o, "physical")));
    cJSON_Delete(o);

    /* A different question gets a different key. */
    char *other = canonical("{\"model\":\"first_order\",\"params\":{\"m\":6.000000000000001,"
                            "\"v\":1,\"e\":0.01},\"options\":{\"history\":20}}");
    cr_expect_str_neq(other, ref);
    free(other);
    char *autom =
        canonical("{\"params\":{\"m\":6,\"v\":1,\"e\":0.01},\"options\":{\"history\":20}}");
    cr_expect_str_neq(autom, ref, "auto and first_order share a key");
    free(autom);

    /* Damping ratios and the coefficients they stand for: c_u = 2 zeta_u v
       sqrt(m) = 2 * 0.25 * 1 * 2 = 1, c_f = zeta_f v = 0.5. */
    char *z = canonical("{\"params\":{\"m\":4,\"v\":1},\"options\":{\"damping\":"
                        "{\"zeta_u\":0.25,\"zeta_f\":0.5}}}");
    char *c = canonical("{\"params\":{\"m\":4,\"v\":1},\"options\":{\"damping\":"
                        "{\"c_f\":0.5,\"c_u\":1}}}");
    cr_expect_str_eq(z, c);
    free(z);
    free(c);

    char *phys = read_example("solve_physical.json");
    char *pc = canonical(phys);
    o = cJSON_Parse(pc);
    cr_expect(cJSON_IsObject(tp_get(o, "physical")), "physical missing from %s", pc);
    cJSON_Delete(o);
    free(pc);
    free(phys);
    free(ref);
}

static void expect_reply(const hd_reply *r, int status, const char *code, const char *field)
{
    cr_expect_eq(r->http_status, status, "status %d, expected %d: %s", r->http_status, status,
                 r->body ? r->body : "");
    cJSON *o = cJSON_Parse(r->body ? r->body : "");
    const cJSON *e = tp_get(o, "error");
    cr_assert(cJSON_IsObject(e), "no error object in %s", r->body ? r->body : "");
    cr_expect_str_eq(tp_get(e, "code")->valuestring, code);
    if (field)
        cr_expect_str_eq(
            cJSON_IsString(tp_get(e, "field")) ? tp_get(e, "field")->valuestring : "(null)", field);
    else
        cr_expect(cJSON_IsNull(tp_get(e, "field")), "field is not null");
    cJSON_Delete(o);
}

Test(handler, input_not_nul_terminated)
{
    static const char req[] = "{\"model\":\"linear\",\"params\":{\"m\":6,\"v\":1}}";
    size_t n = sizeof req - 1;
    char *exact = malloc(n); /* no terminator: reading past n is a bug (ASan) */
    memcpy(exact, req, n);
    hd_reply r;
    hd_solve(exact, n, &r);
    cr_expect_eq(r.http_status, 200, "%s", r.body);
    free(r.body);
    hd_solve(exact, n - 1, &r); /* cut before the last brace */
    expect_reply(&r, 400, "bad_json", "body");
    free(r.body);
    free(exact);
}

Test(handler, invalid_utf8_and_nul)
{
    static const char bad_utf8[] = "{\"model\":\"\xff\",\"params\":{\"m\":6,\"v\":1}}";
    static const char nul_in[] = "{\"params\":{\"m\":6,\"v\":1}}\0";
    hd_reply r;
    hd_solve(bad_utf8, sizeof bad_utf8 - 1, &r);
    expect_reply(&r, 400, "bad_json", "body");
    free(r.body);
    hd_solve(nul_in, sizeof nul_in - 1, &r); /* the NUL is part of the body */
    expect_reply(&r, 400, "bad_json", "body");
    free(r.body);
}

Test(handler, body_too_large)
{
    char *big = malloc(HD_MAX_BODY + 1);
    memset(big, ' ', HD_MAX_BODY + 1);
    hd_reply r;
    hd_solve(big, HD_MAX_BODY + 1, &r);
    expect_reply(&r, 413, "too_large", "body");
    free(r.body);
    free(big);
}

Test(handler, exit_codes)
{
    cr_expect_eq(hd_exit_code(200), 0);
    cr_expect_eq(hd_exit_code(400), 2);
    cr_expect_eq(hd_exit_code(413), 2);
    cr_expect_eq(hd_exit_code(422), 1);
    cr_expect_eq(hd_exit_code(500), 1);
}

Test(handler, core_status_mapping)
{
    struct {
        ci_status st;
        int http;
        const char *code;
    } t[] = {
        {CI_EINVAL, 400, "invalid_request"},   {CI_EUNSTABLE, 422, "unstable_step"},
        {CI_ELIMIT, 422, "limit_exceeded"},    {CI_EMODEL, 422, "model_error"},
        {CI_ENOTIMPL, 422, "not_implemented"}, {CI_ENOMEM, 500, "out_of_memory"},
    };
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
        ci_error e;
        hd_reply r;
        memset(&e, 0, sizeof e);
        e.status = t[i].st;
        strcpy(e.field, "params.m");
        strcpy(e.message, "why");
        hd_reply_core_error(&r, t[i].st, &e);
        expect_reply(&r, t[i].http, t[i].code, "params.m");
        free(r.body);
    }
    /* No field from the core: null. */
    ci_error e;
    hd_reply r;
    memset(&e, 0, sizeof e);
    hd_reply_core_error(&r, CI_EMODEL, &e);
    expect_reply(&r, 422, "model_error", NULL);
    free(r.body);
}

Test(handler, non_finite_results_are_null)
{
    hd_solve_req req;
    hd_reply err = {0, NULL, NULL};
    static const char json[] = "{\"params\":{\"m\":6,\"v\":1}}";
    cr_assert_eq(hd_parse_solve(json, sizeof json - 1, &req, &err), 0);
    ci_result res;
    memset(&res, 0, sizeof res);
    res.model = CI_MODEL_FIRST_ORDER;
    res.cr = NAN;
    res.cr_raw = -INFINITY;
    res.peak_load = INFINITY;
    res.deformation_found = 1;
    res.tau_deformation = NAN;
    char *body = hd_solve_response(&req, &res, 0.0);
    cr_assert_not_null(body);
    cr_expect_eq(ju_check_syntax(body, strlen(body), NULL, NULL), 0, "not strict JSON: %s", body);
    cJSON *o = cJSON_Parse(body);
    cr_assert_not_null(o);
    const char *nulls[] = {"cr", "cr_raw", "peak_load", "tau_deformation"};
    for (int i = 0; i < 4; i++)
        cr_expect(cJSON_IsNull(tp_get(o, nulls[i])), "%s is not null", nulls[i]);
    cr_expect_null(tp_get(o, "history"), "history without samples");
    cJSON_Delete(o);
    free(body);
}
