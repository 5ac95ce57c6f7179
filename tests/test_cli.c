/*
 * test_cli.c - the command line through the real binary ($COLIMPACT_BIN):
 * every api/examples/solve_*.json solves, every entry of tests/data/bad_requests.json
 * is refused with the expected field, exit codes, version, limits.
 */
#include <criterion/criterion.h>

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "colimpact/colimpact.h"
#include "handler.h"
#include "test_proc.h"

#define PATH_LEN 4096

/* stdout of a run: exactly one line of JSON. */
static cJSON *parse_output(const char *what, const tp_run_result *r)
{
    cr_expect(r->out_len > 0 && r->out[r->out_len - 1] == '\n',
              "%s: stdout does not end with a newline", what);
    cr_expect(r->out_len > 0 && memchr(r->out, '\n', r->out_len) == r->out + r->out_len - 1,
              "%s: stdout is more than one line", what);
    cJSON *o = cJSON_Parse(r->out);
    cr_expect(o != NULL, "%s: stdout is not JSON: %.300s", what, r->out);
    return o;
}

static int is_number(const cJSON *o, const char *key)
{
    return cJSON_IsNumber(tp_get(o, key)) && isfinite(tp_get(o, key)->valuedouble);
}

static double num(const cJSON *o, const char *key)
{
    const cJSON *v = tp_get(o, key);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static const char *str(const cJSON *o, const char *key)
{
    const cJSON *v = tp_get(o, key);
    return cJSON_IsString(v) ? v->valuestring : "";
}

/* The interface's fields of a solve response (api/openapi.yaml). */
static void check_solve_response(const char *name, const cJSON *o)
{
    static const char *const numbers[] = {"cr",
                                          "cr_raw",
                                          "cr_liftoff",
                                          "peak_load",
                                          "peak_load_primary",
                                          "linear_peak_load",
                                          "tau_peak",
                                          "rebounds",
                                          "tau_separation",
                                          "final_velocity",
                                          NULL};
    for (int i = 0; numbers[i]; i++)
        cr_expect(is_number(o, numbers[i]), "%s: %s is not a finite number", name, numbers[i]);
    cr_expect(cJSON_IsString(tp_get(o, "model")), "%s: no model", name);
    cr_expect(cJSON_IsString(tp_get(o, "reason")) && str(o, "reason")[0], "%s: no reason", name);

    const cJSON *p = tp_get(o, "params");
    cr_expect(cJSON_IsObject(p), "%s: params is not an object", name);
    if (cJSON_IsObject(p)) {
        cr_expect(is_number(p, "m") && num(p, "m") > 0, "%s: params.m", name);
        cr_expect(is_number(p, "v") && num(p, "v") > 0, "%s: params.v", name);
        cr_expect(is_number(p, "e") && is_number(p, "alpha") && is_number(p, "N"),
                  "%s: params.e, alpha, N", name);
    }

    double cr = num(o, "cr");
    cr_expect(cr >= 0 && cr <= 1, "%s: cr = %g outside [0, 1]", name, cr);
    cr_expect(cr == fmax(0.0, fmin(1.0, num(o, "cr_raw"))), "%s: cr is not cr_raw clipped", name);
    const char *region = str(o, "region");
    cr_expect(strcmp(region, "linear") == 0 || strcmp(region, "transition") == 0 ||
                  strcmp(region, "collapse") == 0,
              "%s: region \"%s\"", name, region);
    cr_expect(num(o, "peak_load") > 0, "%s: peak_load not positive", name);

    const cJSON *td = tp_get(o, "tau_deformation");
    cr_expect(cJSON_IsNull(td) || (cJSON_IsNumber(td) && td->valuedouble > 0),
              "%s: tau_deformation neither null nor a positive number", name);

    const cJSON *contacts = tp_get(o, "contacts");
    cr_expect(cJSON_IsArray(contacts) && cJSON_GetArraySize(contacts) >= 1,
              "%s: contacts is not a non-empty array", name);
    const cJSON *c;
    cJSON_ArrayForEach(c, contacts)
    {
        cr_expect(is_number(c, "start") && is_number(c, "end") && is_number(c, "peak_load"),
                  "%s: a contact lacks start, end or peak_load", name);
        cr_expect(num(c, "end") >= num(c, "start"), "%s: a contact ends before it starts", name);
    }
    cr_expect(cJSON_IsBool(tp_get(o, "separated")), "%s: separated is not a boolean", name);

    const cJSON *en = tp_get(o, "energy");
    cr_expect(cJSON_IsObject(en), "%s: energy is not an object", name);
    if (cJSON_IsObject(en)) {
        cr_expect(is_number(tp_get(en, "initial"), "H") && is_number(tp_get(en, "final"), "H"),
                  "%s: energy.initial.H / final.H", name);
        cr_expect(is_number(en, "drift"), "%s: energy.drift", name);
    }

    const cJSON *w = tp_get(o, "warnings");
    cr_expect(cJSON_IsArray(w), "%s: warnings is not an array", name);
    cJSON_ArrayForEach(c, w) cr_expect(cJSON_IsString(c), "%s: a warning is not a string", name);
    const cJSON *wc = tp_get(o, "warning_codes");
    cr_expect(cJSON_IsArray(wc) && cJSON_GetArraySize(wc) == cJSON_GetArraySize(w),
              "%s: warning_codes is not an array beside warnings", name);
    cJSON_ArrayForEach(c, wc) cr_expect(cJSON_IsString(c) && strcmp(c->valuestring, "unknown") != 0,
                                        "%s: a warning code is not a known name", name);

    const cJSON *cost = tp_get(o, "cost");
    cr_expect(cJSON_IsObject(cost) && is_number(cost, "steps") && is_number(cost, "compute_ms"),
              "%s: cost.steps / cost.compute_ms", name);
    cr_expect(cJSON_IsFalse(tp_get(o, "cached")), "%s: cached is not false", name);
}

/* What each shipped example must show beyond the common fields. */
static void check_example(const char *file, const cJSON *o)
{
    const cJSON *cost = tp_get(o, "cost"), *hist = tp_get(o, "history");
    if (strcmp(file, "solve_first_order.json") == 0) {
        /* The README's worked example: m = 6, v = 1, e = 0.01 lies in the
           transition region (docs/model.md, the paper's results). */
        cr_expect_str_eq(str(o, "model"), "first_order");
        cr_expect_str_eq(str(o, "region"), "transition");
    } else if (strcmp(file, "solve_linear.json") == 0) {
        cr_expect_str_eq(str(o, "model"), "linear");
        cr_expect_float_eq(num(o, "cr"), 1.0, 1e-12);
        cr_expect_str_eq(str(o, "region"), "linear");
    } else if (strcmp(file, "solve_collapse.json") == 0) {
        /* Fig. 15: collapse, primary C_R negative, deformation phase longer
           than the linear (pi/2) v sqrt(m). */
        cr_expect_str_eq(str(o, "region"), "collapse");
        cr_expect_lt(num(o, "cr_raw"), 0.0);
        cr_expect_gt(num(o, "tau_deformation"), 3.14159265358979 / 2 * sqrt(15.0));
    } else if (strcmp(file, "solve_alpha.json") == 0) {
        cr_expect_float_eq(num(tp_get(o, "params"), "alpha"), 0.05, 1e-15);
    } else if (strcmp(file, "solve_physical.json") == 0) {
        cr_expect(cJSON_IsObject(tp_get(o, "derived")), "physical: no derived");
        cr_expect(cJSON_IsObject(tp_get(o, "history_si")), "physical: no history_si");
        cr_expect(is_number(o, "peak_load_N"), "physical: no peak_load_N");
        double m = num(tp_get(o, "params"), "m"), v = num(tp_get(o, "params"), "v");
        cr_expect(m > 0.1 && m < 100 && v > 0.1 && v < 100,
                  "physical example: m = %g, v = %g not moderate", m, v);
    } else if (strcmp(file, "solve_options.json") == 0) {
        cr_expect_str_eq(str(o, "integrator"), "adaptive");
        cr_expect_eq(cJSON_GetArraySize(tp_get(hist, "tau")), 50);
    } else if (strcmp(file, "solve_paper.json") == 0) {
        cr_expect_str_eq(str(o, "integrator"), "paper");
        cr_expect_float_eq(num(cost, "step"), 0.001, 1e-15);
        cr_expect_null(hist, "history 0 still gave a history");
    }
}

Test(cli, examples_solve)
{
    char dir[PATH_LEN], path[2 * PATH_LEN];
    const char *const required[] = {
        "solve_first_order.json", "solve_linear.json",  "solve_alpha.json", "solve_collapse.json",
        "solve_physical.json",    "solve_options.json", "solve_paper.json", NULL};
    int seen[7] = {0}, count = 0;
    struct dirent *de;
    DIR *d;

    tp_path(dir, sizeof dir, "api/examples");
    d = opendir(dir);
    cr_assert_not_null(d, "cannot open %s", dir);
    while ((de = readdir(d)) != NULL) {
        size_t n = strlen(de->d_name);
        /* Solve requests are solve_*.json (sweep_*.json: test_sweep_cli). */
        if (strncmp(de->d_name, "solve_", 6) != 0 || n < 11 ||
            strcmp(de->d_name + n - 5, ".json") != 0)
            continue;
        count++;
        for (int i = 0; required[i]; i++)
            if (strcmp(de->d_name, required[i]) == 0)
                seen[i] = 1;
        snprintf(path, sizeof path, "%s/%s", dir, de->d_name);
        const char *args[] = {"solve", path, NULL};
        tp_run_result r;
        tp_run(args, NULL, 0, &r);
        cr_expect_eq(r.status, 0, "%s: exit %d, stdout %.400s stderr %.200s", de->d_name, r.status,
                     r.out, r.err);
        cJSON *o = parse_output(de->d_name, &r);
        if (o && r.status == 0) {
            check_solve_response(de->d_name, o);
            check_example(de->d_name, o);
        }
        cJSON_Delete(o);
        tp_run_free(&r);
    }
    closedir(d);
    cr_expect_geq(count, 5, "only %d examples", count);
    for (int i = 0; required[i]; i++)
        cr_expect(seen[i], "example %s is missing", required[i]);
}

Test(cli, stdin_and_file_agree)
{
    char path[PATH_LEN];
    size_t len = 0;
    tp_path(path, sizeof path, "api/examples/solve_first_order.json");
    char *text = tp_read_file(path, &len);
    cr_assert_not_null(text);
    const char *a1[] = {"solve", path, NULL}, *a2[] = {"solve", "-", NULL}, *a3[] = {"solve", NULL};
    tp_run_result r1, r2, r3;
    tp_run(a1, NULL, 0, &r1);
    tp_run(a2, text, len, &r2);
    tp_run(a3, text, len, &r3);
    cJSON *o1 = cJSON_Parse(r1.out), *o2 = cJSON_Parse(r2.out), *o3 = cJSON_Parse(r3.out);
    cr_assert(o1 && o2 && o3);
    cr_expect_eq(r2.status, 0);
    cr_expect_eq(r3.status, 0);
    cr_expect_eq(num(o1, "cr_raw"), num(o2, "cr_raw"));
    cr_expect_eq(num(o1, "cr_raw"), num(o3, "cr_raw"));
    cJSON_Delete(o1);
    cJSON_Delete(o2);
    cJSON_Delete(o3);
    tp_run_free(&r1);
    tp_run_free(&r2);
    tp_run_free(&r3);
    free(text);
}

Test(cli, bad_requests_catalogue)
{
    char path[PATH_LEN];
    tp_path(path, sizeof path, "tests/data/bad_requests.json");
    char *text = tp_read_file(path, NULL);
    cr_assert_not_null(text, "cannot read %s", path);
    cJSON *cat = cJSON_Parse(text);
    cr_assert(cJSON_IsArray(cat), "%s is not a JSON array", path);
    cr_expect_geq(cJSON_GetArraySize(cat), 35);

    const cJSON *e;
    cJSON_ArrayForEach(e, cat)
    {
        const char *name = str(e, "name"), *field = str(e, "field");
        const cJSON *req = tp_get(e, "request"), *code = tp_get(e, "code");
        cr_assert(cJSON_IsString(req) && name[0] && field[0], "malformed catalogue entry");

        const char *args[] = {"solve", NULL};
        tp_run_result r;
        tp_run(args, req->valuestring, strlen(req->valuestring), &r);
        cr_expect_eq(r.status, 2, "%s: exit %d (expected 2), stdout %.300s", name, r.status, r.out);
        cJSON *o = parse_output(name, &r);
        const cJSON *err = tp_get(o, "error");
        cr_expect(cJSON_IsObject(err), "%s: no error object in %.300s", name, r.out);
        if (cJSON_IsObject(err)) {
            cr_expect_str_eq(str(err, "field"), field, "%s: field \"%s\", expected \"%s\" (%s)",
                             name, str(err, "field"), field, str(err, "message"));
            if (cJSON_IsString(code))
                cr_expect_str_eq(str(err, "code"), code->valuestring,
                                 "%s: code \"%s\", expected \"%s\" (%s)", name, str(err, "code"),
                                 code->valuestring, str(err, "message"));
            cr_expect(str(err, "message")[0], "%s: empty message", name);
        }
        cJSON_Delete(o);
        tp_run_free(&r);
    }
    cJSON_Delete(cat);
    free(text);
}

/* An error object on stdout with the given exit code, code and field. */
static void expect_error(const char *what, const tp_run_result *r, int status, const char *code,
                         const char *field)
{
    cr_expect_eq(r->status, status, "%s: exit %d, expected %d (%.300s)", what, r->status, status,
                 r->out);
    cJSON *o = parse_output(what, r);
    const cJSON *err = tp_get(o, "error");
    cr_expect(cJSON_IsObject(err), "%s: no error object", what);
    if (code)
        cr_expect_str_eq(str(err, "code"), code, "%s: code %s", what, str(err, "code"));
    if (field)
        cr_expect_str_eq(str(err, "field"), field, "%s: field %s", what, str(err, "field"));
    cJSON_Delete(o);
}

static void run_stdin(const char *json, tp_run_result *r)
{
    const char *args[] = {"solve", NULL};
    tp_run(args, json, strlen(json), r);
}

Test(cli, version)
{
    char expected[128];
    const char *args[] = {"--version", NULL};
    tp_run_result r;
    snprintf(expected, sizeof expected, "colimpact %s (models %s, %s, %s)\n", CI_VERSION,
             CI_MODEL_VERSION_LINEAR, CI_MODEL_VERSION_FO, CI_MODEL_VERSION_FE);
    cr_expect_eq(tp_run(args, NULL, 0, &r), 0);
    cr_expect_str_eq(r.out, expected);
    tp_run_free(&r);
}

Test(cli, usage_errors)
{
    const char *unknown[] = {"frobnicate", NULL}, *none[] = {NULL};
    const char *extra[] = {"solve", "a.json", "b.json", NULL};
    tp_run_result r;
    cr_expect_eq(tp_run(unknown, NULL, 0, &r), 2);
    cr_expect_eq(r.out_len, 0u, "usage went to stdout");
    cr_expect_neq(strstr(r.err, "usage"), NULL, "no usage on stderr");
    tp_run_free(&r);
    cr_expect_eq(tp_run(none, NULL, 0, &r), 2);
    cr_expect_neq(strstr(r.err, "usage"), NULL, "no usage on stderr");
    tp_run_free(&r);
    cr_expect_eq(tp_run(extra, NULL, 0, &r), 2);
    tp_run_free(&r);
}

/* serve with a bad option refuses to start (exit 2) instead of serving. */
Test(cli, serve_bad_options)
{
    const char *const bad[][3] = {{"--port", "70000", NULL},
                                  {"--threads", "0", NULL},
                                  {"--bogus", "1", NULL},
                                  {"--port", NULL, NULL},
                                  {"--bind", "not-an-ip", NULL}};
    const int want[] = {2, 2, 2, 2, 1};
    for (int i = 0; i < 5; i++) {
        const char *args[] = {"serve", bad[i][0], bad[i][1], "--db", "/tmp/ci-never.db", NULL};
        if (!bad[i][1]) {
            args[2] = NULL;
        }
        tp_run_result r;
        tp_run(args, NULL, 0, &r);
        cr_expect_eq(r.status, want[i], "serve %s %s: exit %d, stderr %.200s", bad[i][0],
                     bad[i][1] ? bad[i][1] : "", r.status, r.err);
        tp_run_free(&r);
    }
}

Test(cli, missing_file)
{
    const char *args[] = {"solve", "/nonexistent/colimpact/request.json", NULL};
    tp_run_result r;
    tp_run(args, NULL, 0, &r);
    expect_error("missing file", &r, 2, "io_error", "file");
    tp_run_free(&r);
}

/* A valid request padded with spaces to n bytes. */
static char *padded(size_t n)
{
    static const char req[] = "{\"model\":\"linear\",\"params\":{\"m\":6,\"v\":1}}";
    char *b = malloc(n + 1);
    cr_assert_not_null(b);
    memset(b, ' ', n);
    memcpy(b, req, sizeof req - 1);
    b[n] = '\0';
    return b;
}

Test(cli, body_size_limit)
{
    const char *args[] = {"solve", NULL};
    tp_run_result r;
    char *ok = padded(HD_MAX_BODY), *big = padded(HD_MAX_BODY + 1);
    tp_run(args, ok, HD_MAX_BODY, &r);
    cr_expect_eq(r.status, 0, "a body of exactly 1 MiB is refused: %.200s", r.out);
    tp_run_free(&r);
    tp_run(args, big, HD_MAX_BODY + 1, &r);
    expect_error("1 MiB + 1", &r, 2, "too_large", "body");
    tp_run_free(&r);
    free(ok);
    free(big);
}

Test(cli, computation_failures_exit_1)
{
    tp_run_result r;
    /* The default scheme (rk4) is conditionally stable (dtau < 2 sqrt(2)/omega_max,
       about 2.8 here): a step of 5 must be refused, never answered with numbers. */
    run_stdin("{\"model\":\"first_order\",\"params\":{\"m\":6,\"v\":1,\"e\":0.01},"
              "\"options\":{\"step\":5}}",
              &r);
    expect_error("unstable step", &r, 1, "unstable_step", "options.step");
    tp_run_free(&r);
    run_stdin("{\"model\":\"first_order\",\"params\":{\"m\":6,\"v\":1,\"e\":0.01},"
              "\"options\":{\"max_steps\":10}}",
              &r);
    expect_error("max_steps", &r, 1, "limit_exceeded", "options.max_steps");
    tp_run_free(&r);
    /* fe needs eps_E (the axial waves' scale): a bad request naming it */
    run_stdin("{\"model\":\"fe\",\"params\":{\"m\":6,\"v\":1,\"e\":0.01}}", &r);
    expect_error("fe", &r, 2, "invalid_request", "params.eps_E");
    tp_run_free(&r);
}

/* The README's worked example: the default answer's
 * C_R agrees with the adaptive reference to 1e-4 and the region is
 * transition. */
Test(cli, worked_example_matches_reference)
{
    const char *def = "{\"model\":\"first_order\",\"params\":{\"m\":6,\"v\":1,\"e\":0.01,"
                      "\"alpha\":0}}";
    const char *ref = "{\"model\":\"first_order\",\"params\":{\"m\":6,\"v\":1,\"e\":0.01,"
                      "\"alpha\":0},\"options\":{\"integrator\":\"adaptive\","
                      "\"tolerance\":1e-12,\"history\":0}}";
    const char *args[] = {"solve", NULL};
    double cr[2];
    const char *reqs[2] = {def, ref};
    for (int k = 0; k < 2; k++) {
        tp_run_result r;
        tp_run(args, reqs[k], strlen(reqs[k]), &r);
        cr_assert_eq(r.status, 0, "exit %d: %.300s", r.status, r.out);
        cJSON *o = cJSON_Parse(r.out);
        cr_assert_not_null(o);
        const cJSON *c = tp_get(o, "cr"), *reg = tp_get(o, "region");
        cr_assert(cJSON_IsNumber(c) && cJSON_IsString(reg));
        cr[k] = c->valuedouble;
        cr_assert_str_eq(reg->valuestring, "transition");
        cJSON_Delete(o);
        tp_run_free(&r);
    }
    cr_assert(fabs(cr[0] - cr[1]) < 1e-4, "default %.8f vs adaptive %.8f", cr[0], cr[1]);
}

/* Sweep examples: exit 0, one point per value, in order, each with C_R and
 * its region or an error; a sweep equals the single solves of its points. */
Test(cli, sweep_examples_and_equivalence)
{
    char path[2 * PATH_LEN];
    tp_path(path, sizeof path, "api/examples/sweep_m.json");
    const char *args[] = {"sweep", path, NULL};
    tp_run_result r;
    tp_run(args, NULL, 0, &r);
    cr_assert_eq(r.status, 0, "exit %d: %.300s", r.status, r.out);
    cJSON *o = cJSON_Parse(r.out);
    cr_assert_not_null(o);
    const cJSON *pts = tp_get(o, "points");
    cr_assert(cJSON_IsArray(pts) && cJSON_GetArraySize(pts) >= 10);
    double prev_m = 0;
    int regions_seen[3] = {0, 0, 0};
    for (const cJSON *p = pts->child; p; p = p->next) {
        double m = tp_get(p, "m")->valuedouble;
        cr_assert(m > prev_m, "points out of order");
        prev_m = m;
        const cJSON *reg = tp_get(p, "region");
        cr_assert(cJSON_IsString(reg), "point m=%g has no region", m);
        for (int k = 0; k < 3; k++)
            regions_seen[k] += strcmp(reg->valuestring, ci_region_name((ci_region)k)) == 0;
    }
    cr_assert(regions_seen[0] && regions_seen[1] && regions_seen[2],
              "the example should cross all three regions");
    /* the 5th point solved alone (cr_only does not change C_R) */
    const cJSON *p5 = cJSON_GetArrayItem(pts, 4);
    char req[256];
    snprintf(req, sizeof req,
             "{\"params\":{\"m\":%.17g,\"v\":1,\"e\":0.01},\"options\":{\"history\":0}}",
             tp_get(p5, "m")->valuedouble);
    const char *sargs[] = {"solve", NULL};
    tp_run_result s1;
    tp_run(sargs, req, strlen(req), &s1);
    cr_assert_eq(s1.status, 0);
    cJSON *so = cJSON_Parse(s1.out);
    cr_assert_eq(tp_get(so, "cr_raw")->valuedouble, tp_get(p5, "cr_raw")->valuedouble);
    cr_assert_eq(tp_get(so, "peak_load_primary")->valuedouble,
                 tp_get(p5, "peak_load")->valuedouble);
    cJSON_Delete(so);
    tp_run_free(&s1);
    cJSON_Delete(o);
    tp_run_free(&r);
}

Test(cli, sweep_bad_requests)
{
    static const struct {
        const char *req, *field;
    } bad[] = {
        {"{\"values\":[1,2],\"fixed\":{\"v\":1}}", "vary"},
        {"{\"vary\":\"x\",\"values\":[1,2],\"fixed\":{\"v\":1}}", "vary"},
        {"{\"vary\":\"m\",\"fixed\":{\"v\":1}}", "values"},
        {"{\"vary\":\"m\",\"values\":[],\"fixed\":{\"v\":1}}", "values"},
        {"{\"vary\":\"m\",\"values\":[1,\"a\"],\"fixed\":{\"v\":1}}", "values[1]"},
        {"{\"vary\":\"m\",\"values\":[1,-2],\"fixed\":{\"v\":1}}", "values[1]"},
        {"{\"vary\":\"m\",\"values\":[1,2]}", "fixed"},
        {"{\"vary\":\"m\",\"values\":[1,2],\"fixed\":{}}", "fixed.v"},
        {"{\"vary\":\"m\",\"values\":[1,2],\"fixed\":{\"v\":-1}}", "fixed.v"},
        {"{\"vary\":\"m\",\"values\":{\"from\":0,\"to\":1,\"points\":5},\"fixed\":{\"v\":1}}",
         "values.from"},
        {"{\"vary\":\"m\",\"values\":{\"from\":1,\"to\":9,\"points\":1},\"fixed\":{\"v\":1}}",
         "values.points"},
        {"{\"vary\":\"m\",\"values\":[1],\"fixed\":{\"v\":1},\"extra\":1}", "extra"},
        {"{\"vary\":\"m\",\"values\":[1],\"fixed\":{\"v\":1},\"model\":\"fe\"}", "fixed.eps_E"},
        {"{\"vary\":\"m\",\"values\":[1],\"fixed\":{\"v\":1},\"model\":\"fem\"}", "model"},
    };
    const char *args[] = {"sweep", NULL};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        tp_run_result r;
        tp_run(args, bad[i].req, strlen(bad[i].req), &r);
        expect_error(bad[i].req, &r, 2, NULL, bad[i].field);
        tp_run_free(&r);
    }
}

/* The sweep picture example through the command line: an SVG document
 * with its two panels, the legend and the caption. */
Test(cli, sweep_picture_example)
{
    char path[2 * PATH_LEN];
    tp_path(path, sizeof path, "api/examples/sweep_m_svg.json");
    const char *args[] = {"sweep", path, NULL};
    tp_run_result r;
    tp_run(args, NULL, 0, &r);
    cr_assert_eq(r.status, 0, "exit %d: %.300s", r.status, r.out);
    cr_assert(strncmp(r.out, "<svg", 4) == 0, "%.200s", r.out);
    const char *words[] = {"<g class=\"plot\" id=\"cr\">",
                           "<g class=\"plot\" id=\"peak_load\">",
                           "<g class=\"legend\">",
                           "<g class=\"caption\">",
                           "Model first_order; 24 points along m.",
                           "</svg>"};
    for (int k = 0; k < 6; k++)
        cr_assert(strstr(r.out, words[k]) != NULL, "svg lacks %s", words[k]);
    tp_run_free(&r);
}

/* Regions examples through the command line: the curves as JSON, or the
 * map as SVG with its regions named and the Euler line dashed. */
Test(cli, regions_examples)
{
    char path[2 * PATH_LEN];
    tp_path(path, sizeof path, "api/examples/regions_fig10.json");
    const char *args[] = {"regions", path, NULL};
    tp_run_result r;
    tp_run(args, NULL, 0, &r);
    cr_assert_eq(r.status, 0, "exit %d: %.300s", r.status, r.out);
    cJSON *o = cJSON_Parse(r.out);
    cr_assert_not_null(o);
    const char *keys[] = {"linear_transition", "transition_collapse", "euler"};
    for (int k = 0; k < 3; k++) {
        const cJSON *c = tp_get(o, keys[k]);
        cr_assert(cJSON_IsArray(c) && cJSON_GetArraySize(c) >= 1, "%s empty", keys[k]);
        cr_assert(cJSON_GetArraySize(cJSON_GetArrayItem(c, 0)) >= 5, "%s too short", keys[k]);
    }
    cJSON_Delete(o);
    tp_run_free(&r);

    tp_path(path, sizeof path, "api/examples/regions_fig11_svg.json");
    tp_run(args, NULL, 0, &r);
    cr_assert_eq(r.status, 0, "exit %d", r.status);
    cr_assert(strncmp(r.out, "<svg", 4) == 0);
    const char *words[] = {"linear",           "transition",   "collapse",
                           "stroke-dasharray", "alpha = 0.05", "</svg>"};
    for (int k = 0; k < 6; k++)
        cr_assert(strstr(r.out, words[k]) != NULL, "svg lacks %s", words[k]);
    tp_run_free(&r);
}
