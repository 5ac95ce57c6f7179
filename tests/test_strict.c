/*
 * test_strict.c - what the handlers refuse instead of guessing: classify's
 * repeated, unknown and malformed query parameters; options a sweep or a
 * region map cannot use; range messages that quote the value exactly; a
 * failed sweep point or batch item carrying the error of its own solve.
 */
#include <criterion/criterion.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "batch.h"
#include "classify_handler.h"
#include "handler.h"
#include "regions_handler.h"
#include "sweep_handler.h"
#include "test_proc.h"

#include "colimpact/colimpact.h"

/* ---- helpers --------------------------------------------------------------- */

/* The error object of a reply, expected with that status, code and field;
   returns the parsed body (caller deletes). */
static cJSON *expect_error(const hd_reply *r, int status, const char *code, const char *field)
{
    cr_assert_not_null(r->body);
    cr_assert_eq(r->http_status, status, "status %d, expected %d: %s", r->http_status, status,
                 r->body);
    cJSON *doc = cJSON_Parse(r->body);
    cr_assert_not_null(doc, "not JSON: %s", r->body);
    const cJSON *e = tp_get(doc, "error");
    cr_assert_str_eq(tp_get(e, "code")->valuestring, code, "%s", r->body);
    const cJSON *f = tp_get(e, "field");
    if (field)
        cr_assert(cJSON_IsString(f) && strcmp(f->valuestring, field) == 0, "field, expected %s: %s",
                  field, r->body);
    return doc;
}

static const char *message_of(const cJSON *doc)
{
    return tp_get(tp_get(doc, "error"), "message")->valuestring;
}

/* classify with the parameters of a query string split at '&' and '='
   (no decoding: the transport has done it). */
static void classify(const char *qs, hd_reply *r)
{
    hd_query q = {0};
    char *copy = strdup(qs);
    char *save = NULL;
    for (char *tok = strtok_r(copy, "&", &save); tok; tok = strtok_r(NULL, "&", &save)) {
        char *eq = strchr(tok, '=');
        if (eq)
            hd_query_add(&q, tok, (size_t)(eq - tok), eq + 1, strlen(eq + 1));
        else
            hd_query_add(&q, tok, strlen(tok), NULL, 0);
    }
    free(copy);
    hd_classify_query(&q, 1, NULL, r, NULL);
    hd_query_free(&q);
}

static void expect_classify_error(const char *qs, const char *code, const char *field,
                                  const char *needle)
{
    hd_reply r;
    classify(qs, &r);
    cJSON *doc = expect_error(&r, 400, code, field);
    if (needle)
        cr_expect(strstr(message_of(doc), needle), "%s: message %s lacks %s", qs, message_of(doc),
                  needle);
    cJSON_Delete(doc);
    free(r.body);
}

/* ---- classify's query ---------------------------------------------------- */

Test(strict, classify_repeated_parameter_is_400)
{
    expect_classify_error("m=6&m=7&v=1", "duplicate_field", "m", "given twice");
    expect_classify_error("m=6&v=1&v=1", "duplicate_field", "v", "given twice");
    expect_classify_error("m=6&v=1&alpha=0&alpha=0", "duplicate_field", "alpha", NULL);
}

Test(strict, classify_unknown_parameter_is_400_listing_the_accepted)
{
    expect_classify_error("m=6&v=1&alpa=0.5", "unknown_field", "alpa",
                          "accepts: m, v, e, alpha, N");
    expect_classify_error("m=6&v=1&M=6", "unknown_field", "M", NULL);
    /* a decoded name is matched whole: "m " is not m */
    expect_classify_error("m=6&v=1&m =3", "unknown_field", "m%20", NULL);
    /* a decoded byte outside printable ASCII is shown percent-encoded */
    expect_classify_error("m=6&v=1&\xff=1", "unknown_field", "%FF", NULL);
    expect_classify_error("m=6&v=1&=5", "unknown_field", "query", "without a name");
}

Test(strict, classify_values_must_be_json_numbers)
{
    static const char *const bad[] = {"",     "nan", "NaN", "inf", "-inf", "infinity",
                                      "0x10", " 6",  "6 ",  "+6",  ".5",   "6.",
                                      "1e",   "abc", "6,7", "--6", "1e5x", "\"6\""};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char qs[64];
        snprintf(qs, sizeof qs, "m=6&v=1&e=%s", bad[i]);
        expect_classify_error(qs, "invalid_value", "e", NULL);
        snprintf(qs, sizeof qs, "m=%s&v=1", bad[i]);
        expect_classify_error(qs, "invalid_value", "m", NULL);
    }
    expect_classify_error("m=6&v=1&e", "invalid_value", "e", "empty");
    expect_classify_error("m=6&v=1&e=1e999", "invalid_value", "e", "finite");
    expect_classify_error("m=6&v=1&N=2.5", "invalid_value", "N", "N = 2.5");
}

Test(strict, classify_valid_queries_still_answer)
{
    /* outside the mapped box: solved directly, no map needed */
    static const char *const good[] = {"m=2000&v=1", "v=1&m=2000", "m=2000&v=1&e=0&alpha=0&N=1",
                                       "m=2e3&v=1.0&N=1e0", "m=2000&v=1&e=-0"};
    hd_reply first;
    classify(good[0], &first);
    cr_assert_eq(first.http_status, 200, "%s", first.body);
    for (size_t i = 1; i < sizeof good / sizeof good[0]; i++) {
        hd_reply r;
        classify(good[i], &r);
        cr_assert_eq(r.http_status, 200, "%s: %s", good[i], r.body);
        /* the same answer but for defaults, the parameters left out */
        const char *da = strstr(r.body, ",\"defaults\":"),
                   *db = strstr(first.body, ",\"defaults\":");
        cr_assert(da && db);
        cr_expect(da - r.body == db - first.body &&
                      memcmp(r.body, first.body, (size_t)(da - r.body)) == 0,
                  "%s answers otherwise", good[i]);
        free(r.body);
    }
    free(first.body);
}

Test(strict, classify_range_message_names_the_parameter)
{
    expect_classify_error("m=1000000.1&v=1", "invalid_request", "m", "m = 1000000.1 exceeds");
}

/* ---- range messages quote the value exactly --------------------------- */

/* The number after "= " in msg, read back. */
static double quoted(const char *msg, const char *field)
{
    char pre[96];
    snprintf(pre, sizeof pre, "%s = ", field);
    const char *p = strstr(msg, pre);
    cr_assert_not_null(p, "no \"%s\" in %s", pre, msg);
    return strtod(p + strlen(pre), NULL);
}

/* A solve whose value at path (a JSON template with one %s) is x: refused
   400 naming field, quoting exactly x. */
static void expect_quoted(const char *tmpl, const char *field, double x, const char *text)
{
    char num[40], body[512];
    snprintf(num, sizeof num, "%.17g", x);
    snprintf(body, sizeof body, tmpl, text ? text : num);
    hd_reply r;
    hd_solve(body, strlen(body), &r);
    cJSON *doc = expect_error(&r, 400, "invalid_request", field);
    double back = quoted(message_of(doc), field);
    cr_expect(back == x || (x == 0 && back == 0), "%s: quoted %.17g, sent %.17g: %s", body, back, x,
              message_of(doc));
    cJSON_Delete(doc);
    free(r.body);
}

Test(strict, range_messages_quote_the_value_sent)
{
    static const struct {
        const char *tmpl, *field;
        double limit;
        int up; /* 1: the next double above the limit, 0: below */
    } cases[] = {
        {"{\"params\":{\"m\":%s,\"v\":1}}", "params.m", CI_M_MAX, 1},
        {"{\"params\":{\"m\":%s,\"v\":1}}", "params.m", CI_M_MIN, 0},
        {"{\"params\":{\"m\":6,\"v\":%s}}", "params.v", CI_V_MAX, 1},
        {"{\"params\":{\"m\":6,\"v\":1,\"e\":%s}}", "params.e", CI_E_MAX, 1},
        {"{\"params\":{\"m\":6,\"v\":1,\"alpha\":%s}}", "params.alpha", CI_ALPHA_MAX, 1},
        {"{\"params\":{\"m\":6,\"v\":1},\"options\":{\"tau_end\":%s}}", "options.tau_end",
         CI_TAU_END_MAX, 1},
        {"{\"params\":{\"m\":6,\"v\":1},\"model\":\"first_order\",\"options\":{\"tolerance\":%s}}",
         "options.tolerance", 0.1, 1},
        {"{\"params\":{\"m\":6,\"v\":1},\"options\":{\"step\":%s}}", "options.step", 1e3, 1},
        {"{\"params\":{\"m\":6,\"v\":1},\"options\":{\"damping\":{\"c_u\":%s}}}",
         "options.damping.c_u", 1e6, 1},
        {"{\"params\":{\"m\":6,\"v\":1},\"options\":{\"max_seconds\":%s}}", "options.max_seconds",
         CI_MAX_SECONDS_MAX, 1},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        double lim = cases[i].limit;
        double next = nextafter(lim, cases[i].up ? INFINITY : 0.0);
        expect_quoted(cases[i].tmpl, cases[i].field, next, NULL);
    }
    /* the example, and three that %g misquoted */
    expect_quoted(cases[5].tmpl, "options.tau_end", 1000001, "1000001");
    expect_quoted("{\"params\":{\"m\":6,\"v\":1,\"alpha\":%s}}", "params.alpha",
                  -0.30000000000000004, "-0.30000000000000004");
    expect_quoted("{\"params\":{\"m\":%s,\"v\":1}}", "params.m", 1e-320, "1e-320");
    expect_quoted("{\"params\":{\"m\":6,\"v\":%s}}", "params.v", 0.0, "-0");
}

Test(strict, range_message_text)
{
    static const struct {
        const char *body, *text;
    } cases[] = {
        {"{\"params\":{\"m\":6,\"v\":1},\"options\":{\"tau_end\":1000001}}",
         "options.tau_end = 1000001 exceeds the limit 1e+06"},
        {"{\"params\":{\"m\":1e-320,\"v\":1}}", "params.m = 1e-320 is below the limit 1e-06"},
        {"{\"params\":{\"m\":6,\"v\":1,\"alpha\":-0.30000000000000004}}",
         "params.alpha = -0.30000000000000004 must be >= 0"},
        /* -0 is read as 0 (fields.h): the message quotes what was checked */
        {"{\"params\":{\"m\":-0,\"v\":1}}", "params.m = 0 must be > 0"},
        {"{\"params\":{\"m\":6,\"v\":1,\"e\":-0.0,\"alpha\":10.000000000000002}}",
         "params.alpha = 10.000000000000002 exceeds the limit 10"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        hd_reply r;
        hd_solve(cases[i].body, strlen(cases[i].body), &r);
        cr_assert_eq(r.http_status, 400, "%s", r.body);
        cr_expect(strstr(r.body, cases[i].text), "%s: %s lacks %s", cases[i].body, r.body,
                  cases[i].text);
        free(r.body);
    }
    /* the C API quotes a negative zero as given */
    ci_params p = {-0.0, 1, 0, 0, 1, 0};
    ci_error e;
    cr_assert_eq(ci_params_check(&p, &e), CI_EINVAL);
    cr_expect_str_eq(e.message, "params.m = -0 must be > 0");
}

Test(strict, region_map_messages_quote_the_value_sent)
{
    static const struct {
        const char *body, *field, *text;
    } cases[] = {
        {"{\"e\":100.00000000000001}", "e", "e = 100.00000000000001 exceeds the limit 100"},
        {"{\"m_range\":[0.01,1000000.1]}", "m_range", "m_range[1] = 1000000.1 exceeds"},
        {"{\"m_range\":[1e-320,1]}", "m_range", "m_range[0] = 1e-320 is below"},
        {"{\"v_range\":[0.1,1000.0000000000001]}", "v_range", "v_range[1] = 1000.0000000000001"},
        {"{\"tol_m\":0.05000000000000001}", "tol_m", "tol_m = 0.05000000000000001 must be"},
        {"{\"alpha\":10.000000000000002}", "alpha", "alpha = 10.000000000000002 exceeds"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        hd_reply r;
        int svg = 0;
        hd_regions(cases[i].body, strlen(cases[i].body), 1, NULL, &r, NULL, &svg);
        cJSON *doc = expect_error(&r, 400, "invalid_request", cases[i].field);
        cr_expect(strstr(message_of(doc), cases[i].text), "%s: %s lacks %s", cases[i].body,
                  message_of(doc), cases[i].text);
        cJSON_Delete(doc);
        free(r.body);
    }
}

/* ---- options an endpoint cannot use --------------------------------------- */

static void expect_sweep_unused(const char *body, const char *field)
{
    hd_reply r;
    hd_sweep(body, strlen(body), 1, &r);
    cJSON *doc = expect_error(&r, 400, "invalid_value", field);
    cr_expect(strstr(message_of(doc), "is not used by"), "%s", message_of(doc));
    cr_expect(strncmp(message_of(doc), field, strlen(field)) == 0, "%s", message_of(doc));
    cJSON_Delete(doc);
    free(r.body);
}

static void expect_regions_unused(const char *body, const char *field)
{
    hd_reply r;
    int svg = 0;
    hd_regions(body, strlen(body), 1, NULL, &r, NULL, &svg);
    cJSON *doc = expect_error(&r, 400, "invalid_value", field);
    cr_expect(strstr(message_of(doc), "is not used by"), "%s", message_of(doc));
    cJSON_Delete(doc);
    free(r.body);
}

#define SWEEP_OF(model, opts)                                                                      \
    "{\"vary\":\"m\",\"values\":[4,8],\"fixed\":{\"v\":1,\"e\":0.01},\"model\":\"" model           \
    "\",\"options\":" opts "}"

Test(strict, sweep_refuses_options_it_cannot_use)
{
    expect_sweep_unused(SWEEP_OF("auto", "{\"history\":0}"), "options.history");
    expect_sweep_unused(SWEEP_OF("first_order", "{\"tau_end\":50}"), "options.tau_end");
    expect_sweep_unused(SWEEP_OF("auto", "{\"fe_elements\":8}"), "options.fe_elements");
    expect_sweep_unused(SWEEP_OF("first_order", "{\"fe_geometric\":false}"),
                        "options.fe_geometric");
    expect_sweep_unused(SWEEP_OF("linear", "{\"fe_scene\":1}"), "options.fe_scene");
    expect_sweep_unused(SWEEP_OF("linear", "{\"integrator\":\"rk4\"}"), "options.integrator");
    expect_sweep_unused(SWEEP_OF("linear", "{\"damping\":{\"c_u\":1}}"), "options.damping");
    /* a ratio stands for a coefficient that changes from point to point */
    expect_sweep_unused(SWEEP_OF("first_order", "{\"damping\":{\"zeta_u\":0.1}}"),
                        "options.damping.zeta_u");
    expect_sweep_unused("{\"vary\":\"v\",\"values\":[0.5,1],\"fixed\":{\"m\":6},"
                        "\"options\":{\"damping\":{\"zeta_f\":0.1}}}",
                        "options.damping.zeta_f");
    expect_sweep_unused(SWEEP_OF("first_order", "{\"integrator\":\"adaptive\",\"step\":0.01}"),
                        "options.step");
    expect_sweep_unused(
        SWEEP_OF("first_order", "{\"integrator\":\"adaptive\",\"allow_unstable\":true}"),
        "options.allow_unstable");
}

Test(strict, sweep_keeps_options_it_uses)
{
    static const char *const ok[] = {
        SWEEP_OF("first_order", "{\"integrator\":\"explicit\",\"step\":0.01}"),
        SWEEP_OF("first_order", "{\"integrator\":\"adaptive\",\"tolerance\":1e-8}"),
        SWEEP_OF("first_order", "{\"damping\":{\"zeta_f\":0.1},\"max_steps\":100000}"),
        SWEEP_OF("auto", "{\"tolerance\":0.01,\"fe_geometric\":true}"),
        SWEEP_OF("linear", "{\"max_steps\":100000,\"max_seconds\":10}"),
    };
    for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++) {
        hd_reply r;
        hd_sweep(ok[i], strlen(ok[i]), 1, &r);
        cr_expect_eq(r.http_status, 200, "%s: %s", ok[i], r.body);
        free(r.body);
    }
}

Test(strict, regions_refuse_options_they_cannot_use)
{
    expect_regions_unused("{\"options\":{\"step\":0.1}}", "options.step");
    expect_regions_unused("{\"options\":{\"integrator\":\"adaptive\",\"allow_unstable\":true}}",
                          "options.allow_unstable");
    expect_regions_unused("{\"options\":{\"history\":0}}", "options.history");
    expect_regions_unused("{\"options\":{\"tau_end\":10}}", "options.tau_end");
    expect_regions_unused("{\"options\":{\"fe_elements\":8}}", "options.fe_elements");
    expect_regions_unused("{\"options\":{\"fe_scene\":1}}", "options.fe_scene");
    expect_regions_unused("{\"options\":{\"damping\":{\"zeta_u\":0.1}}}", "options.damping.zeta_u");
    expect_regions_unused("{\"options\":{\"damping\":{\"zeta_f\":0.1}}}", "options.damping.zeta_f");
    /* a fixed step is the stepping integrators' */
    const char *ok = "{\"m_range\":[1,10],\"v_range\":[0.3,3],\"grid\":[4,4],\"tol_m\":0.01,"
                     "\"options\":{\"integrator\":\"rk4\",\"step\":0.05,\"allow_unstable\":false}}";
    hd_reply r;
    int svg = 0;
    hd_regions(ok, strlen(ok), 1, NULL, &r, NULL, &svg);
    cr_expect_eq(r.http_status, 200, "%s", r.body);
    free(r.body);
}

/* ---- a failed point carries its solve's error ---------------------------- */

/* The error object of a solve of (m, v) with the sweep's fixed e and
   options opts (a JSON object text); NULL when the solve answers. */
static cJSON *solve_error(double m, double v, const char *fixed_rest, const char *opts)
{
    char body[512];
    snprintf(body, sizeof body,
             "{\"model\":\"first_order\",\"params\":{\"m\":%.17g,\"v\":%.17g,%s},\"options\":%s}",
             m, v, fixed_rest, opts);
    hd_reply r;
    hd_solve(body, strlen(body), &r);
    cJSON *doc = cJSON_Parse(r.body);
    free(r.body);
    cr_assert_not_null(doc);
    cJSON *e = cJSON_DetachItemFromObject(doc, "error");
    cJSON_Delete(doc);
    return e;
}

static void expect_points_as_solves(const char *opts, int want_failures)
{
    const char *fixed_rest = "\"e\":0.01,\"alpha\":0.05";
    char body[512];
    snprintf(body, sizeof body,
             "{\"vary\":\"m\",\"values\":[4.5,10,30],\"fixed\":{\"v\":3,%s},"
             "\"model\":\"first_order\",\"options\":%s}",
             fixed_rest, opts);
    hd_reply r;
    hd_sweep(body, strlen(body), 1, &r);
    cr_assert_eq(r.http_status, 200, "%s", r.body);
    cJSON *doc = cJSON_Parse(r.body);
    int failures = 0;
    for (const cJSON *pt = tp_get(doc, "points")->child; pt; pt = pt->next) {
        const cJSON *err = cJSON_GetObjectItemCaseSensitive(pt, "error");
        if (!err)
            continue;
        failures++;
        cJSON *ref = solve_error(tp_get(pt, "m")->valuedouble, tp_get(pt, "v")->valuedouble,
                                 fixed_rest, opts);
        cr_assert_not_null(ref, "the point fails in the sweep, its solve answers: %s", r.body);
        char *a = cJSON_PrintUnformatted(err), *b = cJSON_PrintUnformatted(ref);
        cr_expect(cJSON_Compare(err, ref, 1), "sweep point error %s, solve error %s", a, b);
        cr_expect(cJSON_IsString(tp_get(err, "field")), "%s", a);
        free(a);
        free(b);
        cJSON_Delete(ref);
    }
    cr_expect_eq(failures, want_failures, "%s", r.body);
    cJSON_Delete(doc);
    free(r.body);
}

Test(strict, failed_sweep_point_carries_its_solves_error)
{
    /* a fixed step above the stability limit: unstable_step, options.step */
    expect_points_as_solves("{\"integrator\":\"explicit\",\"step\":5}", 3);
    /* too few steps: limit_exceeded, options.max_steps */
    expect_points_as_solves("{\"max_steps\":5}", 3);
}

Test(strict, failed_batch_item_carries_its_solves_error)
{
    static const char *const items[] = {
        ("{\"model\":\"first_order\",\"params\":{\"m\":6,\"v\":1},\"options\":{\"integrator\":"
         "\"explicit\",\"step\":5}}"),
        "{\"params\":{\"m\":6,\"v\":1},\"options\":{\"tau_end\":1000001}}",
        "{\"params\":{\"m\":6,\"v\":1,\"bogus\":1}}",
    };
    char body[2048] = "{\"requests\":[";
    for (size_t i = 0; i < 3; i++) {
        strcat(body, i ? "," : "");
        strcat(body, items[i]);
    }
    strcat(body, "]}");
    hd_reply r;
    hd_batch(body, strlen(body), NULL, &r, NULL, NULL);
    cr_assert_eq(r.http_status, 200, "%s", r.body);
    cJSON *doc = cJSON_Parse(r.body);
    const cJSON *item = tp_get(doc, "results")->child;
    for (size_t i = 0; i < 3; i++, item = item->next) {
        hd_reply s;
        hd_solve(items[i], strlen(items[i]), &s);
        cr_assert_neq(s.http_status, 200);
        cJSON *ref = cJSON_Parse(s.body);
        cr_expect(cJSON_Compare(tp_get(item, "error"), tp_get(ref, "error"), 1),
                  "item %zu: %s against %s", i, cJSON_PrintUnformatted(item), s.body);
        cr_expect_eq(tp_get(item, "status")->valueint, s.http_status);
        cJSON_Delete(ref);
        free(s.body);
    }
    cJSON_Delete(doc);
    free(r.body);
}
