/* test_http_strict.c - the intake rules of server/http_strict.h without a
 * server: which header sets are refused, with which status and field, which
 * request targets, which media types count as JSON. */
#include "http_strict.h"

#include <criterion/criterion.h>
#include <string.h>

/* The refusal of a request whose header lines are names[i]: values[i]. */
static hs_refusal check(const char *const *names, const char *const *values, int n, int http10)
{
    hs_headers h;
    hs_refusal r;
    memset(&h, 0, sizeof h);
    memset(&r, 0, sizeof r);
    for (int i = 0; i < n; i++)
        hs_headers_add(&h, names[i], values[i]);
    int refused = hs_check_headers(&h, http10, &r);
    cr_assert_eq(refused, r.status != 0);
    return r;
}

Test(http_strict, plain_requests_pass)
{
    const char *n1[] = {"Host", "Content-Type", "Content-Length"};
    const char *v1[] = {"x", "application/json", "12"};
    cr_assert_eq(check(n1, v1, 3, 0).status, 0);
    const char *n2[] = {"host", "transfer-encoding"};
    const char *v2[] = {"x", "Chunked"};
    cr_assert_eq(check(n2, v2, 2, 0).status, 0);
    /* HTTP/1.0 needs no Host */
    cr_assert_eq(check(NULL, NULL, 0, 1).status, 0);
}

Test(http_strict, framing_conflicts_are_400_naming_the_header)
{
    const char *n1[] = {"Host", "Content-Length", "content-length"};
    const char *v1[] = {"x", "5", "5"};
    hs_refusal r = check(n1, v1, 3, 0);
    cr_assert_eq(r.status, 400);
    cr_assert_str_eq(r.code, "bad_request");
    cr_assert_str_eq(r.field, "Content-Length");
    cr_assert(r.close);

    const char *n2[] = {"Host", "Transfer-Encoding", "Content-Length"};
    const char *v2[] = {"x", "chunked", "5"};
    r = check(n2, v2, 3, 0);
    cr_assert_eq(r.status, 400);
    cr_assert_str_eq(r.field, "Content-Length");
    cr_assert(strstr(r.message, "Transfer-Encoding"), "%s", r.message);

    const char *n3[] = {"Host", "Transfer-Encoding", "Transfer-Encoding"};
    const char *v3[] = {"x", "chunked", "chunked"};
    r = check(n3, v3, 3, 0);
    cr_assert_eq(r.status, 400);
    cr_assert_str_eq(r.field, "Transfer-Encoding");

    const char *n4[] = {"Transfer-Encoding"};
    const char *v4[] = {"chunked"};
    r = check(n4, v4, 1, 1); /* HTTP/1.0 */
    cr_assert_eq(r.status, 400);
    cr_assert_str_eq(r.field, "Transfer-Encoding");
}

Test(http_strict, whitespace_in_a_name_is_refused_before_anything)
{
    /* "Transfer-Encoding : chunked" as the library splits it */
    const char *n[] = {"Host", "Transfer-Encoding ", "Content-Length"};
    const char *v[] = {"x", "chunked", "5"};
    hs_refusal r = check(n, v, 3, 0);
    cr_assert_eq(r.status, 400);
    cr_assert_str_eq(r.field, "Transfer-Encoding");
    cr_assert(strstr(r.message, "not a token"), "%s", r.message);
    const char *n2[] = {"Host", "X\x01Y"};
    const char *v2[] = {"x", "1"};
    r = check(n2, v2, 2, 0);
    cr_assert_eq(r.status, 400);
    cr_assert_str_eq(r.field, "X?Y"); /* printable in the JSON */
}

Test(http_strict, transfer_codings)
{
    static const struct {
        const char *te;
        int status;
    } cases[] = {
        {"chunked", 0},
        {"CHUNKED", 0},
        {"gzip", 501},
        {"gzip, chunked", 501},
        {"chunked;x=1", 501},
        {"identity", 501},
        {"chunked, chunked", 400},
        {" chunked ", 400},
        {"chunked,", 400},
        {"", 400},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const char *n[] = {"Host", "Transfer-Encoding"};
        const char *v[] = {"x", cases[i].te};
        hs_refusal r = check(n, v, 2, 0);
        cr_assert_eq(r.status, cases[i].status, "\"%s\": %d %s", cases[i].te, r.status, r.message);
        if (r.status) {
            cr_assert_str_eq(r.field, "Transfer-Encoding");
            cr_assert_str_eq(r.code, r.status == 501 ? "not_implemented" : "bad_request");
        }
    }
}

Test(http_strict, host)
{
    hs_refusal r = check(NULL, NULL, 0, 0);
    cr_assert_eq(r.status, 400);
    cr_assert_str_eq(r.field, "Host");
    const char *n[] = {"Host", "HOST"};
    const char *v[] = {"a", "b"};
    r = check(n, v, 2, 1);
    cr_assert_eq(r.status, 400);
    cr_assert_str_eq(r.field, "Host");
}

Test(http_strict, request_targets)
{
    static const struct {
        const char *t;
        size_t len;
        int refused;
    } cases[] = {
        {"/healthz", 8, 0},
        {"/v1/classify?m=6&v=1", 20, 0},
        {"/heal%74hz", 10, 0},
        {"/a%2500", 7, 0}, /* "%25" then "00": a literal "%00" text, no NUL */
        {"/healthz%00abc", 14, 1},
        {"/x?m=6%00", 9, 1},
        {"/healthz\0abc", 12, 1},
        {"/a b", 4, 1},
        {"/a\tb", 4, 1},
        {"/a\x7f", 3, 1},
        {"/caf\xc3\xa9", 6, 1},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        hs_refusal r;
        memset(&r, 0, sizeof r);
        cr_assert_eq(hs_check_target(cases[i].t, cases[i].len, &r), cases[i].refused, "case %zu",
                     i);
        if (cases[i].refused) {
            cr_assert_eq(r.status, 400);
            cr_assert_str_eq(r.field, "path");
            cr_assert(r.close);
        }
    }
    hs_refusal r;
    hs_refuse_nul_target(&r);
    cr_assert_eq(r.status, 400);
    cr_assert_str_eq(r.field, "path");
}

Test(http_strict, json_media_types)
{
    static const char *const yes[] = {
        "application/json",
        "Application/JSON",
        " application/json ",
        "application/json;charset=utf-8",
        "application/json; Charset=\"UTF-8\"",
        "application/problem+json",
        "application/vnd.colimpact.v1+json; charset=utf-8; q=1",
        "application/json;",
    };
    static const char *const no[] = {
        "",
        "text/plain",
        "text/json",
        "application/x-www-form-urlencoded",
        "multipart/form-data; boundary=x",
        "application/jsonx",
        "application/json5",
        "application/+json",
        "application/json; charset=latin-1",
        "application/json; charset=",
        "application/json; charset=\"utf-8",
        "application/json x",
        "application /json",
        "application/json, text/plain",
        "*/*",
    };
    for (size_t i = 0; i < sizeof yes / sizeof yes[0]; i++)
        cr_assert(hs_is_json_type(yes[i]), "\"%s\" should be JSON", yes[i]);
    for (size_t i = 0; i < sizeof no / sizeof no[0]; i++)
        cr_assert(!hs_is_json_type(no[i]), "\"%s\" should not be JSON", no[i]);
}

Test(http_strict, media_refusals_are_415_and_keep_the_connection)
{
    hs_headers h;
    hs_refusal r;
    memset(&h, 0, sizeof h);
    memset(&r, 0, sizeof r);
    cr_assert(hs_check_media(&h, &r)); /* no Content-Type at all */
    cr_assert_eq(r.status, 415);
    cr_assert_str_eq(r.code, "unsupported_media_type");
    cr_assert_str_eq(r.field, "Content-Type");
    cr_assert(!r.close);
    cr_assert(strstr(r.message, "application/json") && strstr(r.message, "+json"), "%s", r.message);

    hs_headers_add(&h, "Content-Type", "application/json");
    memset(&r, 0, sizeof r);
    cr_assert(!hs_check_media(&h, &r));
    hs_headers_add(&h, "content-type", "application/json");
    cr_assert(hs_check_media(&h, &r)); /* two of them */
    cr_assert_eq(r.status, 415);

    memset(&h, 0, sizeof h);
    hs_headers_add(&h, "Content-Type", "text/plain\x80\"");
    cr_assert(hs_check_media(&h, &r));
    cr_assert(strstr(r.message, "\"text/plain?\"\""), "%s", r.message); /* printable ASCII only */
}
