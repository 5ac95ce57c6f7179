/*
 * test_json.c - server/jsonutil: the strict syntax check and exact numbers.
 */
#include <criterion/criterion.h>

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "jsonutil.h"
#include "jsonw.h"

static int syntax_ok(const char *s, size_t n)
{
    return ju_check_syntax(s, n, NULL, NULL) == 0;
}

#define OK(lit)  cr_expect(syntax_ok(lit, sizeof lit - 1), "refused valid JSON: %s", lit)
#define BAD(lit) cr_expect(!syntax_ok(lit, sizeof lit - 1), "accepted invalid JSON: %s", lit)

Test(json, accepts_rfc8259)
{
    OK("{}");
    OK("[]");
    OK(" \t\r\n{ } \n");
    OK("0");
    OK("-0");
    OK("-0.0e-0");
    OK("1E+5");
    OK("123.456e789");
    OK("true");
    OK("null");
    OK("\"\"");
    OK("\"\\\" \\\\ \\/ \\b \\f \\n \\r \\t \\u00e9 \\uD83D\\uDE00\"");
    OK("\"\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80\"");
    OK("{\"a\":[1,2,{\"b\":null,\"c\":[]}],\"d\":\"e\"}");
}

Test(json, refuses_what_cjson_would_let_through)
{
    BAD("");
    BAD("   ");
    BAD("01");
    BAD("-01");
    BAD("1.");
    BAD(".5");
    BAD("+1");
    BAD("1e");
    BAD("1e+");
    BAD("-");
    BAD("NaN");
    BAD("Infinity");
    BAD("[1,]");
    BAD("{\"a\":1,}");
    BAD("{\"a\"}");
    BAD("{a:1}");
    BAD("{\"a\" 1}");
    BAD("'a'");
    BAD("\"\\x\"");
    BAD("\"\\u12\"");
    BAD("\"\\u12g4\"");
    BAD("\"abc");
    BAD("nul");
    BAD("truex");
    BAD("{} {}");
    BAD("\"\\u0000\"");
    BAD("\"\\uD800\"");
    BAD("\"\\uDC00\"");
    BAD("\"\\uD800\\u0041\"");
    BAD("\"a\tb\"");
    BAD("\"\x80\"");
    BAD("\"\xc0\xaf\"");         /* overlong */
    BAD("\"\xe0\x80\xaf\"");     /* overlong */
    BAD("\"\xed\xa0\x80\"");     /* UTF-8 encoded surrogate */
    BAD("\"\xf4\x90\x80\x80\""); /* above U+10FFFF */
    BAD("\"\xc3\"");             /* truncated */
    BAD("\xef\xbb\xbf{}");       /* byte order mark */
    /* A NUL inside the given length. */
    cr_expect(!syntax_ok("{}\0", 3));
    cr_expect(!syntax_ok("\"a\0b\"", 5));
}

Test(json, limits)
{
    char deep[200];
    size_t n = 0;
    for (int i = 0; i < JU_MAX_DEPTH; i++)
        deep[n++] = '[';
    for (int i = 0; i < JU_MAX_DEPTH; i++)
        deep[n++] = ']';
    cr_expect(syntax_ok(deep, n), "depth %d refused", JU_MAX_DEPTH);
    n = 0;
    for (int i = 0; i <= JU_MAX_DEPTH; i++)
        deep[n++] = '[';
    for (int i = 0; i <= JU_MAX_DEPTH; i++)
        deep[n++] = ']';
    cr_expect(!syntax_ok(deep, n), "depth %d accepted", JU_MAX_DEPTH + 1);

    char num[80];
    memset(num, '1', sizeof num);
    cr_expect(syntax_ok(num, JU_MAX_NUMBER), "%d-digit number refused", JU_MAX_NUMBER);
    cr_expect(!syntax_ok(num, JU_MAX_NUMBER + 1), "%d-digit number accepted", JU_MAX_NUMBER + 1);

    size_t off = 99;
    const char *why = NULL;
    cr_expect_eq(ju_check_syntax("{\"a\":01}", 8, &off, &why), -1);
    cr_expect_eq(off, 6u, "offset %zu", off);
    cr_expect_not_null(why);
}

static void expect_format(double x, const char *want)
{
    char buf[JU_NUMBER_BUF];
    ju_format_number(x, buf);
    cr_expect_str_eq(buf, want);
}

Test(json, number_format)
{
    expect_format(6.0, "6");
    expect_format(0.01, "0.01");
    expect_format(-0.0, "0");
    expect_format(1e300, "1e+300");
    expect_format(0.1 + 0.2, "0.30000000000000004");
    expect_format(NAN, "null");
    expect_format(INFINITY, "null");
    expect_format(-INFINITY, "null");
}

static uint64_t rng = 0x9E3779B97F4A7C15u;
static uint64_t next_u64(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return rng;
}

Test(json, numbers_round_trip_exactly)
{
    char buf[JU_NUMBER_BUF];
    int bad = 0, tried = 0;
    double special[] = {5e-324,    2.2250738585072014e-308, 1.7976931348623157e308, 0.1, 1.0 / 3.0,
                        2.0 / 3.0, 123456789.12345678};
    for (size_t i = 0; i < sizeof special / sizeof special[0]; i++) {
        ju_format_number(special[i], buf);
        cr_expect_eq(strtod(buf, NULL), special[i], "%s", buf);
    }
    while (tried < 200000) {
        uint64_t bits = next_u64();
        double x;
        memcpy(&x, &bits, sizeof x);
        if (!isfinite(x))
            continue;
        tried++;
        int len = ju_format_number(x, buf);
        if (strtod(buf, NULL) != x || (size_t)len != strlen(buf) || !syntax_ok(buf, (size_t)len))
            bad++;
    }
    cr_expect_eq(bad, 0, "%d of %d doubles do not round-trip", bad, tried);
}

Test(json, arrays)
{
    double x[] = {1.5, -2.0, 0.1};
    unsigned char f[] = {0, 1, 7};
    strbuf b = STRBUF_INIT;
    jwriter w;
    jw_init(&w, &b);
    jw_obj(&w, NULL);
    jw_num_array(&w, "x", x, 3, 2.0);
    jw_flag_array(&w, "f", f, 3);
    jw_num_array(&w, "empty", x, 0, 1.0);
    jw_end_obj(&w);
    char *s = sb_finish(&b);
    cr_expect_str_eq(s, "{\"x\":[3,-4,0.2],\"f\":[0,1,1],\"empty\":[]}");
    free(s);
}
