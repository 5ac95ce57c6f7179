/*
 * test_output.c - the answer writers: the text buffer, the JSON writer
 * against cJSON's printer (same bytes), the Accept header, and the output
 * choices of a solve (options.fields, options.history_series, "format":
 * "csv") against the full answer of the same request.
 */
#include <criterion/criterion.h>

#include <cjson/cJSON.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "handler.h"
#include "jsonw.h"
#include "output.h"
#include "strbuf.h"

/* ---- strbuf ---------------------------------------------------------------- */

Test(strbuf, grows_and_keeps_every_byte)
{
    strbuf b = STRBUF_INIT;
    char expect[70000];
    size_t n = 0;
    for (int i = 0; i < 10000; i++) {
        int k = snprintf(expect + n, sizeof expect - n, "%d,", i);
        if (i % 3 == 0)
            sb_printf(&b, "%d,", i);
        else if (i % 3 == 1)
            sb_long(&b, i), sb_putc(&b, ',');
        else
            sb_put(&b, expect + n, (size_t)k);
        n += (size_t)k;
    }
    cr_assert_eq(b.len, n);
    cr_assert_eq(strlen(b.s), n, "NUL-terminated at its length");
    char *s = sb_finish(&b);
    cr_assert_not_null(s);
    cr_assert_eq(memcmp(s, expect, n), 0);
    cr_assert_null(b.s, "empty after finish");
    free(s);
}

Test(strbuf, integers_as_printf_writes_them)
{
    const long xs[] = {0,        1,         -1,         9,           10,
                       -10,      123456789, -987654321, 2147483647L, -2147483647L - 1,
                       LONG_MAX, LONG_MIN};
    for (size_t i = 0; i < sizeof xs / sizeof xs[0]; i++) {
        strbuf b = STRBUF_INIT;
        char want[32];
        sb_long(&b, xs[i]);
        snprintf(want, sizeof want, "%ld", xs[i]);
        cr_expect_str_eq(b.s, want);
        sb_free(&b);
    }
}

Test(strbuf, a_failed_buffer_gives_null_and_stays_failed)
{
    strbuf b = STRBUF_INIT;
    sb_puts(&b, "abc");
    cr_assert_eq(sb_reserve(&b, (size_t)-1 / 2), -1, "an impossible size fails");
    sb_puts(&b, "def");
    cr_expect_eq(b.len, 3, "appends after a failure do nothing");
    cr_expect_null(sb_finish(&b));
    char *empty = sb_finish(&b);
    cr_assert_not_null(empty, "a new empty buffer gives \"\"");
    cr_expect_str_eq(empty, "");
    free(empty);
}

/* ---- the JSON writer against cJSON ------------------------------------------- */

static uint64_t next(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

Test(jsonw, strings_escaped_as_cjson_escapes_them)
{
    uint64_t seed = 7;
    for (int t = 0; t < 2000; t++) {
        char s[64];
        int n = 1 + (int)(next(&seed) % 60);
        for (int i = 0; i < n; i++) { /* every byte but NUL, control characters often */
            uint64_t r = next(&seed);
            s[i] = (char)(r % 4 == 0 ? 1 + r / 4 % 31 : 1 + r / 4 % 255);
        }
        s[n] = '\0';
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "k", s);
        char *want = cJSON_PrintUnformatted(o);
        strbuf b = STRBUF_INIT;
        jwriter w;
        jw_init(&w, &b);
        jw_obj(&w, NULL);
        jw_str(&w, "k", s, sizeof s);
        jw_end_obj(&w);
        char *got = sb_finish(&b);
        cr_assert_str_eq(got, want, "string %d", t);
        free(got);
        free(want);
        cJSON_Delete(o);
    }
}

Test(jsonw, nesting_commas_and_literals_as_cjson_prints_them)
{
    cJSON *o = cJSON_CreateObject(), *a, *in;
    cJSON_AddItemToObject(o, "a", a = cJSON_CreateArray());
    cJSON_AddItemToArray(a, cJSON_CreateObject());
    cJSON_AddItemToArray(a, in = cJSON_CreateObject());
    cJSON_AddItemToObject(in, "t", cJSON_CreateTrue());
    cJSON_AddItemToObject(in, "f", cJSON_CreateFalse());
    cJSON_AddItemToObject(in, "n", cJSON_CreateNull());
    cJSON_AddItemToObject(o, "e", cJSON_CreateArray());
    cJSON_AddItemToObject(o, "r", cJSON_CreateRaw("[1,2]"));
    cJSON_AddItemToObject(o, "s", cJSON_CreateString(""));
    char *want = cJSON_PrintUnformatted(o);

    strbuf b = STRBUF_INIT;
    jwriter w;
    jw_init(&w, &b);
    jw_obj(&w, NULL);
    jw_arr(&w, "a");
    jw_obj(&w, NULL);
    jw_end_obj(&w);
    jw_obj(&w, NULL);
    jw_bool(&w, "t", 1);
    jw_bool(&w, "f", 0);
    jw_str_or_null(&w, "n", "", 8);
    jw_end_obj(&w);
    jw_end_arr(&w);
    jw_arr(&w, "e");
    jw_end_arr(&w);
    jw_raw(&w, "r", "[1,2]", 5);
    jw_str(&w, "s", "", 8);
    jw_end_obj(&w);
    char *got = sb_finish(&b);
    cr_expect_str_eq(got, want);
    free(got);
    free(want);
    cJSON_Delete(o);
}

Test(jsonw, number_arrays_read_back_exactly)
{
    double x[257];
    uint64_t seed = 3;
    for (int i = 0; i < 257; i++) {
        uint64_t bits = next(&seed);
        memcpy(&x[i], &bits, sizeof bits);
        if (!isfinite(x[i]))
            x[i] = (double)i;
    }
    x[0] = NAN;
    strbuf b = STRBUF_INIT;
    jwriter w;
    jw_init(&w, &b);
    jw_obj(&w, NULL);
    jw_num_array(&w, "x", x, 257, 1.0);
    jw_end_obj(&w);
    char *got = sb_finish(&b);
    cJSON *o = cJSON_Parse(got);
    cr_assert_not_null(o, "%.200s", got);
    const cJSON *a = cJSON_GetObjectItemCaseSensitive(o, "x");
    cr_assert_eq(cJSON_GetArraySize(a), 257);
    cr_expect(cJSON_IsNull(cJSON_GetArrayItem(a, 0)), "NaN is null");
    /* cJSON reads numbers with its own rounding: read them with strtod. */
    const char *p = strchr(got, '[') + 1;
    p = strchr(p, ',') + 1; /* past null */
    for (int i = 1; i < 257; i++) {
        char *end;
        double y = strtod(p, &end);
        cr_assert(memcmp(&y, &x[i], sizeof y) == 0, "element %d: %.17g read back as %.17g", i, x[i],
                  y);
        p = end + 1;
    }
    free(got);
    cJSON_Delete(o);
}

Test(jsonw, too_deep_nesting_fails_the_buffer)
{
    strbuf b = STRBUF_INIT;
    jwriter w;
    jw_init(&w, &b);
    for (int i = 0; i < JW_MAX_DEPTH + 2; i++)
        jw_arr(&w, NULL);
    cr_expect_null(sb_finish(&b));
}

/* ---- Accept ------------------------------------------------------------------- */

Test(output, accept_header_prefers_what_it_ranks_highest)
{
    static const struct {
        const char *accept;
        hd_format want;
    } cases[] = {
        {NULL, HD_FORMAT_JSON},
        {"", HD_FORMAT_JSON},
        {"*/*", HD_FORMAT_JSON},
        {"application/json", HD_FORMAT_JSON},
        {"text/csv", HD_FORMAT_CSV},
        {"TEXT/CSV", HD_FORMAT_CSV},
        {"text/csv; charset=utf-8", HD_FORMAT_CSV},
        {"text/*", HD_FORMAT_CSV},
        {"text/csv, application/json", HD_FORMAT_JSON}, /* a tie: JSON, the default */
        {"text/csv, application/json;q=0.5", HD_FORMAT_CSV},
        {"application/json;q=0.9, text/csv", HD_FORMAT_CSV},
        {"text/csv;q=0, */*", HD_FORMAT_JSON},
        {"text/csv;q=0.2, */*;q=0.1", HD_FORMAT_CSV},
        {"text/html, image/png", HD_FORMAT_JSON},
        {"text/csvx", HD_FORMAT_JSON},
        {" text/csv ;q=1.0 ", HD_FORMAT_CSV},
        {"image/svg+xml", HD_FORMAT_SVG},
        {"IMAGE/SVG+XML", HD_FORMAT_SVG},
        {"image/*", HD_FORMAT_SVG},
        {"image/svg+xml, application/json", HD_FORMAT_JSON}, /* a tie: JSON */
        {"image/svg+xml, text/csv", HD_FORMAT_CSV},          /* a tie: the table */
        {"image/svg+xml;q=0.5, application/json;q=0.4", HD_FORMAT_SVG},
        {"image/svg+xml;q=0, */*", HD_FORMAT_JSON},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++)
        cr_expect_eq(hd_format_from_accept(cases[i].accept), cases[i].want, "Accept: %s",
                     cases[i].accept ? cases[i].accept : "(none)");
}

/* ---- output choices of a solve ------------------------------------------------ */

static hd_reply solve_as(const char *json, hd_accept accept)
{
    hd_reply r;
    hd_solve_as(json, strlen(json), NULL, accept, &r, NULL);
    cr_assert_not_null(r.body);
    return r;
}

static cJSON *parse_ok(const char *json)
{
    hd_reply r = solve_as(json, HD_ACCEPT_JSON);
    cr_assert_eq(r.http_status, 200, "%s -> %d %s", json, r.http_status, r.body);
    cr_assert_null(r.content_type, "a JSON answer");
    cJSON *o = cJSON_Parse(r.body);
    free(r.body);
    cr_assert_not_null(o);
    return o;
}

static void expect_error(const char *json, hd_accept accept, int status, const char *field)
{
    hd_reply r = solve_as(json, accept);
    cJSON *o = cJSON_Parse(r.body);
    const cJSON *e = cJSON_GetObjectItemCaseSensitive(o, "error");
    const cJSON *f = cJSON_GetObjectItemCaseSensitive(e, "field");
    cr_expect_eq(r.http_status, status, "%s -> %d %s", json, r.http_status, r.body);
    cr_expect(cJSON_IsString(f) && strcmp(f->valuestring, field) == 0, "%s: field in %s", json,
              r.body);
    cr_expect_null(r.content_type, "errors are JSON");
    cJSON_Delete(o);
    free(r.body);
}

#define BASE "\"model\":\"first_order\",\"params\":{\"m\":6,\"v\":1,\"e\":0.01,\"alpha\":0}"

Test(output, fields_keep_exactly_the_members_named_and_the_always_ones)
{
    cJSON *full = parse_ok("{" BASE ",\"options\":{\"history\":20}}");
    cJSON *part = parse_ok("{" BASE ",\"options\":{\"history\":20,\"fields\":[\"region\",\"cr\","
                           "\"energy\",\"history\"]}}");
    const char *kept[] = {"model",         "cr",      "region", "energy", "warnings",
                          "warning_codes", "history", "cached"};
    int n = 0;
    for (const cJSON *c = part->child; c; c = c->next, n++) {
        cr_assert(n < 8, "more members than asked for: %s", c->string);
        cr_expect_str_eq(c->string, kept[n], "member %d in the answer's order", n);
        char *a = cJSON_PrintUnformatted(c);
        char *b = cJSON_PrintUnformatted(cJSON_GetObjectItemCaseSensitive(full, c->string));
        cr_expect_str_eq(a, b, "%s as in the full answer", c->string);
        free(a);
        free(b);
    }
    cr_expect_eq(n, 8);
    cJSON_Delete(full);
    cJSON_Delete(part);
}

Test(output, history_series_choose_the_series_of_both_histories)
{
    const char *phys =
        "{\"model\":\"first_order\",\"physical\":{\"E\":70e9,\"rho\":2700,\"A\":1e-4,"
        "\"r\":0.01,\"L\":1,\"mass\":10,\"v0\":5},\"options\":{\"history\":10%s}}";
    char a[512], b[512];
    snprintf(a, sizeof a, phys, "");
    snprintf(b, sizeof b, phys, ",\"history_series\":[\"contact\",\"P\"]");
    cJSON *full = parse_ok(a), *part = parse_ok(b);
    static const char *const names[2][3] = {{"history", "P", "contact"},
                                            {"history_si", "P_N", "contact"}};
    for (int h = 0; h < 2; h++) {
        const cJSON *hp = cJSON_GetObjectItemCaseSensitive(part, names[h][0]);
        const cJSON *hf = cJSON_GetObjectItemCaseSensitive(full, names[h][0]);
        cr_assert_eq(cJSON_GetArraySize(hp), 2, "%s has the two series", names[h][0]);
        cr_expect_str_eq(hp->child->string, names[h][1], "in the answer's order");
        cr_expect_str_eq(hp->child->next->string, names[h][2]);
        for (const cJSON *s = hp->child; s; s = s->next) {
            char *x = cJSON_PrintUnformatted(s);
            char *y = cJSON_PrintUnformatted(cJSON_GetObjectItemCaseSensitive(hf, s->string));
            cr_expect_str_eq(x, y, "%s.%s", names[h][0], s->string);
            free(x);
            free(y);
        }
    }
    cJSON_Delete(full);
    cJSON_Delete(part);
}

/* The numbers of CSV row i, column c (0-based), by strtod. */
static double csv_cell(const char *csv, int row, int col)
{
    const char *p = csv;
    for (int i = 0; i <= row; i++)
        p = strchr(p, '\n') + 1; /* row 0 follows the header */
    for (int c = 0; c < col; c++)
        p = strchr(p, ',') + 1;
    return strtod(p, NULL);
}

Test(output, csv_is_the_history_table_with_si_columns_for_physical_input)
{
    const char *req = "{\"model\":\"first_order\",\"physical\":{\"E\":70e9,\"rho\":2700,\"A\":1e-4,"
                      "\"r\":0.01,\"L\":1,\"mass\":10,\"v0\":5},\"options\":{\"history\":25}%s}";
    char j[512], c[512];
    snprintf(j, sizeof j, req, "");
    snprintf(c, sizeof c, req, ",\"format\":\"csv\"");
    cJSON *full = parse_ok(j);
    hd_reply r = solve_as(c, HD_ACCEPT_JSON);
    cr_assert_eq(r.http_status, 200, "%s", r.body);
    cr_assert_not_null(r.content_type);
    cr_expect(strncmp(r.content_type, "text/csv", 8) == 0, "%s", r.content_type);
    const char *header = "tau,u0,du0,f,P,P1,contact,t_s,u0_m,du0_ms,f_m,P_N,P1_N\n";
    cr_assert(strncmp(r.body, header, strlen(header)) == 0, "header: %.100s", r.body);
    int rows = 0;
    for (const char *p = r.body; *p; p++)
        rows += *p == '\n';
    cr_expect_eq(rows, 26, "a header and 25 rows");
    static const char *const cols[13][2] = {
        {"history", "tau"},       {"history", "u0"},     {"history", "du0"},
        {"history", "f"},         {"history", "P"},      {"history", "P1"},
        {"history", "contact"},   {"history_si", "t_s"}, {"history_si", "u0_m"},
        {"history_si", "du0_ms"}, {"history_si", "f_m"}, {"history_si", "P_N"},
        {"history_si", "P1_N"}};
    for (int i = 0; i < 25; i++) {
        for (int k = 0; k < 13; k++) {
            const cJSON *s = cJSON_GetObjectItemCaseSensitive(
                cJSON_GetObjectItemCaseSensitive(full, cols[k][0]), cols[k][1]);
            double want = cJSON_GetArrayItem(s, i)->valuedouble, got = csv_cell(r.body, i, k);
            /* The same writer and the same double: equal, not close. */
            cr_expect(got == want, "row %d %s.%s: %.17g vs %.17g", i, cols[k][0], cols[k][1], got,
                      want);
        }
    }
    free(r.body);

    /* Accept: text/csv gives the same table; "format":"json" overrides it. */
    snprintf(c, sizeof c, req, ",\"format\":\"csv\"");
    hd_reply a = solve_as(c, HD_ACCEPT_JSON);
    hd_reply b = solve_as(j, HD_ACCEPT_CSV);
    cr_expect_str_eq(a.body, b.body);
    snprintf(c, sizeof c, req, ",\"format\":\"json\"");
    hd_reply d = solve_as(c, HD_ACCEPT_CSV);
    cr_expect_null(d.content_type, "the request's format wins over Accept");
    free(a.body);
    free(b.body);
    free(d.body);
    cJSON_Delete(full);
}

Test(output, csv_columns_follow_history_series)
{
    hd_reply r = solve_as("{" BASE ",\"format\":\"csv\",\"options\":{\"history\":5,"
                          "\"history_series\":[\"P\",\"tau\"]}}",
                          HD_ACCEPT_JSON);
    cr_assert_eq(r.http_status, 200, "%s", r.body);
    cr_expect(strncmp(r.body, "tau,P\n", 6) == 0, "%.40s", r.body);
    free(r.body);
}

Test(output, bad_output_choices_are_400s_naming_the_field)
{
    expect_error("{" BASE ",\"options\":{\"fields\":[\"cr\",\"crr\"]}}", HD_ACCEPT_JSON, 400,
                 "options.fields");
    expect_error("{" BASE ",\"options\":{\"fields\":[]}}", HD_ACCEPT_JSON, 400, "options.fields");
    expect_error("{" BASE ",\"options\":{\"fields\":\"cr\"}}", HD_ACCEPT_JSON, 400,
                 "options.fields");
    expect_error("{" BASE ",\"options\":{\"fields\":[\"cr\",\"cr\"]}}", HD_ACCEPT_JSON, 400,
                 "options.fields");
    expect_error("{" BASE ",\"options\":{\"fields\":[1]}}", HD_ACCEPT_JSON, 400, "options.fields");
    expect_error("{" BASE ",\"options\":{\"history_series\":[\"Q\"]}}", HD_ACCEPT_JSON, 400,
                 "options.history_series");
    expect_error("{" BASE ",\"format\":\"xml\"}", HD_ACCEPT_JSON, 400, "format");
    expect_error("{" BASE ",\"format\":\"csv\",\"options\":{\"history\":0}}", HD_ACCEPT_JSON, 400,
                 "options.history");
    expect_error("{" BASE ",\"options\":{\"history\":0}}", HD_ACCEPT_CSV, 400, "options.history");
    expect_error("{" BASE ",\"format\":\"csv\",\"options\":{\"fields\":[\"cr\"]}}", HD_ACCEPT_JSON,
                 400, "options.fields");
    expect_error("{" BASE ",\"format\":\"csv\"}", HD_ACCEPT_JSON_ONLY, 400, "format");
}

Test(output, output_choices_change_the_cache_key_only_when_given)
{
    const char *plain = "{" BASE "}";
    const char *json = "{" BASE ",\"format\":\"json\",\"options\":{}}";
    const char *fields = "{" BASE ",\"options\":{\"fields\":[\"cr\"]}}";
    const char *csv = "{" BASE ",\"format\":\"csv\"}";
    const char *reqs[4] = {plain, json, fields, csv};
    char *keys[4];
    for (int i = 0; i < 4; i++) {
        hd_solve_req rq;
        hd_reply err = {0, NULL, NULL};
        cr_assert_eq(hd_parse_solve(reqs[i], strlen(reqs[i]), &rq, &err), 0, "%s", err.body);
        keys[i] = hd_canonical_request(&rq);
        cr_assert_not_null(keys[i]);
    }
    cr_expect_str_eq(keys[0], keys[1], "format json and empty options are the default");
    cr_expect(strstr(keys[0], "output") == NULL, "no output part by default: %s", keys[0]);
    cr_expect_str_neq(keys[0], keys[2]);
    cr_expect_str_neq(keys[0], keys[3]);
    cr_expect_str_neq(keys[2], keys[3]);
    for (int i = 0; i < 4; i++)
        free(keys[i]);
}
